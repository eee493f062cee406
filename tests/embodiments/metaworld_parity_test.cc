// Meta-World 3.1.1's own episodes, replayed on its own scene through rsim's registered tasks
// (issue 25). Meta-World wrote everything compared here (scripts/peers/make_metaworld_ledger.py,
// on its pinned mujoco 3.3.0): the ledger (its state after each reset) and, per task, two
// episodes of its scripted policy: the float32 actions, and per step the hand and object
// positions of its observation and info["success"]. rsim loads the ledger entry, sends the same
// actions through metaworld_robot.yaml's action map and the task's step on mujoco 3.17.0.

#include "embodiments/sawyer/metaworld.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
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

// Meta-World's own code on mujoco 3.17.0 (tests/testdata/metaworld/exact/): the same physics on
// both sides. Measured: 0 on every step of every episode (hand, object, success) and in the whole
// 39-D observation after the last step, on all ten tasks.
constexpr double kExactBound = 1e-12;

// Per task, about twice the largest deviation measured (both fixture episodes, all 50 resets).
//
// reset_obs: the observation of the ledger's state against the one Meta-World's reset returned.
// 0 where the reset ends in mj_forward. door-open: 1.6e-8, the handle's pose as 3.3.0 and 3.17.0
// compile the scene. drawer-open (7.7e-5 m) and window-open (5.4e-5 m): the reset returns
// kinematics one physics step stale (no mj_forward after its last mj_step). window-close (0.2 m):
// it also sets the window's slide to 0.2 without mj_forward. rsim's experts start from the
// ledger's observation, as Meta-World's policies start from the stale one.
//
// hand, object, success_step: the version gap, 3.3.0 (Meta-World's pin) against 3.17.0 (rsim's).
// Meta-World's own code on 3.17.0 matches rsim exactly (the test above), so these are the
// deviation of Meta-World from itself across the two MuJoCo versions. Measured maxima
// (hand / object, m): reach 0.53e-3 / 0.56e-3, push 1.6e-3 / 0.022, pick-place 0.93e-3 / 6.6e-3,
// door-open 0.063 / 0.062, drawer-open 1.1e-3 / 2.2e-3, drawer-close 1.9e-3 / 2.3e-3,
// button-press-topdown 0.025 / 7.0e-3, peg-insert-side 0.010 / 5.1e-3, window-open 0.014 /
// 1.7e-3, window-close 0.157 / 4.4e-3. The centimetres are Meta-World's own across the versions,
// not rsim's (they are the same against its code on 3.17.0). First-success steps: the same on
// every episode but one of reach's (1 apart).
struct GapBounds {
  double reset_obs;
  double hand, object;
  int success_step;  // first-success steps apart
};
GapBounds GapBoundsOf(const std::string& task) {
  static const std::map<std::string, GapBounds> kBounds = {
      {"reach_metaworld", {1e-12, 1e-3, 1e-3, 1}},
      {"push_metaworld", {1e-12, 3e-3, 0.05, 3}},
      {"pick_place_metaworld", {1e-12, 2e-3, 0.015, 1}},
      {"door_open_metaworld", {5e-8, 0.13, 0.13, 1}},
      {"drawer_open_metaworld", {2e-4, 3e-3, 5e-3, 1}},
      {"drawer_close_metaworld", {1e-12, 4e-3, 5e-3, 1}},
      {"button_press_topdown_metaworld", {1e-12, 0.05, 0.015, 1}},
      {"peg_insert_side_metaworld", {1e-12, 0.02, 0.011, 1}},
      {"window_open_metaworld", {2e-4, 0.03, 4e-3, 1}},
      {"window_close_metaworld", {0.2 + 1e-6, 0.32, 9e-3, 1}},
  };
  return kBounds.at(task);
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
  // As EpisodeRunner resets: the episode's model fields, then its state. This test's model is
  // its own.
  void Reset(std::uint64_t seed) {
    task->ResetModel(*model, seed);
    task->Reset(*model, *data, seed);
  }
  Env env() const { return dynamic_cast<const ReferenceTask&>(*task).env(); }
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

class MetaWorldParity : public ::testing::TestWithParam<std::string> {};

// The observation compares whole: SciPy's quaternions and MuJoCo's xquat included.
double MaxDeviation(const Observation& rsim, const nlohmann::json& reference) {
  EXPECT_EQ(reference.size(), kObservationSize);
  double worst = 0;
  for (std::size_t k = 0; k < kObservationSize; ++k) {
    worst = std::max(worst, std::abs(rsim[k] - reference[k].get<double>()));
  }
  return worst;
}

TEST_P(MetaWorldParity, EveryResetIsMetaWorldsStateAndObservation) {
  Loaded w(GetParam());
  const auto& ledger = dynamic_cast<const ReferenceTask&>(*w.task).ledger();
  ASSERT_EQ(ledger.entries.size(), 50u);
  const nlohmann::json entries = ReadJson(ledger.file)["entries"];
  Observer observer(*w.model, w.env());
  double worst = 0;
  for (const LedgerEntry& e : ledger.entries) {
    w.Reset(e.seed);
    const nlohmann::json& entry = entries[static_cast<std::size_t>(e.episode)];
    const double deviation = MaxDeviation(observer.First(*w.data, e.goal), entry["obs"]);
    worst = std::max(worst, deviation);
    EXPECT_LE(deviation, GapBoundsOf(GetParam()).reset_obs) << "seed " << e.seed;
    EXPECT_EQ(MaxDeviation(observer.Begin(e), entry["obs"]), 0.0) << "the experts start from it";
  }
  std::cout << GetParam() << ": reset observations within " << worst << " of Meta-World's\n";
}

// rsim's episode for a recorded action sequence: per step the observed hand, the object and
// success.
struct Replayed {
  std::vector<Observation> obs;
  std::vector<bool> success;
};

Replayed Replay(Loaded& w, const nlohmann::json& episode) {
  Replayed r;
  const int substeps = w.spec.Substeps(*w.model);
  const std::uint64_t seed = episode["seed"].get<std::uint64_t>();
  w.Reset(seed);
  Observer observer(*w.model, w.env());
  const std::array<double, 3> goal =
      dynamic_cast<const ReferenceTask&>(*w.task).ledger().ForSeed(seed).goal;
  observer.First(*w.data, goal);
  for (const auto& step : episode["actions"]) {
    const std::vector<double> action = step.get<std::vector<double>>();
    w.actions->Apply(action, *w.data);
    w.task->Step(*w.model, *w.data, substeps);
    r.obs.push_back(observer.Next(*w.data, goal));
    r.success.push_back(w.task->IsSuccess(w.task->Reward(*w.model, *w.data)));
  }
  return r;
}

// The largest |rsim - reference| of hand and object over an episode, and the first-success steps.
struct Deviation {
  double hand = 0, object = 0;
  double final_obs = 0;  // the whole 39-D observation after the last step
  int rsim_first = -1, reference_first = -1;
  bool rsim_success = false, reference_success = false;
};

Deviation Compare(const Replayed& r, const nlohmann::json& reference) {
  Deviation d;
  for (std::size_t t = 0; t < r.obs.size(); ++t) {
    for (std::size_t k = 0; k < 3; ++k) {
      d.hand = std::max(d.hand, std::abs(r.obs[t][k] - reference["hand_pos"][t][k].get<double>()));
      d.object =
          std::max(d.object, std::abs(r.obs[t][4 + k] - reference["obj_pos"][t][k].get<double>()));
    }
    const bool ref = reference["success"][t].get<bool>();
    if (r.success[t] && d.rsim_first < 0) d.rsim_first = static_cast<int>(t);
    if (ref && d.reference_first < 0) d.reference_first = static_cast<int>(t);
    d.rsim_success = d.rsim_success || r.success[t];
    d.reference_success = d.reference_success || ref;
  }
  d.final_obs = MaxDeviation(r.obs.back(), reference["final_obs"]);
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
    const Deviation d = Compare(r, exact["episodes"][e]);
    std::cout << GetParam() << " seed " << recorded["episodes"][e]["seed"] << ": max |hand| "
              << d.hand << " m, max |object| " << d.object << " m, final observation "
              << d.final_obs << " against Meta-World on 3.17.0\n";
    EXPECT_LE(d.hand, kExactBound);
    EXPECT_LE(d.object, kExactBound);
    EXPECT_LE(d.final_obs, kExactBound);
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
    const Deviation d = Compare(Replay(w, episode), episode);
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
                                           "pick_place_metaworld", "door_open_metaworld",
                                           "drawer_open_metaworld", "drawer_close_metaworld",
                                           "button_press_topdown_metaworld",
                                           "peg_insert_side_metaworld", "window_open_metaworld",
                                           "window_close_metaworld"),
                         [](const auto& param_info) { return param_info.param; });

