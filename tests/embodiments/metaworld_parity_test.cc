// Meta-World 3.1.1's own episodes, replayed on its own scene through rsim's registered tasks
// (issue 25). Meta-World wrote everything compared here (scripts/peers/make_metaworld_ledger.py,
// on its pinned mujoco 3.3.0): the ledger (its state after each reset) and, per task, two
// episodes of its scripted policy: the float32 actions, and per step the hand and object
// positions of its observation and info["success"]. rsim loads the ledger entry, sends the same
// actions through metaworld_robot.yaml's action map and the task's step on mujoco 3.17.0.

#include "embodiments/sawyer/metaworld.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "embodiments/registry.h"
#include "manifest/robot_description.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::embodiments::sawyer::metaworld {
namespace {

const std::filesystem::path kRoot = RSIM_SOURCE_DIR;

// Initial states: rsim's reset loads the ledger, so the kinematics of Meta-World's state must
// read back to its observation (3.3.0's and 3.17.0's forward kinematics agree to rounding).
constexpr double kInitialStateBound = 1e-12;
// Meta-World's own code on mujoco 3.17.0 (tests/testdata/metaworld/exact/): the same physics on
// both sides. Measured: 0 on every step of every episode.
constexpr double kExactBound = 1e-12;

// The version gap, 3.3.0 (Meta-World's pin) against 3.17.0 (rsim's), per task: about twice the
// largest deviation measured over both fixture episodes. Meta-World's own code on 3.17.0 deviates
// from its 3.3.0 run by the same amounts. Measured maxima (hand / object): reach 0.53 mm / -,
// push 1.6 mm / 2.2 cm, pick-place 0.93 mm / 6.6 mm; first-success steps at most 1 apart. The
// push object's centimetres are the contact between the closing gripper and the puck going
// another way.
struct GapBounds {
  double hand, object;
  int success_step;  // first-success steps apart
};
GapBounds GapBoundsOf(const std::string& task) {
  if (task == "reach_metaworld") return {1e-3, 1e-3, 1};
  if (task == "push_metaworld") return {3e-3, 0.05, 3};
  return {2e-3, 0.015, 1};  // pick_place_metaworld
}

// One registered Meta-World task, loaded as the session loads it.
struct Loaded {
  explicit Loaded(const std::string& task_name)
      : spec(sim::LoadTaskSpec(kRoot / "embodiments/sawyer" / task_name / "task.yaml")),
        model(sim::LoadTaskModel(spec, {})),
        robot(manifest::LoadRobot(spec.robot_file).robot) {
    actions = std::make_unique<sim::ActionMap>(sim::ActionMap::BuildAll(*model, robot));
    task = Builtin().FindTask("sawyer", task_name).create(spec, *model);
    data.reset(mj_makeData(model.get()));
  }
  sim::TaskSpec spec;
  sim::ModelPtr model;
  manifest::RobotDescription robot;
  std::unique_ptr<sim::ActionMap> actions;
  std::unique_ptr<sim::Task> task;
  sim::DataPtr data;
};

nlohmann::json ReadJson(const std::filesystem::path& file) {
  std::ifstream in(file);
  EXPECT_TRUE(in) << file;
  return nlohmann::json::parse(in);
}

// Meta-World's observation clips the hand to _HAND_SPACE.
std::array<double, 3> ObservedHand(const mjModel& model, const mjData& data) {
  constexpr std::array<double, 3> lo = {-0.525, 0.348, -0.0525}, hi = {0.525, 1.025, 0.7};
  std::array<double, 3> hand = HandPos(model, data);
  for (std::size_t k = 0; k < 3; ++k) hand[k] = std::clamp(hand[k], lo[k], hi[k]);
  return hand;
}

class MetaWorldParity : public ::testing::TestWithParam<std::string> {};

TEST_P(MetaWorldParity, EveryResetIsMetaWorldsState) {
  Loaded w(GetParam());
  const auto& ledger = dynamic_cast<const ReferenceTask&>(*w.task).ledger();
  ASSERT_EQ(ledger.entries.size(), 50u);
  const int obj = mj_name2id(w.model.get(), mjOBJ_BODY, "obj");
  for (const LedgerEntry& e : ledger.entries) {
    w.task->Reset(*w.model, *w.data, e.seed);
    const nlohmann::json entry =
        ReadJson(ledger.file)["entries"][static_cast<std::size_t>(e.episode)];
    const std::array<double, 3> hand = ObservedHand(*w.model, *w.data);
    for (std::size_t k = 0; k < 3; ++k) {
      EXPECT_NEAR(hand[k], entry["obs"][k].get<double>(), kInitialStateBound) << "seed " << e.seed;
      if (obj >= 0) {
        EXPECT_NEAR(w.data->xpos[3 * obj + static_cast<int>(k)], entry["obs"][4 + k].get<double>(),
                    kInitialStateBound)
            << "seed " << e.seed;
      }
    }
  }
}

// rsim's episode for a recorded action sequence: per step the observed hand, the object and
// success.
struct Replayed {
  std::vector<std::array<double, 3>> hand, object;
  std::vector<bool> success;
};

Replayed Replay(Loaded& w, const nlohmann::json& episode) {
  Replayed r;
  const int substeps = w.spec.Substeps(*w.model);
  const int obj = mj_name2id(w.model.get(), mjOBJ_BODY, "obj");
  w.task->Reset(*w.model, *w.data, episode["seed"].get<std::uint64_t>());
  for (const auto& step : episode["actions"]) {
    const std::vector<double> action = step.get<std::vector<double>>();
    w.actions->Apply(action, *w.data);
    w.task->Step(*w.model, *w.data, substeps);
    r.hand.push_back(ObservedHand(*w.model, *w.data));
    std::array<double, 3> o{};
    for (int k = 0; k < 3; ++k)
      o[static_cast<std::size_t>(k)] = obj >= 0 ? w.data->xpos[3 * obj + k] : 0;
    r.object.push_back(o);
    r.success.push_back(w.task->IsSuccess(w.task->Reward(*w.model, *w.data)));
  }
  return r;
}

// The largest |rsim - reference| of hand and object over an episode, and the first-success steps.
struct Deviation {
  double hand = 0, object = 0;
  int rsim_first = -1, reference_first = -1;
  bool rsim_success = false, reference_success = false;
};

Deviation Compare(const Replayed& r, const nlohmann::json& reference, bool has_object) {
  Deviation d;
  for (std::size_t t = 0; t < r.hand.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      d.hand = std::max(d.hand, std::abs(r.hand[t][k] - reference["hand_pos"][t][k].get<double>()));
      if (has_object) {
        d.object =
            std::max(d.object, std::abs(r.object[t][k] - reference["obj_pos"][t][k].get<double>()));
      }
    }
    const bool ref = reference["success"][t].get<bool>();
    if (r.success[t] && d.rsim_first < 0) d.rsim_first = static_cast<int>(t);
    if (ref && d.reference_first < 0) d.reference_first = static_cast<int>(t);
    d.rsim_success = d.rsim_success || r.success[t];
    d.reference_success = d.reference_success || ref;
  }
  return d;
}

