#pragma once

// `rsim bench`: rsim's harness overheads measured side by side with bare MuJoCo in one run, as
// ratios (rsim over bare), each the median of several repeats, plus the raw numbers and the
// machine they were measured on; and, where their PyPI packages import, against the peers users
// would otherwise run: ONNX Runtime for the policy call, gym-aloha for whole episodes.

#include <ostream>
#include <string>
#include <vector>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct BenchOptions {
  bool quick = false;        // fewer episodes, frames and repeats (minutes on 2 cores)
  std::string json;          // where to write the report
  std::string command_line;  // recorded in the report
  // Runs the peers (onnxruntime, gym-aloha); "" = the first of .venv-peers, .venv-export and
  // python3 that imports the peer's package.
  std::string peer_python;
  // Only the ONNX comparisons: the in-tree ACT and the benchmark model set against onnxruntime.
  bool onnx_only = false;
};

// How much the host itself moved during a run: for each bare loop, (max - min) / median of its
// repeats. The bare loops run the same work every repeat, so a wide spread is the machine (other
// jobs, a busy host under the VM), and the paired medians carry noise of that order.
struct HostNoise {
  double bare_1_thread = 0;   // physics steps/s, one thread
  double bare_2_threads = 0;  // physics steps/s, two threads
  double bare_render = 0;     // ms per frame
};
// Above this spread of a bare physics loop the report says the host was too busy for the
// physics ratios. On one 2-vCPU VM a quiet run's loops spread 0.15-0.20; three runs next to a
// busy neighbour spread 0.35-0.43, and their rollout ratios read 0.945-1.05 and their scaling
// 0.85-1.07 x bare where the quiet run read 0.98 and 0.98.
inline constexpr double kBusyHostSpread = 0.30;
// (max - min) / median of `values`; 0 for fewer than two values or a zero median.
double RelativeSpread(const std::vector<double>& values);
HostNoise MeasureHostNoise(const std::vector<double>& bare_1_thread,
                           const std::vector<double>& bare_2_threads,
                           const std::vector<double>& bare_render);
bool HostWasBusy(const HostNoise& noise);

// Runs every measurement and writes the JSON report; returns 0, or throws rsim::Error.
int BenchCommand(const Workspace& ws, const BenchOptions& options, std::ostream& out,
                 std::ostream& err);

// `rsim bench`'s flags (eval/cli.cc registers the command).
void AddBenchFlags(CLI::App& command, BenchOptions& options);

}  // namespace rsim::eval
