#include "eval/check_command.h"

#include <algorithm>

#include "eval/cli.h"
#include "manifest/field_reader.h"
#include "manifest/suite.h"
#include "manifest/vocabulary.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

std::string ChooseEmbodiment(const Workspace& ws, const manifest::Manifest& m,
                             const std::string& requested) {
  const auto& canonical = manifest::CanonicalEmbodiments();
  if (!requested.empty()) {
    if (std::find(canonical.begin(), canonical.end(), requested) == canonical.end()) {
      ThrowInputError("--embodiment", "unknown embodiment '" + requested + "'",
                      "one of " + manifest::JoinChoices(canonical),
                      manifest::ClosestMatch(requested, canonical).empty()
                          ? ""
                          : "did you mean '" + manifest::ClosestMatch(requested, canonical) + "'?");
    }
    return requested;
  }
  for (const auto& tag : m.embodiment_tags) {
    if (std::find(canonical.begin(), canonical.end(), tag) != canonical.end() &&
        std::filesystem::is_regular_file(ws.scenes_dir() / tag / "robot.yaml")) {
      return tag;
    }
  }
  ThrowInputError("--embodiment", "the skill names no embodiment with an rsim scene",
                  "--embodiment E (one of " + manifest::JoinChoices(canonical) +
                      "), or --scene and --robot for a custom rig");
}

}  // namespace

manifest::CompatibilityReport RunCheck(const Workspace& ws, const CheckOptions& options) {
  manifest::ManifestContext context;
  context.suite_ids = manifest::SuiteIds(ws.suites_dir());
  const manifest::LoadedManifest skill =
      manifest::LoadManifest(ws.ResolveSkill(options.skill), context);

  std::filesystem::path robot_file;
  std::filesystem::path scene_file;
  if (!options.scene.empty() || !options.robot.empty()) {
    if (options.scene.empty() || options.robot.empty()) {
      ThrowInputError("--scene/--robot", "a custom rig needs both files",
                      "--scene USER.xml --robot USER_robot.yaml");
    }
    robot_file = options.robot;
    scene_file = options.scene;
  } else {
    const std::string embodiment = ChooseEmbodiment(ws, skill.manifest, options.embodiment);
    robot_file = ws.scenes_dir() / embodiment / "robot.yaml";
    if (!std::filesystem::is_regular_file(robot_file)) {
      ThrowInputError("--embodiment", "rsim has no scene for '" + embodiment + "' yet",
                      "an embodiment with a folder under " + ws.scenes_dir().string());
    }
  }
  const manifest::LoadedRobot robot = manifest::LoadRobot(robot_file);
  if (scene_file.empty()) scene_file = robot.mjcf_path;
  const sim::ModelPtr model = sim::LoadModel(
      scene_file, options.scene.empty() ? robot.file.parent_path()
                                        : std::filesystem::path(options.scene).parent_path());
  const manifest::SceneSurface surface = sim::ExtractSurface(*model, scene_file.string());
  manifest::RenderRequest render{options.width, options.height};
  return manifest::CheckCompatibility(skill.manifest, robot.robot, surface, render);
}

int CheckCommand(const Workspace& ws, const CheckOptions& options, std::ostream& out) {
  const manifest::CompatibilityReport report = RunCheck(ws, options);
  if (options.json) {
    out << report.ToJson().dump(2) << '\n';
  } else {
    out << report.Format();
  }
  return report.ok() ? kExitOk : kExitMismatch;
}

}  // namespace rsim::eval
