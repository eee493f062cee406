// ALOHA insertion (ACT; benchmarks.md §1.1): the left arm picks the socket, the right arm the peg,
// and they insert mid-air. Reward stages read from contacts: 1 both grippers touch their objects;
// 2 both objects are off the table; 3 the peg touches the socket with both off the table; 4 the
// peg touches the pin inside the socket.

#include "embodiments/aloha/fingers.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::aloha::insertion {
class Insertion : public sim::SceneTask {
 public:
  Insertion(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        peg_({Require(model, mjOBJ_GEOM, "peg")}),
        pin_({Require(model, mjOBJ_GEOM, "pin")}),
        socket_(Geoms(model, {"socket"})),
        table_({Require(model, mjOBJ_GEOM, "table")}),
        left_(Geoms(model, kLeftFingers)),
        right_(Geoms(model, kRightFingers)) {
    socket_.erase(*pin_.begin());  // the pin is judged on its own
    // Peg first, then socket, sharing one y range (ACT's sample_insertion_pose order).
    PlaceFreeJoint(model, "peg_joint", "peg_x", "y");
    PlaceFreeJoint(model, "socket_joint", "socket_x", "y");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const bool left = sim::InContact(data, socket_, left_) || sim::InContact(data, pin_, left_);
    const bool right = sim::InContact(data, peg_, right_);
    const bool peg_table = sim::InContact(data, peg_, table_);
    const bool socket_table =
        sim::InContact(data, socket_, table_) || sim::InContact(data, pin_, table_);
    const bool peg_socket = sim::InContact(data, peg_, socket_);
    const bool pin = sim::InContact(data, peg_, pin_);
    double reward = 0;
    if (left && right) reward = 1;
    if (left && right && !peg_table && !socket_table) reward = 2;
    if (peg_socket && !peg_table && !socket_table) reward = 3;
    if (pin) reward = 4;
    return reward;
  }
  double max_reward() const override { return 4; }

 private:
  std::set<int> peg_, pin_, socket_, table_, left_, right_;
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<Insertion>(spec, model);
}

}  // namespace rsim::embodiments::aloha::insertion
