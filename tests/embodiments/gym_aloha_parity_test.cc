// gym-aloha's own episodes, replayed in rsim (embodiments/aloha/gym_aloha.h: the registered tasks
// transfer_cube_gym_aloha and insertion_gym_aloha, run by rsim's episode runner) on gym-aloha's own
// scene: the episodes in tests/testdata/gym_aloha/parity/ were written by gym-aloha 0.1.5 itself
// on mujoco 3.17.0 (scripts/peers/make_gym_aloha_parity.py in .venv-gym-aloha-exact), each a
// seed's reset and a fixed float32 action sequence (smooth random ones, a reach, and the actions
// rsim's own expert sent on this scene, which gym-aloha's episode must end in success too). rsim
// must give the same initial state to the bit, the same qpos and qvel at every step within 1e-9,
// and the same rewards. The actions go through the robot file's action map
// (embodiments/aloha/gym_aloha_robot.yaml: actuators bound by joint, the second finger mirrored,
// float32 arithmetic), as a policy's would.

#include "embodiments/aloha/gym_aloha.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "embodiments/registry.h"
#include "eval/rollout.h"
#include "manifest/robot_description.h"
#include "nn/npy.h"
#include "sim/action_map.h"
#include "sim/egl_context.h"
#include "sim/mujoco_ptr.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::embodiments::aloha::gym_aloha {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = fs::path(RSIM_SOURCE_DIR) / ".deps/gym_aloha-0.1.5/assets";
const fs::path kParity = fs::path(RSIM_TESTDATA_DIR) / "gym_aloha/parity";
const fs::path kAsInstalled = fs::path(RSIM_TESTDATA_DIR) / "gym_aloha/as_installed";
// gym-aloha as users install it (mujoco 3.8.1) against rsim (3.17.0), on its free-motion episodes
// (the smooth ones: no contact beyond the fingers' own): measured 9.8e-9 (qpos) and 4.8e-7 (qvel)
// at most over 400 steps; the bounds are ten times that. Once objects are touched the versions'
// contact solvers part ways (measured: 9e-4 to 2e-2 in qpos), so contact episodes are held to the
// same reward stages and the same success instead.
constexpr double kAsInstalledFreeQposBound = 1e-7;
constexpr double kAsInstalledFreeQvelBound = 5e-6;
// rsim's top-camera render against gym-aloha's of the same state
// (RsimRendersTheTopCameraAsGymAlohaDoes): measured 0 and 0 (equal to the bit: the same MuJoCo, the
// same settings, llvmpipe on both sides); the bounds leave room for another machine's llvmpipe
// (other SIMD widths round edges apart).
constexpr double kFrameMeanAbsBound = 1.0;
constexpr double kFrameShareOver32Bound = 0.01;

struct Episode {
  nlohmann::json meta;
  nn::Tensor actions, qpos, qvel, reward;
};

Episode LoadEpisode(const fs::path& folder) {
  std::ifstream meta(folder / "meta.json");
  return {nlohmann::json::parse(meta), nn::ReadNpy(folder / "actions.npy"),
          nn::ReadNpy(folder / "qpos.npy"), nn::ReadNpy(folder / "qvel.npy"),
          nn::ReadNpy(folder / "reward.npy")};
}

// The fixture's float32 actions, one row per control step, as a policy would send them.
class Playback : public policies::Policy {
 public:
  explicit Playback(const nn::Tensor& actions) : actions_(actions) {}
  void Reset(std::uint64_t) override {}
  void Act(const policies::Observation& observation, policies::ActionChunk& chunk) override {
    const int dim = static_cast<int>(actions_.dim(1));
    const float* row = actions_.data<float>() + observation.step * dim;
    chunk.Resize(1, dim);
    std::copy(row, row + dim, chunk.values.begin());
  }

 private:
  const nn::Tensor& actions_;
};

