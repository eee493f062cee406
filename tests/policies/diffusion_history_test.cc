// A diffusion policy's observation history (policies/onnx_policy.h, rsim.observation_history):
// lerobot's n_obs_steps. The models are built here with rsim's graph builder so that the denoiser's
// answer shows which observations it was conditioned on: the encoder passes the state through,
// and the denoiser predicts the clean sample as its global_cond, laid out along the chunk. With
// sample prediction, DDIM and alpha_bar = 1 at the last step, the sampled chunk is exactly that
// prediction, whatever the noise.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "core/error.h"
#include "nn/graph_builder.h"
#include "policies/onnx_policy.h"
#include "sim/action_map.h"
#include "sim/mujoco_ptr.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::policies {
namespace {

using ::testing::HasSubstr;
constexpr auto kFloat = onnx::TensorProto::FLOAT;

// state [1, 1] -> global_cond [1, 1]: the observation's encoding is its state.
nn::Model Encoder() {
  nn::GraphBuilder g;
  g.Input("observation.state", kFloat, {-1, 1}, {"batch"});
  g.Node("Identity", {"observation.state"}, {"global_cond"});
  g.Output("global_cond");
  return g.Build("encoder");
}

// global_cond [1, history] -> prediction [1, 2 * history, 1]: the conditioning twice over, so
// row r of the chunk is observation r mod history of the history, oldest first.
nn::Model Denoiser(int history, const std::string& metadata_history) {
  nn::GraphBuilder g;
  const std::int64_t rows = 2 * history;
  g.Input("noisy_action", kFloat, {-1, rows, 1}, {"batch"});
  g.Input("timestep", onnx::TensorProto::INT64, {-1}, {"batch"});
  g.Input("global_cond", kFloat, {-1, history}, {"batch"});
  g.Int64Initializer("shape", {1, rows, 1});
  auto& concat = g.Node("Concat", {"global_cond", "global_cond"}, {"twice"});
  nn::GraphBuilder::SetInt(concat, "axis", 1);
  g.Node("Reshape", {"twice", "shape"}, {"prediction"});
  g.Output("prediction");
  auto add = [&](const std::string& key, const std::string& value) {
    auto* prop = g.proto().add_metadata_props();
    prop->set_key(key);
    prop->set_value(value);
  };
  add("rsim.diffusion.train_steps", "10");
  add("rsim.diffusion.prediction", "sample");
  add("rsim.diffusion.sampler", "ddim");
  add("rsim.diffusion.inference_steps", "2");
  add("rsim.diffusion.clip_sample", "0");
  add("rsim.diffusion.set_alpha_to_one", "1");
  add("rsim.action_scale", "1");
  add("rsim.action_offset", "0");
  if (!metadata_history.empty()) add(kObservationHistoryKey, metadata_history);
  return g.Build("denoiser");
}

struct Fixture {
  explicit Fixture(int history, const std::string& metadata_history)
      : model(sim::LoadModelFromString("<mujoco/>")),
        encoder(Encoder()),
        denoiser(Denoiser(history, metadata_history)) {
    contract.state_key = "observation.state";
    contract.n_dof = 1;
    contract.chunk_size = 2 * history;
  }
  std::unique_ptr<Policy> Create() const {
    return CreateDiffusionPolicy({*model, spec, actions, &denoiser, &contract, &encoder});
  }
  sim::ModelPtr model;
  sim::TaskSpec spec;
  sim::ActionMap actions;
  nn::Model encoder, denoiser;
  OnnxContract contract;
};

ActionChunk Call(Policy& policy, double state, int step, bool act) {
  const std::vector<double> values = {state};
  Observation observation;
  observation.step = step;
  observation.state = values;
  ActionChunk chunk;
  if (act) {
    policy.Act(observation, chunk);
  } else {
    policy.Observe(observation);
  }
  return chunk;
}

TEST(DiffusionHistoryTest, TheDenoiserSeesTheLastObservationsOldestFirstFromTheNewestsRow) {
  const Fixture f(2, "2");
  const auto policy = f.Create();
  ASSERT_TRUE(policy->ObservesEveryStep());
  policy->Reset(1000);
  // The first call of an episode: the history is two copies of its observation. The chunk's 4
  // rows are [s0, s0, s0, s0]; execution starts at row 1, so 3 come back.
  EXPECT_EQ(Call(*policy, 10, 0, true).values, (std::vector<double>{10, 10, 10}));
  Call(*policy, 11, 1, false);  // the runner's steps between calls
  Call(*policy, 12, 2, false);
  // At step 3 the history is [s2, s3]: rows [s2, s3, s2, s3] from row 1.
  EXPECT_EQ(Call(*policy, 13, 3, true).values, (std::vector<double>{13, 12, 13}));
  // A new episode forgets the last one's observations.
  policy->Reset(1001);
  EXPECT_EQ(Call(*policy, 20, 0, true).values, (std::vector<double>{20, 20, 20}));
}

TEST(DiffusionHistoryTest, WithoutTheKeyThePolicyActsOnItsOwnObservation) {
  const Fixture f(1, "");
  const auto policy = f.Create();
  EXPECT_FALSE(policy->ObservesEveryStep());
  policy->Reset(1000);
  EXPECT_EQ(Call(*policy, 10, 0, true).values, (std::vector<double>{10, 10}));
  EXPECT_EQ(Call(*policy, 13, 3, true).values, (std::vector<double>{13, 13}));
}

TEST(DiffusionHistoryTest, AConditioningWidthThatIsNotHistoryTimesTheEncodersIsRefusedAtLoad) {
  // The denoiser conditions on 2 encodings, the metadata says 3.
  const Fixture f(2, "3");
  try {
    f.Create();
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("float32[batch, 3] (3 x the encoder's global_cond, "
                                    "rsim.observation_history 3)"));
  }
  const Fixture bad(2, "two");
  try {
    bad.Create();
    FAIL() << "expected an error";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("denoiser metadata rsim.observation_history is 'two'; "
                                    "expected a whole number from 1 to chunk_size (4)"));
  }
}

}  // namespace
}  // namespace rsim::policies
