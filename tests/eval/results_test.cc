// The suite score: the mean over tasks of the aggregate the suite names.

#include "eval/results.h"

#include <gtest/gtest.h>

namespace rsim::eval {
namespace {

EpisodeRecord Episode(const std::string& task, int index, bool success, double max_reward) {
  EpisodeRecord record{task, index, {}};
  record.result.success = success;
  record.result.max_reward = max_reward;
  record.result.steps = 10;
  return record;
}

// Task a: 1 of 2 successes, coverages 0.96 and 0.5; task b: 0 of 1, coverage 0.7.
const std::vector<EpisodeRecord> kEpisodes{Episode("a", 0, true, 0.96), Episode("a", 1, false, 0.5),
                                           Episode("b", 0, false, 0.7)};

TEST(SuiteAggregatesTest, ScoresTheSuccessRateByDefault) {
  const nlohmann::json summary = SuiteAggregates(kEpisodes, {"a", "b"}, 1.0);
  EXPECT_DOUBLE_EQ(summary["score"].get<double>(), (0.5 + 0.0) / 2);
  EXPECT_EQ(summary["score_metric"], "success_rate");
}

TEST(SuiteAggregatesTest, ScoresTheAverageMaxRewardPerTaskThenOverTasks) {
  const nlohmann::json summary = SuiteAggregates(kEpisodes, {"a", "b"}, 1.0, "avg_max_reward");
  // Task by task first (0.73 and 0.7), so a task's episode count does not weigh it.
  EXPECT_DOUBLE_EQ(summary["score"].get<double>(), ((0.96 + 0.5) / 2 + 0.7) / 2);
  EXPECT_EQ(summary["score_metric"], "avg_max_reward");
  EXPECT_DOUBLE_EQ(summary["per_task"]["a"]["success_rate"].get<double>(), 0.5);
}

}  // namespace
}  // namespace rsim::eval
