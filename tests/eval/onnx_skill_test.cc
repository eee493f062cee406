// A skill whose own policy is an ONNX export (runtime: onnx, weights_uri: local://...onnx): the
// session loads the model, renders at its image size, checks it against the manifest and the
// scene bindings before any control, and runs it on rsim's executor; the static gate reports a
// model that breaks the contract. The models are policies/export/make_act_test_models.py's and
// make_diffusion_test_models.py's (tests/testdata/onnx_skills/), with PyTorch's output for a
// sample input, and the shipped diffusion-pusht with its own.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "core/error.h"
#include "eval/eval_command.h"
#include "eval/gate_command.h"
#include "eval/session.h"
#include "nn/executor.h"
#include "nn/model.h"
#include "nn/npy.h"
#include "tests/temp_path.h"

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;
using ::testing::HasSubstr;

const fs::path kRoot = RSIM_SOURCE_DIR;
const fs::path kModels = fs::path(RSIM_TESTDATA_DIR) / "onnx_skills";

constexpr const char* kManifest = R"(schema_version: "0.1"
name: rsim/onnx-test-skill
version: 0.1.0
license: apache-2.0
kind: vla
model_family: act
embodiment_tags: [aloha]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.images.top
    min_width: 128
    min_height: 96
actuators_required:
  - kind: joint_position
    control_mode_semantics:
      mode: absolute
runtime: onnx
weights_uri: local://MODEL
chunk_size: 50
policy_extras:
  temporal_ensemble_coeff: 0.01
latency_budget:
  per_chunk_ms: 200
description: A tiny ACT-style export with random weights, for rsim's tests.
actions: [transfer]
evaluated_tasks: [transfer_cube]
)";

class OnnxSkillTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = rsim::testing::MakeTempWorkspace("rsim_onnx_skill_test", false);
    ws_.root = root_;
  }
  void TearDown() override { fs::remove_all(root_); }

  // rskills/<name>/ with the manifest above pointing at a copy of `model`; `edit` replaces the
  // first occurrence of its first string by its second.
  fs::path Skill(const std::string& name, const std::string& model,
                 std::pair<std::string, std::string> edit = {}) {
    const fs::path dir = root_ / "rskills" / name;
    fs::create_directories(dir);
    fs::copy_file(kModels / model, dir / model);
    std::string text = kManifest;
    text.replace(text.find("MODEL"), 5, model);
    if (!edit.first.empty()) text.replace(text.find(edit.first), edit.first.size(), edit.second);
    std::ofstream(dir / "rskill.yaml") << text;
    return dir / "rskill.yaml";
  }

  SessionOptions Options(const fs::path& manifest) {
    SessionOptions o;
    o.skill = manifest.string();
    o.max_steps = 6;
    return o;
  }

  fs::path root_;
  Workspace ws_;
};

TEST_F(OnnxSkillTest, OwnPolicyRendersAtTheModelsSizeAndEnsemblesEveryStep) {
  const auto session = Session::Open(ws_, Options(Skill("tiny", "tiny_act.onnx")));
  EXPECT_EQ(session->policy().name, "onnx");
  EXPECT_TRUE(session->policy_is_skills_own());
  EXPECT_EQ(session->policy_weights().filename(), "tiny_act.onnx");
  EXPECT_EQ(session->render().width, 128);
  EXPECT_EQ(session->render().height, 96);
  ASSERT_EQ(session->cameras().size(), 1u);
  EXPECT_EQ(session->cameras()[0].feature_key, "observation.images.top");
  ASSERT_TRUE(session->rollout().chunks.temporal_ensemble_coefficient.has_value());
  EXPECT_DOUBLE_EQ(*session->rollout().chunks.temporal_ensemble_coefficient, 0.01);

  Worker worker(*session);
  const EpisodeResult first = worker.Run(1000);
  EXPECT_EQ(first.outcome, Outcome::kCompleted) << first.detail;
  EXPECT_EQ(first.steps, 6);
  EXPECT_EQ(first.policy_calls, 6);  // temporal ensembling asks every step
  // Deterministic: the same seed gives the same rewards and the same clamping.
  const EpisodeResult again = worker.Run(1000);
  EXPECT_EQ(again.sum_reward, first.sum_reward);
  EXPECT_EQ(again.clamped_values, first.clamped_values);
}

