#pragma once

// `rsim replay`: a recorded observation sequence through a skill's policy and its chunk schedule
// (eval/action_schedule.h), no physics: the actions an episode with those observations would
// apply, step by step. How an imported policy is compared with its origin over a whole episode
// (policies/export/import_lerobot.py --episode-check).

#include <ostream>
#include <string>
#include <vector>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct ReplayOptions {
  std::string skill;
  std::string embodiment;           // default: the skill's first with a scene
  std::string state;                // .npy, float32 or float64 [T, state dim], in action units
  std::vector<std::string> images;  // KEY=F.npy, uint8 [T, H, W, 3] RGB, row 0 at the top
  std::string out;                  // .npy, float64 [T, action dim]
};

// Opens the skill's session (checks included), then for t = 0..T-1 feeds observation t and
// writes the action the schedule takes. Throws rsim::InputError naming the flag and file (a
// policy that reads the simulator, such as a scripted expert; a missing camera, an image of another
// size than the skill renders, a state of the wrong width, sequences of different lengths), what
// Session::Open throws, rsim::Error when the policy fails or returns a chunk of the wrong shape
// (with the step).
int ReplayCommand(const Workspace& ws, const ReplayOptions& options, std::ostream& out,
                  std::ostream& err);

void AddReplayFlags(CLI::App& command, ReplayOptions& options);

}  // namespace rsim::eval
