#include "sim/scene_task.h"

#include <cmath>

#include "core/error.h"
#include "core/strings.h"

namespace rsim::sim {

double SeededUniform::Next() {
  std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  z ^= z >> 31;
  return static_cast<double>(z >> 11) * 0x1.0p-53;
}

int RequireId(const mjModel& model, const TaskSpec& spec, int type, const std::string& name) {
  const int id = mj_name2id(&model, type, name.c_str());
  if (id < 0) {
    throw Error(spec.file.string() + ": error: task '" + spec.name + "' needs " +
                mju_type2Str(type) + " '" + name + "', which " + spec.scene_xml.string() +
                " does not define");
  }
  return id;
}

int RequireKeyframe(const mjModel& model, const TaskSpec& spec) {
  if (spec.keyframe.empty()) {
    ThrowInputError(spec.file.string() + ": keyframe",
                    "task '" + spec.name + "' resets to a keyframe and task.yaml names none",
                    "keyframe: NAME, a <key> of " + spec.scene_xml.string());
  }
  const int key = mj_name2id(&model, mjOBJ_KEY, spec.keyframe.c_str());
  if (key >= 0) return key;
  std::vector<std::string> names;
  for (int k = 0; k < model.nkey; ++k) {
    const char* name = mj_id2name(&model, mjOBJ_KEY, k);
    names.push_back(name != nullptr ? name : "#" + std::to_string(k));
  }
  Diagnostic d =
      UnknownChoice(spec.file.string(),
                    "task '" + spec.name + "' resets to a keyframe that " +
                        spec.scene_xml.string() + " does not define",
                    spec.keyframe, names, "a <key name=\"" + spec.keyframe + "\"> in the scene");
  d.line = spec.keyframe_line;
  d.column = spec.keyframe_column;
  d.path = "keyframe";
  throw InputError({d});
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

void PositionInFrame(const mjData& data, int body, int frame, double local[3]) {
  const double* p = data.xpos + 3 * body;
  const double* f = data.xpos + 3 * frame;
  const double* r = data.xmat + 9 * frame;  // the frame's axes are the columns
  const double d[3] = {p[0] - f[0], p[1] - f[1], p[2] - f[2]};
  for (int i = 0; i < 3; ++i) local[i] = r[i] * d[0] + r[3 + i] * d[1] + r[6 + i] * d[2];
}

TwoFingerGrasp::TwoFingerGrasp(const mjModel& model, const TaskSpec& spec,
                               const std::string& object_geom, const std::string& table_geom,
                               const std::string& finger_a_body, const std::string& finger_b_body)
    : object_({RequireId(model, spec, mjOBJ_GEOM, object_geom)}),
      table_({RequireId(model, spec, mjOBJ_GEOM, table_geom)}),
      finger_a_(GeomsOfBodies(model, spec, {finger_a_body})),
      finger_b_(GeomsOfBodies(model, spec, {finger_b_body})) {}

TwoFingerGrasp::Contacts TwoFingerGrasp::Read(const mjData& data) const {
  return {InContact(data, object_, finger_a_), InContact(data, object_, finger_b_),
          InContact(data, object_, table_)};
}

void PlaceFree(const mjModel& model, mjData& data, int joint, double x, double y) {
  double* q = data.qpos + model.jnt_qposadr[joint];
  q[0] = x;
  q[1] = y;
}

void PlaceFlat(const mjModel& model, mjData& data, int joint, double x, double y, double yaw) {
  double* q = data.qpos + model.jnt_qposadr[joint];
  q[0] = x;
  q[1] = y;
  q[3] = std::cos(0.5 * yaw);
  q[4] = 0;
  q[5] = 0;
  q[6] = std::sin(0.5 * yaw);
}

SceneTask::SceneTask(const TaskSpec& spec, const mjModel& model)
    : spec_(spec), key_(RequireKeyframe(model, spec)) {}

int SceneTask::RequireMocap(const mjModel& model, const std::string& body) const {
  const int mocap = model.body_mocapid[Require(model, mjOBJ_BODY, body)];
  if (mocap < 0) {
    throw Error(spec_.file.string() + ": error: task '" + spec_.name + "' needs body '" + body +
                "' to be a mocap body in " + spec_.scene_xml.string());
  }
  return mocap;
}

UniformRange SceneTask::Range(const std::string& name) const {
  if (!spec_.randomize.contains(name)) {
    throw Error(spec_.file.string() + ": error: randomize." + name +
                " is missing; expected [lo, hi]");
  }
  const auto& r = spec_.randomize.at(name);
  return {r.at(0).get<double>(), r.at(1).get<double>()};
}

int SceneTask::PlaceFreeJoint(const mjModel& model, const std::string& joint, const std::string& x,
                              const std::string& y, const std::string& yaw) {
  Placement p;
  p.joint = Require(model, mjOBJ_JOINT, joint);
  p.x = Range(x);
  p.y = Range(y);
  if (!yaw.empty()) p.yaw = Range(yaw);
  placements_.push_back(p);
  return p.joint;
}

int SceneTask::PlaceMocap(const mjModel& model, const std::string& body, const std::string& x,
                          const std::string& y) {
  Placement p;
  p.mocap = RequireMocap(model, body);
  p.x = Range(x);
  p.y = Range(y);
  placements_.push_back(p);
  return p.mocap;
}

void SceneTask::Reset(const mjModel& model, mjData& data, std::uint64_t seed) const {
  SeededUniform random = StartReset(model, data, seed);
  for (const Placement& p : placements_) {
    const double x = p.x.Draw(random);
    const double y = p.y.Draw(random);
    if (p.mocap >= 0) {
      data.mocap_pos[3 * p.mocap + 0] = x;
      data.mocap_pos[3 * p.mocap + 1] = y;
    } else if (p.yaw) {
      PlaceFlat(model, data, p.joint, x, y, p.yaw->Draw(random));
    } else {
      PlaceFree(model, data, p.joint, x, y);
    }
  }
  Forward(model, data);
}

SeededUniform SceneTask::StartReset(const mjModel& model, mjData& data, std::uint64_t seed) const {
  mj_resetDataKeyframe(&model, &data, key_);
  return SeededUniform(seed);
}

}  // namespace rsim::sim
