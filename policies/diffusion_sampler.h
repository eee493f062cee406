#pragma once

// The reverse diffusion of a diffusion policy (Chi et al. 2023), in C++: a noise schedule read
// from the denoiser's ONNX metadata, DDPM and DDIM steps with the same arithmetic as the
// `diffusers` schedulers those policies are trained with (DDPMScheduler with variance
// "fixed_small", DDIMScheduler with eta 0 and "leading" timestep spacing), and Gaussian noise drawn
// from the episode seed.
//
// Metadata keys (all strings, as ONNX metadata_props are):
//   rsim.diffusion.train_steps       T, e.g. "100"
//   rsim.diffusion.beta_schedule     "squaredcos_cap_v2" | "linear" | "scaled_linear"
//   rsim.diffusion.beta_start/end    for the linear schedules, e.g. "0.0001" / "0.02"
//   rsim.diffusion.prediction        "epsilon" | "sample"
//   rsim.diffusion.sampler           "ddpm" | "ddim"
//   rsim.diffusion.inference_steps   DDIM steps (DDPM always takes T), e.g. "10"
//   rsim.diffusion.clip_sample       "1.0" to clip the predicted clean sample to [-1, 1], "0" not
//   rsim.diffusion.set_alpha_to_one  DDIM's final step: "1" (alpha_bar = 1) or "0" (alpha_bar_0)

#include <cstdint>
#include <functional>
#include <map>
#include <span>
#include <string>
#include <vector>

namespace rsim::policies {

struct DiffusionSchedule {
  enum class Prediction { kEpsilon, kSample };
  enum class Sampler { kDdpm, kDdim };
  int train_steps = 100;
  std::string beta_schedule = "squaredcos_cap_v2";
  double beta_start = 1e-4, beta_end = 0.02;
  Prediction prediction = Prediction::kEpsilon;
  Sampler sampler = Sampler::kDdim;
  int inference_steps = 10;
  double clip_sample = 1.0;  // 0: no clipping
  bool set_alpha_to_one = true;
  std::vector<double> alphas_cumprod;  // per training timestep, computed by Finish()

  // Reads the keys above from `metadata`; absent keys keep their defaults. Throws
  // rsim::InputError naming `origin`, the key, the bad value and the valid choices.
  static DiffusionSchedule FromMetadata(const std::map<std::string, std::string>& metadata,
                                        const std::string& origin);
  // Computes alphas_cumprod from the betas. Throws rsim::InputError for an unknown schedule or
  // bad bounds (called by FromMetadata).
  void Finish(const std::string& origin);
  // The timesteps the sampler visits, in order (T-1 ... 0 for DDPM; DDIM's leading spacing).
  std::vector<int> Timesteps() const;
};

// Standard normal draws from a seed, identical on every platform and standard library (std::
// normal_distribution's algorithm is implementation-defined, so it would not be): SplitMix64
// bits, Box-Muller pairs.
class GaussianNoise {
 public:
  explicit GaussianNoise(std::uint64_t seed = 0) { Seed(seed); }
  void Seed(std::uint64_t seed);
  void Fill(std::span<float> out);

 private:
  double Uniform();  // in (0, 1)
  std::uint64_t state_ = 0;
  bool has_spare_ = false;
  double spare_ = 0;
};

// The model: writes its prediction (noise or clean sample, per the schedule) for `sample` at
// timestep `t` into `prediction` (same size).
using Denoiser =
    std::function<void(int t, std::span<const float> sample, std::span<float> prediction)>;

// Runs the reverse process in place: `sample` holds the initial noise x_T on entry and the
// denoised x_0 on return. `noise` supplies DDPM's per-step noise (DDIM with eta 0 draws none).
// `scratch` is resized as needed and reused (no allocation once sized).
void ReverseDiffusion(const DiffusionSchedule& schedule, const Denoiser& denoiser,
                      std::span<float> sample, GaussianNoise& noise, std::vector<float>& scratch);

}  // namespace rsim::policies
