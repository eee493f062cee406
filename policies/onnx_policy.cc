#include "policies/onnx_policy.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include "core/error.h"
#include "policies/diffusion_sampler.h"

namespace rsim::policies {
namespace {

const nn::ValueInfo* FindValue(const std::vector<nn::ValueInfo>& values, const std::string& name) {
  for (const auto& v : values) {
    if (v.name == name) return &v;
  }
  return nullptr;
}

// Checks a float32 tensor of rank `expected.size()`: each expected dimension > 0 must match, 0
// accepts anything (the batch), -1 requires a fixed size.
void CheckTensor(const nn::ValueInfo& value, const std::vector<std::int64_t>& expected,
                 const std::string& wanted, std::vector<std::string>& problems) {
  const std::string got = value.TypeString();
  if (value.dtype != nn::DType::kFloat32 || !value.shape ||
      value.shape->size() != expected.size()) {
    problems.push_back("'" + value.name + "' is " + got + "; expected " + wanted);
    return;
  }
  for (std::size_t i = 0; i < expected.size(); ++i) {
    const nn::Dim& d = (*value.shape)[i];
    const bool fits = expected[i] == 0 || (expected[i] < 0 ? d.known() : d.value == expected[i]);
    if (!fits) {
      problems.push_back("'" + value.name + "' is " + got + "; expected " + wanted);
      return;
    }
  }
}

// The inputs of a model that reads observations: the state and every required camera, by their
// feature keys, and nothing else.
void CheckFeatureInputs(const nn::Model& model, const OnnxContract& contract,
                        std::vector<std::string>& problems) {
  std::string expected_inputs = contract.state_key;
  for (const auto& key : contract.image_keys) expected_inputs += ", " + key;
  for (const auto& input : model.inputs()) {
    const bool known =
        input.name == contract.state_key ||
        std::count(contract.image_keys.begin(), contract.image_keys.end(), input.name) > 0;
    if (!known) {
      problems.push_back("input '" + input.name + "' is not a feature of the manifest; expected " +
                         "inputs named " + expected_inputs);
    }
  }
  if (const auto* state = FindValue(model.inputs(), contract.state_key)) {
    CheckTensor(*state, {0, contract.n_dof},
                "float32[batch, " + std::to_string(contract.n_dof) + "] (the robot's state)",
                problems);
  } else {
    problems.push_back("no input '" + contract.state_key + "' (the robot's state, float32[batch, " +
                       std::to_string(contract.n_dof) + "])");
  }
  for (const auto& key : contract.image_keys) {
    if (const auto* image = FindValue(model.inputs(), key)) {
      CheckTensor(*image, {0, 3, -1, -1},
                  "float32[batch, 3, H, W] with H and W fixed (RGB in [0, 1])", problems);
    } else {
      problems.push_back("no input '" + key +
                         "' (a camera the manifest requires, float32[batch, 3, H, W])");
    }
  }
}

// The inputs of a model that reads observations (the ACT model, a diffusion policy's encoder),
// allocated once at the model's shapes and refilled from each observation.
class FeatureInputs {
 public:
  FeatureInputs(const nn::Executor& executor, const nn::Model& model, const OnnxContract& contract)
      : contract_(contract) {
    tensors_.resize(executor.inputs().size());
    pointers_.resize(executor.inputs().size());
    state_input_ = *executor.FindInput(contract_.state_key);
    tensors_[state_input_].Reset(nn::DType::kFloat32, {1, contract_.n_dof});
    const ImageSize size = OnnxImageSize(model, contract_);
    for (const auto& key : contract_.image_keys) {
      const std::size_t index = *executor.FindInput(key);
      image_inputs_.push_back({key, index});
      tensors_[index].Reset(nn::DType::kFloat32, {1, 3, size.height, size.width});
    }
    for (std::size_t i = 0; i < tensors_.size(); ++i) pointers_[i] = &tensors_[i];
  }

  // Throws rsim::Error for a state of the wrong width or a camera not rendered at the model's
  // size.
  std::span<const nn::Tensor* const> Fill(const Observation& observation) {
    if (static_cast<int>(observation.state.size()) != contract_.n_dof) {
      throw Error("onnx policy: observation.state has " + std::to_string(observation.state.size()) +
                  " values; the model takes " + std::to_string(contract_.n_dof));
    }
    float* state = tensors_[state_input_].data<float>();
    for (int i = 0; i < contract_.n_dof; ++i) state[i] = static_cast<float>(observation.state[i]);
    for (const auto& [key, index] : image_inputs_) FillImage(observation, key, tensors_[index]);
    return pointers_;
  }

