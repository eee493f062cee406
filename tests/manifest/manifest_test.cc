#include "manifest/manifest.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include "tests/manifest/test_util.h"
#include "tests/temp_path.h"

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorFrom;
using ::testing::Not;
using testing::WithKey;

// A valid vla manifest in the reference's test-fixture shape (smolvla on so100_follower), with
// every value on one line so a test can swap a single key.
constexpr char kValid[] = R"(schema_version: "0.1"
name: OpenRAL/rskill-smolvla-test
version: 0.1.0
license: apache-2.0
kind: vla
model_family: smolvla
embodiment_tags: [so100_follower]
sensors_required: [{modality: rgb, vla_feature_key: observation.images.camera1, min_width: 256, min_height: 256}]
actuators_required: [{kind: joint_position, control_mode_semantics: {mode: absolute}}]
weights_uri: hf://lerobot/smolvla_base
chunk_size: 50
latency_budget: {per_chunk_ms: 40}
description: A test skill.
actions: [pick]
)";

ManifestContext TestContext() {
  ManifestContext context;
  context.suite_ids = {"rsim_aloha_transfer_cube", "rsim_pusht"};
  context.embodiments = testing::kEmbodiments;
  context.skill_dir = "/nonexistent/skill";
  context.require_local_weights = false;
  return context;
}

Manifest Parse(const std::string& yaml, const ManifestContext& context = TestContext()) {
  return ParseManifest(LoadYamlString(yaml, "inline.yaml"), context).manifest;
}

std::string ErrorOf(const std::string& yaml, const ManifestContext& context = TestContext()) {
  return InputErrorFrom([&] { Parse(yaml, context); });
}

// Error text after replacing `key` in the valid fixture.
std::string ErrorWith(const std::string& key, const std::string& line) {
  return ErrorOf(WithKey(kValid, key, line));
}

TEST(ManifestTest, ValidFixtureParsesWithDefaults) {
  const Manifest m = Parse(kValid);
  EXPECT_EQ(m.name, "OpenRAL/rskill-smolvla-test");
  EXPECT_EQ(m.role, "s1");
  EXPECT_EQ(m.runtime, "pytorch");
  EXPECT_EQ(m.quantization.dtype, "fp32");
  EXPECT_EQ(m.chunk_size, 50);
  ASSERT_EQ(m.actuators_required.size(), 1u);
  EXPECT_FALSE(m.actuators_required[0].n_dof.has_value());
  EXPECT_EQ(m.sensors_required[0].count, 1);
  EXPECT_TRUE(m.is_commercial_use_allowed());
}

TEST(ManifestTest, SchemaVersionMayBeOmittedButNotAFloat) {
  EXPECT_EQ(Parse(WithKey(kValid, "schema_version", "")).schema_version, "0.1");
  const std::string error = ErrorWith("schema_version", "schema_version: 0.1");
  EXPECT_THAT(error,
              AllOf(HasSubstr("inline.yaml:1:17: error: schema_version: wrong type"),
                    HasSubstr("got 0.1 (a float)"), HasSubstr("expected the string \"0.1\"")));
  EXPECT_THAT(ErrorWith("schema_version", "schema_version: \"1\""),
              AllOf(HasSubstr("schema_version: unsupported value"), HasSubstr("got \"1\"")));
  EXPECT_THAT(ErrorWith("schema_version", "schema_version: \"0\""), HasSubstr("got \"0\""));
}

TEST(ManifestTest, MissingRequiredFieldsAreAllReported) {
  std::string yaml = kValid;
  for (const char* key :
       {"weights_uri", "latency_budget", "chunk_size", "model_family", "version"}) {
    yaml = WithKey(yaml, key, "");
  }
  const std::string error = ErrorOf(yaml);
  EXPECT_THAT(error, AllOf(HasSubstr("missing required key 'latency_budget'"),
                           HasSubstr("missing required key 'chunk_size'"),
                           HasSubstr("missing required key 'version'"),
                           HasSubstr("model_family: kind 'vla' requires model_family"),
                           HasSubstr("weights_uri: kind 'vla' requires weights_uri")));
}

TEST(ManifestTest, OnlyNameIsRefused) {
  const std::string error = ErrorOf("name: OpenRAL/x\n");
  EXPECT_THAT(error, AllOf(HasSubstr("missing required key 'version'"),
                           HasSubstr("missing required key 'kind'"),
                           HasSubstr("missing required key 'description'"),
                           HasSubstr("missing required key 'actions'")));
}

TEST(ManifestTest, UnknownTopLevelKeysSuggestNearMisses) {
  for (const char* stale : {"commercial_use_allowed", "dispatch_target", "engine_uri", "signature",
                            "metadata", "policy_id"}) {
    const std::string error = ErrorOf(std::string(kValid) + stale + ": 1\n");
    EXPECT_THAT(error, AllOf(HasSubstr("inline.yaml:15:1: error: "),
                             HasSubstr("unknown key '" + std::string(stale) + "'")));
  }
  EXPECT_THAT(ErrorOf(std::string(kValid) + "chunk_sizes: 3\n"),
              HasSubstr("did you mean 'chunk_size'?"));
}

