// The nightly page from inline results: numbers formatted for people, the interval each metric
// calls for, verdict badges and reasons, failed episodes first, trend bands, no script.

#include "eval/nightly_page.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>

namespace rsim::eval {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

nlohmann::json Episode(const std::string& task, int index, bool success, double max_reward) {
  return {{"task", task},
          {"index", index},
          {"seed", 1000 + index},
          {"outcome", index == 2 ? "diverged" : "completed"},
          {"success", success},
          {"max_reward", max_reward},
          {"steps", 300},
          {"detail", index == 2 ? "qacc blew up" : ""},
          {"timings_ms", {{"policy_call_p50", 20.0 + index}, {"policy_call_max", 40.0 + index}}}};
}

// A coverage-scored result: episode max rewards 0.9, 0.7, 0.5, 0.3 (mean 0.6, sd 0.258).
nlohmann::json CoverageResult() {
  nlohmann::json r;
  r["summary"] = {{"score", 0.6},
                  {"score_metric", "avg_max_reward"},
                  {"success_rate_wilson95", {0.01, 0.5}},
                  {"wall_s", 354.2},
                  {"outcomes", {{"completed", 3}, {"diverged", 1}}},
                  {"step_ms", {{"episode_p50", 3.5}, {"episode_p99", 4.25}}}};
  r["episodes"] = {Episode("push_t", 0, true, 0.9), Episode("push_t", 1, false, 0.7),
                   Episode("push_t", 2, false, 0.5), Episode("push_t", 3, false, 0.3)};
  r["provenance"] = {{"gl_renderer", "llvmpipe (LLVM 15.0.6, 256 bits)"}};
  return r;
}

nlohmann::json SuccessResult() {
  nlohmann::json r;
  r["summary"] = {{"score", 0.75},
                  {"score_metric", "success_rate"},
                  {"success_rate_wilson95", {0.3, 0.95}},
                  {"wall_s", 4.24},
                  {"outcomes", {{"completed", 4}}}};
  r["episodes"] = {Episode("transfer_cube", 0, true, 4), Episode("transfer_cube", 1, true, 4),
                   Episode("transfer_cube", 3, false, 2), Episode("transfer_cube", 4, true, 4)};
  return r;
}

TEST(NightlyPageTest, FormatsNumbersForPeople) {
  EXPECT_EQ(FormatSeconds(354.2), "354 s");
  EXPECT_EQ(FormatSeconds(4.24), "4.2 s");
  EXPECT_EQ(FormatScore(0.709888), "0.71");
}

TEST(NightlyPageTest, CoverageGetsTheIntervalOfItsMeanNotTheSuccessRatesWilson) {
  const ScoreInterval s = ScoreIntervalOf(CoverageResult());
  EXPECT_EQ(s.metric, "average max reward");
  // 0.6 +- 1.96 * 0.2582 / 2
  EXPECT_NEAR(s.low, 0.6 - 0.2530, 1e-3);
  EXPECT_NEAR(s.high, 0.6 + 0.2530, 1e-3);
  const ScoreInterval w = ScoreIntervalOf(SuccessResult());
  EXPECT_EQ(w.interval, "Wilson 95%");
  EXPECT_DOUBLE_EQ(w.low, 0.3);
  EXPECT_DOUBLE_EQ(w.high, 0.95);
}

std::vector<NightlyRun> Runs() {
  SuiteVerdict drop{.verdict = Verdict::kDrop,
                    .statistic = "exact sign test on per-episode max reward",
                    .pairs = 4,
                    .worse = 4,
                    .better = 0,
                    .p_value = 0.0625,
                    .recorded_score = 0.8,
                    .fresh_score = 0.6,
                    .reason = "average max reward recorded 0.8, fresh 0.6"};
  std::vector<NightlyRun> runs;
  runs.push_back({.skill = "diffusion-pusht", .suite = "rsim_pusht", .result = CoverageResult()});
  runs.back().verdict = drop;
  runs.back().videos = {{.index = 1, .task = "push_t", .path = "a/b.mp4", .failed = true}};
  runs.push_back({.skill = "act-aloha", .suite = "rsim_aloha", .result = SuccessResult()});
  runs.push_back({.skill = "x", .suite = "rsim_x", .problem = "does not fit: 7 DoF, scene has 14"});
  return runs;
}

TEST(NightlyPageTest, HeaderRowsBadgesAndReasons) {
  const NightlyHeader header{.date = "2026-12-21",
                             .revision = "abc123",
                             .machine = "Xeon, 2 hardware threads, vm",
                             .renderer = "llvmpipe",
                             .wall_s = 354.2};
  const std::string html = NightlyHtml(header, Runs(), {});
  EXPECT_THAT(html, AllOf(HasSubstr("<title>rsim nightly 2026-12-21</title>"),
                          HasSubstr("<dt>revision</dt><dd>abc123</dd>"),
                          HasSubstr("<dt>wall time</dt><dd>354 s</dd>"),
                          HasSubstr("<dd>3, 2 failing</dd>")));
  EXPECT_THAT(html, AllOf(HasSubstr("<span class=\"badge fail\">drop</span>"),
                          HasSubstr("<span class=\"badge none\">no baseline</span>"),
                          HasSubstr("<span class=\"badge fail\">did not run</span>"),
                          HasSubstr("0.80 recorded, 0.60 now over 4 pairs; 4 worse, 0 better")));
  // The coverage row shows its own interval, not the success rate's 0.01-0.50.
  EXPECT_THAT(html, HasSubstr(">0.35&ndash;0.85</td>"));
  EXPECT_THAT(html, Not(HasSubstr("0.01&ndash;0.50")));
  EXPECT_THAT(html,
              AllOf(HasSubstr("does not fit: 7 DoF, scene has 14"),
                    HasSubstr("<video src=\"a/b.mp4\""), HasSubstr("failed: push_t episode 1")));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
}

TEST(NightlyPageTest, DrillDownShowsOutcomesLatencyAndFailedEpisodesFirst) {
  const std::string html = NightlyHtml({.date = "2026-12-21"}, Runs(), {});
  EXPECT_THAT(html, AllOf(HasSubstr("<th>diverged</th>"), HasSubstr("<th>policy_error</th>"),
                          HasSubstr("<th>action_invalid</th>"),
                          HasSubstr("<th>policy_timeout</th>"), HasSubstr(">4.25</td>")));
  // In act-aloha's table the failed episode 3 comes before the successful episode 0.
  const std::size_t table = html.find("act-aloha / rsim_aloha");
  ASSERT_NE(table, std::string::npos);
  const std::size_t failed = html.find(
      "<tr class=\"failed\"><td>transfer_cube</td><td "
      "class=\"num\">3</td>",
      table);
  const std::size_t first = html.find("<tr><td>transfer_cube</td><td class=\"num\">0</td>", table);
  ASSERT_NE(failed, std::string::npos);
  ASSERT_NE(first, std::string::npos);
  EXPECT_LT(failed, first);
}

TEST(NightlyPageTest, TrendsJoinEarlierNightsWithTheirBands) {
  const nlohmann::json earlier = {
      {"runs",
       {{{"skill", "act-aloha"},
         {"suite", "rsim_aloha"},
         {"score", 0.5},
         {"wilson95", {0.2, 0.8}}}}}};  // a night written before interval95
  const std::string html = NightlyHtml({.date = "2026-12-21"}, Runs(), {{"2026-12-20", earlier}});
  EXPECT_THAT(html, AllOf(HasSubstr("<h3>act-aloha / rsim_aloha</h3><svg class=\"trend\""),
                          HasSubstr("<title>2026-12-20: 0.50 (0.20-0.80)</title>"),
                          HasSubstr("<title>2026-12-21: 0.75 (0.30-0.95)</title>"),
                          HasSubstr("<polygon class=\"band\"")));
}

}  // namespace
}  // namespace rsim::eval
