// Bare mj_step against rsim's physics-only rollout step on the ALOHA transfer_cube model: the
// same model, the same substeps per control step, the hold policy, no cameras.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>

#include "embodiments/registry.h"
#include "eval/rollout.h"
#include "manifest/robot_description.h"
#include "policies/policy.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim {
namespace {

struct Aloha {
  Aloha()
      : spec(sim::LoadTaskSpec(std::filesystem::path(RSIM_SOURCE_DIR) /
                               "embodiments/aloha/transfer_cube/task.yaml")),
        model(sim::LoadModel(spec.scene_xml)),
        robot(manifest::LoadRobot(spec.robot_file)),
        actions(sim::ActionMap::BuildAll(*model, robot.robot)),
        task(embodiments::Builtin().FindTask("aloha", "transfer_cube").create(spec, *model)),
        substeps(spec.Substeps(*model)) {}
  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::LoadedRobot robot;
  sim::ActionMap actions;
  std::unique_ptr<sim::Task> task;
  int substeps;
};

const Aloha& Scene() {
  static const Aloha aloha;
  return aloha;
}

// One control step of bare MuJoCo: `substeps` mj_step with ctrl held at the reset's value. The
// state is reset every episode length (as an episode would be), outside the timing.
void BM_BareControlStep(benchmark::State& state) {
  const Aloha& a = Scene();
  const sim::DataPtr data(mj_makeData(a.model.get()));
  a.task->Reset(*a.model, *data, 0);
  int step = 0;
  for (auto _ : state) {
    for (int s = 0; s < a.substeps; ++s) mj_step(a.model.get(), data.get());
    if (++step == static_cast<int>(a.spec.episode_steps)) {
      state.PauseTiming();
      a.task->Reset(*a.model, *data, 0);
      step = 0;
      state.ResumeTiming();
    }
  }
  state.counters["physics_steps_per_s"] = benchmark::Counter(
      static_cast<double>(state.iterations() * a.substeps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareControlStep)->Unit(benchmark::kMicrosecond);

// One control step of rsim's EpisodeRunner (state, hold policy, action map, substeps, reward):
// whole episodes, reported per control step.
void BM_RsimRolloutControlStep(benchmark::State& state) {
  const Aloha& a = Scene();
  auto policy = policies::FindBuiltinPolicy("hold")->create({*a.model, a.spec, a.actions});
  const int steps = static_cast<int>(a.spec.episode_steps);
  eval::EpisodeRunner episode(*a.model, *a.task, a.actions, *policy, nullptr,
                              {.max_steps = steps, .substeps = a.substeps, .chunks = {}});
  std::int64_t control_steps = 0;
  for (auto _ : state) {
    const eval::EpisodeResult r = episode.Run(0);
    benchmark::DoNotOptimize(r.sum_reward);
    control_steps += r.steps;
  }
  state.counters["physics_steps_per_s"] = benchmark::Counter(
      static_cast<double>(control_steps * a.substeps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_RsimRolloutControlStep)->Unit(benchmark::kMillisecond);

// The same with bare MuJoCo, whole episodes including the task reset: comparable to the above.
void BM_BareEpisode(benchmark::State& state) {
  const Aloha& a = Scene();
  const sim::DataPtr data(mj_makeData(a.model.get()));
  const int steps = static_cast<int>(a.spec.episode_steps);
  std::int64_t control_steps = 0;
  for (auto _ : state) {
    a.task->Reset(*a.model, *data, 0);
    for (int step = 0; step < steps; ++step) {
      for (int s = 0; s < a.substeps; ++s) mj_step(a.model.get(), data.get());
    }
    benchmark::DoNotOptimize(data->qpos[0]);
    control_steps += steps;
  }
  state.counters["physics_steps_per_s"] = benchmark::Counter(
      static_cast<double>(control_steps * a.substeps), benchmark::Counter::kIsRate);
}
BENCHMARK(BM_BareEpisode)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace rsim

BENCHMARK_MAIN();