TEST(ManifestTest, UnknownNestedKeysAreErrors) {
  const std::string error =
      ErrorWith("sensors_required", "sensors_required: [{modality: rgb, min_widht: 3}]");
  EXPECT_THAT(error, AllOf(HasSubstr("inline.yaml:8:"),
                           HasSubstr("sensors_required[0].min_widht: unknown key 'min_widht'"),
                           HasSubstr("did you mean 'min_width'?")));
  EXPECT_THAT(ErrorWith("latency_budget", "latency_budget: {per_chunk_ms: 4, budget: 3}"),
              HasSubstr("latency_budget.budget: unknown key"));
  EXPECT_THAT(
      ErrorWith("actuators_required",
                "actuators_required: [{kind: joint_position, control_mode_semantics: {mode: "
                "absolute, frame: x}}]"),
      HasSubstr("actuators_required[0].control_mode_semantics.frame: unknown key 'frame'"));
}

TEST(ManifestTest, RoleMustBeKnown) {
  EXPECT_THAT(ErrorWith("role", "role: s9"),
              AllOf(HasSubstr("role: unknown role; got s9"), HasSubstr("s0, s1 or s2")));
}

TEST(ManifestTest, NamesNeedOwnerSlashRepo) {
  for (const char* bad : {"no-slash", "/leading", "trailing/", "two/slashes/here",
                          "\"owner/repo with space\"", "_leading_underscore/repo", "\"\""}) {
    const std::string error = ErrorWith("name", std::string("name: ") + bad);
    EXPECT_THAT(error, AllOf(HasSubstr("inline.yaml:2:7: error: name: "), HasSubstr("owner/repo")))
        << bad;
  }
}

TEST(ManifestTest, VersionsMustBeSemVer) {
  for (const char* bad : {"v1.0.0", "\"1.0\"", "\"1\"", "1.0.0.0", "1.0.0-", "abc", "\"\""}) {
    const std::string error = ErrorWith("version", std::string("version: ") + bad);
    EXPECT_THAT(error, AllOf(HasSubstr("inline.yaml:3:10: error: version: "), HasSubstr("SemVer")))
        << bad;
  }
  EXPECT_THAT(ErrorWith("version", "version: 1.0"), HasSubstr("got 1.0 (a float)"));
  EXPECT_EQ(Parse(WithKey(kValid, "version", "version: 1.2.3-rc.1+build.5")).version,
            "1.2.3-rc.1+build.5");
}

TEST(ManifestTest, WeightsUriSchemesAndConfinement) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"http://example.com/w", "unsupported scheme 'http'"},
      {"https://example.com/w", "unsupported scheme 'https'"},
      {"s3://bucket/key", "unsupported scheme 's3'"},
      {"file:///etc/passwd", "unsupported scheme 'file'"},
      {"rskill://x", "unsupported scheme 'rskill'"},
      {"owner/repo", "not a URI"},
      {"hf://no-slash", "malformed value"},
      {"hf://a/b@", "malformed value"},
      {"hf://a/b/c", "malformed value"},
      {"local://../x", "local path leaves the skill folder"},
      {"local://a/../../x", "local path leaves the skill folder"},
      {"local:///abs/path", "absolute local path"},
  };
  for (const auto& [uri, what] : cases) {
    const std::string error = ErrorWith("weights_uri", "weights_uri: " + uri);
    EXPECT_THAT(error, AllOf(HasSubstr("inline.yaml:10:14: error: weights_uri: " + what),
                             HasSubstr("got " + uri)))
        << uri;
  }
  EXPECT_TRUE(Parse(WithKey(kValid, "weights_uri", "weights_uri: hf://lerobot/smolvla_base@a1b2c3"))
                  .weights_uri.has_value());
}

TEST(ManifestTest, LocalWeightsResolveInsideTheSkillFolder) {
  const std::filesystem::path dir = rsim::testing::UniqueTempPath("rsim_local_weights");
  std::filesystem::create_directories(dir / "weights");
  std::ofstream(dir / "weights" / "model.onnx") << "x";
  ManifestContext context = TestContext();
  context.skill_dir = dir;
  context.require_local_weights = true;
  const std::string yaml =
      WithKey(kValid, "weights_uri", "weights_uri: local://weights/model.onnx");
  const LoadedManifest loaded = ParseManifest(LoadYamlString(yaml, "inline.yaml"), context);
  EXPECT_EQ(loaded.local_weights, dir / "weights" / "model.onnx");
  const std::string missing =
      WithKey(kValid, "weights_uri", "weights_uri: local://weights/no.onnx");
  EXPECT_THAT(ErrorOf(missing, context),
              AllOf(HasSubstr("weights_uri: local weights not found"), HasSubstr("no.onnx")));
  std::filesystem::remove_all(dir);
}

