#include "sim/tasks/task_util.h"

#include "manifest/error.h"
#include "manifest/field_reader.h"

namespace rsim::sim::tasks {

int RequireId(const mjModel& model, const TaskSpec& spec, int type, const std::string& name) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) {
    throw Error(spec.file.string() + ": error: task '" + spec.name + "' needs " +
                mju_type2Str(type) + " '" + name + "', which " + spec.scene_xml.string() +
                " does not define");
  }
  return id;
}

std::set<int> GeomsOfBodies(const mjModel& model, const TaskSpec& spec,
                            const std::vector<std::string>& bodies) {
  std::set<int> geoms;
  for (const std::string& body : bodies) {
    const int b = RequireId(model, spec, mjOBJ_BODY, body);
    for (int g = 0; g < model.ngeom; ++g) {
      if (model.geom_bodyid[g] == b) geoms.insert(g);
    }
  }
  return geoms;
}

bool InContact(const mjData& data, const std::set<int>& a, const std::set<int>& b) {
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& c = data.contact[i];
    if (c.exclude != 0) continue;
    if ((a.count(c.geom1) && b.count(c.geom2)) || (a.count(c.geom2) && b.count(c.geom1))) {
      return true;
    }
  }
  return false;
}

double SeededUniform::Next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

std::pair<double, double> Range(const TaskSpec& spec, const std::string& name) {
  if (!spec.randomize.contains(name)) {
    throw Error(spec.file.string() + ": error: randomize." + name +
                " is missing; expected [lo, hi]");
  }
  const auto& r = spec.randomize.at(name);
  return {r.at(0).get<double>(), r.at(1).get<double>()};
}

int RequireKeyframe(const mjModel& model, const TaskSpec& spec) {
  const int key = mj_name2id(&model, mjOBJ_KEY, spec.keyframe.c_str());
  if (key >= 0) return key;
  std::vector<std::string> names;
  for (int k = 0; k < model.nkey; ++k) {
    const char* name = mj_id2name(&model, mjOBJ_KEY, k);
    names.push_back(name != nullptr ? name : "#" + std::to_string(k));
  }
  Diagnostic d;
  d.file = spec.file.string();
  d.line = spec.keyframe_line;
  d.column = spec.keyframe_column;
  d.path = "keyframe";
  d.what = "task '" + spec.name + "' resets to a keyframe that " + spec.scene_xml.string() +
           " does not define";
  d.got = "'" + spec.keyframe + "'";
  d.expected = names.empty() ? "a <key name=\"" + spec.keyframe + "\"> in the scene"
                             : "one of " + manifest::JoinChoices(names);
  if (const std::string near = manifest::ClosestMatch(spec.keyframe, names); !near.empty()) {
    d.hint = "did you mean '" + near + "'?";
  }
  throw InputError({d});
}

void ResetToKeyframe(const mjModel& model, mjData& data, int key) {
  mj_resetDataKeyframe(&model, &data, key);
}

}  // namespace rsim::sim::tasks
