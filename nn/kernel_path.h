#pragma once

// Which of the executor's hand-written kernel families computes: one process-wide choice, so
// that a recorded score and its replay run the same arithmetic on every CPU that offers it.
//
//   scalar  Eigen and plain loops only (every CPU, every architecture).
//   avx2    the AVX2/FMA sgemm and vector loops (nn/ops/sgemm.h, nn/ops/vector_math.h).
//   avx512  as avx2, with the sgemm's 8 x 32 AVX-512 register tile and kernels of its own
//           (padded-row, phase-plane, channel-tiled and transposed convolutions, vector MaxPool
//           rows, 16-lane softmax rows, LayerNorm two rows to a vector). Every one of them sums
//           in avx2's order: the same bits as avx2, faster (BitsOf).
//
// The default is the fastest path the CPU has: avx512, else avx2 (AVX2 and FMA), else scalar.
// A record names the path that made it and replays wherever a path with the same bits runs
// (avx2 and avx512 alike), so the faster default changes no replay. RSIM_ISA selects another path
// for a whole process (rsim's main reads it once, before any model is built).

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace rsim::nn {

enum class KernelPath { kScalar, kAvx2, kAvx512 };

std::string_view KernelPathName(KernelPath path);  // "scalar", "avx2", "avx512"
std::optional<KernelPath> ParseKernelPath(std::string_view name);

// The paths this CPU (and this build) can run, scalar first.
std::vector<KernelPath> SupportedKernelPaths();
bool KernelPathSupported(KernelPath path);
// "scalar, avx2": the supported paths, for messages.
std::string OfferedKernelPaths();

// The path whose bits `path` computes: avx512 computes avx2's, the others their own. Two paths
// with the same BitsOf give identical results on every model (tests/nn/kernel_path_test.cc).
KernelPath BitsOf(KernelPath path);

// The path kernels use now.
KernelPath ActiveKernelPath();

// Makes `path` the active one. Kernels read it as executors are built and as they run, so set it
// before building executors: one built earlier may keep weights packed for the old path. Throws
// rsim::Error when the CPU lacks it, naming the paths it has.
void SetKernelPath(KernelPath path);

// Applies RSIM_ISA when it is set. Throws rsim::Error for a name that is no kernel path (with the
// valid names) or a path this CPU lacks (with the ones it has). Returns the active path.
KernelPath ApplyKernelPathFromEnvironment();

}  // namespace rsim::nn
