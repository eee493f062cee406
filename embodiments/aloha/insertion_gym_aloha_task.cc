// gym-aloha's insertion (AlohaInsertion-v0) on its own scene: gym_aloha.h.

#include "embodiments/aloha/gym_aloha.h"

namespace rsim::embodiments::aloha::insertion_gym_aloha {

std::unique_ptr<sim::Task> CreateTask(const sim::TaskSpec& spec, const mjModel& model) {
  return std::make_unique<gym_aloha::ReferenceTask>(spec, model, gym_aloha::Task::kInsertion);
}

}  // namespace rsim::embodiments::aloha::insertion_gym_aloha
