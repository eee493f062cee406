#pragma once

// Crash-safety testing of the write path. Every step of it that a crash could interrupt (open,
// each chunk written, fsync, close, rename, the directory's fsync) of every results file, journal
// line and manifest write-back calls WriteStep() first. RSIM_FAULT_ABORT_AT=N (read once, at the
// first step) makes the N-th such step of the process (1-based) end the process at once with
// _exit(kExitFaultInjected), as a crash there would: nothing after it runs, nothing is flushed.
// RSIM_FAULT_CHUNK_BYTES=B writes files in chunks of B bytes instead of 4 KiB, so that a test
// gets many kill points out of small files. Unset, both cost one relaxed atomic increment.

#include <cstddef>
#include <string_view>

namespace rsim::eval {

inline constexpr int kExitFaultInjected = 86;

// Counts one write-path step; ends the process if it is the chosen one. `what` (e.g. "rename
// result.json") goes into the message on stderr. Thread-safe.
void WriteStep(std::string_view what);

// The steps counted so far in this process.
long WriteStepsSoFar();

// The chunk size of file writes: 4096, or RSIM_FAULT_CHUNK_BYTES.
std::size_t WriteChunkBytes();

// RSIM_FAULT_PERTURB_ACTIONS=1 (read once): every applied action's first value moves by one ulp,
// a stand-in for an executor or kernel change that moves outputs by rounding, so that a test can
// show the replay check reporting the drift (tests/eval/gate_test.cc). Unset: false.
bool PerturbActions();

// RSIM_FAULT_FAIL_SHARD=K (read once): `rsim eval --shard K/N` fails at its plan, every time, a
// stand-in for a shard that fails for good on a scheduler (tests/eval/slurm_test.cc). Unset: -1.
int FailingShard();

// For in-process tests (typically in a fork()ed child): abort at step `n` of the steps counted
// from now on (0: never), chunks of `chunk_bytes` (0: keep). Overrides the environment.
void SetFaultInjection(long n, std::size_t chunk_bytes);

}  // namespace rsim::eval