TEST(ManifestTest, EmbodimentTags) {
  EXPECT_THAT(ErrorWith("embodiment_tags", "embodiment_tags: []"),
              AllOf(HasSubstr("inline.yaml:7:18: error: embodiment_tags: embodiment_tags must be "
                              "non-empty; got []"),
                    HasSubstr("[any]")));
  EXPECT_THAT(ErrorWith("embodiment_tags", ""), HasSubstr("embodiment_tags must be non-empty"));
  EXPECT_THAT(ErrorWith("embodiment_tags", "embodiment_tags: [lerobot]"),
              AllOf(HasSubstr("embodiment_tags[0]: unknown embodiment tag; got lerobot"),
                    HasSubstr("aloha, franka_panda")));
  EXPECT_THAT(ErrorWith("embodiment_tags", "embodiment_tags: [alhoa]"),
              HasSubstr("did you mean 'aloha'?"));
  EXPECT_THAT(ErrorWith("embodiment_tags", "embodiment_tags: [so101_follower]"),
              AllOf(HasSubstr("unsupported embodiment tag; got so101_follower"),
                    HasSubstr("rsim has no scene for it")));
  const Manifest several = Parse(
      WithKey(kValid, "embodiment_tags", "embodiment_tags: [so100_follower, franka_panda, any]"));
  EXPECT_EQ(several.embodiment_tags.size(), 3u);
}

TEST(ManifestTest, ModelFamilies) {
  for (const char* bad : {"groot", "custom", "smolvla2", "\"\""}) {
    EXPECT_THAT(ErrorWith("model_family", std::string("model_family: ") + bad),
                HasSubstr("model_family: "))
        << bad;
  }
  EXPECT_THAT(ErrorWith("model_family", "model_family: smolvla2"),
              HasSubstr("did you mean 'smolvla'?"));
}

TEST(ManifestTest, ChunkSizeIsAPositiveIntegerNotAStringOrFloat) {
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: 0"),
              AllOf(HasSubstr("inline.yaml:11:13: error: chunk_size: out of range; got 0"),
                    HasSubstr("expected an integer > 0")));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: -1"), HasSubstr("got -1"));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: -100"), HasSubstr("got -100"));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: 1.5"),
              AllOf(HasSubstr("chunk_size: wrong type"), HasSubstr("got 1.5 (a float)")));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: \"16\""),
              AllOf(HasSubstr("chunk_size: wrong type"), HasSubstr("got \"16\" (a string)")));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: 16.0"), HasSubstr("got 16.0 (a float)"));
  EXPECT_THAT(ErrorWith("chunk_size", "chunk_size: true"), HasSubstr("got true (a boolean)"));
}

TEST(ManifestTest, BenchmarksAreKnownSuitesWithScoresInUnitInterval) {
  const std::string key_error = ErrorWith("benchmarks", "benchmarks: {my_custom_suite: 0.5}");
  EXPECT_THAT(key_error, AllOf(HasSubstr("inline.yaml:15:"),
                               HasSubstr("benchmarks.my_custom_suite: unknown benchmark suite"),
                               HasSubstr("rsim_aloha_transfer_cube")));
  EXPECT_THAT(ErrorWith("benchmarks", "benchmarks: {rsim_alhoa_transfer_cube: 0.5}"),
              HasSubstr("did you mean 'rsim_aloha_transfer_cube'?"));
  for (const char* bad : {"1.2", "-0.01", "1.01", "2.0", "-1.0"}) {
    EXPECT_THAT(ErrorWith("benchmarks", std::string("benchmarks: {pusht: ") + bad + "}"),
                AllOf(HasSubstr("benchmarks.pusht: out of range; got " + std::string(bad)),
                      HasSubstr("expected a number in [0, 1]")))
        << bad;
  }
  EXPECT_THAT(ErrorWith("benchmarks", "benchmarks: {pusht: .nan}"),
              HasSubstr("benchmarks.pusht: NaN is not a value; got .nan"));
  EXPECT_THAT(ErrorWith("benchmarks", "benchmarks: {pusht: true}"),
              HasSubstr("benchmarks.pusht: wrong type; got true (a boolean)"));
  EXPECT_THAT(ErrorWith("benchmarks", "benchmarks: {pusht: \"0.5\"}"),
              HasSubstr("benchmarks.pusht: wrong type; got \"0.5\" (a string)"));
  const Manifest ok = Parse(
      WithKey(kValid, "benchmarks", "benchmarks: {pusht: 1, rsim_aloha_transfer_cube: 0.82}"));
  EXPECT_DOUBLE_EQ(ok.benchmarks.at("pusht"), 1.0);
}

TEST(ManifestTest, VramAndUrlsAndFallback) {
  EXPECT_THAT(ErrorWith("min_vram_gb", "min_vram_gb: {sextupling: 1.0}"),
              HasSubstr("unknown quantization dtype; got sextupling"));
  EXPECT_THAT(ErrorWith("min_vram_gb", "min_vram_gb: {fp32: 0.0}"),
              HasSubstr("min_vram_gb.fp32: out of range; got 0.0"));
  EXPECT_THAT(ErrorWith("paper_url", "paper_url: ftp://x.org/p"),
              HasSubstr("paper_url: malformed value; got ftp://x.org/p"));
  EXPECT_THAT(ErrorWith("dataset_uri", "dataset_uri: https://huggingface.co/datasets/a/b"),
              HasSubstr("dataset_uri: malformed value"));
  EXPECT_THAT(ErrorWith("fallback_skill_id", "fallback_skill_id: no-slash"),
              HasSubstr("fallback_skill_id: malformed value"));
  EXPECT_THAT(ErrorWith("fallback_skill_id", "fallback_skill_id: OpenRAL/rskill-smolvla-test"),
              HasSubstr("fallback_skill_id: fallback_skill_id cannot equal the skill's own name"));
}

