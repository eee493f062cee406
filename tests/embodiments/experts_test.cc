// Every registered task's scripted expert, run as `rsim run --embodiment E --task T --policy
// scripted` runs it (Session, Worker, the production EpisodeRunner): it succeeds on every seed of
// the README's table (1000-1019), it needs the privileged state, the hold baseline does not solve
// its task, and its trajectories are the recorded ones.
//
// Behaviour kept, shown exactly: seeds 1000-1004 are digested step by step (the raw bytes of qpos,
// ctrl and the reward after every control step, then the outcome). The digests in
// tests/testdata/expert_digests.json were written before the experts and tasks were rebuilt on one
// skeleton and moved into one folder per embodiment; a refactor that keeps behaviour keeps every
// one. Re-record only for a change meant to alter a trajectory, and say so in its commit:
//   RSIM_RECORD_EXPERT_DIGESTS=$PWD/tests/testdata/expert_digests.json
//   build/tests/embodiments/experts_test

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <optional>
#include <string>

#include <nlohmann/json.hpp>

#include "core/error.h"
#include "eval/results.h"
#include "eval/session.h"

namespace rsim::eval {
namespace {

using ::testing::HasSubstr;

constexpr std::uint64_t kFirstSeed = 1000;
constexpr int kReadmeSeeds = 20;   // the README's success table: seeds 1000-1019
constexpr int kDigestedSeeds = 5;  // seeds 1000-1004

class DigestObserver : public StepObserver {
 public:
  explicit DigestObserver(const mjModel& model) : model_(model) {}
  void OnReset(const mjData& data) override { Append(data, 0.0); }
  void OnStep(int, const mjData& data, double reward) override { Append(data, reward); }
  const std::string& bytes() const { return bytes_; }

 private:
  void Append(const mjData& data, double reward) {
    bytes_.append(reinterpret_cast<const char*>(data.qpos), sizeof(mjtNum) * model_.nq);
    bytes_.append(reinterpret_cast<const char*>(data.ctrl), sizeof(mjtNum) * model_.nu);
    bytes_.append(reinterpret_cast<const char*>(&reward), sizeof(reward));
  }

