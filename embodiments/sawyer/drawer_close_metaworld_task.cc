// Meta-World's drawer-close-v3 on its own scene: metaworld.h.

#include "embodiments/sawyer/metaworld.h"

namespace rsim::embodiments::sawyer::drawer_close_metaworld {

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<metaworld::ReferenceTask>(spec, model, metaworld::Env::kDrawerClose);
}

}  // namespace rsim::embodiments::sawyer::drawer_close_metaworld
