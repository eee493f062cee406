#pragma once

#include <ostream>
#include <string>
#include <vector>

#include "embodiments/registry.h"

namespace rsim::eval {

// Exit codes of the rsim CLI (see README "Exit codes").
enum ExitCode : int {
  kExitOk = 0,
  kExitGateFailed = 1,  // a gate or an expected verdict failed
  kExitBadInput = 2,    // bad input or usage
  kExitMismatch = 3,    // compatibility mismatch
  kExitRuntime = 4,     // runtime failure
};
// Two more, owned by the code that exits with them: kExitWatchdog (5, eval/watchdog.h) and
// kExitInterrupted (130, eval/interrupt.h).

// Runs the rsim command line `args` (args[0] is the program name), writing to `out` and `err`,
// with the embodiments of `registry` (default: the shipped ones, embodiments::Builtin()) and
// the data Workspace::Discover finds. Never throws: every error is printed and mapped to an
// exit code.
int RunCli(const std::vector<std::string>& args, const embodiments::Registry& registry,
           std::ostream& out, std::ostream& err);
int RunCli(const std::vector<std::string>& args, std::ostream& out, std::ostream& err);

}  // namespace rsim::eval
