// lerobot's own Diffusion Policy sampling, reproduced by rsim without Python. The fixture
// (tests/testdata/lerobot_diffusion/, written by scripts/lerobot/make_diffusion_fixture.py in
// .venv-lerobot) holds lerobot's U-Net as import_lerobot.py exports it, an encoder that equals
// lerobot's on the episode's observations (its fixed camera image makes the encoder an affine map
// of the state beside constant image features; the script checks it on every step), the
// episode's states and lerobot's select_action output per step, sampled with DDPM from rsim's
// noise stream for seed 0 with n_obs_steps 2. rsim runs it as `rsim replay` does: the diffusion
// policy with its observation history, and the chunk schedule.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <vector>

#include "eval/action_schedule.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"
#include "policies/onnx_policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
const fs::path kFixture = fs::path(RSIM_TESTDATA_DIR) / "lerobot_diffusion";

// The fixture's episode on the active kernel path: rsim's largest error relative to lerobot's
// largest action, in `error`.
void RelativeErrorOnThisPath(double& error) {
  const nn::Model encoder = nn::Model::Load(kFixture / "encoder.onnx");
  const nn::Model denoiser = nn::Model::Load(kFixture / "denoiser.onnx");
  const nn::Tensor states = nn::ReadNpy(kFixture / "states.npy");
  const nn::Tensor expected = nn::ReadNpy(kFixture / "actions.npy");
  ASSERT_EQ(states.dim(1), 4);
  ASSERT_EQ(expected.shape(), states.shape());
  EXPECT_EQ(denoiser.metadata().at(policies::kObservationHistoryKey), "2");
  EXPECT_EQ(denoiser.metadata().at("rsim.diffusion.sampler"), "ddpm");

  policies::OnnxContract contract;
  contract.state_key = "observation.state";
  contract.n_dof = 4;
  contract.chunk_size = 8;  // lerobot's horizon
  const sim::ModelPtr model = sim::LoadModelFromString("<mujoco/>");
  const sim::TaskSpec spec;
  const sim::ActionMap actions;
  const auto policy =
      policies::CreateDiffusionPolicy({*model, spec, actions, &denoiser, &contract, &encoder});
  ActionSchedule schedule({.n_action_steps = 4, .chunk_size = 8});
  policy->Reset(0);  // rsim replay's seed; the fixture's noise stream
  std::vector<double> state(4), action(4);
  double worst = 0, largest = 0;
  for (std::int64_t t = 0; t < states.dim(0); ++t) {
    for (int d = 0; d < 4; ++d)
      state[static_cast<std::size_t>(d)] = states.data<float>()[t * 4 + d];
    policies::Observation observation;
    observation.step = static_cast<int>(t);
    observation.state = state;
    if (!schedule.Next(action)) {
      policy->Act(observation, schedule.chunk());
      ASSERT_EQ(schedule.chunk().rows, 7);  // the horizon from row n_obs_steps - 1
      schedule.Accept(static_cast<int>(t), action);
    } else {
      policy->Observe(observation);
    }
    for (int d = 0; d < 4; ++d) {
      const double want = expected.data<float>()[t * 4 + d];
      worst = std::max(worst, std::abs(action[static_cast<std::size_t>(d)] - want));
      largest = std::max(largest, std::abs(want));
    }
  }
  std::cout << "rsim (kernel path " << nn::KernelPathName(nn::ActiveKernelPath())
            << ") against lerobot over " << states.dim(0) << " steps: max relative error "
            << worst / largest << "\n";
  error = worst / largest;
}

// On every kernel path this CPU offers: each has convolution and Gemm kernels of its own.
TEST(LerobotDiffusionFixtureTest, RsimSamplesLerobotsActionsStepForStep) {
  const nn::KernelPath before = nn::ActiveKernelPath();
  for (nn::KernelPath path : nn::SupportedKernelPaths()) {
    nn::SetKernelPath(path);
    double error = INFINITY;
    RelativeErrorOnThisPath(error);
    EXPECT_LE(error, 1e-4) << nn::KernelPathName(path);  // the importer's tolerance
  }
  nn::SetKernelPath(before);
}

}  // namespace
}  // namespace rsim::eval