// policy_extras is free-form except `server`, which rsim reads: checked where it is written.
TEST(ManifestTest, APolicyServerIsCheckedWithItsPosition) {
  const std::string base = kValid;  // 14 lines; policy_extras is line 15
  const Manifest served = Parse(
      base + "policy_extras: {server: {url: \"ws://10.0.0.2:8000\", mapping: aloha_sim}, k: 1}\n");
  ASSERT_TRUE(served.policy_server.has_value());
  EXPECT_EQ(served.policy_server->url, "ws://10.0.0.2:8000");
  EXPECT_EQ(served.policy_server->mapping, "aloha_sim");
  EXPECT_EQ(served.policy_extras["k"], 1);
  EXPECT_FALSE(Parse(base + "policy_extras: {anything: [1, 2]}\n").policy_server.has_value());

  EXPECT_THAT(ErrorOf(base + "policy_extras:\n  server: ws://10.0.0.2:8000\n"),
              AllOf(HasSubstr("inline.yaml:16:11: error: policy_extras.server: wrong type"),
                    HasSubstr("a mapping")));
  EXPECT_THAT(ErrorOf(base + "policy_extras:\n  server: {url: http://h:1}\n"),
              AllOf(HasSubstr("inline.yaml:16:17: error: policy_extras.server.url: malformed "
                              "value; got http://h:1"),
                    HasSubstr("ws://HOST:PORT")));
  EXPECT_THAT(ErrorOf(base + "policy_extras:\n  server: {mapping: aloha_sim}\n"),
              HasSubstr("policy_extras.server: missing required key 'url'"));
  EXPECT_THAT(ErrorOf(base + "policy_extras:\n  server: {url: \"ws://h:1\", mappng: x}\n"),
              AllOf(HasSubstr("policy_extras.server.mappng: unknown key 'mappng'"),
                    HasSubstr("did you mean 'mapping'")));
}

TEST(ManifestTest, DescriptionActionsAndLatency) {
  EXPECT_THAT(
      ErrorWith("description", "description: " + std::string(501, 'x')),
      AllOf(HasSubstr("description: too long; got 501 characters"), HasSubstr("at most 500")));
  EXPECT_THAT(ErrorWith("description", "description: \"\""),
              HasSubstr("description: empty string"));
  EXPECT_THAT(ErrorWith("actions", "actions: []"), HasSubstr("actions: too few entries; got 0"));
  EXPECT_THAT(ErrorWith("actions", "actions: [telekinesis]"),
              HasSubstr("actions[0]: unknown action; got telekinesis"));
  EXPECT_THAT(ErrorWith("latency_budget", "latency_budget: {per_chunk_ms: 0}"),
              HasSubstr("latency_budget.per_chunk_ms: out of range; got 0"));
  EXPECT_THAT(ErrorWith("latency_budget", "latency_budget: {per_chunk_ms: -1}"),
              HasSubstr("got -1"));
  EXPECT_THAT(ErrorWith("latency_budget", "latency_budget: {per_chunk_ms: 5, warmup_ms: 0}"),
              HasSubstr("latency_budget.warmup_ms: out of range; got 0"));
}

TEST(ManifestTest, ActuatorsRequiredForActuatingKinds) {
  EXPECT_THAT(ErrorWith("actuators_required", "actuators_required: []"),
              AllOf(HasSubstr("inline.yaml:9:21: error: actuators_required: a vla skill must "
                              "declare at least one actuator; got []"),
                    HasSubstr("ADR-0013")));
  EXPECT_THAT(ErrorWith("actuators_required", ""),
              HasSubstr("actuators_required: a vla skill must declare at least one actuator; got "
                        "nothing"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: telekinesis, control_mode_semantics: {mode: "
                        "absolute}}]"),
              HasSubstr("actuators_required[0].kind: unknown control mode; got telekinesis"));
  EXPECT_THAT(ErrorWith("actuators_required", "actuators_required: [{kind: joint_position}]"),
              HasSubstr("inline.yaml:9:22: error: actuators_required[0]: missing required key "
                        "'control_mode_semantics'"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: joint_position, n_dof: 0, "
                        "control_mode_semantics: {mode: absolute}}]"),
              HasSubstr("actuators_required[0].n_dof: out of range; got 0"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: joint_position, n_dof: -1, "
                        "control_mode_semantics: {mode: absolute}}]"),
              HasSubstr("got -1"));
  EXPECT_THAT(
      ErrorWith("actuators_required",
                "actuators_required: [{kind: joint_position, control_mode_semantics: "
                "{mode: sideways}}]"),
      HasSubstr("control_mode_semantics.mode: unknown control mode semantics; got sideways"));
  // Explicit n_dof and vla_action_key on a canonical tag are fine.
  const Manifest explicit_dof =
      Parse(WithKey(kValid, "actuators_required",
                    "actuators_required: [{kind: joint_position, n_dof: 6, vla_action_key: action, "
                    "control_mode_semantics: {mode: absolute}}]"));
  EXPECT_EQ(explicit_dof.actuators_required[0].n_dof, 6);
}

TEST(ManifestTest, GripperAndCartesianSemanticsPerKind) {
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: gripper_position, control_mode_semantics: "
                        "{mode: absolute}}]"),
              AllOf(HasSubstr("actuators_required[0].control_mode_semantics: kind "
                              "'gripper_position' requires control_mode_semantics."
                              "gripper_convention"),
                    HasSubstr("normalized_open_unit")));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: joint_position, control_mode_semantics: "
                        "{mode: absolute, gripper_convention: normalized_open_unit}}]"),
              HasSubstr("must not declare a gripper_convention"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: cartesian_delta, control_mode_semantics: "
                        "{mode: delta}}]"),
              HasSubstr("kind 'cartesian_delta' requires control_mode_semantics.reference_frame"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: joint_position, control_mode_semantics: "
                        "{mode: absolute, reference_frame: base}}]"),
              AllOf(HasSubstr("must not declare a reference_frame"), HasSubstr("got base")));
}