// A suite's render size (640x480 for ACT's protocol) is a default: a model that takes 128x96 can
// take nothing else, so its size wins, and rsim eval records the size rendered. An explicit
// --width/--height still overrides both (and then the contract check refuses a mismatch).
TEST_F(OnnxSkillTest, SuiteRenderSizeGivesWayToTheModelsFixedSize) {
  const fs::path manifest = Skill("tiny", "tiny_act.onnx");
  SessionOptions o = Options(manifest);
  o.default_width = 640;
  o.default_height = 480;
  const auto session = Session::Open(ws_, o);
  EXPECT_EQ(session->render().width, 128);
  EXPECT_EQ(session->render().height, 96);

  std::ofstream(root_ / "eval" / "suites" / "rsim_tiny.yaml")
      << "id: rsim_tiny\ndescription: Two short episodes.\nembodiment: aloha\n"
         "tasks: [transfer_cube]\nepisodes: 2\nbase_seed: 1000\nmax_steps: 3\n"
         "render: {width: 640, height: 480, shadows: false, msaa_samples: 0}\n";
  EvalOptions eval{
      .skill = manifest.string(), .suite = "rsim_tiny", .out = (root_ / "run").string()};
  eval.progress_bar = false;
  std::ostringstream sink;
  const nlohmann::json result = RunEvaluation(ws_, eval, sink, sink);
  ASSERT_EQ(result["episodes"].size(), 2u);
  for (const auto& e : result["episodes"]) EXPECT_EQ(e["outcome"], "completed") << e.dump();
  EXPECT_EQ(result["protocol"]["render"]["width"], 128) << result["protocol"].dump();
  EXPECT_EQ(result["protocol"]["render"]["height"], 96);
}

TEST_F(OnnxSkillTest, ExecutorMatchesPyTorchOnTheSampleInput) {
  const nn::Model model = nn::Model::Load(kModels / "tiny_act.onnx");
  nn::Executor executor(model);
  const nn::Tensor state = nn::ReadNpy(kModels / "tiny_act.observation.state.npy");
  const nn::Tensor image = nn::ReadNpy(kModels / "tiny_act.observation.images.top.npy");
  const nn::Tensor expected = nn::ReadNpy(kModels / "tiny_act.action.npy");
  const auto outputs =
      executor.Run({{"observation.state", state}, {"observation.images.top", image}});
  const nn::Tensor& got = outputs.at("action");
  ASSERT_EQ(got.shape(), expected.shape());
  double max_error = 0, max_value = 0;
  for (std::int64_t i = 0; i < got.size(); ++i) {
    max_error =
        std::max<double>(max_error, std::abs(got.data<float>()[i] - expected.data<float>()[i]));
    max_value = std::max<double>(max_value, std::abs(expected.data<float>()[i]));
  }
  EXPECT_LE(max_error / max_value, 1e-4) << "max abs error " << max_error;
}

TEST_F(OnnxSkillTest, WrongChunkIsRefusedBeforeAnyControlNamingTheShapes) {
  try {
    Session::Open(ws_, Options(Skill("short", "tiny_act_chunk10.onnx")));
    FAIL() << "a 10-step chunk for a chunk_size 50 manifest was accepted";
  } catch (const PolicyUnavailable& e) {
    EXPECT_THAT(e.what(), HasSubstr("tiny_act_chunk10.onnx"));
    EXPECT_THAT(e.what(), HasSubstr("'action' is float32[batch, 10, 14]"));
    EXPECT_THAT(e.what(), HasSubstr("expected float32[batch, 50, 14] (chunk_size, n_dof)"));
  }
}

TEST_F(OnnxSkillTest, InputsMustBeTheManifestsFeatureKeys) {
  // The manifest now requires the angle camera as well, which the model does not take.
  const fs::path manifest = Skill(
      "cams", "tiny_act.onnx",
      {"actuators_required:",
       "  - modality: rgb\n    vla_feature_key: observation.images.angle\n    min_width: 128\n"
       "    min_height: 96\nactuators_required:"});
  try {
    Session::Open(ws_, Options(manifest));
    FAIL() << "a model without the angle camera input was accepted";
  } catch (const PolicyUnavailable& e) {
    EXPECT_THAT(e.what(), HasSubstr("no input 'observation.images.angle'"));
  }
}

