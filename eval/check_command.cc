#include "eval/check_command.h"

#include <algorithm>

#include "core/strings.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/matrix.h"
#include "manifest/suite.h"
#include "sim/scene.h"

namespace rsim::eval {
namespace {

std::string ChooseEmbodiment(const Workspace& ws, const manifest::Manifest& m,
                             const std::string& requested) {
  const auto& canonical = ws.embodiments().names();
  if (!requested.empty()) {
    ws.embodiments().Find(requested);  // throws, listing them
    return requested;
  }
  for (const auto& tag : m.embodiment_tags) {
    if (std::find(canonical.begin(), canonical.end(), tag) != canonical.end()) return tag;
  }
  ThrowInputError("--embodiment", "the skill names no embodiment with an rsim scene",
                  "--embodiment E (one of " + JoinChoices(canonical) +
                      "), or --scene and --robot for a custom rig");
}

}  // namespace

manifest::CompatibilityReport RunCheck(const Workspace& ws, const CheckOptions& options) {
  const manifest::LoadedManifest skill =
      manifest::LoadManifest(ws.ResolveSkill(options.skill), ws.ManifestContext());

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
    robot_file = ws.EmbodimentDir(embodiment) / "robot.yaml";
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

namespace {

class CheckCliCommand : public Command {
 public:
  CLI::App* Register(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "check",
        "Check a skill against an embodiment's scene: sensors onto cameras, actuators onto "
        "actuator groups; every mismatch at once (exit 3 on any)");
    c->add_option("--skill", options_.skill, "Skill name under rskills/, folder or rskill.yaml");
    c->add_flag("--all", all_,
                "Every in-tree skill on every embodiment, against the expected matrix (exit 1 "
                "on any difference)");
    c->add_option("--expected", expected_,
                  "The expected matrix for --all (default: rskills/compatibility_matrix.yaml)");
    c->add_option("--embodiment", options_.embodiment,
                  "Embodiment to check against (default: the skill's first with a scene)");
    c->add_option("--scene", options_.scene, "A custom rig's MJCF (with --robot)");
    c->add_option("--robot", options_.robot, "The robot file describing --scene");
    c->add_option("--width", options_.width, "Render width (default: each camera's own)");
    c->add_option("--height", options_.height, "Render height (default: each camera's own)");
    c->add_flag("--json", options_.json, "Print the report as JSON");
    return c;
  }
  int Run(const Workspace& ws, const std::string&, std::ostream& out, std::ostream& err) override {
    if (all_) {
      return CheckAllCommand(
          ws,
          expected_.empty() ? (ws.skills_dir() / "compatibility_matrix.yaml").string() : expected_,
          out);
    }
    if (options_.skill.empty()) {
      err << "rsim check: give --skill S or --all\n";
      return kExitBadInput;
    }
    return CheckCommand(ws, options_, out);
  }

 private:
  CheckOptions options_;
  bool all_ = false;
  std::string expected_;
};

}  // namespace

std::unique_ptr<Command> MakeCheckCommand() { return std::make_unique<CheckCliCommand>(); }

}  // namespace rsim::eval