constexpr char kCustomTags[] = "embodiment_tags: [custom]";
constexpr char kExtra[] = R"(embodiment_extra:
  sensors: [{modality: rgb, vla_feature_key: observation.images.wrist}]
  actuators: [{kind: joint_position, n_dof: 4, vla_action_key: action, control_mode_semantics: {mode: absolute}}])";
constexpr char kCustomActuators[] =
    "actuators_required: [{kind: joint_position, n_dof: 4, vla_action_key: action, "
    "control_mode_semantics: {mode: absolute}}]";

TEST(ManifestTest, CustomEmbodimentRules) {
  std::string ok = WithKey(kValid, "embodiment_tags", kCustomTags);
  ok = WithKey(ok, "actuators_required", kCustomActuators);
  ok += kExtra + std::string("\n");
  EXPECT_TRUE(Parse(ok).embodiment_extra.has_value());

  // custom without embodiment_extra
  std::string no_extra = WithKey(WithKey(kValid, "embodiment_tags", kCustomTags),
                                 "actuators_required", kCustomActuators);
  EXPECT_THAT(ErrorOf(no_extra),
              HasSubstr("embodiment_tags: embodiment_tags contains 'custom' but embodiment_extra "
                        "is not set"));
  // embodiment_extra without custom
  EXPECT_THAT(ErrorOf(std::string(kValid) + kExtra + "\n"),
              HasSubstr("embodiment_extra: embodiment_extra is set but 'custom' is not in "
                        "embodiment_tags"));
  // custom actuator without n_dof / vla_action_key
  std::string bare = WithKey(ok, "actuators_required",
                             "actuators_required: [{kind: joint_position, control_mode_semantics: "
                             "{mode: absolute}}]");
  EXPECT_THAT(ErrorOf(bare), AllOf(HasSubstr("actuators_required[0]: a custom embodiment's "
                                             "actuator must declare n_dof"),
                                   HasSubstr("must declare vla_action_key")));
  // requirement the declared surface does not offer
  std::string mismatch =
      WithKey(ok, "actuators_required",
              "actuators_required: [{kind: joint_position, n_dof: 7, "
              "vla_action_key: action, control_mode_semantics: {mode: absolute}}]");
  EXPECT_THAT(ErrorOf(mismatch),
              AllOf(HasSubstr("actuators_required[0]: not among the actuators embodiment_extra "
                              "declares"),
                    HasSubstr("n_dof: 7")));
  // EmbodimentExtra with empty lists or an extra key
  std::string empty_lists =
      WithKey(ok, "embodiment_extra", "embodiment_extra: {sensors: [], actuators: []}");
  EXPECT_THAT(ErrorOf(empty_lists),
              AllOf(HasSubstr("embodiment_extra.sensors: too few entries"),
                    HasSubstr("embodiment_extra.actuators: too few entries")));
  std::string extra_key = ok + "  wheels: 4\n";
  EXPECT_THAT(ErrorOf(extra_key), HasSubstr("embodiment_extra.wheels: unknown key 'wheels'"));
}

TEST(ManifestTest, ProcessorsAreOptionalAndMustDiffer) {
  EXPECT_NO_THROW(Parse(kValid));  // smolvla without processors: ADR-0013 §5 decides
  const std::string same =
      "processors: {preprocessor_uri: hf://lerobot/x/pre.json, postprocessor_uri: "
      "hf://lerobot/x/pre.json}";
  EXPECT_THAT(ErrorWith("processors", same),
              HasSubstr("processors: preprocessor_uri and postprocessor_uri must point to "
                        "different files; got 'hf://lerobot/x/pre.json' twice"));
  EXPECT_THAT(ErrorWith("processors",
                        "processors: {preprocessor_uri: hf://lerobot/x, postprocessor_uri: "
                        "hf://lerobot/x/post.json}"),
              HasSubstr("processors.preprocessor_uri: malformed value; got hf://lerobot/x"));
  EXPECT_NO_THROW(Parse(WithKey(kValid, "processors",
                                "processors: {preprocessor_uri: hf://lerobot/x@v1/a/pre.json, "
                                "postprocessor_uri: hf://lerobot/x@v1/a/post.json}")));
}