 private:
  // HWC uint8 RGB -> CHW float32 in [0, 1].
  static void FillImage(const Observation& observation, const std::string& key,
                        nn::Tensor& tensor) {
    const ImageView* image = nullptr;
    for (const auto& view : observation.images) {
      if (view.feature_key == key) image = &view;
    }
    const auto height = tensor.dim(2), width = tensor.dim(3);
    if (image == nullptr || image->width != width || image->height != height) {
      throw Error("onnx policy: camera " + key + " was not rendered at the model's " +
                  std::to_string(width) + "x" + std::to_string(height));
    }
    float* out = tensor.data<float>();
    const std::int64_t plane = height * width;
    const std::uint8_t* rgb = image->rgb.data();
    constexpr float kScale = 1.0f / 255.0f;
    for (std::int64_t p = 0; p < plane; ++p) {
      out[p] = rgb[3 * p] * kScale;
      out[plane + p] = rgb[3 * p + 1] * kScale;
      out[2 * plane + p] = rgb[3 * p + 2] * kScale;
    }
  }

  const OnnxContract& contract_;
  std::size_t state_input_ = 0;
  std::vector<std::pair<std::string, std::size_t>> image_inputs_;
  std::vector<nn::Tensor> tensors_;
  std::vector<const nn::Tensor*> pointers_;
};

class OnnxPolicy : public Policy {
 public:
  OnnxPolicy(const nn::Model& model, const OnnxContract& contract)
      : executor_(model),
        contract_(contract),
        inputs_(executor_, model, contract_),
        action_output_(*executor_.FindOutput("action")) {}

  void Reset(std::uint64_t) override {}  // deterministic: the same observation, the same chunk

  void Act(const Observation& observation, ActionChunk& chunk) override {
    executor_.Run(inputs_.Fill(observation));
    const nn::Tensor& action = executor_.output(action_output_);
    const int rows = static_cast<int>(action.dim(1)), dim = static_cast<int>(action.dim(2));
    chunk.Resize(rows, dim);
    const float* values = action.data<float>();
    for (int i = 0; i < rows * dim; ++i) chunk.values[static_cast<std::size_t>(i)] = values[i];
  }

 private:
  nn::Executor executor_;
  OnnxContract contract_;
  FeatureInputs inputs_;
  std::size_t action_output_ = 0;
};

// n comma-separated numbers from the denoiser's metadata `key`. Throws rsim::InputError.
std::vector<float> ReadVector(const nn::Model& model, const std::string& key, int n) {
  const auto it = model.metadata().find(key);
  const std::string expected = std::to_string(n) + " comma-separated numbers (one per DoF)";
  if (it == model.metadata().end()) {
    ThrowInputError(model.origin() + ": metadata " + key, "missing", expected);
  }
  std::vector<float> values;
  std::string_view rest = it->second;
  while (!rest.empty()) {
    const std::size_t comma = rest.find(',');
    std::string_view item = rest.substr(0, comma);
    while (!item.empty() && item.front() == ' ') item.remove_prefix(1);
    float v = 0;
    const auto [end, ec] = std::from_chars(item.data(), item.data() + item.size(), v);
    if (ec != std::errc() || end != item.data() + item.size() || !std::isfinite(v)) {
      ThrowInputError(model.origin() + ": metadata " + key, "not a list of numbers", expected, {},
                      "'" + it->second + "'");
    }
    values.push_back(v);
    if (comma == std::string_view::npos) break;
    rest.remove_prefix(comma + 1);
  }
  if (static_cast<int>(values.size()) != n) {
    ThrowInputError(model.origin() + ": metadata " + key, "wrong length", expected, {},
                    std::to_string(values.size()) + " numbers");
  }
  return values;
}

// The denoiser's rsim.observation_history: how many observations, oldest first, its global_cond
// concatenates (lerobot's n_obs_steps); 1 without the key. A bad value is added to `problems`
// (and 1 returned).
int ObservationHistory(const nn::Model& denoiser, int chunk_size,
                       std::vector<std::string>& problems) {
  const auto it = denoiser.metadata().find(kObservationHistoryKey);
  if (it == denoiser.metadata().end()) return 1;
  int k = 0;
  const std::string& text = it->second;
  const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), k);
  if (ec != std::errc() || end != text.data() + text.size() || k < 1 || k > chunk_size) {
    problems.push_back("denoiser metadata " + std::string(kObservationHistoryKey) + " is '" + text +
                       "'; expected a whole number from 1 to chunk_size (" +
                       std::to_string(chunk_size) + ")");
    return 1;
  }
  return k;
}

