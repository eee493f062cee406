#pragma once

#include <filesystem>
#include <optional>
#include <ostream>
#include <string>

#include "eval/cli_forward.h"
#include "eval/workspace.h"
#include "manifest/compatibility.h"

namespace rsim::eval {

struct CheckOptions {
  std::string skill;
  std::string embodiment;  // default: the skill's first embodiment tag with an rsim scene
  // A task of the embodiment: check against its scene and robot file (a reference task's own,
  // e.g. Meta-World's Sawyer) instead of the embodiment's robot.yaml and robot.xml.
  std::string task;
  std::string scene;                          // custom: the user's MJCF
  std::string robot;                          // custom: the user's robot file describing that scene
  std::optional<std::int64_t> width, height;  // render size (default: each camera's own)
  bool json = false;
};

// Loads the skill, its robot and scene, and checks them. Throws rsim::InputError on bad input
// (unknown skill or embodiment, invalid files) and sim::SceneError on a scene that does not load.
manifest::CompatibilityReport RunCheck(const Workspace& ws, const CheckOptions& options);

// `rsim check`: prints the report; returns 0 when compatible, 3 on any mismatch.
int CheckCommand(const Workspace& ws, const CheckOptions& options, std::ostream& out);

// `rsim check` as typed: one skill's check, or the whole matrix (--all).
struct CheckCliOptions {
  CheckOptions check;
  bool all = false;
  std::string expected;  // the matrix expectations for --all
};
void AddCheckFlags(CLI::App& command, CheckCliOptions& options);
// Exit codes as CheckCommand's; --all as CheckAllCommand's (eval/matrix.h); neither: 2.
int RunCheckCli(const Workspace& ws, const CheckCliOptions& options, std::ostream& out,
                std::ostream& err);

}  // namespace rsim::eval
