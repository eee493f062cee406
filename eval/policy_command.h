#pragma once

// `rsim policy`: ONNX models on rsim's own executor (nn/).
//   inspect MODEL.onnx                       IR/opset, producer, inputs/outputs, metadata, op
//                                            histogram, the nodes rsim cannot run
//   run MODEL.onnx --input NAME=F.npy ...    runs the model once (or --repeat N times, timed,
//                                            --profile: per op type too) and
//       [--output [NAME=]F.npy ...]          writes or prints its outputs
//   conformance [--markdown F.md]            the ONNX node conformance cases against the skip list

#include <ostream>
#include <string>
#include <vector>

#include "eval/cli_forward.h"

namespace rsim::eval {

struct Workspace;

struct PolicyOptions {
  std::string action;                // "inspect", "run" or "conformance" (set by the parser)
  std::string model;                 // MODEL.onnx
  std::vector<std::string> inputs;   // NAME=FILE.npy, or FILE.npy for a one-input model
  std::vector<std::string> outputs;  // NAME=FILE.npy, or FILE.npy for a one-output model
  int repeat = 1;                    // run: calls to time (the first is the warm-up)
  bool profile = false;              // run: with repeat, the time per op type
  std::string markdown;              // conformance: where to write the table
  std::string data_dir;              // conformance: the ONNX node cases
  std::string skips;                 // conformance: the skip list
};

// Runs the parsed subcommand. Returns 0; 3 when inspect finds nodes rsim cannot run; 1 when
// conformance finds a case that fails without a skip entry. Throws InputError for a bad model or
// .npy file or a wrong input (the CLI exits 2) and rsim::Error for a failure while running (4).
int PolicyCommand(const PolicyOptions& options, std::ostream& out, std::ostream& err);

// `rsim policy`'s subcommands and flags, and its entry for eval/cli.cc's table (the workspace is
// unused: a model file in, numbers out).
void AddPolicyFlags(CLI::App& command, PolicyOptions& options);
int RunPolicyCli(const Workspace& ws, const PolicyOptions& options, std::ostream& out,
                 std::ostream& err);

}  // namespace rsim::eval
