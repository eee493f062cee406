#pragma once

// A skill's ONNX-exported policy, run in-process by rsim's executor (rsim::nn). The I/O contract
// (docs/onnx.md):
//   inputs   `<state key>` (observation.state) float32 [batch, n_dof], in action units;
//            `observation.images.<camera>` float32 [batch, 3, H, W] in [0, 1], RGB, row 0 at
//            the top, for each camera the manifest requires (H and W fixed in the model);
//   output   `action` float32 [batch, chunk_size, n_dof] in action units;
//   normalisation statistics live inside the model. The batch axis may be symbolic; rsim feeds 1.

#include <memory>
#include <string>
#include <vector>

#include "manifest/manifest.h"
#include "nn/executor.h"
#include "nn/model.h"
#include "policies/policy.h"

namespace rsim::policies {

// What the model must look like for a manifest on a robot.
struct OnnxContract {
  std::string state_key;                // the robot's state feature key
  int n_dof = 0;                        // the action group's width
  int chunk_size = 0;                   // the manifest's chunk_size
  std::vector<std::string> image_keys;  // the manifest's required camera feature keys
};

// The contract of `manifest` on a robot whose state key and action width are given.
OnnxContract ContractFor(const manifest::Manifest& manifest, std::string state_key, int n_dof);

// Every way `model` breaks `contract`, one sentence each naming the tensor, what it is and what
// was expected (empty when it fits).
std::vector<std::string> CheckOnnxContract(const nn::Model& model, const OnnxContract& contract);

// The image size the model takes (its first image input's H and W), or {0, 0} without one.
struct ImageSize {
  int width = 0, height = 0;
};
ImageSize OnnxImageSize(const nn::Model& model, const OnnxContract& contract);

// The denoiser metadata key of a diffusion policy's observation history (below).
constexpr const char* kObservationHistoryKey = "rsim.observation_history";

// A diffusion policy ships two models. The observation encoder takes the feature-keyed inputs
// above and returns `global_cond` float32 [batch, C]. The denoiser takes `noisy_action` float32
// [batch, chunk_size, n_dof], `timestep` int64 [batch] and `global_cond` [batch, C], and returns
// `prediction` [batch, chunk_size, n_dof] (noise or clean sample, in the normalised action space).
// The denoiser's metadata holds the noise schedule (policies/diffusion_sampler.h) and
// rsim.action_scale / rsim.action_offset (n_dof comma-separated numbers each):
// action = sample * scale + offset. With rsim.observation_history k > 1 (lerobot's n_obs_steps)
// the denoiser's global_cond is the last k observations' encodings, oldest first ([batch, k * C]):
// rsim encodes every control step's observation, starts an episode with k copies of its first,
// and executes the chunk from row k - 1 (the newest observation's row), so a call returns
// chunk_size - k + 1 rows. Returns every breach, as CheckOnnxContract does.
std::vector<std::string> CheckDiffusionContract(const nn::Model& encoder, const nn::Model& denoiser,
                                                const OnnxContract& contract);

// Creates the policy from context.onnx_model (which must be set and outlive the policy) and
// context.onnx_contract. Throws rsim::InputError listing the contract breaches, or the executor's
// list of unsupported ops.
std::unique_ptr<Policy> CreateOnnxPolicy(const PolicyContext& context);

// The diffusion policy from context.onnx_encoder and context.onnx_model (the denoiser): encode the
// observation, draw x_T from the episode seed's noise stream, run the reverse process of the
// denoiser's schedule, unnormalise. Throws rsim::InputError as CreateOnnxPolicy does, and for bad
// schedule or normalisation metadata.
std::unique_ptr<Policy> CreateDiffusionPolicy(const PolicyContext& context);

}  // namespace rsim::policies
