#pragma once

// `rsim bench`: rsim's harness overheads measured side by side with bare MuJoCo in one run, as
// ratios (rsim over bare), each the median of several repeats, plus the raw numbers and the
// machine they were measured on; and, where their PyPI packages import, against the peers users
// would otherwise run: ONNX Runtime for the policy call, gym-aloha for whole episodes.

#include <ostream>
#include <string>

#include "eval/workspace.h"

namespace rsim::eval {

struct BenchOptions {
  bool quick = false;        // fewer episodes, frames and repeats (minutes on 2 cores)
  std::string json;          // where to write the report
  std::string command_line;  // recorded in the report
  // Runs the peers (onnxruntime, gym-aloha); "" = the first of .venv-peers, .venv-export and
  // python3 that imports the peer's package.
  std::string peer_python;
};

// Runs every measurement and writes the JSON report; returns 0, or throws rsim::Error.
int BenchCommand(const Workspace& ws, const BenchOptions& options, std::ostream& out,
                 std::ostream& err);

}  // namespace rsim::eval