// Compares every control step with gym-aloha's: qpos, qvel, reward.
class Comparison : public eval::StepObserver {
 public:
  Comparison(const Episode& e, const mjModel& model) : e_(e), nq_(model.nq), nv_(model.nv) {}
  void OnReset(const mjData& data) override {
    for (int i = 0; i < nq_; ++i) {
      initial_differs += data.qpos[i] != e_.qpos.data<double>()[i];
    }
    if (on_state) on_state(0, data);
  }
  void OnStep(int t, const mjData& data, double reward) override {
    if (on_state) on_state(t + 1, data);
    const double* qpos = e_.qpos.data<double>() + (t + 1) * nq_;
    const double* qvel = e_.qvel.data<double>() + (t + 1) * nv_;
    for (int i = 0; i < nq_; ++i) max_qpos = std::max(max_qpos, std::abs(data.qpos[i] - qpos[i]));
    for (int i = 0; i < nv_; ++i) max_qvel = std::max(max_qvel, std::abs(data.qvel[i] - qvel[i]));
    stages.insert(static_cast<int>(reward));
    rewards_differ += reward != e_.reward.data<double>()[t];
  }

  int initial_differs = 0, rewards_differ = 0;
  double max_qpos = 0, max_qvel = 0;
  std::set<int> stages;  // the reward stages the episode reached
  // Called with the state after each step (0: after the reset), for the frame checks.
  std::function<void(int state, const mjData& data)> on_state;

 private:
  const Episode& e_;
  int nq_, nv_;
};

class GymAlohaParityTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!fs::exists(kAssets / "bimanual_viperx_transfer_cube.xml")) {
      GTEST_SKIP() << "no " << kAssets << ": run bash scripts/fetch_gym_aloha.sh";
    }
  }
};

// The registered task (its reset, legacy step and reward) run by rsim's episode runner, with the
// actions through the robot file's action map, against the episode gym-aloha wrote.
struct Replay {
  eval::EpisodeResult result;
  Comparison compare;
  int steps = 0;
};

using StateHook = std::function<void(const mjModel& model, int state, const mjData& data)>;

Replay ReplayInRsim(const Episode& e, const StateHook& hook = {}) {
  const std::string name = e.meta["task"].get<std::string>() + "_gym_aloha";
  const sim::TaskSpec spec =
      sim::LoadTaskSpec(fs::path(RSIM_SOURCE_DIR) / "embodiments/aloha" / name / "task.yaml");
  EXPECT_TRUE(spec.reference_scene.has_value());
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml, spec.reference_scene->root);
  const auto task = Builtin().FindTask("aloha", name).create(spec, *model);
  const sim::ActionMap actions =
      sim::ActionMap::BuildAll(*model, manifest::LoadRobot(spec.robot_file).robot);
  EXPECT_EQ(spec.Substeps(*model), 10);
  EXPECT_EQ(e.qpos.dim(1), model->nq);
  Playback playback(e.actions);
  const auto steps = static_cast<int>(e.actions.dim(0));
  eval::EpisodeRunner runner(*model, *task, actions, playback, nullptr,
                             {.max_steps = steps, .substeps = spec.Substeps(*model)});
  Replay replay{.compare = Comparison(e, *model), .steps = steps};
  if (hook) {
    replay.compare.on_state = [&](int state, const mjData& data) { hook(*model, state, data); };
  }
  replay.result = runner.Run(e.meta["seed"].get<std::uint64_t>(), &replay.compare);
  EXPECT_EQ(replay.result.outcome, eval::Outcome::kCompleted) << replay.result.detail;
  EXPECT_EQ(replay.result.steps, steps);
  return replay;
}

