// rsim's reverse diffusion against diffusers' own schedulers: the reference runs
// (tests/testdata/diffusion/reference.json, from policies/export/make_diffusion_reference.py)
// start from rsim's seeded noise, use rsim's noise stream for DDPM's per-step draws and the same
// analytic model, so the C++ result must equal diffusers' to float precision.

#include "policies/diffusion_sampler.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include <nlohmann/json.hpp>

#include "core/error.h"

namespace rsim::policies {
namespace {

using ::testing::HasSubstr;

nlohmann::json Reference() {
  std::ifstream in(std::string(RSIM_TESTDATA_DIR) + "/diffusion/reference.json");
  return nlohmann::json::parse(in);
}

// The same stand-in model as the generator: 0.5 x + 0.1 cos(0.05 t + i).
void Model(int t, std::span<const float> x, std::span<float> out) {
  for (std::size_t i = 0; i < x.size(); ++i) {
    out[i] = static_cast<float>(0.5 * x[i] + 0.1 * std::cos(0.05 * t + static_cast<double>(i)));
  }
}

TEST(GaussianNoiseTest, MatchesThePortableDefinitionBitForBit) {
  const nlohmann::json ref = Reference();
  GaussianNoise noise(7);
  std::vector<float> got(8);
  noise.Fill(got);
  const auto expected = ref["cases"][0]["first_noise_seed7"].get<std::vector<float>>();
  EXPECT_EQ(got, expected);
}

TEST(GaussianNoiseTest, SameSeedSameDrawsOtherSeedOtherDraws) {
  std::vector<float> a(64), b(64), c(64);
  GaussianNoise(1000).Fill(a);
  GaussianNoise(1000).Fill(b);
  GaussianNoise(1001).Fill(c);
  EXPECT_EQ(a, b);
  EXPECT_NE(a, c);
  double mean = 0;
  std::vector<float> many(20000);
  GaussianNoise(3).Fill(many);
  for (float v : many) mean += v;
  EXPECT_NEAR(mean / many.size(), 0.0, 0.03);
}

TEST(ReverseDiffusionTest, EqualsDiffusersOnEveryReferenceCase) {
  const nlohmann::json ref = Reference();
  ASSERT_GE(ref["cases"].size(), 4u);
  for (const auto& c : ref["cases"]) {
    SCOPED_TRACE(c["name"].get<std::string>());
    const auto metadata = c["metadata"].get<std::map<std::string, std::string>>();
    const DiffusionSchedule schedule = DiffusionSchedule::FromMetadata(metadata, "reference");
    EXPECT_EQ(schedule.Timesteps(), c["timesteps"].get<std::vector<int>>());
    std::vector<float> sample(c["size"].get<std::size_t>());
    GaussianNoise initial(7), steps(8);
    initial.Fill(sample);
    std::vector<float> scratch;
    ReverseDiffusion(schedule, Model, sample, steps, scratch);
    const auto expected = c["result"].get<std::vector<double>>();
    ASSERT_EQ(sample.size(), expected.size());
    for (std::size_t i = 0; i < sample.size(); ++i) {
      EXPECT_NEAR(sample[i], expected[i], 2e-5) << "element " << i;
    }
  }
}

TEST(DiffusionScheduleTest, BadMetadataNamesTheKeyTheValueAndTheChoices) {
  const auto message = [](std::map<std::string, std::string> metadata) {
    try {
      DiffusionSchedule::FromMetadata(metadata, "denoiser.onnx");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(accepted)");
  };
  const std::string sampler = message({{"rsim.diffusion.sampler", "euler"}});
  EXPECT_THAT(sampler, HasSubstr("denoiser.onnx: metadata rsim.diffusion.sampler"));
  EXPECT_THAT(sampler, HasSubstr("'euler'"));
  EXPECT_THAT(sampler, HasSubstr("one of ddpm, ddim"));
  EXPECT_THAT(
      message({{"rsim.diffusion.train_steps", "100"}, {"rsim.diffusion.inference_steps", "200"}}),
      HasSubstr("an integer in [1, 100]"));
  EXPECT_THAT(message({{"rsim.diffusion.beta_schedule", "sigmoid"}}),
              HasSubstr("one of squaredcos_cap_v2, linear, scaled_linear"));
  EXPECT_THAT(message({{"rsim.diffusion.train_steps", "ten"}}), HasSubstr("'ten'"));
  EXPECT_THAT(message({{"rsim.diffusion.beta_schedule", "linear"},
                       {"rsim.diffusion.beta_start", "0.5"},
                       {"rsim.diffusion.beta_end", "0.1"}}),
              HasSubstr("must be below beta_end"));
}

}  // namespace
}  // namespace rsim::policies