std::string TaskFile(const std::string& task) { return task.substr(0, task.find("_metaworld")); }

// Meta-World's code on rsim's MuJoCo: the same episode to rounding, the same success every step.
TEST_P(MetaWorldParity, OnTheSameMujocoRsimIsMetaWorldStepForStep) {
  Loaded w(GetParam());
  const nlohmann::json recorded =
      ReadJson(kRoot / "tests/testdata/metaworld/episodes" / (TaskFile(GetParam()) + ".json"));
  const nlohmann::json exact =
      ReadJson(kRoot / "tests/testdata/metaworld/exact" / (TaskFile(GetParam()) + ".json"));
  ASSERT_EQ(exact["versions"]["mujoco"], "3.17.0");
  ASSERT_EQ(recorded["episodes"].size(), exact["episodes"].size());
  for (std::size_t e = 0; e < exact["episodes"].size(); ++e) {
    const Replayed r = Replay(w, recorded["episodes"][e]);
    const Deviation d = Compare(r, exact["episodes"][e], GetParam() != "reach_metaworld");
    std::cout << GetParam() << " seed " << recorded["episodes"][e]["seed"] << ": max |hand| "
              << d.hand << " m, max |object| " << d.object << " m against Meta-World on 3.17.0\n";
    EXPECT_LE(d.hand, kExactBound);
    EXPECT_LE(d.object, kExactBound);
    for (std::size_t t = 0; t < r.success.size(); ++t) {
      ASSERT_EQ(r.success[t], exact["episodes"][e]["success"][t].get<bool>()) << "step " << t;
    }
  }
}