TEST_F(OnnxSkillTest, OnnxRuntimeNeedsLocalOnnxWeights) {
  const fs::path manifest =
      Skill("weights", "tiny_act.onnx",
            {"weights_uri: local://tiny_act.onnx", "weights_uri: hf://someone/some-policy"});
  try {
    Session::Open(ws_, Options(manifest));
    FAIL() << "runtime onnx with hf:// weights was accepted";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("weights_uri"));
    EXPECT_THAT(e.what(), HasSubstr("local://MODEL.onnx"));
    EXPECT_THAT(e.what(), HasSubstr("hf://someone/some-policy"));
  }
}

TEST_F(OnnxSkillTest, StaticGateReportsTheContractBreach) {
  Skill("good", "tiny_act.onnx");
  Skill("short", "tiny_act_chunk10.onnx");
  std::ostringstream out, err;
  GateOptions good;
  good.skill = (root_ / "rskills" / "good" / "rskill.yaml").string();
  EXPECT_EQ(GateCommand(ws_, good, out, err), 0) << out.str() << err.str();
  EXPECT_THAT(out.str(), HasSubstr("static: ONNX I/O contract on aloha"));
  GateOptions bad;
  bad.skill = (root_ / "rskills" / "short" / "rskill.yaml").string();
  out.str("");
  EXPECT_EQ(GateCommand(ws_, bad, out, err), 1) << out.str() << err.str();
  EXPECT_THAT(out.str(), HasSubstr("'action' is float32[batch, 10, 14]"));
}

constexpr const char* kDiffusionManifest = R"(schema_version: "0.1"
name: rsim/diffusion-test-skill
version: 0.1.0
license: apache-2.0
kind: vla
model_family: diffusion
embodiment_tags: [pusht]
sensors_required:
  - modality: rgb
    vla_feature_key: observation.image
    min_width: 96
    min_height: 96
actuators_required:
  - kind: joint_position
    n_dof: 2
    control_mode_semantics:
      mode: absolute
runtime: onnx
weights_uri: local://tiny_diffusion_denoiser.onnx
policy_extras:
  observation_encoder: ENCODER
chunk_size: 16
n_action_steps: 8
latency_budget:
  per_chunk_ms: 500
description: A tiny diffusion policy with random weights, for rsim's tests.
actions: [push]
evaluated_tasks: [push_t]
)";

class DiffusionSkillTest : public OnnxSkillTest {
 protected:
  fs::path DiffusionSkill(const std::string& encoder) {
    const fs::path dir = root_ / "rskills" / "diffusion";
    fs::create_directories(dir);
    for (const char* f : {"tiny_diffusion_denoiser.onnx", "tiny_diffusion_encoder.onnx"}) {
      fs::copy_file(kModels / f, dir / f, fs::copy_options::overwrite_existing);
    }
    std::string text = kDiffusionManifest;
    text.replace(text.find("ENCODER"), 7, encoder);
    std::ofstream(dir / "rskill.yaml") << text;
    return dir / "rskill.yaml";
  }
};

// One policy call on a PushT observation read from .npy files (state float32 [1, 2], image uint8
// [96, 96, 3]), for episode seed `seed`.
policies::ActionChunk CallOnce(policies::Policy& policy, const fs::path& state_file,
                               const fs::path& image_file, std::uint64_t seed) {
  const nn::Tensor state = nn::ReadNpy(state_file);
  const nn::Tensor image = nn::ReadNpy(image_file);
  const std::vector<double> state_values(state.data<float>(), state.data<float>() + 2);
  const std::vector<policies::ImageView> images = {
      {"observation.image", 96, 96,
       std::span<const std::uint8_t>(image.data<std::uint8_t>(),
                                     static_cast<std::size_t>(image.size()))}};
  policies::Observation observation;
  observation.state = state_values;
  observation.images = images;
  policies::ActionChunk chunk;
  policy.Reset(seed);
  policy.Act(observation, chunk);
  return chunk;
}

std::unique_ptr<policies::Policy> OwnPolicy(const Session& session) {
  return session.policy().create({session.model(), session.spec(), session.actions(),
                                  session.onnx_model(), &session.onnx_contract(),
                                  session.onnx_encoder()});
}

