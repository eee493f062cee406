// The cart's reach expert: reads the marker and commands the rail so that the tip lands on it.

#include "policies/scripted/expert.h"

namespace rsim::embodiments::cart::reach {
namespace {

class ReachExpert : public policies::scripted::ScriptedExpert {
 public:
  explicit ReachExpert(const policies::PolicyContext& context)
      : ScriptedExpert(context, "scripted_reach"),
        marker_(RequireMocap("marker")),
        tip_offset_(model().site_pos[3 * Require(mjOBJ_SITE, "tip")]),
        rail_(DofOf("rail", "the cart's rail DoF")) {}

  void Reset(std::uint64_t) override {}

  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const mjData& data = Privileged(observation);
    const std::span<double> row = StartRow(observation, chunk);
    row[rail_] = actions().ToAction(rail_, data.mocap_pos[3 * marker_] - tip_offset_);
  }

 private:
  int marker_;
  double tip_offset_;  // the tip's x in the cart's frame
  std::size_t rail_;
};

}  // namespace

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return std::make_unique<ReachExpert>(context);
}

}  // namespace rsim::embodiments::cart::reach
