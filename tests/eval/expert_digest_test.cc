// Behaviour kept, shown exactly: every task's scripted expert on seeds 1000-1004, run the way
// `rsim run --embodiment E --task T --policy scripted` runs it, digested step by step (the raw
// bytes of qpos, ctrl and the reward after each control step, then the outcome). The digests in
// tests/testdata/expert_digests.json were written by this test before the experts and tasks were
// rebuilt on one skeleton; a refactor that keeps behaviour keeps every one of them.
//
// Re-record (only for a change that is meant to alter a trajectory, and say so in its commit):
//   RSIM_RECORD_EXPERT_DIGESTS=$PWD/tests/testdata/expert_digests.json
//   build/tests/eval/expert_digest_test

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <string>

#include <nlohmann/json.hpp>

#include "eval/results.h"
#include "eval/session.h"
#include "sim/task.h"

namespace rsim::eval {
namespace {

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

nlohmann::json DigestAll() {
  const Workspace ws{RSIM_SOURCE_DIR};
  nlohmann::json all = nlohmann::json::object();
  for (const sim::TaskEntry& entry : sim::BuiltinTasks()) {
    SessionOptions options;
    options.embodiment = std::string(entry.embodiment);
    options.task = std::string(entry.name);
    options.policy = "scripted";
    const auto session = Session::Open(ws, options);
    Worker worker(*session);
    nlohmann::json episodes = nlohmann::json::object();
    for (std::uint64_t seed = 1000; seed < 1005; ++seed) {
      DigestObserver observer(session->model());
      const EpisodeResult result = worker.Run(seed, &observer);
      std::string tail = std::string(OutcomeName(result.outcome)) + (result.success ? "+" : "-") +
                         std::to_string(result.steps);
      episodes[std::to_string(seed)] = Sha256Hex(observer.bytes() + tail) + " " + tail;
    }
    all[options.embodiment + "/" + options.task] = episodes;
  }
  return all;
}

TEST(ExpertDigestTest, EveryExpertsTrajectoriesAreTheRecordedOnes) {
  const nlohmann::json fresh = DigestAll();
  if (const char* record = std::getenv("RSIM_RECORD_EXPERT_DIGESTS"); record && *record) {
    std::ofstream(record) << fresh.dump(2) << "\n";
    GTEST_SKIP() << "recorded " << record;
  }
  std::ifstream in(std::string(RSIM_TESTDATA_DIR) + "/expert_digests.json");
  ASSERT_TRUE(in) << "tests/testdata/expert_digests.json is missing";
  const nlohmann::json recorded = nlohmann::json::parse(in);
  for (const auto& [task, episodes] : recorded.items()) {
    ASSERT_TRUE(fresh.contains(task)) << task << " is recorded but no longer registered";
    for (const auto& [seed, digest] : episodes.items()) {
      EXPECT_EQ(fresh[task][seed], digest) << task << " seed " << seed << " changed its trajectory";
    }
  }
  for (const auto& [task, unused] : fresh.items()) {
    EXPECT_TRUE(recorded.contains(task)) << task << " has no recorded digests";
  }
}

}  // namespace
}  // namespace rsim::eval