TEST(ManifestTest, NActionStepsAtMostChunkSize) {
  EXPECT_THAT(ErrorWith("n_action_steps", "n_action_steps: 51"),
              AllOf(HasSubstr("n_action_steps: n_action_steps exceeds chunk_size; got 51"),
                    HasSubstr("at most chunk_size = 50")));
}

TEST(ManifestTest, ActionContractSlots) {
  auto slots = [](const std::string& s) {
    return ErrorWith("action_contract", "action_contract: {dim: 7, slots: " + s + "}");
  };
  EXPECT_THAT(slots("[]"), HasSubstr("slots must not be empty"));
  EXPECT_THAT(slots("[{range: [0, 5], control_mode: cartesian_delta, ee: tcp, frame: base}]"),
              HasSubstr("index 6 is not covered by any slot"));
  EXPECT_THAT(slots("[{range: [0, 5], control_mode: cartesian_delta, ee: tcp, frame: base}, "
                    "{range: [5, 6], control_mode: gripper_position, ee: tcp}]"),
              HasSubstr("index 5 is covered by multiple slots"));
  EXPECT_THAT(slots("[{range: [0, 7], control_mode: joint_position}]"),
              HasSubstr("range reaches beyond dim; got hi 7"));
  EXPECT_THAT(slots("[{range: [3, 1], control_mode: joint_position}]"), HasSubstr("range lo > hi"));
  EXPECT_THAT(slots("[{range: [-1, 6], control_mode: joint_position}]"),
              HasSubstr("range[0]: out of range; got -1"));
  EXPECT_THAT(slots("[{range: [0, 6], discard: true, ee: tcp}]"),
              HasSubstr("a discard slot must set nothing else"));
  EXPECT_THAT(slots("[{range: [0, 6]}]"), HasSubstr("slot needs a control_mode"));
  EXPECT_THAT(slots("[{range: [0, 6], control_mode: cartesian_delta, ee: tcp}]"),
              HasSubstr("a cartesian_delta slot requires frame"));
  EXPECT_THAT(slots("[{range: [0, 6], control_mode: joint_position, frame: base}]"),
              HasSubstr("a joint_position slot must not set frame"));
  EXPECT_THAT(slots("[{range: [0, 6], control_mode: joint_position, joint_names: [a, b]}]"),
              HasSubstr("joint_names length differs from the slot width; got 2; expected 7"));
  EXPECT_THAT(slots("[{range: [0, 5], control_mode: joint_position}, {range: [6, 6], "
                    "control_mode: gripper_position, frame: base}]"),
              HasSubstr("a gripper_position slot requires ee"));
  EXPECT_THAT(slots("[{range: [0, 5], control_mode: joint_position}, {range: [6, 6], "
                    "control_mode: body_twist, ee: x}]"),
              HasSubstr("a body_twist slot requires frame"));
  EXPECT_NO_THROW(Parse(WithKey(kValid, "action_contract",
                                "action_contract: {dim: 7, slots: [{range: [0, 5], control_mode: "
                                "cartesian_delta, ee: tcp, frame: base}, {range: [6, 6], "
                                "control_mode: gripper_position, ee: tcp}]}")));
}

TEST(ManifestTest, ActionContractDimMatchesDeclaredDofs) {
  std::string yaml = WithKey(kValid, "actuators_required",
                             "actuators_required: [{kind: joint_position, n_dof: 6, "
                             "control_mode_semantics: {mode: absolute}}]");
  yaml = WithKey(yaml, "action_contract", "action_contract: {dim: 7}");
  EXPECT_THAT(ErrorOf(yaml), HasSubstr("action_contract.dim: action_contract.dim differs from "
                                       "the actuators' total n_dof; got 7; expected 6"));
}

TEST(ManifestTest, StateContractBindings) {
  EXPECT_THAT(ErrorWith("state_contract", "state_contract: {layout: rc365}"),
              HasSubstr("layout 'rc365' requires bindings"));
  EXPECT_THAT(ErrorWith("state_contract",
                        "state_contract: {layout: smolvla_9d, bindings: {eef_frame: tcp}}"),
              HasSubstr("layout 'smolvla_9d' takes no bindings"));
  EXPECT_THAT(ErrorWith("state_contract",
                        "state_contract: {layout: human300_16d, bindings: {eef_frame: tcp}}"),
              HasSubstr("layout 'human300_16d' requires base_frame"));
  EXPECT_THAT(ErrorWith("state_contract",
                        "state_contract: {layout: libero_eef8d, bindings: {eef_frame: tcp}}"),
              HasSubstr("requires gripper_qpos_joints"));
}

