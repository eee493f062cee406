#pragma once

// Everything an evaluation of one (skill, task) shares across its workers, built once: the
// compiled model (const, shared), the robot and task files, the compatibility report and the
// action bindings, the policy entry, the cameras to render. Each worker then owns its EGL
// context, renderer, mjData, task and policy instance (Worker).

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "eval/rollout.h"
#include "eval/workspace.h"
#include "manifest/compatibility.h"
#include "manifest/manifest.h"
#include "manifest/robot_description.h"
#include "nn/model.h"
#include "policies/onnx_policy.h"
#include "policies/policy.h"
#include "policies/remote_policy.h"
#include "sim/egl_context.h"
#include "sim/renderer.h"
#include "sim/scene.h"
#include "sim/task.h"

namespace rsim::eval {

struct SessionOptions {
  std::string skill;           // empty: a run without a skill (needs embodiment and policy)
  std::string embodiment;      // default: the skill's first embodiment with a scene
  std::string task;            // default: the skill's evaluated task, else the embodiment's first
  std::string policy;          // default: the skill's own; ws://HOST:PORT: a served policy
  std::string policy_mapping;  // a served policy's mapping (policies/remote_policy.h); default:
                               // the manifest's, else the embodiment's
  std::optional<int> width, height;  // render size (default: the cameras' own)
  // A suite's render size: used like width/height, except where the skill's own ONNX model fixes
  // its image size, which then wins (the model can take no other; the result records the size
  // used).
  std::optional<int> default_width, default_height;
  bool shadows = false;
  int msaa_samples = 0;
  std::string renderer = "auto";  // auto | gpu | cpu
  std::optional<int> max_steps;   // default: the task's episode length
};

// Raised when the skill does not fit the scene: the report says why (exit code 3).
class MismatchError : public Error {
 public:
  explicit MismatchError(manifest::CompatibilityReport report);
  const manifest::CompatibilityReport& report() const { return report_; }

 private:
  manifest::CompatibilityReport report_;
};

// Raised when the skill's own policy cannot run here (exit code 2), with the reason.
class PolicyUnavailable : public Error {
 public:
  using Error::Error;
};

struct Camera {
  int id = -1;
  std::string feature_key;
};

class Session {
 public:
  // Loads and checks everything. Throws InputError (bad input), MismatchError, PolicyUnavailable,
  // sim::SceneError.
  static std::unique_ptr<Session> Open(const Workspace& ws, const SessionOptions& options);

  const mjModel& model() const { return *model_; }
  const sim::TaskSpec& spec() const { return spec_; }
  // The task's registration: how to build it, and its scripted expert.
  const embodiments::TaskRegistration& task() const { return *task_; }
  const manifest::LoadedRobot& robot() const { return robot_; }
  const std::optional<manifest::LoadedManifest>& skill() const { return skill_; }
  const std::optional<manifest::CompatibilityReport>& report() const { return report_; }
  const sim::ActionMap& actions() const { return actions_; }
  const policies::PolicyEntry& policy() const { return *policy_; }
  // A new instance of the policy, built against everything the session resolved (model, task,
  // action map, ONNX models, the task's expert, the served endpoint): one per worker. Throws what
  // the policy's factory throws.
  std::unique_ptr<policies::Policy> CreatePolicy() const;
  // True when the policy is the skill's own (not a --policy override): required for --record.
  bool policy_is_skills_own() const { return own_policy_; }
  // The file that identifies the policy's parameters (local weights), if any.
  const std::filesystem::path& policy_weights() const { return weights_; }
  // The sha256 of the weights' bytes as they were loaded (read inside the skill folder), or empty.
  const std::string& policy_weights_sha256() const { return weights_sha256_; }
  const std::vector<Camera>& cameras() const { return cameras_; }
  // The skill's own ONNX export when that is the policy (runtime: onnx), else null; shared by
  // every worker (each builds its own executor on it).
  const nn::Model* onnx_model() const { return onnx_model_.get(); }
  const policies::OnnxContract& onnx_contract() const { return onnx_contract_; }
  // A diffusion skill's observation encoder (onnx_model() is then its denoiser), else null.
  const nn::Model* onnx_encoder() const { return onnx_encoder_.get(); }
  // The served policy's endpoint when the policy is remote, else null; `remote_metadata()` the
  // keys of the metadata frame its server sent when the session probed it.
  const policies::RemoteEndpoint* remote() const { return remote_ ? &*remote_ : nullptr; }
  const std::string& remote_metadata() const { return remote_metadata_; }
  const sim::RenderOptions& render() const { return render_; }
  const std::string& embodiment() const { return embodiment_; }
  const std::string& renderer_choice() const { return renderer_; }
  RolloutConfig rollout() const { return rollout_; }
  // The embodiment's data folder (Workspace::EmbodimentDir).
  const std::filesystem::path& embodiment_dir() const { return embodiment_dir_; }
  // The files whose content decides the result: the scene MJCF files, task.yaml, robot.yaml.
  std::vector<std::filesystem::path> scene_files() const;
  // Their sha256, keyed by the path below the embodiments folder ("aloha/robot.yaml"): a key
  // that stays the same wherever the data is installed.
  nlohmann::json SceneFileHashes() const;

