// rsim's expert for Meta-World's reach-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::reach_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_reach_metaworld", metaworld::ReachStrategy,
                               metaworld::Env::kReach);
}

}  // namespace rsim::embodiments::sawyer::reach_metaworld
