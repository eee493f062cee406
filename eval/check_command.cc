#include "eval/check_command.h"

#include <algorithm>

#include "core/strings.h"
#include "eval/cli.h"
#include "eval/command.h"
#include "eval/matrix.h"
#include "manifest/suite.h"
#include "sim/scene.h"
#include "sim/task.h"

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
  }
  std::optional<sim::TaskSpec> task;
  std::filesystem::path embodiment_dir;
  if (options.scene.empty()) {
    const std::string embodiment = ChooseEmbodiment(ws, skill.manifest, options.embodiment);
    embodiment_dir = ws.EmbodimentDir(embodiment);
    robot_file = embodiment_dir / "robot.yaml";
    if (!options.task.empty()) {
      ws.embodiments().FindTask(embodiment, options.task);  // throws, listing the tasks
      task = sim::LoadTaskSpec(embodiment_dir / options.task / "task.yaml");
      robot_file = task->robot_file;
      scene_file = task->scene_xml;
    }
  } else if (!options.task.empty()) {
    ThrowInputError("--task", "a task brings its own scene", "--task or --scene/--robot, not both");
  }
  const manifest::LoadedRobot robot = manifest::LoadRobot(robot_file);
  if (scene_file.empty()) scene_file = robot.mjcf_path;
  // A task's scene loads as the session loads it; a robot's or a custom rig's from its folder.
  const sim::ModelPtr model =
      task ? sim::LoadTaskModel(*task, embodiment_dir)
           : sim::LoadModel(scene_file, options.scene.empty()
                                            ? robot.file.parent_path()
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

void AddCheckFlags(CLI::App& c, CheckCliOptions& o) {
  c.add_option("--skill", o.check.skill, "Skill name under rskills/, folder or rskill.yaml");
  c.add_flag("--all", o.all,
             "Every in-tree skill on every embodiment, against the expected matrix (exit 1 on "
             "any difference)");
  c.add_option("--expected", o.expected,
               "The expected matrix for --all (default: rskills/compatibility_matrix.yaml)");
  c.add_option("--embodiment", o.check.embodiment,
               "Embodiment to check against (default: the skill's first with a scene)");
  c.add_option("--task", o.check.task,
               "A task of --embodiment: check against its own scene and robot file");
  c.add_option("--scene", o.check.scene, "A custom rig's MJCF (with --robot)");
  c.add_option("--robot", o.check.robot, "The robot file describing --scene");
  c.add_option("--width", o.check.width, "Render width (default: each camera's own)");
  c.add_option("--height", o.check.height, "Render height (default: each camera's own)");
  c.add_flag("--json", o.check.json, "Print the report as JSON");
}

int RunCheckCli(const Workspace& ws, const CheckCliOptions& o, std::ostream& out,
                std::ostream& err) {
  if (o.all) {
    const std::string expected =
        o.expected.empty() ? (ws.skills_dir() / "compatibility_matrix.yaml").string() : o.expected;
    return CheckAllCommand(ws, expected, out);
  }
  if (o.check.skill.empty()) {
    err << "rsim check: give --skill S or --all\n";
    return kExitBadInput;
  }
  return CheckCommand(ws, o.check, out);
}

}  // namespace rsim::eval
