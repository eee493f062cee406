// Meta-World's button-press-topdown-v3 on its own scene: metaworld.h.

#include "embodiments/sawyer/metaworld.h"

namespace rsim::embodiments::sawyer::button_press_topdown_metaworld {

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<metaworld::ReferenceTask>(spec, model,
                                                    metaworld::Env::kButtonPressTopdown);
}

}  // namespace rsim::embodiments::sawyer::button_press_topdown_metaworld
