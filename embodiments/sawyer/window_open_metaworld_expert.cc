// rsim's expert for Meta-World's window-open-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::window_open_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_window_open_metaworld",
                               metaworld::WindowOpenStrategy, metaworld::Env::kWindowOpen);
}

}  // namespace rsim::embodiments::sawyer::window_open_metaworld
