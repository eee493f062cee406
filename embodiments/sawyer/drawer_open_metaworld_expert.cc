// rsim's expert for Meta-World's drawer-open-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::drawer_open_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_drawer_open_metaworld",
                               metaworld::DrawerOpenStrategy, metaworld::Env::kDrawerOpen);
}

}  // namespace rsim::embodiments::sawyer::drawer_open_metaworld
