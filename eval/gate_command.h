#pragma once

#include <optional>
#include <ostream>
#include <string>

#include "eval/cli_forward.h"
#include "eval/gate.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct GateOptions {
  std::string skill;  // or all skills
  bool all = false;
  bool dynamic = false;         // also re-run every recorded suite and compare
  std::optional<int> episodes;  // dynamic: only the first N episodes of each recorded suite
  std::string policy;           // dynamic: a candidate policy in place of the skill's own
  std::string policy_mapping;   // a served policy's observation mapping (--policy-mapping)
  // Static: one policy call to the served policy (--policy ws://..., or the manifest's
  // policy_extras.server), its reply checked against the bound action groups. Plain gates never
  // contact a server.
  bool probe_remote = false;
  std::string junit;  // write JUnit XML here
  int jobs = 1;
  std::string renderer = "auto";
};

// Runs the gate; every case is printed with its reason. Returns 0 when all pass, 1 when any
// fails, 2 on bad input.
int GateCommand(const Workspace& ws, const GateOptions& options, std::ostream& out,
                std::ostream& err);

std::vector<GateCase> RunGate(const Workspace& ws, const GateOptions& options);

// `rsim gate`'s flags (eval/cli.cc registers the command).
void AddGateFlags(CLI::App& command, GateOptions& options);

}  // namespace rsim::eval
