#pragma once

// `rsim render`: one still of a task's reset state from a robot camera, as a PNG (thumbnails).

#include <optional>
#include <ostream>
#include <string>

#include "eval/cli_forward.h"
#include "eval/workspace.h"

namespace rsim::eval {

struct RenderStillOptions {
  std::string embodiment;
  std::string task;    // default: the embodiment's first task
  std::string camera;  // default: the robot's first camera
  std::uint64_t seed = 0;
  std::optional<int> width, height;  // default: the camera's declared size
  bool shadows = true;               // a still can afford shadows
  int msaa_samples = 4;
  std::string out;
  std::string renderer = "auto";
};

// Writes the PNG; returns 0, or throws rsim::InputError / rsim::Error.
int RenderStillCommand(const Workspace& ws, const RenderStillOptions& options, std::ostream& out,
                       std::ostream& err);

// `rsim render`'s flags (eval/cli.cc registers the command).
void AddRenderFlags(CLI::App& command, RenderStillOptions& options);

}  // namespace rsim::eval