TEST_F(DiffusionSkillTest, PolicyCallEqualsThePythonPipelineForTheSameSeed) {
  SessionOptions options = Options(DiffusionSkill("tiny_diffusion_encoder.onnx"));
  const auto session = Session::Open(ws_, options);
  EXPECT_EQ(session->policy().name, "onnx_diffusion");
  EXPECT_EQ(session->render().width, 96);
  EXPECT_EQ(session->rollout().chunks.n_action_steps, 8);
  auto policy = OwnPolicy(*session);

  const fs::path state = kModels / "tiny_diffusion.observation.state.npy";
  const fs::path image = kModels / "tiny_diffusion.observation.image.npy";
  const nn::Tensor expected = nn::ReadNpy(kModels / "tiny_diffusion.action_seed1000.npy");
  const policies::ActionChunk chunk = CallOnce(*policy, state, image, 1000);
  ASSERT_EQ(chunk.rows, 16);
  ASSERT_EQ(chunk.dim, 2);
  for (int i = 0; i < 32; ++i) {
    EXPECT_NEAR(chunk.values[static_cast<std::size_t>(i)], expected.data<float>()[i], 0.01)
        << "value " << i;  // actions span hundreds of PushT units: 1e-5 relative
  }
  // The noise comes from the episode seed: the same seed repeats the chunk, another does not.
  EXPECT_EQ(CallOnce(*policy, state, image, 1000).values, chunk.values);
  EXPECT_NE(CallOnce(*policy, state, image, 1001).values, chunk.values);

  Worker worker(*session);
  const EpisodeResult result = worker.Run(1000);
  EXPECT_EQ(result.outcome, Outcome::kCompleted) << result.detail;
  EXPECT_EQ(result.policy_calls, 1);  // 6 steps, 8 executed per chunk
}

// The in-tree diffusion-pusht as it ships: train_diffusion.py's export wrote a dataset frame and
// the chunk the PyTorch pipeline (encoder, ten DDIM steps from rsim's noise for seed 1000,
// unnormalisation) samples from it.
TEST_F(DiffusionSkillTest, ShippedDiffusionPushtEqualsThePythonPipeline) {
  const fs::path skill = kRoot / "rskills" / "diffusion-pusht";
  // The source tree itself (read only): its suites are the manifest's benchmarks keys.
  Workspace tree;
  tree.root = kRoot;
  const auto session = Session::Open(tree, Options(skill / "rskill.yaml"));
  ASSERT_EQ(session->policy().name, "onnx_diffusion");
  EXPECT_TRUE(session->policy_is_skills_own());
  EXPECT_EQ(session->render().width, 96);
  auto policy = OwnPolicy(*session);
  const nn::Tensor expected = nn::ReadNpy(skill / "test_io" / "action_seed1000.npy");
  const policies::ActionChunk chunk = CallOnce(*policy, skill / "test_io" / "observation.state.npy",
                                               skill / "test_io" / "observation.image.npy", 1000);
  ASSERT_EQ(chunk.rows, 16);
  ASSERT_EQ(chunk.dim, 2);
  ASSERT_EQ(expected.size(), 32);
  double max_error = 0, max_value = 0;
  for (int i = 0; i < 32; ++i) {
    const double want = expected.data<float>()[i];
    max_error = std::max(max_error, std::abs(chunk.values[static_cast<std::size_t>(i)] - want));
    max_value = std::max(max_value, std::abs(want));
  }
  EXPECT_LE(max_error / max_value, 1e-4) << "max abs error " << max_error << " PushT units";
  RecordProperty("relative_error", std::to_string(max_error / max_value));
}

TEST_F(DiffusionSkillTest, EncoderMustBeAnOnnxFileInsideTheSkill) {
  for (const std::string bad : {"../../tiny_diffusion_encoder.onnx", "/etc/passwd"}) {
    try {
      Session::Open(ws_, Options(DiffusionSkill(bad)));
      ADD_FAILURE() << bad << " was accepted";
    } catch (const InputError& e) {
      EXPECT_THAT(e.what(), HasSubstr("policy_extras.observation_encoder"));
      EXPECT_THAT(e.what(), HasSubstr("'" + bad + "'"));
      EXPECT_THAT(e.what(), HasSubstr("inside the skill folder"));
    }
  }
}

}  // namespace
}  // namespace rsim::eval
