// Meta-World's drawer-open-v3 on its own scene: metaworld.h.

#include "embodiments/sawyer/metaworld.h"

namespace rsim::embodiments::sawyer::drawer_open_metaworld {

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<metaworld::ReferenceTask>(spec, model, metaworld::Env::kDrawerOpen);
}

}  // namespace rsim::embodiments::sawyer::drawer_open_metaworld