class DiffusionPolicy : public Policy {
 public:
  DiffusionPolicy(const nn::Model& encoder, const nn::Model& denoiser, const OnnxContract& contract,
                  int history)
      : encoder_(encoder),
        denoiser_(denoiser),
        contract_(contract),
        inputs_(encoder_, encoder, contract_),
        schedule_(DiffusionSchedule::FromMetadata(denoiser.metadata(), denoiser.origin())),
        scale_(ReadVector(denoiser, "rsim.action_scale", contract.n_dof)),
        offset_(ReadVector(denoiser, "rsim.action_offset", contract.n_dof)),
        history_(history) {
    const std::size_t cond = *encoder_.FindOutput("global_cond");
    cond_output_ = cond;
    noisy_index_ = *denoiser_.FindInput("noisy_action");
    timestep_index_ = *denoiser_.FindInput("timestep");
    cond_index_ = *denoiser_.FindInput("global_cond");
    prediction_output_ = *denoiser_.FindOutput("prediction");
    denoiser_tensors_.resize(denoiser_.inputs().size());
    denoiser_inputs_.resize(denoiser_.inputs().size());
    denoiser_tensors_[noisy_index_].Reset(nn::DType::kFloat32,
                                          {1, contract_.chunk_size, contract_.n_dof});
    denoiser_tensors_[timestep_index_].Reset(nn::DType::kInt64, {1});
    for (std::size_t i = 0; i < denoiser_tensors_.size(); ++i) {
      denoiser_inputs_[i] = &denoiser_tensors_[i];
    }
    sample_.resize(static_cast<std::size_t>(contract_.chunk_size * contract_.n_dof));
    // Built once: the reverse process calls it inference_steps times per chunk.
    denoise_ = [this](int t, std::span<const float> x, std::span<float> prediction) {
      std::copy(x.begin(), x.end(), denoiser_tensors_[noisy_index_].data<float>());
      denoiser_tensors_[timestep_index_].data<std::int64_t>()[0] = t;
      denoiser_.Run(denoiser_inputs_);
      const float* out = denoiser_.output(prediction_output_).data<float>();
      std::copy(out, out + prediction.size(), prediction.begin());
    };
  }

  // The episode seed starts the noise stream: the same seed, the same samples. The observation
  // history starts empty.
  void Reset(std::uint64_t seed) override {
    noise_.Seed(seed);
    conds_.clear();
  }

  bool ObservesEveryStep() const override { return history_ > 1; }
  void Observe(const Observation& observation) override { Remember(observation); }

  // With a history of k, the chunk is the sample's rows from k - 1 on: lerobot executes from
  // index n_obs_steps - 1, the row of the newest observation.
  void Act(const Observation& observation, ActionChunk& chunk) override {
    Remember(observation);
    nn::Tensor& cond_in = denoiser_tensors_[cond_index_];
    cond_in.Reset(nn::DType::kFloat32, {1, static_cast<std::int64_t>(conds_.size())});
    std::copy(conds_.begin(), conds_.end(), cond_in.data<float>());
    noise_.Fill(sample_);
    ReverseDiffusion(schedule_, denoise_, sample_, noise_, scratch_);
    const int first = history_ - 1;
    chunk.Resize(contract_.chunk_size - first, contract_.n_dof);
    for (int r = first; r < contract_.chunk_size; ++r) {
      for (int d = 0; d < contract_.n_dof; ++d) {
        const std::size_t i = static_cast<std::size_t>(r * contract_.n_dof + d);
        chunk.values[i - static_cast<std::size_t>(first * contract_.n_dof)] =
            static_cast<double>(sample_[i]) * scale_[static_cast<std::size_t>(d)] +
            offset_[static_cast<std::size_t>(d)];
      }
    }
  }

