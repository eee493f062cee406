#pragma once

// `rsim collect`: demonstrations for imitation learning, recorded from a policy (normally the
// task's scripted expert) through the same session, cameras and action map an evaluation uses.
// One HDF5 file per episode, laid out as the ACT codebase keeps its simulated episodes
// (docs/datasets.md):
//
//   episode_<i>.hdf5
//     attrs: sim=1, seed, success, max_reward, steps, task, embodiment, policy, skill
//     /observations/qpos            float64 [T, n_dof]  observation.state (action units)
//     /observations/images/<camera> uint8   [T, H, W, 3] each observed camera, row 0 at the top
//     /action                       float64 [T, n_dof]  what the policy commanded at step t
//   dataset.json: the episodes, their seeds and outcomes, and the provenance of the run.
//
// Row t holds the observation the policy saw at control step t and the action it returned.

#include <cstdint>
#include <optional>
#include <ostream>
#include <string>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct CollectOptions {
  std::string skill;   // the skill whose cameras and action contract the data is for
  std::string policy;  // default: scripted (the task's expert)
  std::string task;    // default: the skill's evaluated task
  int episodes = 50;
  // Training seeds: disjoint from the suites' evaluation seeds (1000 and up) by default.
  std::uint64_t seed = 0;
  std::optional<int> width, height;  // render size (default: the cameras' own)
  // Render settings of the suite the data is for (a policy sees at evaluation what it trained
  // on): gym-aloha's suites render with shadows and 4x MSAA, rsim's own without.
  bool shadows = false;
  int msaa_samples = 0;
  std::optional<int> max_steps;  // default: the task's episode length
  std::string out;               // folder to write; created, must not hold episodes yet
  bool only_successes = false;   // keep failed episodes out of the dataset
  std::string renderer = "auto";
  std::string command_line;
};

// Returns the exit code: 0 when the dataset was written, 2 on bad input (an out folder that
// already holds episodes, a skill without cameras), 4 when a file cannot be written. Throws
// MismatchError and PolicyUnavailable from Session::Open (RunCli: exit 3 and 2). Every file is
// written to a temporary name and renamed when complete.
int CollectCommand(const Workspace& ws, const CollectOptions& options, std::ostream& out,
                   std::ostream& err);

// `rsim collect`'s flags (eval/cli.cc registers the command).
void AddCollectFlags(CLI::App& command, CollectOptions& options);

}  // namespace rsim::eval
