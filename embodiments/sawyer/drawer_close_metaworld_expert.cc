// rsim's expert for Meta-World's drawer-close-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::drawer_close_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_drawer_close_metaworld",
                               metaworld::DrawerCloseStrategy, metaworld::Env::kDrawerClose);
}

}  // namespace rsim::embodiments::sawyer::drawer_close_metaworld