 private:
  // The render size asked for; unset: decided by the model's inputs or the suite.
  struct RenderSize {
    std::optional<int> width, height;
  };
  Session() = default;
  // Open's steps, in order; each throws what Open documents.
  void LoadSkillAndTask(const Workspace& ws, const SessionOptions& options);
  void LoadOnnxModels(RenderSize* size);
  void CheckAgainstScene(const RenderSize& size);
  void ChoosePolicy(const Workspace& ws, const SessionOptions& options, bool onnx_policy);
  void ChooseRemote(const std::string& url, const SessionOptions& options);
  void ChooseCameras(const RenderSize& size, const SessionOptions& options);
  void ConfigureRollout(const SessionOptions& options);

  sim::ModelPtr model_;
  sim::TaskSpec spec_;
  const embodiments::TaskRegistration* task_ = nullptr;
  manifest::LoadedRobot robot_;
  std::optional<manifest::LoadedManifest> skill_;
  std::optional<manifest::CompatibilityReport> report_;
  sim::ActionMap actions_;
  const policies::PolicyEntry* policy_ = nullptr;
  bool own_policy_ = false;
  std::filesystem::path weights_;
  std::string weights_sha256_;
  std::vector<Camera> cameras_;
  std::shared_ptr<const nn::Model> onnx_model_, onnx_encoder_;
  policies::OnnxContract onnx_contract_;
  std::optional<policies::RemoteEndpoint> remote_;
  std::string remote_metadata_;
  sim::RenderOptions render_;
  std::string embodiment_;
  std::filesystem::path embodiment_dir_;
  std::string renderer_;
  RolloutConfig rollout_;
};

// The cameras a policy observes, rendered every control step on this worker's EGL context.
class CameraFrames : public FrameSource {
 public:
  // Throws sim::RenderError.
  CameraFrames(const mjModel& model, sim::RendererChoice choice, const sim::RenderOptions& options,
               std::vector<Camera> cameras);
  // Frees the renderer's GL objects in its own context, whichever is current on the thread.
  ~CameraFrames() override;
  // Makes the worker's context current first: workers that take turns on one thread (rsim
  // bench's sides) each draw into their own framebuffers.
  bool Render(const mjData& data, std::string* error) override;
  std::span<const policies::ImageView> images() const override { return views_; }
  sim::Renderer& renderer() { return renderer_; }
  const sim::EglContext& context() const { return *context_; }

 private:
  std::unique_ptr<sim::EglContext> context_;
  sim::Renderer renderer_;
  std::vector<Camera> cameras_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<policies::ImageView> views_;
};

// One worker's private state. Build it on the thread that uses it (EGL contexts are per thread).
class Worker {
 public:
  // `with_frames`: render the observed cameras (and keep a renderer for videos) even if the
  // policy observes none, when `need_renderer` is set. Throws sim::RenderError or rsim::Error.
  Worker(const Session& session, bool need_renderer = false);
  EpisodeResult Run(std::uint64_t seed, StepObserver* observer = nullptr) {
    return runner_->Run(seed, observer);
  }
  CameraFrames* frames() { return frames_.get(); }
  EpisodeRunner& runner() { return *runner_; }

 private:
  std::unique_ptr<CameraFrames> frames_;
  std::unique_ptr<sim::Task> task_;
  std::unique_ptr<policies::Policy> policy_;
  std::unique_ptr<EpisodeRunner> runner_;
};

sim::RendererChoice ParseRendererChoice(const std::string& name);

}  // namespace rsim::eval
