// rsim's expert for Meta-World's door-open-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::door_open_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_door_open_metaworld", metaworld::DoorOpenStrategy,
                               metaworld::Env::kDoorOpen);
}

}  // namespace rsim::embodiments::sawyer::door_open_metaworld
