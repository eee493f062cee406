#include "sim/tasks/aloha/aloha_tasks.h"

#include "sim/tasks/task_util.h"

namespace rsim::sim::tasks {
namespace {

const std::vector<std::string> kLeftFingers = {"left/left_finger_link", "left/right_finger_link"};
const std::vector<std::string> kRightFingers = {"right/left_finger_link",
                                                "right/right_finger_link"};

// Places a free body at (x, y) keeping the keyframe's height and orientation.
void PlaceFree(const mjModel& model, mjData& data, int joint, double x, double y) {
  const int adr = model.jnt_qposadr[joint];
  data.qpos[adr + 0] = x;
  data.qpos[adr + 1] = y;
}

class TransferCube : public Task {
 public:
  TransferCube(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        cube_joint_(RequireId(model, spec, mjOBJ_JOINT, "cube_joint")),
        cube_({RequireId(model, spec, mjOBJ_GEOM, "cube")}),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        left_(GeomsOfBodies(model, spec, kLeftFingers)),
        right_(GeomsOfBodies(model, spec, kRightFingers)),
        x_(Range(spec, "cube_x")),
        y_(Range(spec, "cube_y")) {}

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double x = random.In(x_.first, x_.second);
    const double y = random.In(y_.first, y_.second);
    PlaceFree(model, data, cube_joint_, x, y);
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool right = InContact(data, cube_, right_);
    const bool left = InContact(data, cube_, left_);
    const bool table = InContact(data, cube_, table_);
    double reward = 0;
    if (right) reward = 1;
    if (right && !table) reward = 2;
    if (left) reward = 3;
    if (left && !table) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  TaskSpec spec_;
  int key_;
  int cube_joint_;
  std::set<int> cube_, table_, left_, right_;
  std::pair<double, double> x_, y_;
};

class Insertion : public Task {
 public:
  Insertion(const TaskSpec& spec, const mjModel& model)
      : spec_(spec),
        key_(RequireKeyframe(model, spec)),
        peg_joint_(RequireId(model, spec, mjOBJ_JOINT, "peg_joint")),
        socket_joint_(RequireId(model, spec, mjOBJ_JOINT, "socket_joint")),
        peg_({RequireId(model, spec, mjOBJ_GEOM, "peg")}),
        pin_({RequireId(model, spec, mjOBJ_GEOM, "pin")}),
        socket_(GeomsOfBodies(model, spec, {"socket"})),
        table_({RequireId(model, spec, mjOBJ_GEOM, "table")}),
        left_(GeomsOfBodies(model, spec, kLeftFingers)),
        right_(GeomsOfBodies(model, spec, kRightFingers)),
        peg_x_(Range(spec, "peg_x")),
        socket_x_(Range(spec, "socket_x")),
        y_(Range(spec, "y")) {
    socket_.erase(*pin_.begin());  // the pin is judged on its own
  }

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    ResetToKeyframe(model, data, key_);
    SeededUniform random(seed);
    const double peg_x = random.In(peg_x_.first, peg_x_.second);
    const double peg_y = random.In(y_.first, y_.second);
    const double socket_x = random.In(socket_x_.first, socket_x_.second);
    const double socket_y = random.In(y_.first, y_.second);
    PlaceFree(model, data, peg_joint_, peg_x, peg_y);
    PlaceFree(model, data, socket_joint_, socket_x, socket_y);
    Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool left = InContact(data, socket_, left_) || InContact(data, pin_, left_);
    const bool right = InContact(data, peg_, right_);
    const bool peg_table = InContact(data, peg_, table_);
    const bool socket_table = InContact(data, socket_, table_) || InContact(data, pin_, table_);
    const bool peg_socket = InContact(data, peg_, socket_);
    const bool pin = InContact(data, peg_, pin_);
    double reward = 0;
    if (left && right) reward = 1;
    if (left && right && !peg_table && !socket_table) reward = 2;
    if (peg_socket && !peg_table && !socket_table) reward = 3;
    if (pin) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  TaskSpec spec_;
  int key_;
  int peg_joint_, socket_joint_;
  std::set<int> peg_, pin_, socket_, table_, left_, right_;
  std::pair<double, double> peg_x_, socket_x_, y_;
};

}  // namespace

std::unique_ptr<Task> CreateAlohaTransferCube(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<TransferCube>(spec, model);
}

std::unique_ptr<Task> CreateAlohaInsertion(const TaskSpec& spec, const mjModel& model) {
  return std::make_unique<Insertion>(spec, model);
}

}  // namespace rsim::sim::tasks
