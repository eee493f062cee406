#include "policies/diffusion_sampler.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <numbers>

#include "core/error.h"

namespace rsim::policies {
namespace {

constexpr const char* kPrefix = "rsim.diffusion.";

const std::string* Find(const std::map<std::string, std::string>& metadata, const char* key) {
  const auto it = metadata.find(std::string(kPrefix) + key);
  return it == metadata.end() ? nullptr : &it->second;
}

[[noreturn]] void Bad(const std::string& origin, const char* key, const std::string& value,
                      const std::string& expected) {
  ThrowInputError(origin + ": metadata " + kPrefix + key, "invalid value", expected, {},
                  "'" + value + "'");
}

void ReadInt(const std::map<std::string, std::string>& metadata, const char* key, int low, int high,
             const std::string& origin, int& out) {
  const std::string* v = Find(metadata, key);
  if (v == nullptr) return;
  int parsed = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), parsed);
  if (ec != std::errc() || end != v->data() + v->size() || parsed < low || parsed > high) {
    Bad(origin, key, *v,
        "an integer in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  out = parsed;
}

void ReadDouble(const std::map<std::string, std::string>& metadata, const char* key, double low,
                double high, const std::string& origin, double& out) {
  const std::string* v = Find(metadata, key);
  if (v == nullptr) return;
  double parsed = 0;
  const auto [end, ec] = std::from_chars(v->data(), v->data() + v->size(), parsed);
  if (ec != std::errc() || end != v->data() + v->size() || !(parsed >= low && parsed <= high)) {
    Bad(origin, key, *v, "a number in [" + std::to_string(low) + ", " + std::to_string(high) + "]");
  }
  out = parsed;
}

template <typename Enum>
void ReadChoice(const std::map<std::string, std::string>& metadata, const char* key,
                const std::vector<std::pair<std::string, Enum>>& choices, const std::string& origin,
                Enum& out) {
  const std::string* v = Find(metadata, key);
  if (v == nullptr) return;
  std::string names;
  for (const auto& [name, value] : choices) {
    if (*v == name) {
      out = value;
      return;
    }
    names += (names.empty() ? "" : ", ") + name;
  }
  Bad(origin, key, *v, "one of " + names);
}

}  // namespace

DiffusionSchedule DiffusionSchedule::FromMetadata(
    const std::map<std::string, std::string>& metadata, const std::string& origin) {
  DiffusionSchedule s;
  ReadInt(metadata, "train_steps", 1, 10000, origin, s.train_steps);
  if (const std::string* v = Find(metadata, "beta_schedule")) s.beta_schedule = *v;
  ReadDouble(metadata, "beta_start", 0.0, 1.0, origin, s.beta_start);
  ReadDouble(metadata, "beta_end", 0.0, 1.0, origin, s.beta_end);
  ReadChoice(metadata, "prediction",
             std::vector<std::pair<std::string, Prediction>>{{"epsilon", Prediction::kEpsilon},
                                                             {"sample", Prediction::kSample}},
             origin, s.prediction);
  ReadChoice(metadata, "sampler",
             std::vector<std::pair<std::string, Sampler>>{{"ddpm", Sampler::kDdpm},
                                                          {"ddim", Sampler::kDdim}},
             origin, s.sampler);
  ReadInt(metadata, "inference_steps", 1, s.train_steps, origin, s.inference_steps);
  ReadDouble(metadata, "clip_sample", 0.0, 1e6, origin, s.clip_sample);
  int alpha_to_one = s.set_alpha_to_one ? 1 : 0;
  ReadInt(metadata, "set_alpha_to_one", 0, 1, origin, alpha_to_one);
  s.set_alpha_to_one = alpha_to_one == 1;
  s.Finish(origin);
  return s;
}

void DiffusionSchedule::Finish(const std::string& origin) {
  std::vector<double> betas(static_cast<std::size_t>(train_steps));
  const double n = train_steps;
  if (beta_schedule == "squaredcos_cap_v2") {
    // Nichol & Dhariwal's cosine schedule, each beta capped at 0.999 (diffusers' name).
    const auto alpha_bar = [](double t) {
      const double c = std::cos((t + 0.008) / 1.008 * std::numbers::pi / 2);
      return c * c;
    };
    for (int i = 0; i < train_steps; ++i) {
      betas[static_cast<std::size_t>(i)] =
          std::min(1.0 - alpha_bar((i + 1) / n) / alpha_bar(i / n), 0.999);
    }
  } else if (beta_schedule == "linear" || beta_schedule == "scaled_linear") {
    if (!(beta_start < beta_end)) {
      ThrowInputError(origin + ": metadata rsim.diffusion.beta_start", "must be below beta_end",
                      "0 <= beta_start < beta_end <= 1", {},
                      std::to_string(beta_start) + " >= " + std::to_string(beta_end));
    }
    const bool scaled = beta_schedule == "scaled_linear";
    const double lo = scaled ? std::sqrt(beta_start) : beta_start;
    const double hi = scaled ? std::sqrt(beta_end) : beta_end;
    for (int i = 0; i < train_steps; ++i) {
      const double b = train_steps == 1 ? lo : lo + (hi - lo) * i / (n - 1);
      betas[static_cast<std::size_t>(i)] = scaled ? b * b : b;
    }
  } else {
    ThrowInputError(origin + ": metadata rsim.diffusion.beta_schedule", "unknown schedule",
                    "one of squaredcos_cap_v2, linear, scaled_linear", {},
                    "'" + beta_schedule + "'");
  }
  alphas_cumprod.resize(betas.size());
  double product = 1.0;
  for (std::size_t i = 0; i < betas.size(); ++i) {
    product *= 1.0 - betas[i];
    alphas_cumprod[i] = product;
  }
}

std::vector<int> DiffusionSchedule::Timesteps() const {
  std::vector<int> steps;
  if (sampler == Sampler::kDdpm) {
    for (int t = train_steps - 1; t >= 0; --t) steps.push_back(t);
  } else {
    const int ratio = train_steps / inference_steps;  // "leading" spacing
    for (int i = inference_steps - 1; i >= 0; --i) steps.push_back(i * ratio);
  }
  return steps;
}

void GaussianNoise::Seed(std::uint64_t seed) {
  state_ = seed;
  has_spare_ = false;
}

double GaussianNoise::Uniform() {
  // SplitMix64 (Steele, Lea, Flood 2014): fixed arithmetic, the same bits everywhere.
  std::uint64_t z = (state_ += 0x9e3779b97f4a7c15ULL);
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  z ^= z >> 31;
  return (static_cast<double>(z >> 11) + 0.5) * (1.0 / 9007199254740992.0);  // (0, 1)
}

void GaussianNoise::Fill(std::span<float> out) {
  for (float& v : out) {
    if (has_spare_) {
      has_spare_ = false;
      v = static_cast<float>(spare_);
      continue;
    }
    const double radius = std::sqrt(-2.0 * std::log(Uniform()));
    const double angle = 2.0 * std::numbers::pi * Uniform();
    spare_ = radius * std::sin(angle);
    has_spare_ = true;
    v = static_cast<float>(radius * std::cos(angle));
  }
}

void ReverseDiffusion(const DiffusionSchedule& schedule, const Denoiser& denoiser,
                      std::span<float> sample, GaussianNoise& noise, std::vector<float>& scratch) {
  const std::size_t n = sample.size();
  scratch.resize(2 * n);
  const std::span<float> prediction(scratch.data(), n), step_noise(scratch.data() + n, n);
  const std::vector<int> steps = schedule.Timesteps();
  const int stride = schedule.sampler == DiffusionSchedule::Sampler::kDdpm
                         ? 1
                         : schedule.train_steps / schedule.inference_steps;
  const auto& ac = schedule.alphas_cumprod;
  const double clip = schedule.clip_sample;
  for (const int t : steps) {
    denoiser(t, sample, prediction);
    const int prev = t - stride;
    const double a_t = ac[static_cast<std::size_t>(t)];
    const double final_alpha = schedule.set_alpha_to_one ? 1.0 : ac.front();
    const double a_prev =
        prev >= 0 ? ac[static_cast<std::size_t>(prev)]
                  : (schedule.sampler == DiffusionSchedule::Sampler::kDdpm ? 1.0 : final_alpha);
    const double b_t = 1.0 - a_t, b_prev = 1.0 - a_prev;
    const bool ddpm = schedule.sampler == DiffusionSchedule::Sampler::kDdpm;
    if (ddpm && t > 0) noise.Fill(step_noise);
    // DDPM's posterior mean coefficients and "fixed_small" variance.
    const double alpha_step = a_t / a_prev, beta_step = 1.0 - alpha_step;
    const double coef_x0 = std::sqrt(a_prev) * beta_step / b_t;
    const double coef_xt = std::sqrt(alpha_step) * b_prev / b_t;
    const double sigma = std::sqrt(std::max(b_prev / b_t * beta_step, 1e-20));
    for (std::size_t i = 0; i < n; ++i) {
      const double x = sample[i], out = prediction[i];
      double x0, eps;
      if (schedule.prediction == DiffusionSchedule::Prediction::kEpsilon) {
        eps = out;
        x0 = (x - std::sqrt(b_t) * eps) / std::sqrt(a_t);
      } else {
        x0 = out;
        eps = (x - std::sqrt(a_t) * x0) / std::sqrt(b_t);
      }
      if (clip > 0) x0 = std::clamp(x0, -clip, clip);
      double next;
      if (ddpm) {
        next = coef_x0 * x0 + coef_xt * x;
        if (t > 0) next += sigma * step_noise[i];
      } else {
        // DDIM, eta 0: the model's own epsilon (diffusers' use_clipped_model_output=False).
        next = std::sqrt(a_prev) * x0 + std::sqrt(b_prev) * eps;
      }
      sample[i] = static_cast<float>(next);
    }
  }
}

}  // namespace rsim::policies
