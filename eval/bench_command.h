#pragma once

// `rsim bench`: rsim's harness overheads measured side by side with bare MuJoCo in one run, as
// ratios (rsim over bare), each the median of several repeats, plus the raw numbers and the
// machine they were measured on.

#include <ostream>
#include <string>

#include "eval/workspace.h"

namespace rsim::eval {

struct BenchOptions {
  bool quick = false;        // fewer episodes, frames and repeats (minutes on 2 cores)
  std::string json;          // where to write the report
  std::string command_line;  // recorded in the report
  std::string peer_python;   // runs the onnxruntime peer; "" = .venv-export's, else python3
};

// Runs every measurement and writes the JSON report; returns 0, or throws rsim::Error.
int BenchCommand(const Workspace& ws, const BenchOptions& options, std::ostream& out,
                 std::ostream& err);

}  // namespace rsim::eval
