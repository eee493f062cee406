// rsim's expert for Meta-World's window-close-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::window_close_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_window_close_metaworld",
                               metaworld::WindowCloseStrategy, metaworld::Env::kWindowClose);
}

}  // namespace rsim::embodiments::sawyer::window_close_metaworld
