#pragma once

// `rsim run`: roll out episodes of a skill (or of a bare embodiment) and report them.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct RunOptions {
  std::string skill;             // a skill; or empty with `embodiment` for a run without one
  std::string embodiment;        // default: the skill's embodiment
  std::string task;              // default: the skill's evaluated task, else the embodiment's first
  std::string policy;            // registered policy or ws://HOST:PORT; default: the skill's own
  std::string policy_mapping;    // a served policy's observation mapping
  std::optional<int> max_steps;  // default: the task's episode length
  int episodes = 1;
  std::optional<std::uint64_t> seed;  // first episode's seed; default: the suite's base seed
  std::string video;                  // write an H.264 mp4 of the observed camera
  std::string json;                   // write per-episode results and the summary
  std::string renderer = "auto";      // auto | gpu | cpu
  std::optional<int> width, height;
  std::string command_line;  // recorded in the JSON
};

// Returns the exit code: 0 when every episode ran (whatever its success), 2 on bad input (no
// --skill and no --embodiment, --episodes < 1). Throws MismatchError and PolicyUnavailable from
// Session::Open, InputError and rsim::Error: RunCli maps them to 3, 2, 2 and 4.
int RunCommand(const Workspace& ws, const RunOptions& options, std::ostream& out,
               std::ostream& err);

// `rsim run`'s flags (eval/cli.cc registers the command).
void AddRunFlags(CLI::App& command, RunOptions& options);

}  // namespace rsim::eval