std::string KindFixture(const std::string& kind, const std::string& extra) {
  std::string yaml = WithKey(kValid, "kind", "kind: " + kind);
  yaml = WithKey(yaml, "model_family", "");
  yaml = WithKey(yaml, "actuators_required", "");
  yaml = WithKey(yaml, "embodiment_tags", "embodiment_tags: [any]");
  return yaml + extra;
}

TEST(ManifestTest, PerKindRules) {
  // vlm: weights required, actuates nothing, no policy blocks.
  EXPECT_NO_THROW(Parse(KindFixture("vlm", "")));
  EXPECT_THAT(ErrorOf(WithKey(KindFixture("vlm", ""), "weights_uri", "")),
              HasSubstr("weights_uri: kind 'vlm' requires weights_uri"));
  EXPECT_THAT(ErrorOf(KindFixture("vlm",
                                  "actuators_required: [{kind: joint_position, "
                                  "control_mode_semantics: {mode: absolute}}]\n")),
              HasSubstr("A vlm actuates nothing."));
  EXPECT_THAT(ErrorOf(KindFixture("vlm", "action_contract: {dim: 2}\n")),
              HasSubstr("action_contract: kind 'vlm' must not declare action_contract"));
  EXPECT_THAT(ErrorOf(KindFixture("vlm", "detector: {labels: [cup]}\n")),
              HasSubstr("kind 'vlm' must not declare detector"));
  // detector
  EXPECT_THAT(ErrorOf(KindFixture("detector", "")),
              HasSubstr("detector: kind 'detector' requires detector"));
  EXPECT_NO_THROW(
      Parse(KindFixture("detector", "detector: {labels: [cup], score_threshold: 0.3}\n")));
  EXPECT_THAT(ErrorOf(KindFixture("detector", "detector: {labels: [cup], score_threshold: 1.3}\n")),
              HasSubstr("detector.score_threshold: out of range; got 1.3"));
  // reward
  EXPECT_THAT(ErrorOf(KindFixture("reward", "reward: {progress_range: [1, 0]}\n")),
              HasSubstr("progress_range needs max > min"));
  EXPECT_THAT(
      ErrorOf(KindFixture("reward", "reward: {check_floor: 0.9, success_threshold: 0.5}\n")),
      HasSubstr("check_floor exceeds success_threshold"));
  // ros_action
  std::string ros = KindFixture("ros_action",
                                "ros_integration: {package: p, interface_type: t, interface_name: "
                                "/move}\nactuators_required: [{kind: joint_position, "
                                "control_mode_semantics: {mode: absolute}}]\n");
  ros = WithKey(ros, "weights_uri", "");
  EXPECT_THAT(ErrorOf(ros), HasSubstr("chunk_size: ROS skills execute one goal at a time; got 50; "
                                      "expected chunk_size=1"));
  ros = WithKey(ros, "chunk_size", "chunk_size: 1");
  EXPECT_NO_THROW(Parse(ros));
  EXPECT_THAT(ErrorOf(WithKey(ros, "ros_integration",
                              "ros_integration: {package: p, interface_type: t, interface_name: "
                              "move}")),
              HasSubstr("ROS path"));
  EXPECT_THAT(ErrorOf(WithKey(ros, "ros_integration",
                              "ros_integration: {package: p, interface_type: t, interface_name: "
                              "/m, default_goal_json: \"{oops\"}")),
              HasSubstr("not valid JSON"));
  EXPECT_THAT(ErrorOf(WithKey(ros, "ros_integration",
                              "ros_integration: {package: p, interface_type: t, interface_name: "
                              "/m, default_goal_json: \"[1]\"}")),
              HasSubstr("must be a JSON object"));
  // playbook
  std::string playbook = KindFixture("playbook",
                                     "playbook: {trigger: t, body_uri: b, composes_tools: [x], "
                                     "done_predicate: d, max_steps: 3}\n");
  playbook = WithKey(playbook, "weights_uri", "");
  const std::string pb_error = ErrorOf(playbook);
  EXPECT_THAT(pb_error, AllOf(HasSubstr("role: playbooks run at role s2; got s1"),
                              HasSubstr("playbooks must list the 'plan' action"),
                              HasSubstr("playbooks run one step at a time")));
  // vla must not carry a detector block; playbook block only on playbooks
  EXPECT_THAT(ErrorOf(std::string(kValid) + "detector: {labels: [cup]}\n"),
              HasSubstr("kind 'vla' must not declare detector"));
  EXPECT_THAT(ErrorOf(std::string(kValid) + "playbook: {trigger: t, body_uri: b, composes_tools: "
                                            "[x], done_predicate: d, max_steps: 3}\n"),
              HasSubstr("only playbook skills carry a playbook block"));
}

