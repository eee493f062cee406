// rsim's expert for Meta-World's push-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::push_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_push_metaworld", metaworld::PushStrategy,
                               metaworld::Env::kPush);
}

}  // namespace rsim::embodiments::sawyer::push_metaworld