// Meta-World as users install it (mujoco 3.3.0): within the version gap's bounds, and the same
// outcome on every recorded episode.
TEST_P(MetaWorldParity, MetaWorldsEpisodesReplayWithinTheVersionGapAndSucceedAlike) {
  Loaded w(GetParam());
  const nlohmann::json recorded =
      ReadJson(kRoot / "tests/testdata/metaworld/episodes" / (TaskFile(GetParam()) + ".json"));
  ASSERT_EQ(recorded["versions"]["mujoco"], "3.3.0");
  const GapBounds bounds = GapBoundsOf(GetParam());
  for (const auto& episode : recorded["episodes"]) {
    const Deviation d = Compare(Replay(w, episode), episode, GetParam() != "reach_metaworld");
    std::cout << GetParam() << " seed " << episode["seed"] << ": max |hand| " << d.hand
              << " m, max |object| " << d.object << " m against Meta-World on 3.3.0; first "
              << "success at step " << d.rsim_first << " (Meta-World " << d.reference_first
              << ")\n";
    EXPECT_LE(d.hand, bounds.hand);
    EXPECT_LE(d.object, bounds.object);
    EXPECT_TRUE(d.reference_success) << "Meta-World's policy succeeds on every fixture episode";
    EXPECT_EQ(d.rsim_success, d.reference_success);
    EXPECT_LE(std::abs(d.rsim_first - d.reference_first), bounds.success_step);
  }
}

INSTANTIATE_TEST_SUITE_P(Tasks, MetaWorldParity,
                         ::testing::Values("reach_metaworld", "push_metaworld",
                                           "pick_place_metaworld"),
                         [](const auto& param_info) { return param_info.param; });

TEST(MetaWorldLedgerTest, ASeedTheLedgerLacksIsRefusedWithTheRange) {
  Loaded w("reach_metaworld");
  try {
    w.task->Reset(*w.model, *w.data, 999);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no ledger entry for seed 999; the ledger holds seeds "
                                         "1000 ... 1049"),
              std::string::npos)
        << e.what();
  }
}

TEST(MetaWorldLedgerTest, AModelWithoutMetaWorldsWeldIsRefused) {
  const sim::TaskSpec spec =
      sim::LoadTaskSpec(kRoot / "embodiments/sawyer/reach_metaworld/task.yaml");
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml, spec.reference_scene->root);
  try {  // no ApplyModelWrites: the weld keeps its compiled torque scale
    ReferenceTask(spec, *model, Goal::kReach);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("eq_data[0] is not what Meta-World's reset writes"),
              std::string::npos)
        << e.what();
  }
}

TEST(MetaWorldLedgerTest, AMalformedLedgerNamesTheFileAndTheField) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("rsim_ledger_" + std::to_string(::getpid()) + ".json");
  nlohmann::json ledger = ReadJson(kRoot / "embodiments/sawyer/metaworld_ledger/reach.json");
  ledger["entries"][3].erase("qpos");
  std::ofstream(file) << ledger.dump();
  try {
    LoadLedger(file);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find(file.string() + ": error: entries[3].qpos: missing"),
              std::string::npos)
        << e.what();
  }
  ledger["entries"][3]["qpos"] = "not numbers";
  std::ofstream(file) << ledger.dump();
  EXPECT_THROW(LoadLedger(file), Error);
  std::filesystem::remove(file);
}

}  // namespace
}  // namespace rsim::embodiments::sawyer::metaworld