TEST_P(GymAlohaParityTest, RsimReplaysGymAlohasEpisode) {
  const Episode e = LoadEpisode(kParity / GetParam());
  ASSERT_EQ(e.meta["label"], "exact") << "the exactness fixtures come from mujoco 3.17.0";
  ASSERT_EQ(e.meta["versions"]["mujoco"], mj_versionString());
  const Replay r = ReplayInRsim(e);
  const Comparison& compare = r.compare;
  std::cout << GetParam() << ": " << r.steps << " steps, max |qpos - gym-aloha's| "
            << compare.max_qpos << ", max |qvel - gym-aloha's| " << compare.max_qvel << "\n";
  EXPECT_EQ(compare.initial_differs, 0) << "the initial qpos is gym-aloha's to the bit";
  EXPECT_LE(compare.max_qpos, 1e-9);
  EXPECT_LE(compare.max_qvel, 1e-9);
  EXPECT_EQ(compare.rewards_differ, 0);
  // The reset's draws are recorded as gym-aloha's sampler gives them.
  EXPECT_EQ(r.result.reset_draws["object_qpos"].get<std::vector<double>>(),
            std::vector<double>(e.qpos.data<double>() + 16, e.qpos.data<double>() + e.qpos.dim(1)));
  // The reach episode is there for the contact stages: without them the reward check is empty.
  if (e.meta["actions"] == "reach") {
    EXPECT_EQ(compare.stages, (std::set<int>{0, 1, 2}));
  }
  // rsim's expert's actions on this scene, replayed by gym-aloha itself: it succeeds there too.
  if (e.meta["actions"] == "expert") {
    EXPECT_TRUE(compare.stages.contains(4)) << "gym-aloha's episode reached reward 4";
    EXPECT_TRUE(r.result.success);
  }
}

// The top camera as gym-aloha renders it (dm_control, 480x640, the scene's 4x MSAA and its one
// shadow-casting light) against rsim's render of the same state with the reference suites'
// settings (shadows, MSAA 4). gym-aloha's own repeat renders differ by nothing here (the fixture
// records it), so the bounds are the two renderers' difference, measured: see kFrame*. The
// frames of one episode differ from each other by far more, so the check can fail.
struct FrameDifference {
  double mean_abs = 0;       // over every channel of every pixel, in levels of 255
  double share_over_32 = 0;  // pixels with some channel more than 32 levels apart
};

FrameDifference Difference(std::span<const std::uint8_t> a, std::span<const std::uint8_t> b) {
  FrameDifference d;
  std::size_t over = 0;
  for (std::size_t i = 0; i < a.size(); i += 3) {
    int worst = 0;
    for (std::size_t c = 0; c < 3; ++c) {
      const int diff = std::abs(static_cast<int>(a[i + c]) - static_cast<int>(b[i + c]));
      d.mean_abs += diff;
      worst = std::max(worst, diff);
    }
    over += worst > 32;
  }
  d.mean_abs /= static_cast<double>(a.size());
  d.share_over_32 = static_cast<double>(over) / static_cast<double>(a.size() / 3);
  return d;
}

TEST_P(GymAlohaParityTest, RsimRendersTheTopCameraAsGymAlohaDoes) {
  if (!fs::exists(kParity / GetParam() / "frames.npy")) {
    GTEST_SKIP() << GetParam() << " keeps no frames (only the expert episodes do)";
  }
  const Episode e = LoadEpisode(kParity / GetParam());
  const nn::Tensor frames = nn::ReadNpy(kParity / GetParam() / "frames.npy");
  const std::vector<int> steps = e.meta["frames"]["steps"].get<std::vector<int>>();
  ASSERT_EQ(frames.dim(0), static_cast<std::int64_t>(steps.size()));
  ASSERT_EQ(e.meta["frames"]["repeat_max_abs_diff"], 0) << "gym-aloha's repeat renders differ";
  const auto context = sim::EglContext::Create(sim::RendererChoice::kAuto);
  std::unique_ptr<sim::Renderer> renderer;
  std::vector<std::uint8_t> rgb;
  std::vector<FrameDifference> differences;
  const std::size_t frame_bytes = 480 * 640 * 3;
  ReplayInRsim(e, [&](const mjModel& model, int state, const mjData& data) {
    const auto k = std::find(steps.begin(), steps.end(), state);
    if (k == steps.end()) return;
    if (!renderer) {
      renderer = std::make_unique<sim::Renderer>(
          model,
          sim::RenderOptions{.width = 640, .height = 480, .shadows = true, .msaa_samples = 4});
      rgb.resize(renderer->frame_bytes());
    }
    renderer->Render(data, mj_name2id(&model, mjOBJ_CAMERA, "top"), rgb);
    const std::uint8_t* gym = frames.data<std::uint8_t>() + (k - steps.begin()) * frame_bytes;
    differences.push_back(Difference(rgb, {gym, frame_bytes}));
  });
  ASSERT_EQ(differences.size(), steps.size());
  const std::span<const std::uint8_t> first{frames.data<std::uint8_t>(), frame_bytes};
  const std::span<const std::uint8_t> second{frames.data<std::uint8_t>() + frame_bytes,
                                             frame_bytes};
  const FrameDifference moved = Difference(first, second);  // measured: 7% of pixels
  EXPECT_GT(moved.share_over_32, kFrameShareOver32Bound)
      << "the arms moved between the first two frames: a difference the bounds must see";
  for (std::size_t i = 0; i < steps.size(); ++i) {
    std::cout << GetParam() << " frame after step " << steps[i] << ": mean |rsim - gym-aloha| "
              << differences[i].mean_abs << " levels, " << 100 * differences[i].share_over_32
              << "% of pixels more than 32 levels apart\n";
    EXPECT_LE(differences[i].mean_abs, kFrameMeanAbsBound) << "step " << steps[i];
    EXPECT_LE(differences[i].share_over_32, kFrameShareOver32Bound) << "step " << steps[i];
  }
}

