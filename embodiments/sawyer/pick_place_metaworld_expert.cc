// rsim's expert for Meta-World's pick-place-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::pick_place_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_pick_place_metaworld",
                               metaworld::PickPlaceStrategy, metaworld::Env::kPickPlace);
}

}  // namespace rsim::embodiments::sawyer::pick_place_metaworld