TEST(MetaWorldLedgerTest, ASeedTheLedgerLacksIsRefusedWithTheRange) {
  Loaded w("reach_metaworld");
  try {
    w.Reset(999);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("no ledger entry for seed 999; the ledger holds seeds "
                                         "1000 ... 1049"),
              std::string::npos)
        << e.what();
  }
}

TEST(MetaWorldLedgerTest, AResetOnAModelWithoutTheEpisodesWritesIsRefused) {
  Loaded w("door_open_metaworld");
  ASSERT_TRUE(w.task->WritesModelAtReset());
  try {  // the loaded model: the door where the scene puts it, not where episode 1000's reset did
    w.task->Reset(*w.model, *w.data, 1000);
    FAIL() << "expected an error";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), ::testing::HasSubstr("the model does not hold the body_pos of 'door' "
                                               "that Meta-World's reset writes for seed 1000; "
                                               "call ResetModel on a model of your own first"));
  }
  EXPECT_NO_THROW(w.Reset(1000));
}

TEST(MetaWorldLedgerTest, AFieldAnEntryLeavesAloneIsRestoredToTheScenes) {
  const std::filesystem::path file = std::filesystem::temp_directory_path() /
                                     ("rsim_ledger_door_" + std::to_string(::getpid()) + ".json");
  nlohmann::json ledger = ReadJson(kRoot / "embodiments/sawyer/metaworld_ledger/door_open.json");
  ledger["entries"][1]["model"]["body_pos"] = nlohmann::json::object();  // 1001 leaves it alone
  std::ofstream(file) << ledger.dump();
  Loaded w("door_open_metaworld");
  const int door = mj_name2id(w.model.get(), mjOBJ_BODY, "door");
  const std::vector<double> scene(w.model->body_pos + 3 * door, w.model->body_pos + 3 * door + 3);
  w.spec.ledger = file;
  const auto task = Builtin().FindTask("sawyer", "door_open_metaworld").create(w.spec, *w.model);
  task->ResetModel(*w.model, 1000);
  EXPECT_EQ(std::vector<double>(w.model->body_pos + 3 * door, w.model->body_pos + 3 * door + 3),
            ledger["entries"][0]["model"]["body_pos"]["door"].get<std::vector<double>>());
  task->ResetModel(*w.model, 1001);
  EXPECT_EQ(std::vector<double>(w.model->body_pos + 3 * door, w.model->body_pos + 3 * door + 3),
            scene);
  std::filesystem::remove(file);
}

