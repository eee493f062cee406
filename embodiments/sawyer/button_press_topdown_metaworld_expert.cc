// rsim's expert for Meta-World's button-press-topdown-v3: metaworld_expert.h.

#include "embodiments/sawyer/metaworld_expert.h"

namespace rsim::embodiments::sawyer::button_press_topdown_metaworld {

std::unique_ptr<policies::Policy> CreateExpert(const policies::PolicyContext& context) {
  return metaworld::MakeExpert(context, "scripted_button_press_topdown_metaworld",
                               metaworld::ButtonPressTopdownStrategy,
                               metaworld::Env::kButtonPressTopdown);
}

}  // namespace rsim::embodiments::sawyer::button_press_topdown_metaworld
