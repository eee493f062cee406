// The cart's reach task: reward 1 when the tip is within objects.success_distance_m of the marker
// along the rail, else a shaped value falling off over half a metre.

#include <algorithm>
#include <cmath>

#include "sim/scene_task.h"

namespace rsim::embodiments::cart::reach {
namespace {

class Reach : public sim::SceneTask {
 public:
  Reach(const sim::TaskSpec& spec, const mjModel& model)
      : SceneTask(spec, model),
        tip_(Require(model, mjOBJ_SITE, "tip")),
        success_(spec.ObjectNumber("/success_distance_m")) {
    marker_ = PlaceMocap(model, "marker", "marker_x", "marker_y");
  }

  double Reward(const mjModel&, const mjData& data) const override {
    const double d = std::abs(data.site_xpos[3 * tip_] - data.mocap_pos[3 * marker_]);
    return d <= success_ ? 1.0 : 0.5 * std::max(0.0, 1.0 - d / 0.5);
  }
  double max_reward() const override { return 1.0; }

 private:
  int tip_;
  double success_;
  int marker_ = -1;
};

}  // namespace

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<Reach>(spec, model);
}

}  // namespace rsim::embodiments::cart::reach