 private:
  nn::Executor encoder_, denoiser_;
  OnnxContract contract_;
  FeatureInputs inputs_;
  DiffusionSchedule schedule_;
  std::vector<float> scale_, offset_;
  std::size_t cond_output_ = 0, noisy_index_ = 0, timestep_index_ = 0, cond_index_ = 0;
  std::size_t prediction_output_ = 0;
  std::vector<nn::Tensor> denoiser_tensors_;
  std::vector<const nn::Tensor*> denoiser_inputs_;
  std::vector<float> sample_, scratch_;
  GaussianNoise noise_;
  Denoiser denoise_;
  int history_ = 1;
  std::vector<float> conds_;  // the last history_ encodings, oldest first

  // Encodes `observation` and appends it to the history, dropping the oldest. The first one of
  // an episode fills the whole history, as lerobot's queues start with copies of it.
  void Remember(const Observation& observation) {
    encoder_.Run(inputs_.Fill(observation));
    const nn::Tensor& cond = encoder_.output(cond_output_);
    const float* values = cond.data<float>();
    const auto width = static_cast<std::size_t>(cond.size());
    if (conds_.empty()) {
      for (int k = 0; k < history_; ++k) conds_.insert(conds_.end(), values, values + width);
      return;
    }
    std::copy(conds_.begin() + static_cast<std::ptrdiff_t>(width), conds_.end(), conds_.begin());
    std::copy(values, values + width, conds_.end() - static_cast<std::ptrdiff_t>(width));
  }
};

}  // namespace

OnnxContract ContractFor(const manifest::Manifest& manifest, std::string state_key, int n_dof) {
  OnnxContract contract;
  contract.state_key = std::move(state_key);
  contract.n_dof = n_dof;
  contract.chunk_size = static_cast<int>(manifest.chunk_size);
  for (const auto& sensor : manifest.sensors_required) {
    if (sensor.modality == "rgb" && sensor.vla_feature_key) {
      contract.image_keys.push_back(*sensor.vla_feature_key);
    }
  }
  return contract;
}

std::vector<std::string> CheckOnnxContract(const nn::Model& model, const OnnxContract& contract) {
  std::vector<std::string> problems;
  CheckFeatureInputs(model, contract, problems);
  const std::string action_shape = "float32[batch, " + std::to_string(contract.chunk_size) + ", " +
                                   std::to_string(contract.n_dof) + "] (chunk_size, n_dof)";
  if (const auto* action = FindValue(model.outputs(), "action")) {
    CheckTensor(*action, {0, contract.chunk_size, contract.n_dof}, action_shape, problems);
  } else {
    std::string names;
    for (const auto& o : model.outputs()) names += (names.empty() ? "" : ", ") + o.name;
    problems.push_back("no output 'action' (" + action_shape + "); the model's outputs are " +
                       names);
  }
  return problems;
}

ImageSize OnnxImageSize(const nn::Model& model, const OnnxContract& contract) {
  for (const auto& key : contract.image_keys) {
    const auto* image = FindValue(model.inputs(), key);
    if (image && image->shape && image->shape->size() == 4 && (*image->shape)[2].known() &&
        (*image->shape)[3].known()) {
      return {static_cast<int>((*image->shape)[3].value),
              static_cast<int>((*image->shape)[2].value)};
    }
  }
  return {};
}

std::unique_ptr<Policy> CreateOnnxPolicy(const PolicyContext& context) {
  if (context.onnx_model == nullptr || context.onnx_contract == nullptr) {
    ThrowInputError("--policy onnx", "the onnx policy runs a skill's own ONNX weights",
                    "a skill with runtime: onnx and weights_uri: local://MODEL.onnx");
  }
  const auto problems = CheckOnnxContract(*context.onnx_model, *context.onnx_contract);
  if (!problems.empty()) {
    std::string what = "does not follow rsim's ONNX I/O contract:";
    for (const auto& p : problems) what += "\n  - " + p;
    ThrowInputError(context.onnx_model->origin(), what,
                    "the contract in docs/onnx.md (inputs named by the manifest's feature keys)");
  }
  return std::make_unique<OnnxPolicy>(*context.onnx_model, *context.onnx_contract);
}