// The same episodes written by gym-aloha as users install it (its own mujoco 3.8.1, dm-control
// 1.0.41: .venv-peers), against rsim on 3.17.0. The initial state is the same to the bit (the
// sampler and the reset are not physics); the steps differ by what the MuJoCo versions' physics
// differ by (the bounds above); every episode reaches the same best reward stage, so success is
// the same.
class GymAlohaAsInstalledTest : public GymAlohaParityTest {};

TEST_P(GymAlohaAsInstalledTest, RsimMatchesGymAlohaAsUsersInstallIt) {
  const Episode e = LoadEpisode(kAsInstalled / GetParam());
  ASSERT_EQ(e.meta["label"], "as_installed");
  const Replay r = ReplayInRsim(e);
  const Comparison& compare = r.compare;
  std::cout << GetParam() << " (gym-aloha on mujoco "
            << e.meta["versions"]["mujoco"].get<std::string>() << "): " << r.steps
            << " steps, max |qpos - gym-aloha's| " << compare.max_qpos
            << ", max |qvel - gym-aloha's| " << compare.max_qvel << ", rewards differ at "
            << compare.rewards_differ << " steps\n";
  EXPECT_EQ(compare.initial_differs, 0);
  if (e.meta["actions"] == "smooth") {
    EXPECT_LE(compare.max_qpos, kAsInstalledFreeQposBound);
    EXPECT_LE(compare.max_qvel, kAsInstalledFreeQvelBound);
  }
  const double gym_max =
      *std::max_element(e.reward.data<double>(), e.reward.data<double>() + e.reward.dim(0));
  EXPECT_EQ(r.result.max_reward, gym_max);
  EXPECT_EQ(r.result.success, gym_max >= 4);
}

INSTANTIATE_TEST_SUITE_P(
    Fixtures, GymAlohaAsInstalledTest,
    ::testing::Values("transfer_cube_seed1000_smooth", "transfer_cube_seed1001_smooth",
                      "insertion_seed1000_smooth", "transfer_cube_seed1000_reach",
                      "transfer_cube_seed1000_expert", "insertion_seed1000_expert"));

INSTANTIATE_TEST_SUITE_P(
    Fixtures, GymAlohaParityTest,
    ::testing::Values("transfer_cube_seed1000_smooth", "transfer_cube_seed1001_smooth",
                      "insertion_seed1000_smooth", "transfer_cube_seed1000_reach",
                      "transfer_cube_seed1000_expert", "insertion_seed1000_expert"));

}  // namespace
}  // namespace rsim::embodiments::aloha::gym_aloha
