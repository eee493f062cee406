#include "manifest/suite.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/manifest/test_util.h"

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorFrom;
using testing::WithKey;

constexpr char kSuite[] = R"(id: rsim_aloha_transfer_cube
description: Transfer the cube.
embodiment: aloha
tasks: [transfer_cube]
episodes: 50
base_seed: 1000
)";

Suite Parse(const std::string& yaml,
            const std::string& file = "suites/rsim_aloha_transfer_cube.yaml") {
  return ParseSuite(LoadYamlString(yaml, file), testing::kEmbodiments).suite;
}
std::string ErrorOf(const std::string& yaml,
                    const std::string& file = "suites/rsim_aloha_transfer_cube.yaml") {
  return InputErrorFrom([&] { Parse(yaml, file); });
}

TEST(SuiteTest, ParsesWithRenderDefaults) {
  const Suite s = Parse(kSuite);
  EXPECT_EQ(s.episodes, 50);
  EXPECT_EQ(s.render.width, 640);
  EXPECT_FALSE(s.render.shadows);
  EXPECT_FALSE(s.max_steps.has_value());
  EXPECT_EQ(s.score, "success_rate");
}

TEST(SuiteTest, ScoreNamesAnAggregate) {
  EXPECT_EQ(Parse(std::string(kSuite) + "score: avg_max_reward\n").score, "avg_max_reward");
  EXPECT_THAT(ErrorOf(std::string(kSuite) + "score: coverage\n"),
              AllOf(HasSubstr("suites/rsim_aloha_transfer_cube.yaml:7:8: error: score:"),
                    HasSubstr("coverage"), HasSubstr("success_rate"), HasSubstr("avg_max_reward")));
}

TEST(SuiteTest, IdMustBeTheFileStemAndAnRsimId) {
  EXPECT_THAT(ErrorOf(kSuite, "suites/other.yaml"),
              AllOf(HasSubstr("suites/other.yaml:1:5: error: id: suite id differs from its file "
                              "name; got 'rsim_aloha_transfer_cube'"),
                    HasSubstr("expected 'other'")));
  EXPECT_THAT(
      ErrorOf(WithKey(kSuite, "id", "id: aloha_transfer_cube"), "suites/aloha_transfer_cube.yaml"),
      HasSubstr("id: malformed value; got aloha_transfer_cube; expected rsim_"));
}

TEST(SuiteTest, FieldRules) {
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "embodiment", "embodiment: alhoa")),
              HasSubstr("did you mean 'aloha'?"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "episodes", "episodes: 0")),
              HasSubstr("episodes: out of range; got 0"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "tasks", "tasks: []")), HasSubstr("tasks: too few entries"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "tasks", "tasks: [a, a]")),
              HasSubstr("tasks[1]: duplicate task"));
  EXPECT_THAT(ErrorOf(std::string(kSuite) + "render: {width: 8}\n"),
              HasSubstr("render.width: out of range; got 8"));
  EXPECT_THAT(ErrorOf(std::string(kSuite) + "seeds: [1]\n"), HasSubstr("unknown key 'seeds'"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "base_seed", "")),
              HasSubstr("missing required key 'base_seed'"));
}

}  // namespace
}  // namespace rsim::manifest
