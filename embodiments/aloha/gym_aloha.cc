#include "embodiments/aloha/gym_aloha.h"

#include <algorithm>

#include "core/error.h"
#include "core/numpy_random.h"

namespace rsim::embodiments::aloha::gym_aloha {
namespace {

std::uint32_t NumpySeed(std::uint64_t seed) {
  if (seed > 0xffffffffULL) {
    throw Error("gym-aloha seed " + std::to_string(seed) +
                " is out of range: np.random.RandomState takes 0 <= seed < 2^32");
  }
  return static_cast<std::uint32_t>(seed);
}

int GeomId(const mjModel& model, const std::string& name) {
  const int id = mj_name2id(&model, mjOBJ_GEOM, name.c_str());
  if (id < 0) throw Error("gym-aloha scene: no geom '" + name + "' (is it gym-aloha's MJCF?)");
  return id;
}

// A free joint's qpos as gym-aloha writes it: the position, then the quaternion 1 0 0 0.
void AppendFreeJoint(std::vector<double>& qpos, const std::array<double, 3>& position) {
  qpos.insert(qpos.end(), position.begin(), position.end());
  qpos.insert(qpos.end(), {1.0, 0.0, 0.0, 0.0});
}

// One ranges-vector draw of rng.uniform(low, high): x, y, z in order from one generator.
std::array<double, 3> Uniform3(NumpyRandomState& rng, const std::array<double, 3>& low,
                               const std::array<double, 3>& high) {
  std::array<double, 3> out{};
  for (std::size_t i = 0; i < 3; ++i) out[i] = rng.Uniform(low[i], high[i]);
  return out;
}

}  // namespace

std::vector<double> ObjectQpos(Task task, std::uint32_t seed) {
  NumpyRandomState rng(seed);
  std::vector<double> qpos;
  if (task == Task::kTransferCube) {  // utils.sample_box_pose
    AppendFreeJoint(qpos, Uniform3(rng, {0.0, 0.4, 0.05}, {0.2, 0.6, 0.05}));
  } else {  // utils.sample_insertion_pose: the peg, then the socket
    AppendFreeJoint(qpos, Uniform3(rng, {0.1, 0.4, 0.05}, {0.2, 0.6, 0.05}));
    AppendFreeJoint(qpos, Uniform3(rng, {-0.2, 0.4, 0.05}, {-0.1, 0.6, 0.05}));
  }
  return qpos;
}

void Reset(const mjModel& model, mjData& data, std::span<const double> object_qpos) {
  const auto arm = static_cast<int>(kStartArmPose.size());
  if (model.nq != arm + static_cast<int>(object_qpos.size()) || model.nu < arm) {
    throw Error("gym-aloha reset: the model has nq " + std::to_string(model.nq) + " and nu " +
                std::to_string(model.nu) + "; gym-aloha's scene with these objects has nq " +
                std::to_string(arm + object_qpos.size()) + " and 16 actuators");
  }
  mj_resetData(&model, &data);
  std::copy(kStartArmPose.begin(), kStartArmPose.end(), data.qpos);
  std::copy(kStartArmPose.begin(), kStartArmPose.end(), data.ctrl);
  std::copy(object_qpos.begin(), object_qpos.end(), data.qpos + arm);
  // physics.after_reset(): "no meaningful control inputs yet". dm_control sets the flag on its
  // model; here a copy of the struct carries it (every array still the shared model's, and
  // mj_forward only reads them), so a model other workers use is never written.
  mjModel without_actuation = model;
  without_actuation.opt.disableflags |= mjDSBL_ACTUATION;
  mj_forward(&without_actuation, &data);
}

void LegacyStep(const mjModel& model, mjData& data, int substeps) {
  mj_step2(&model, &data);
  for (int i = 1; i < substeps; ++i) mj_step(&model, &data);
  mj_step1(&model, &data);
}

Reward::Reward(const mjModel& model, Task task)
    : task_(task),
      left_finger_(GeomId(model, "vx300s_left/10_left_gripper_finger")),
      right_finger_(GeomId(model, "vx300s_right/10_right_gripper_finger")),
      table_(GeomId(model, "table")) {
  if (task == Task::kTransferCube) {
    object_ = {GeomId(model, "red_box")};
  } else {
    object_ = {GeomId(model, "red_peg")};
    for (const char* s : {"socket-1", "socket-2", "socket-3", "socket-4"}) {
      sockets_.push_back(GeomId(model, s));
    }
    pin_ = GeomId(model, "pin");
  }
}

bool Reward::Touching(const mjData& data, std::span<const int> first, int second) const {
  for (int i = 0; i < data.ncon; ++i) {
    const mjContact& c = data.contact[i];
    if (c.geom[1] == second && std::find(first.begin(), first.end(), c.geom[0]) != first.end()) {
      return true;
    }
  }
  return false;
}

int Reward::operator()(const mjData& data) const {
  if (task_ == Task::kTransferCube) {
    const bool left = Touching(data, object_, left_finger_);
    const bool right = Touching(data, object_, right_finger_);
    const bool table = Touching(data, object_, table_);
    int reward = 0;
    if (right) reward = 1;
    if (right && !table) reward = 2;  // lifted
    if (left) reward = 3;             // attempted transfer
    if (left && !table) reward = 4;   // transferred
    return reward;
  }
  const bool right = Touching(data, object_, right_finger_);
  const bool left = Touching(data, sockets_, left_finger_);
  const bool peg_on_table = Touching(data, object_, table_);
  const bool socket_on_table = Touching(data, sockets_, table_);
  bool peg_in_socket = false;
  for (const int socket : sockets_)
    peg_in_socket = peg_in_socket || Touching(data, object_, socket);
  const bool pin = Touching(data, object_, pin_);
  int reward = 0;
  if (left && right) reward = 1;                                       // touch both
  if (left && right && !peg_on_table && !socket_on_table) reward = 2;  // grasp both
  if (peg_in_socket && !peg_on_table && !socket_on_table) reward = 3;  // peg and socket touch
  if (pin) reward = 4;                                                 // inserted
  return reward;
}

ReferenceTask::ReferenceTask(const sim::TaskSpec& spec, const mjModel& model, gym_aloha::Task task)
    : task_(task), reward_(model, task), file_(spec.file.string()) {
  const int objects = task == gym_aloha::Task::kTransferCube ? 1 : 2;
  const int nq = static_cast<int>(kStartArmPose.size()) + 7 * objects;
  if (model.nq != nq || model.nu != static_cast<int>(kStartArmPose.size())) {
    throw Error(file_ + ": error: task '" + spec.name + "' needs gym-aloha's scene (nq " +
                std::to_string(nq) + ", 16 actuators); " + spec.scene_xml.string() + " has nq " +
                std::to_string(model.nq) + " and " + std::to_string(model.nu) + " actuators");
  }
  if (spec.Substeps(model) != 10) {
    throw Error(file_ + ": error: gym-aloha steps 10 physics steps of 0.002 s per control step; " +
                "control_hz " + std::to_string(spec.control_hz) + " gives " +
                std::to_string(spec.Substeps(model)));
  }
}

void ReferenceTask::Reset(const mjModel& model, mjData& data, std::uint64_t seed) const {
  const std::vector<double> objects = ObjectQpos(task_, NumpySeed(seed));
  gym_aloha::Reset(model, data, objects);
}

nlohmann::json ReferenceTask::ResetDraws(std::uint64_t seed) const {
  return {{"object_qpos", ObjectQpos(task_, NumpySeed(seed))}};
}

}  // namespace rsim::embodiments::aloha::gym_aloha
