#include <cmath>

// PushT on rsim's planar scene (benchmarks.md §1.2): reward = coverage of the goal T by the
// block, exactly, in [0, 1]; success at coverage >= 0.95 (gym-pusht rewards clip(coverage /
// 0.95, 0, 1); rsim records the coverage itself). Reset: pusher xy ~ U{50..449} and block xy ~
// U{100..399} (integers, like numpy's randint), block angle ~ N(0, 1) (Box-Muller), all drawn
// from the seed in gym-pusht's order. A pusher drawn within 2 units of the block is redrawn
// (gym-pusht lets its kinematic agent start inside the T), so the episode never starts in deep
// penetration.

#include "embodiments/pusht/pusht.h"
#include "sim/scene_task.h"

namespace rsim::embodiments::pusht::push_t {
constexpr double kPusherRadius = 15;  // units
constexpr double kPusherClearance = 2;

// An integer in [lo, hi), like numpy's randint(lo, hi).
double RandInt(sim::SeededUniform& random, const sim::UniformRange& range) {
  return std::floor(range.Draw(random));
}

// A standard normal draw (Box-Muller; 1 - u keeps the log finite).
double Normal(sim::SeededUniform& random) {
  const double u1 = random.Next();
  const double u2 = random.Next();
  return std::sqrt(-2.0 * std::log(1.0 - u1)) * std::cos(2.0 * M_PI * u2);
}

class PushT : public sim::SceneTask {
 public:
  PushT(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        layout_(model, spec.scene_xml.string()),
        act_x_(Require(model, mjOBJ_ACTUATOR, "pusher_x")),
        act_y_(Require(model, mjOBJ_ACTUATOR, "pusher_y")),
        pusher_x_(Range("pusher_x")),
        pusher_y_(Range("pusher_y")),
        block_x_(Range("block_x")),
        block_y_(Range("block_y")),
        angle_normal_(Range("block_angle_normal")) {}

  void Reset(const mjModel& model, mjData& data, std::uint64_t seed) const override {
    sim::SeededUniform random = StartReset(model, data, seed);
    Point2 pusher{RandInt(random, pusher_x_), RandInt(random, pusher_y_)};
    const Pose2 block{RandInt(random, block_x_), RandInt(random, block_y_),
                      angle_normal_.lo + angle_normal_.hi * Normal(random)};
    for (int tries = 0;
         tries < 100 && DistanceToTee(block, pusher) < kPusherRadius + kPusherClearance; ++tries) {
      pusher = {RandInt(random, pusher_x_), RandInt(random, pusher_y_)};
    }
    layout_.SetBlock(data, block);
    layout_.SetPusher(data, pusher);
    double x, y, unused;
    WorldFromPusht({pusher.x, pusher.y, 0}, x, y, unused);
    data.ctrl[act_x_] = x;  // the servos hold the pusher where it starts
    data.ctrl[act_y_] = y;
    sim::Forward(model, data);
  }

  double Reward(const mjModel&, const mjData& data) const override {
    return Coverage(layout_.Block(data), layout_.goal());
  }
  double max_reward() const override { return 1; }
  double SuccessThreshold() const override { return kSuccessCoverage; }

 private:
  pusht::PushtLayout layout_;
  int act_x_, act_y_;
  sim::UniformRange pusher_x_, pusher_y_, block_x_, block_y_;
  sim::UniformRange angle_normal_;  // lo: the mean, hi: the standard deviation
};

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<PushT>(spec, model);
}

}  // namespace rsim::embodiments::pusht::push_t