std::vector<std::string> CheckDiffusionContract(const nn::Model& encoder, const nn::Model& denoiser,
                                                const OnnxContract& contract) {
  std::vector<std::string> problems;
  CheckFeatureInputs(encoder, contract, problems);
  const auto* cond_out = FindValue(encoder.outputs(), "global_cond");
  if (cond_out == nullptr) {
    problems.push_back("encoder " + encoder.origin() +
                       ": no output 'global_cond' (float32[batch, C])");
  } else {
    CheckTensor(*cond_out, {0, -1}, "float32[batch, C] with C fixed", problems);
  }
  const std::string chunk = "float32[batch, " + std::to_string(contract.chunk_size) + ", " +
                            std::to_string(contract.n_dof) + "] (chunk_size, n_dof)";
  const auto* noisy = FindValue(denoiser.inputs(), "noisy_action");
  const auto* timestep = FindValue(denoiser.inputs(), "timestep");
  const auto* cond_in = FindValue(denoiser.inputs(), "global_cond");
  const auto* prediction = FindValue(denoiser.outputs(), "prediction");
  if (noisy == nullptr) {
    problems.push_back("denoiser: no input 'noisy_action' (" + chunk + ")");
  } else {
    CheckTensor(*noisy, {0, contract.chunk_size, contract.n_dof}, chunk, problems);
  }
  if (timestep == nullptr) {
    problems.push_back("denoiser: no input 'timestep' (int64[batch])");
  } else if (timestep->dtype != nn::DType::kInt64 || !timestep->shape ||
             timestep->shape->size() != 1) {
    problems.push_back("'timestep' is " + timestep->TypeString() + "; expected int64[batch]");
  }
  const int history = ObservationHistory(denoiser, contract.chunk_size, problems);
  if (cond_in == nullptr) {
    problems.push_back("denoiser: no input 'global_cond' (float32[batch, C])");
  } else if (cond_out != nullptr && cond_out->shape && cond_out->shape->size() == 2 &&
             (*cond_out->shape)[1].known()) {
    const std::int64_t width = history * (*cond_out->shape)[1].value;
    CheckTensor(*cond_in, {0, width},
                "float32[batch, " + std::to_string(width) + "] (" +
                    (history == 1 ? std::string("the encoder's global_cond")
                                  : std::to_string(history) + " x the encoder's global_cond, " +
                                        kObservationHistoryKey + " " + std::to_string(history)) +
                    ")",
                problems);
  }
  if (prediction == nullptr) {
    problems.push_back("denoiser: no output 'prediction' (" + chunk + ")");
  } else {
    CheckTensor(*prediction, {0, contract.chunk_size, contract.n_dof}, chunk, problems);
  }
  for (const auto& input : denoiser.inputs()) {
    if (input.name != "noisy_action" && input.name != "timestep" && input.name != "global_cond") {
      problems.push_back("denoiser input '" + input.name +
                         "' is not one rsim feeds; expected noisy_action, timestep, global_cond");
    }
  }
  return problems;
}

std::unique_ptr<Policy> CreateDiffusionPolicy(const PolicyContext& context) {
  if (context.onnx_model == nullptr || context.onnx_encoder == nullptr ||
      context.onnx_contract == nullptr) {
    ThrowInputError("--policy onnx_diffusion",
                    "the diffusion policy runs a skill's own denoiser and encoder",
                    "a skill with model_family: diffusion, runtime: onnx, weights_uri: "
                    "local://DENOISER.onnx and policy_extras.observation_encoder: ENCODER.onnx");
  }
  const auto problems =
      CheckDiffusionContract(*context.onnx_encoder, *context.onnx_model, *context.onnx_contract);
  if (!problems.empty()) {
    std::string what = "does not follow rsim's diffusion I/O contract:";
    for (const auto& p : problems) what += "\n  - " + p;
    ThrowInputError(context.onnx_model->origin(), what, "the contract in docs/onnx.md");
  }
  std::vector<std::string> unused;
  const int history =
      ObservationHistory(*context.onnx_model, context.onnx_contract->chunk_size, unused);
  return std::make_unique<DiffusionPolicy>(*context.onnx_encoder, *context.onnx_model,
                                           *context.onnx_contract, history);
}

}  // namespace rsim::policies
