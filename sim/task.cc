#include "sim/task.h"

#include "sim/scene.h"

#include <algorithm>
#include <cmath>

#include "manifest/field_reader.h"
#include "manifest/yaml_document.h"

namespace rsim::sim {
namespace {

using manifest::ListOf;
using manifest::Number;
using manifest::ObjectReader;

// reference_scene as written: paths relative to task.yaml, resolved by LoadTaskSpec.
struct ReferenceSceneFields {
  std::string package, version, root, hashes, fetch;
};

void ParseReferenceScene(ObjectReader& r, ReferenceSceneFields& s) {
  r.Required("package", s.package,
             manifest::String({.pattern = "^[A-Za-z0-9][A-Za-z0-9._-]*$",
                               .expected = "the package's PyPI name, e.g. gym-aloha"}));
  r.Required("version", s.version,
             manifest::String({.pattern = "^[0-9][A-Za-z0-9.+-]*$",
                               .expected = "the pinned version, e.g. 0.1.5"}));
  r.Required("root", s.root, manifest::String({.min_length = 1}),
             "where the set-up unpacked the package, relative to task.yaml");
  r.Required("hashes", s.hashes, manifest::String({.min_length = 1}),
             "sha256sum list of every file it ships, paths relative to root");
  r.Required("fetch", s.fetch, manifest::String({.min_length = 1}),
             "the command that unpacks it (named when a file is missing or differs)");
}

struct TaskFields {
  std::string scene = "scene.xml";
  std::string robot = "../robot.yaml";
  std::optional<std::string> ledger;
  std::optional<ReferenceSceneFields> reference_scene;
};

void ParseTaskFields(ObjectReader& r, TaskSpec& t, TaskFields& f) {
  r.Required("task", t.name,
             manifest::String({.pattern = "^[a-z][a-z0-9_]*$", .expected = "a task name"}));
  r.Required("embodiment", t.embodiment,
             manifest::String({.pattern = "^[a-z][a-z0-9_]*$",
                               .expected = "the name of the embodiment folder task.yaml sits in"}));
  r.Required("description", t.description, manifest::String({.min_length = 1, .max_length = 500}));
  r.Default("scene", f.scene, manifest::String({.min_length = 1}), "MJCF, relative to task.yaml");
  r.Default("robot", f.robot, manifest::String({.min_length = 1}),
            "the robot file, relative to task.yaml (default: the embodiment's)");
  r.Required("control_hz", t.control_hz, Number({.exclusive_minimum = 0.0}));
  r.Required("episode_steps", t.episode_steps, manifest::Integer({.minimum = 1}));
  r.Default("keyframe", t.keyframe, manifest::String({.min_length = 1}),
            "the reset keyframe; a task whose reset writes the whole state needs none");
  r.Default("objects", t.objects, manifest::AnyMapping(), "object sizes, in metres");
  r.Default("randomize", t.randomize, manifest::AnyMapping(),
            "reset ranges drawn from the episode seed, name -> [lo, hi]");
  r.Optional("reference_scene", f.reference_scene,
             manifest::ObjectOf<ReferenceSceneFields>("ReferenceScene", ParseReferenceScene),
             "the scene is another project's, as its package ships it");
  r.Optional("ledger", f.ledger, manifest::String({.min_length = 1}),
             "the reference's initial state per episode, relative to task.yaml");
  r.Default("model_writes", t.model_writes, manifest::AnyMapping(),
            "model values the reference writes before any episode: {eq_data: {INDEX: [...]}}");
}

}  // namespace

void ApplyModelWrites(const TaskSpec& spec, mjModel& model) {
  if (!spec.model_writes.contains("eq_data")) return;
  for (const auto& [key, values] : spec.model_writes["eq_data"].items()) {
    const std::string where = spec.file.string() + ": error: model_writes.eq_data." + key;
    int index = -1;
    try {
      index = std::stoi(key);
    } catch (const std::exception&) {
      throw Error(where + ": not an equality index; expected 0 ... " +
                  std::to_string(model.neq - 1));
    }
    if (index < 0 || index >= model.neq) {
      throw Error(where + ": equality " + key + " is past the scene's " +
                  std::to_string(model.neq) + " equalities");
    }
    // The reference may write fewer fields than this MuJoCo has (3.3.0 had 11); the rest keep
    // their compiled values.
    if (!values.is_array() || values.empty() || values.size() > mjNEQDATA) {
      throw Error(where + ": expected 1 ... " + std::to_string(mjNEQDATA) + " numbers; got " +
                  values.dump());
    }
    for (int k = 0; k < static_cast<int>(values.size()); ++k) {
      model.eq_data[index * mjNEQDATA + k] = values[static_cast<std::size_t>(k)].get<double>();
    }
  }
}

ModelPtr LoadTaskModel(const TaskSpec& spec, const std::filesystem::path& own_root) {
  ModelPtr model =
      LoadModel(spec.scene_xml, spec.reference_scene ? spec.reference_scene->root : own_root);
  ApplyModelWrites(spec, *model);
  return model;
}

ModelPtr CopyModel(const mjModel& model) {
  ModelPtr copy(mj_copyModel(nullptr, &model));
  if (!copy) throw Error("MuJoCo could not copy the model (out of memory?)");
  return copy;
}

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
  TaskFields fields;
  ParseTaskFields(reader, spec, fields);
  reader.Finish();
  spec.file = task_yaml;
  if (const YAML::Mark mark = ctx.MarkOf("keyframe"); mark.line >= 0) {
    spec.keyframe_line = mark.line + 1;
    spec.keyframe_column = mark.column + 1;
  }
  const std::filesystem::path folder = task_yaml.parent_path();
  spec.scene_xml = (folder / fields.scene).lexically_normal();
  spec.robot_file = (folder / fields.robot).lexically_normal();
  if (fields.reference_scene) {
    const ReferenceSceneFields& r = *fields.reference_scene;
    spec.reference_scene = ReferenceScene{.package = r.package,
                                          .version = r.version,
                                          .root = (folder / r.root).lexically_normal(),
                                          .hashes = (folder / r.hashes).lexically_normal(),
                                          .fetch = r.fetch};
    if (!std::filesystem::is_regular_file(spec.reference_scene->hashes)) {
      ctx.ErrorAtPath("reference_scene.hashes", "hash list not found",
                      spec.reference_scene->hashes.string(), "a sha256sum file");
    }
  }
  for (const auto& [name, range] : spec.randomize.items()) {
    if (!range.is_array() || range.size() != 2 || !range[0].is_number() || !range[1].is_number() ||
        range[0].get<double>() > range[1].get<double>()) {
      ctx.ErrorAtPath("randomize." + name, "a range is [lo, hi] with lo <= hi", range.dump(),
                      "two numbers");
    }
  }
  if (!std::filesystem::is_regular_file(spec.scene_xml)) {
    ctx.ErrorAtPath("scene",
                    spec.reference_scene
                        ? "scene file not found: " + spec.reference_scene->package + " " +
                              spec.reference_scene->version + " is not unpacked; run " +
                              spec.reference_scene->fetch
                        : std::string("scene file not found"),
                    spec.scene_xml.string(), "an MJCF file");
  }
  if (fields.ledger) {
    spec.ledger = (folder / *fields.ledger).lexically_normal();
    if (!std::filesystem::is_regular_file(*spec.ledger)) {
      ctx.ErrorAtPath("ledger", "ledger not found", spec.ledger->string(), "a JSON file");
    }
  }
  for (const auto& [key, value] : spec.model_writes.items()) {
    if (key != "eq_data" || !value.is_object()) {
      ctx.ErrorAtPath("model_writes." + key, "unknown model write", key,
                      "eq_data: {INDEX: [numbers]}");
    }
  }
  if (!std::filesystem::is_regular_file(spec.robot_file)) {
    ctx.ErrorAtPath("robot", "robot file not found", spec.robot_file.string(), "a robot.yaml");
  }
  if (spec.embodiment != folder.parent_path().filename().string() && !spec.embodiment.empty()) {
    ctx.ErrorAtPath("embodiment", "task.yaml sits in another embodiment's folder", spec.embodiment,
                    folder.parent_path().filename().string());
  }
  ctx.ThrowIfErrors();
  return spec;
}

}  // namespace rsim::sim
