#pragma once

// Another program run to completion with its output captured: how `rsim submit` talks to a
// scheduler's command-line tools (sbatch, scancel). No shell: arguments pass as they are.

#include <string>
#include <vector>

namespace rsim::eval {

struct ProcessOutput {
  int exit_code = 0;  // the program's exit status, or 128 + the signal that ended it
  std::string out;    // its standard output
  std::string err;    // its standard error
};

// Runs argv[0], looked up on PATH, with `argv`, and waits for it. Throws rsim::Error naming the
// program when it cannot be started (not found, not executable).
ProcessOutput RunProcess(const std::vector<std::string>& argv);

// Whether `program` is an executable on PATH.
bool OnPath(const std::string& program);

}  // namespace rsim::eval
