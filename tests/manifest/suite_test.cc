#include "manifest/suite.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "tests/manifest/test_util.h"

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorFrom;
using ::testing::Not;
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
      HasSubstr("aloha_transfer_cube.yaml:1:5: error: id: suite id collides with an external "
                "benchmark name; got aloha_transfer_cube; expected an rsim_ id (only a suite "
                "with a reference block"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "id", "id: my_suite"), "suites/my_suite.yaml"),
              HasSubstr("id: a suite of rsim's own scenes has an rsim_ id; got my_suite"));
  EXPECT_THAT(ErrorOf(WithKey(kSuite, "id", "id: Rsim-x"), "suites/Rsim-x.yaml"),
              HasSubstr("id: malformed value; got Rsim-x; expected rsim_<lowercase_words>"));
}

// A reference block alone lets a suite carry the benchmark's own name.
constexpr char kReference[] = R"(reference:
  benchmark: gym-aloha AlohaTransferCube-v0
  package: gym-aloha
  version: 0.1.5
  protocol: seeds 1000 + i, 400 steps, success at reward 4
  scene_sha256:
    ../.deps/gym_aloha-0.1.5/assets/bimanual_viperx_transfer_cube.xml: f29eda25c5ac8df9388efa743bcbeeea8b3f49cb7126962fb510879f60381317
  parity_test: Fixtures/GymAlohaParityTest.RsimReplaysGymAlohasEpisode
)";

TEST(SuiteTest, AReferenceSuiteCarriesTheBenchmarksName) {
  const std::string yaml =
      WithKey(kSuite, "id", "id: aloha_transfer_cube") + std::string(kReference);
  const Suite s = Parse(yaml, "suites/aloha_transfer_cube.yaml");
  ASSERT_TRUE(s.reference.has_value());
  EXPECT_EQ(s.reference->package, "gym-aloha");
  EXPECT_EQ(s.reference->scene_sha256.size(), 1u);
  EXPECT_FALSE(Parse(kSuite).reference.has_value());

  // An rsim_ id is rsim's own scene: it cannot also claim to be the reference.
  EXPECT_THAT(ErrorOf(std::string(kSuite) + kReference),
              HasSubstr("rsim_aloha_transfer_cube.yaml:1:5: error: id: a suite with a reference "
                        "block runs the reference's benchmark; got 'rsim_aloha_transfer_cube'; "
                        "expected the benchmark's own name, not an rsim_ id"));
  std::string bad_hash = yaml;
  bad_hash.replace(bad_hash.find("f29eda"), 6, "F29EDA");
  EXPECT_THAT(ErrorOf(bad_hash, "suites/aloha_transfer_cube.yaml"),
              AllOf(HasSubstr("aloha_transfer_cube.yaml:13:72: error: reference.scene_sha256."),
                    HasSubstr("got F29EDA"), HasSubstr("expected a sha256, 64 hex digits"),
                    Not(HasSubstr("collides"))));
  std::string no_test = yaml;
  no_test.erase(no_test.find("  parity_test:"));
  EXPECT_THAT(ErrorOf(no_test, "suites/aloha_transfer_cube.yaml"),
              HasSubstr("reference: missing required key 'parity_test'"));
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
