#pragma once

// A compiled MuJoCo scene: the model, loaded once and shared read-only by every worker.

#include <filesystem>
#include <string>

#include "core/error.h"
#include "manifest/compatibility.h"
#include "sim/mujoco_ptr.h"

namespace rsim::sim {

// A scene that cannot be loaded: MuJoCo's compiler message, which names the XML line.
class SceneError : public Error {
 public:
  using Error::Error;
};

// Compiles `xml_path`. Throws SceneError with MuJoCo's message (file, line and element) if the
// MJCF does not compile, or if an <include> or asset file would leave the scene's folder tree
// `confine_to` (default: the folder of xml_path's parent, i.e. the embodiment folder).
ModelPtr LoadModel(const std::filesystem::path& xml_path,
                   const std::filesystem::path& confine_to = {});

// Compiles MJCF text (tests). Throws SceneError.
ModelPtr LoadModelFromString(const std::string& xml);

// What the compiled model offers to the compatibility checker.
manifest::SceneSurface ExtractSurface(const mjModel& model, const std::string& source);

}  // namespace rsim::sim
