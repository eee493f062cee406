// gym-aloha's own episodes, replayed in rsim (embodiments/aloha/gym_aloha.h) on gym-aloha's own
// scene: the episodes in tests/testdata/gym_aloha/parity/ were written by gym-aloha 0.1.5 itself
// on mujoco 3.17.0 (scripts/peers/make_gym_aloha_parity.py in .venv-gym-aloha-exact), each a
// seed's reset and a fixed float32 action sequence. rsim must give the same initial state to the
// bit, the same qpos and qvel at every step within 1e-9, and the same rewards. The actions go
// through the robot file's action map (tests/testdata/gym_aloha/robot.yaml: actuators bound by
// joint, the second finger mirrored, float32 arithmetic), as a policy's would.

#include "embodiments/aloha/gym_aloha.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <string>

#include <nlohmann/json.hpp>

#include "manifest/robot_description.h"
#include "nn/npy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"

namespace rsim::embodiments::aloha::gym_aloha {
namespace {

namespace fs = std::filesystem;

const fs::path kAssets = fs::path(RSIM_SOURCE_DIR) / ".deps/gym_aloha-0.1.5/assets";
const fs::path kParity = fs::path(RSIM_TESTDATA_DIR) / "gym_aloha/parity";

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

// The robot file, read as if it sat beside the scene (its mjcf names gym-aloha's scene file).
manifest::RobotDescription GymAlohaRobot() {
  std::stringstream text;
  text << std::ifstream(fs::path(RSIM_TESTDATA_DIR) / "gym_aloha/robot.yaml").rdbuf();
  return manifest::ParseRobot(
             manifest::LoadYamlString(text.str(), (kAssets / "robot.yaml").string()))
      .robot;
}

class GymAlohaParityTest : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!fs::exists(kAssets / "bimanual_viperx_transfer_cube.xml")) {
      GTEST_SKIP() << "no " << kAssets << ": run bash scripts/fetch_gym_aloha.sh";
    }
  }
};

TEST_P(GymAlohaParityTest, RsimReplaysGymAlohasEpisode) {
  const Episode e = LoadEpisode(kParity / GetParam());
  ASSERT_EQ(e.meta["label"], "exact") << "the exactness fixtures come from mujoco 3.17.0";
  ASSERT_EQ(e.meta["versions"]["mujoco"], mj_versionString());
  const bool transfer = e.meta["task"] == "transfer_cube";
  const Task task = transfer ? Task::kTransferCube : Task::kInsertion;
  const sim::ModelPtr model = sim::LoadModel(
      kAssets / (transfer ? "bimanual_viperx_transfer_cube.xml" : "bimanual_viperx_insertion.xml"),
      kAssets);
  sim::DataPtr data(mj_makeData(model.get()));
  const sim::ActionMap actions = sim::ActionMap::BuildAll(*model, GymAlohaRobot());
  const Reward reward(*model, task);
  const int substeps = static_cast<int>(std::lround(0.02 / model->opt.timestep));
  ASSERT_EQ(substeps, 10);

  Reset(*model, *data, ObjectQpos(task, e.meta["seed"].get<std::uint32_t>()));
  const int nq = model->nq, nv = model->nv;
  ASSERT_EQ(e.qpos.dim(1), nq);
  const double* qpos = e.qpos.data<double>();
  const double* qvel = e.qvel.data<double>();
  for (int i = 0; i < nq; ++i) {
    ASSERT_EQ(data->qpos[i], qpos[i]) << "initial qpos[" << i << "]";
  }
  const auto steps = e.actions.dim(0);
  const float* a = e.actions.data<float>();
  double max_qpos = 0, max_qvel = 0;
  int rewards_differ = 0;
  std::set<int> stages;  // the reward stages the episode reached
  std::vector<double> action(14);
  for (std::int64_t t = 0; t < steps; ++t) {
    std::copy(a + t * 14, a + (t + 1) * 14, action.begin());
    actions.Apply(action, *data);
    LegacyStep(*model, *data, substeps);
    for (int i = 0; i < nq; ++i) {
      max_qpos = std::max(max_qpos, std::abs(data->qpos[i] - qpos[(t + 1) * nq + i]));
    }
    for (int i = 0; i < nv; ++i) {
      max_qvel = std::max(max_qvel, std::abs(data->qvel[i] - qvel[(t + 1) * nv + i]));
    }
    const int r = reward(*data);
    stages.insert(r);
    rewards_differ += r != static_cast<int>(e.reward.data<double>()[t]);
  }
  std::cout << GetParam() << ": " << steps << " steps, max |qpos - gym-aloha's| " << max_qpos
            << ", max |qvel - gym-aloha's| " << max_qvel << "\n";
  EXPECT_LE(max_qpos, 1e-9);
  EXPECT_LE(max_qvel, 1e-9);
  EXPECT_EQ(rewards_differ, 0);
  // The reach episode is there for the contact stages: without them the reward check is empty.
  if (e.meta["actions"] == "reach") {
    EXPECT_EQ(stages, (std::set<int>{0, 1, 2}));
  }
}

INSTANTIATE_TEST_SUITE_P(Fixtures, GymAlohaParityTest,
                         ::testing::Values("transfer_cube_seed1000_smooth",
                                           "transfer_cube_seed1001_smooth",
                                           "insertion_seed1000_smooth",
                                           "transfer_cube_seed1000_reach"));

}  // namespace
}  // namespace rsim::embodiments::aloha::gym_aloha