TEST(ManifestTest, MoreReferencePinnedCases) {
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: warp_drive, control_mode_semantics: {mode: "
                        "absolute}}]"),
              HasSubstr("unknown control mode; got warp_drive"));
  EXPECT_THAT(ErrorWith("actuators_required",
                        "actuators_required: [{kind: joint_position, speed: 3, "
                        "control_mode_semantics: {mode: absolute}}]"),
              HasSubstr("actuators_required[0].speed: unknown key 'speed'"));
  EXPECT_THAT(ErrorWith("model_family", "model_family: qwen35"),
              HasSubstr("model_family: unknown model family; got qwen35"));
  EXPECT_THAT(ErrorOf(KindFixture("vlm",
                                  "ros_integration: {package: p, interface_type: t, "
                                  "interface_name: /x}\n")),
              HasSubstr("kind 'vlm' must not declare ros_integration"));
  for (const char* bad : {"frame_window_s: 0", "target_fps: -1", "num_bins: 0"}) {
    EXPECT_THAT(ErrorOf(KindFixture("reward", std::string("reward: {") + bad + "}\n")),
                HasSubstr("out of range"))
        << bad;
  }
  std::string playbook =
      WithKey(KindFixture("playbook",
                          "playbook: {trigger: t, body_uri: b, composes_tools: [], "
                          "done_predicate: d, max_steps: 0}\nactuators_required: [{kind: "
                          "joint_position, control_mode_semantics: {mode: absolute}}]\n"),
              "role", "role: s2");
  const std::string pb = ErrorOf(playbook);
  EXPECT_THAT(pb, AllOf(HasSubstr("playbook.composes_tools: too few entries"),
                        HasSubstr("playbook.max_steps: out of range; got 0")));
  std::string playbook_ok =
      WithKey(WithKey(KindFixture("playbook",
                                  "playbook: {trigger: t, body_uri: b, composes_tools: [x], "
                                  "done_predicate: d, max_steps: 3}\n"),
                      "role", "role: s2"),
              "actions", "actions: [plan]");
  playbook_ok = WithKey(playbook_ok, "chunk_size", "chunk_size: 1");
  EXPECT_THAT(ErrorOf(playbook_ok), HasSubstr("kind 'playbook' must not declare weights_uri"));
  EXPECT_NO_THROW(Parse(WithKey(playbook_ok, "weights_uri", "")));
  EXPECT_THAT(ErrorOf(WithKey(playbook_ok, "weights_uri", "") +
                      "actuators_required: [{kind: joint_position, control_mode_semantics: {mode: "
                      "absolute}}]\n"),
              HasSubstr("A playbook composes other skills and actuates nothing itself."));
  for (const char* uri : {"rskill://x/pre.json", "https://hf.co/x/pre.json"}) {
    EXPECT_THAT(ErrorWith("processors", std::string("processors: {preprocessor_uri: ") + uri +
                                            ", postprocessor_uri: hf://a/b/post.json}"),
                HasSubstr("processors.preprocessor_uri: malformed value"))
        << uri;
  }
  // Empty tags are refused for every kind.
  for (const char* kind : {"vlm", "detector", "reward"}) {
    EXPECT_THAT(ErrorOf(WithKey(KindFixture(kind, ""), "embodiment_tags", "embodiment_tags: []")),
                HasSubstr("embodiment_tags must be non-empty"))
        << kind;
  }
}

TEST(ManifestTest, EveryErrorOfAFileInOneRun) {
  std::string yaml = WithKey(kValid, "schema_version", "schema_version: 0.1");
  yaml = WithKey(yaml, "chunk_size", "chunk_size: \"16\"");
  yaml = WithKey(yaml, "embodiment_tags", "embodiment_tags: [alhoa]");
  yaml = WithKey(yaml, "n_action_steps", "n_action_steps: 0");
  yaml += "bogus: 1\n";
  const std::string error = ErrorOf(yaml);
  EXPECT_THAT(error,
              AllOf(HasSubstr("schema_version: wrong type"), HasSubstr("chunk_size: wrong type"),
                    HasSubstr("did you mean 'aloha'?"), HasSubstr("n_action_steps: out of range"),
                    HasSubstr("unknown key 'bogus'")));
  // Field errors come in file order.
  EXPECT_LT(error.find("schema_version"), error.find("chunk_size"));
}

TEST(ManifestTest, CommercialUseFollowsLicense) {
  EXPECT_TRUE(
      Parse(WithKey(kValid, "license", "license: nvidia_open_model")).is_commercial_use_allowed());
  EXPECT_FALSE(Parse(WithKey(kValid, "license", "license: permissive_research"))
                   .is_commercial_use_allowed());
  EXPECT_FALSE(Parse(WithKey(kValid, "license", "")).is_commercial_use_allowed());  // unknown
  EXPECT_THAT(ErrorWith("license", "license: MIT"), HasSubstr("did you mean 'mit'?"));
}

TEST(ManifestTest, OpenRalV1AlohaManifestValidatesUnchanged) {
  const std::filesystem::path file =
      std::filesystem::path(RSIM_TESTDATA_DIR) / "openral_v1" / "act-aloha.rskill.yaml";
  ManifestContext context = TestContext();
  const LoadedManifest loaded = LoadManifest(file, context);
  EXPECT_EQ(loaded.manifest.name, "OpenRAL/rskill-act-aloha");
  EXPECT_EQ(loaded.manifest.chunk_size, 100);
  EXPECT_DOUBLE_EQ(loaded.manifest.benchmarks.at("aloha_transfer_cube"), 0.82);
  EXPECT_FALSE(loaded.manifest.processors.has_value());
}

}  // namespace
}  // namespace rsim::manifest