TEST(MetaWorldObservationTest, SciPysQuaternionIsXFirstOnItsBranches) {
  const double identity[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};
  EXPECT_EQ(ScipyQuatFromMatrix(identity), (std::array<double, 4>{0, 0, 0, 1}));
  const double half_turn_x[9] = {1, 0, 0, 0, -1, 0, 0, 0, -1};  // the diagonal's branch
  EXPECT_EQ(ScipyQuatFromMatrix(half_turn_x), (std::array<double, 4>{1, 0, 0, 0}));
  const double quarter_turn_z[9] = {0, -1, 0, 1, 0, 0, 0, 0, 1};
  const std::array<double, 4> q = ScipyQuatFromMatrix(quarter_turn_z);
  EXPECT_NEAR(q[2], std::sqrt(0.5), 1e-15);
  EXPECT_NEAR(q[3], std::sqrt(0.5), 1e-15);
}

TEST(MetaWorldLedgerTest, AModelWithoutMetaWorldsWeldIsRefused) {
  const sim::TaskSpec spec =
      sim::LoadTaskSpec(kRoot / "embodiments/sawyer/reach_metaworld/task.yaml");
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml, spec.reference_scene->root);
  try {  // no ApplyModelWrites: the weld keeps its compiled torque scale
    ReferenceTask(spec, *model, Env::kReach);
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
