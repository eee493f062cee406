#include "sim/task.h"

#include <algorithm>
#include <cmath>

#include "manifest/field_reader.h"
#include "manifest/yaml_document.h"

namespace rsim::sim {
namespace {

using manifest::ListOf;
using manifest::Number;
using manifest::ObjectReader;

void ParseTaskFields(ObjectReader& r, TaskSpec& t, std::string& scene) {
  r.Required("task", t.name,
             manifest::String({.pattern = "^[a-z][a-z0-9_]*$", .expected = "a task name"}));
  r.Required("embodiment", t.embodiment,
             manifest::String({.pattern = "^[a-z][a-z0-9_]*$",
                               .expected = "the name of the embodiment folder task.yaml sits in"}));
  r.Required("description", t.description, manifest::String({.min_length = 1, .max_length = 500}));
  r.Default("scene", scene, manifest::String({.min_length = 1}), "MJCF, relative to task.yaml");
  r.Required("control_hz", t.control_hz, Number({.exclusive_minimum = 0.0}));
  r.Required("episode_steps", t.episode_steps, manifest::Integer({.minimum = 1}));
  r.Required("keyframe", t.keyframe, manifest::String({.min_length = 1}));
  r.Default("objects", t.objects, manifest::AnyMapping(), "object sizes, in metres");
  r.Default("randomize", t.randomize, manifest::AnyMapping(),
            "reset ranges drawn from the episode seed, name -> [lo, hi]");
}

}  // namespace

int TaskSpec::Substeps(const mjModel& model) const {
  const double steps = 1.0 / (control_hz * model.opt.timestep);
  const double rounded = std::round(steps);
  if (rounded < 1 || std::abs(steps - rounded) > 1e-6) {
    throw Error(file.string() + ": error: control_hz " + std::to_string(control_hz) +
                " is not a whole number of physics steps of " + std::to_string(model.opt.timestep) +
                " s");
  }
  return static_cast<int>(rounded);
}

double TaskSpec::ObjectNumber(const std::string& pointer) const {
  const nlohmann::json::json_pointer path(pointer);
  if (!objects.contains(path) || !objects.at(path).is_number()) {
    throw Error(file.string() + ": error: objects" + pointer +
                " is missing or not a number; expected a number (metres unless the key says)");
  }
  return objects.at(path).get<double>();
}

TaskSpec LoadTaskSpec(const std::filesystem::path& task_yaml) {
  const manifest::YamlDocument doc = manifest::LoadYamlFile(task_yaml);
  manifest::Context ctx(doc.file);
  ObjectReader reader(ctx, doc.root, "");
  TaskSpec spec;
  std::string scene = "scene.xml";
  ParseTaskFields(reader, spec, scene);
  reader.Finish();
  spec.file = task_yaml;
  if (const YAML::Mark mark = ctx.MarkOf("keyframe"); mark.line >= 0) {
    spec.keyframe_line = mark.line + 1;
    spec.keyframe_column = mark.column + 1;
  }
  spec.scene_xml = (task_yaml.parent_path() / scene).lexically_normal();
  spec.robot_file = task_yaml.parent_path().parent_path() / "robot.yaml";
  for (const auto& [name, range] : spec.randomize.items()) {
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
        range[0].get<double>() > range[1].get<double>()) {
      ctx.ErrorAtPath("randomize." + name, "a range is [lo, hi] with lo <= hi", range.dump(),
                      "two numbers");
    }
  }
  if (!std::filesystem::is_regular_file(spec.scene_xml)) {
    ctx.ErrorAtPath("scene", "scene file not found", spec.scene_xml.string(), "an MJCF file");
  }
  if (spec.embodiment != task_yaml.parent_path().parent_path().filename().string() &&
      !spec.embodiment.empty()) {
    ctx.ErrorAtPath("embodiment", "task.yaml sits in another embodiment's folder", spec.embodiment,
                    task_yaml.parent_path().parent_path().filename().string());
  }
  ctx.ThrowIfErrors();
  return spec;
}

}  // namespace rsim::sim
