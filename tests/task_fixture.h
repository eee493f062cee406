#pragma once

// One registered task loaded the way rsim loads it (embodiments/<e>/<task>/task.yaml, its scene,
// the robot file, every action group bound), for tests of tasks, experts and policies; episodes
// run through the production EpisodeRunner.

#include <filesystem>
#include <memory>
#include <string>
#include <string_view>

#include "embodiments/registry.h"
#include "eval/rollout.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::testing {

struct TaskFixture {
  TaskFixture(std::string_view embodiment, std::string_view task_name)
      : registration(embodiments::Builtin().FindTask(embodiment, task_name)),
        spec(sim::LoadTaskSpec(std::filesystem::path(RSIM_SOURCE_DIR) / "embodiments" /
                               std::string(embodiment) / std::string(task_name) / "task.yaml")),
        model(sim::LoadTaskModel(spec, {})),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(registration.create(spec, *model)),
        substeps(spec.Substeps(*model)) {}

  policies::PolicyContext context() const {
    return {*model, spec, actions, nullptr, nullptr, nullptr, registration.expert.create};
  }
  std::unique_ptr<policies::Policy> Expert() const { return registration.expert.create(context()); }
  // A fresh mjData at the task's reset for `seed`.
  sim::DataPtr Reset(std::uint64_t seed) const {
    sim::DataPtr data(mj_makeData(model.get()));
    task->Reset(*model, *data, seed);
    return data;
  }
  int Id(int type, const char* name) const { return mj_name2id(model.get(), type, name); }
  // One episode of `policy` through the production episode runner (no cameras).
  eval::EpisodeResult Run(policies::Policy& policy, std::uint64_t seed) const {
    eval::EpisodeRunner runner(
        *model, *task, actions, policy, nullptr,
        {.max_steps = static_cast<int>(spec.episode_steps), .substeps = substeps});
    return runner.Run(seed);
  }

  const embodiments::TaskRegistration& registration;
  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
};

}  // namespace rsim::testing