  const mjModel& model_;
  std::string bytes_;
};

struct TaskName {
  std::string embodiment, task;
  std::string key() const { return embodiment + "/" + task; }
};

std::vector<TaskName> Registered() {
  std::vector<TaskName> all;
  for (const auto& e : embodiments::Builtin().embodiments()) {
    for (const auto& t : e.tasks) all.push_back({std::string(e.name), std::string(t.name)});
  }
  return all;
}

std::unique_ptr<Session> Open(const TaskName& t, const std::string& policy) {
  SessionOptions options;
  options.embodiment = t.embodiment;
  options.task = t.task;
  options.policy = policy;
  return Session::Open(Workspace{RSIM_SOURCE_DIR}, options);
}

const nlohmann::json& RecordedDigests() {
  static const nlohmann::json recorded = [] {
    std::ifstream in(std::string(RSIM_TESTDATA_DIR) + "/expert_digests.json");
    return in ? nlohmann::json::parse(in) : nlohmann::json::object();
  }();
  return recorded;
}

// Where the reference's own scripted policy succeeds on the same MuJoCo as rsim's, from the
// same initial states (Meta-World's, run by scripts/peers/make_metaworld_exact.py --success):
// an expert that follows its strategy succeeds and fails on the same seeds. Null for a task
// without a reference policy, which must succeed on every seed.
std::optional<bool> ReferencePolicySucceeds(const Session& session, std::uint64_t seed) {
  if (!session.spec().ledger) return std::nullopt;
  static const nlohmann::json table = [] {
    std::ifstream in(std::string(RSIM_TESTDATA_DIR) + "/metaworld/policy_success_mujoco_3.17.json");
    return nlohmann::json::parse(in);
  }();
  const std::string name = session.spec().name;
  const std::string task = name.substr(0, name.rfind("_metaworld"));
  return table.at("tasks").at(task).at("per_episode").at(seed - kFirstSeed).get<bool>();
}

class ExpertTest : public ::testing::TestWithParam<TaskName> {};

TEST_P(ExpertTest, SucceedsOnEverySeedOfTheReadmeAndKeepsItsRecordedTrajectories) {
  const auto session = Open(GetParam(), "scripted");
  Worker worker(*session);
  nlohmann::json digests = nlohmann::json::object();
  for (int i = 0; i < kReadmeSeeds; ++i) {
    const std::uint64_t seed = kFirstSeed + static_cast<std::uint64_t>(i);
    DigestObserver observer(session->model());
    const EpisodeResult r = worker.Run(seed, &observer);
    EXPECT_EQ(r.success, ReferencePolicySucceeds(*session, seed).value_or(true))
        << GetParam().key() << " seed " << seed << ": " << OutcomeName(r.outcome)
        << ", best reward " << r.max_reward << " " << r.detail;
    if (i >= kDigestedSeeds) continue;
    const std::string tail =
        std::string(OutcomeName(r.outcome)) + (r.success ? "+" : "-") + std::to_string(r.steps);
    digests[std::to_string(seed)] = Sha256Hex(observer.bytes() + tail) + " " + tail;
  }
  if (const char* file = std::getenv("RSIM_RECORD_EXPERT_DIGESTS"); file && *file) {
    // Merges this task's digests into the file (run the binary itself: one case at a time).
    nlohmann::json all = nlohmann::json::object();
    if (std::ifstream in(file); in) all = nlohmann::json::parse(in);
    all[GetParam().key()] = digests;
    std::ofstream(file) << all.dump(2) << "\n";
    GTEST_SKIP() << "recorded " << GetParam().key() << " into " << file;
  }
  ASSERT_TRUE(RecordedDigests().contains(GetParam().key()))
      << GetParam().key() << " has no recorded digests in tests/testdata/expert_digests.json";
  const nlohmann::json& recorded = RecordedDigests()[GetParam().key()];
  for (const auto& [seed, digest] : recorded.items()) {
    EXPECT_EQ(digests[seed], digest)
        << GetParam().key() << " seed " << seed << " changed its trajectory";
  }
}

TEST_P(ExpertTest, NeedsThePrivilegedState) {
  const auto session = Open(GetParam(), "scripted");
  const sim::ActionMap& actions = session->actions();
  auto expert = session->task().expert.create(
      {session->model(), session->spec(), actions, nullptr, nullptr, nullptr, nullptr});
  expert->Reset(0);
  std::vector<double> state(actions.dim());
  policies::ActionChunk chunk;
  try {
    expert->Act(policies::Observation{0, state, {}, nullptr}, chunk);
    FAIL() << GetParam().key() << ": acted without the simulator state";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr(std::string(session->task().expert.name) +
                                    ": needs the simulator state"));
  }
}

TEST_P(ExpertTest, TheHoldBaselineDoesNotSolveItsTask) {
  const auto session = Open(GetParam(), "hold");
  Worker worker(*session);
  for (int i = 0; i < kDigestedSeeds; ++i) {
    const EpisodeResult r = worker.Run(kFirstSeed + static_cast<std::uint64_t>(i));
    EXPECT_FALSE(r.success) << GetParam().key() << " seed " << kFirstSeed + i;
  }
}

TEST(ExpertDigestsTest, EveryRecordedTaskIsRegistered) {
  std::vector<std::string> registered;
  for (const TaskName& t : Registered()) registered.push_back(t.key());
  for (const auto& [task, unused] : RecordedDigests().items()) {
    EXPECT_THAT(registered, ::testing::Contains(task)) << task << " is recorded, not registered";
  }
}

std::string TestName(const ::testing::TestParamInfo<TaskName>& info) {
  return info.param.embodiment + "_" + info.param.task;
}

INSTANTIATE_TEST_SUITE_P(EveryExpert, ExpertTest, ::testing::ValuesIn(Registered()), TestName);

}  // namespace
}  // namespace rsim::eval
