#include "eval/run_command.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <iomanip>
#include <memory>
#include <numeric>
#include <sstream>

#include <nlohmann/json.hpp>

#include "eval/cli.h"
#include "eval/rollout.h"
#include "eval/video_writer.h"
#include "manifest/compatibility.h"
#include "manifest/suite.h"
#include "manifest/vocabulary.h"
#include "policies/policy.h"
#include "sim/egl_context.h"
#include "sim/mujoco_errors.h"
#include "sim/renderer.h"
#include "sim/scene.h"

#ifndef RSIM_VERSION
#define RSIM_VERSION "0.0.0"
#endif
#ifndef RSIM_GIT_REVISION
#define RSIM_GIT_REVISION "unknown"
#endif

namespace rsim::eval {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void Fail(std::string where, std::string what, std::string expected,
                       std::string hint = {}) {
  Diagnostic d;
  d.file = std::move(where);
  d.what = std::move(what);
  d.expected = std::move(expected);
  d.hint = std::move(hint);
  throw InputError({d});
}

// The observed cameras, rendered every control step with one EGL context and one renderer.
class CameraFrames : public FrameSource {
 public:
  struct Camera {
    int id;
    std::string key;
  };
  CameraFrames(const mjModel& model, sim::RendererChoice choice, const sim::RenderOptions& options,
               std::vector<Camera> cameras)
      : context_(sim::EglContext::Create(choice)),
        renderer_(model, options),
        cameras_(std::move(cameras)) {
    buffers_.resize(cameras_.size(), std::vector<std::uint8_t>(renderer_.frame_bytes()));
    for (std::size_t i = 0; i < cameras_.size(); ++i) {
      views_.push_back({cameras_[i].key, options.width, options.height, buffers_[i]});
    }
  }

  bool Render(const mjData& data, std::string* error) override {
    try {
      for (std::size_t i = 0; i < cameras_.size(); ++i) {
        renderer_.Render(data, cameras_[i].id, buffers_[i]);
        if (sim::AnalyzeFrame(buffers_[i]).constant) {
          *error = "camera for " + cameras_[i].key + " rendered a constant frame";
          return false;
        }
      }
    } catch (const Error& e) {
      *error = e.what();
      return false;
    }
    return true;
  }
  std::span<const policies::ImageView> images() const override { return views_; }
  const std::vector<std::uint8_t>& frame(std::size_t i) const { return buffers_[i]; }
  sim::Renderer& renderer() { return renderer_; }
  const sim::EglContext& context() const { return *context_; }

 private:
  std::unique_ptr<sim::EglContext> context_;
  sim::Renderer renderer_;
  std::vector<Camera> cameras_;
  std::vector<std::vector<std::uint8_t>> buffers_;
  std::vector<policies::ImageView> views_;
};

// Writes the video camera every control step. When the policy observes that camera, the
// video is the observed frames themselves (no second render); otherwise it renders its own.
class VideoRecorder : public StepObserver {
 public:
  VideoRecorder(VideoWriter& writer, sim::Renderer& renderer, int camera_id, bool observed)
      : writer_(writer),
        renderer_(renderer),
        camera_id_(camera_id),
        observed_(observed),
        frame_(renderer.frame_bytes()) {}
  void OnReset(const mjData&) override {}
  void OnObserved(int, std::span<const policies::ImageView> images) override {
    if (observed_ && error_.empty()) Guard([&] { writer_.Write(images.front().rgb); });
  }
  void OnStep(int, const mjData& data, double) override {
    if (observed_ || !error_.empty()) return;
    Guard([&] {
      renderer_.Render(data, camera_id_, frame_);
      writer_.Write(frame_);
    });
  }
  // Why the video stopped, if it did: a video fault never ends the episode.
  const std::string& error() const { return error_; }

 private:
  VideoWriter& writer_;
  sim::Renderer& renderer_;
  int camera_id_;
  template <typename Fn>
  void Guard(Fn&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      error_ = e.what();
    }
  }

  bool observed_;
  std::vector<std::uint8_t> frame_;
  std::string error_;
};

double Median(std::vector<double> v) {
  if (v.empty()) return 0;
  std::sort(v.begin(), v.end());
  return v.size() % 2 ? v[v.size() / 2] : 0.5 * (v[v.size() / 2 - 1] + v[v.size() / 2]);
}

std::string ChooseTask(const Workspace& ws, const std::string& embodiment,
                       const std::string& requested, const manifest::Manifest* skill) {
  if (!requested.empty()) return requested;
  if (skill != nullptr) {
    for (const auto& t : skill->evaluated_tasks) {
      if (fs::is_regular_file(ws.scenes_dir() / embodiment / t / "task.yaml")) return t;
    }
  }
  for (const auto& entry : sim::BuiltinTasks()) {
    if (entry.embodiment == embodiment) return std::string(entry.name);
  }
  Fail("--task", "embodiment '" + embodiment + "' has no task yet", "an embodiment with a task");
}

}  // namespace

int RunCommand(const Workspace& ws, const RunOptions& options, std::ostream& out,
               std::ostream& err) {
  if (options.episodes < 1) Fail("--episodes", "at least one episode", ">= 1");
  // 1. The skill, if any, and its embodiment.
  std::optional<manifest::LoadedManifest> skill;
  std::string embodiment = options.embodiment;
  if (!options.skill.empty()) {
    manifest::ManifestContext context;
    context.suite_ids = manifest::SuiteIds(ws.suites_dir());
    skill = manifest::LoadManifest(ws.ResolveSkill(options.skill), context);
    if (embodiment.empty()) {
      for (const auto& tag : skill->manifest.embodiment_tags) {
        if (fs::is_regular_file(ws.scenes_dir() / tag / "robot.yaml")) {
          embodiment = tag;
          break;
        }
      }
    }
  }
  if (embodiment.empty()) {
    Fail("--embodiment", "no embodiment to run on",
         "--skill S, or --embodiment E (one of " +
             manifest::JoinChoices(manifest::CanonicalEmbodiments()) + ")");
  }
  const std::string task_name =
      ChooseTask(ws, embodiment, options.task, skill ? &skill->manifest : nullptr);
  const sim::TaskEntry& task_entry = sim::FindTask(embodiment, task_name);
  const sim::TaskSpec spec =
      sim::LoadTaskSpec(ws.scenes_dir() / embodiment / task_name / "task.yaml");
  const manifest::LoadedRobot robot = manifest::LoadRobot(spec.robot_file);

  // 2. The scene, checked against the skill before any control is applied.
  const sim::ModelPtr model = sim::LoadModel(spec.scene_xml, ws.scenes_dir() / embodiment);
  const manifest::SceneSurface surface = sim::ExtractSurface(*model, spec.scene_xml.string());
  std::optional<manifest::CompatibilityReport> report;
  if (skill) {
    report = manifest::CheckCompatibility(skill->manifest, robot.robot, surface,
                                          {options.width, options.height});
    if (!report->ok()) {
      err << "rsim run: " << skill->manifest.name << " does not fit " << embodiment << ":\n";
      for (const manifest::Check* c : report->failures()) {
        err << "  FAIL " << c->subject << ": " << c->what << "; expected " << c->expected
            << "; found " << c->found << '\n';
      }
      return kExitMismatch;
    }
  } else {
    for (const auto& check : manifest::VerifyRobotAgainstScene(robot.robot, surface)) {
      if (!check.passed) {
        err << "rsim run: robot file does not describe the scene: " << check.what << "; expected "
            << check.expected << "; found " << check.found << '\n';
        return kExitMismatch;
      }
    }
  }
  const sim::ActionMap actions = report
                                     ? sim::ActionMap::Build(*model, robot.robot, report->actuators)
                                     : sim::ActionMap::BuildAll(*model, robot.robot);

  // 3. The policy: a registered one, or the skill's own.
  if (options.policy.empty()) {
    if (!skill) Fail("--policy", "a run without a skill needs a policy", "--policy NAME");
    const auto& m = skill->manifest;
    const bool runnable = m.runtime == "onnx" && !skill->local_weights.empty();
    if (!runnable) {
      err << "rsim run: cannot run " << m.name << "'s own policy: its weights ("
          << m.weights_uri.value_or("none") << ", runtime " << m.runtime
          << ") are not an ONNX file inside the skill folder, and rsim runs only in-process ONNX "
             "exports (runtime: onnx, weights_uri: local://...).\n"
          << "  Run a registered policy instead, e.g. --policy scripted (or hold, random, zero).\n";
      return kExitBadInput;
    }
    err << "rsim run: ONNX policies are not available in this build yet; use --policy scripted\n";
    return kExitBadInput;
  }
  const policies::PolicyEntry& policy_entry = policies::FindPolicy(options.policy, task_name);
  const policies::PolicyContext policy_context{*model, spec, actions};
  std::unique_ptr<policies::Policy> policy = policy_entry.create(policy_context);

  // 4. Cameras: the skill's required ones (observations) and the video camera.
  std::vector<CameraFrames::Camera> cameras;
  int width = options.width.value_or(0), height = options.height.value_or(0);
  if (report) {
    for (const auto& binding : report->sensors) {
      const manifest::CameraDescription* cam = robot.robot.FindCamera(binding.camera);
      cameras.push_back({mj_name2id(model.get(), mjOBJ_CAMERA, cam->mjcf_name().c_str()),
                         binding.vla_feature_key});
      width = std::max<int>(width, static_cast<int>(binding.width));
      height = std::max<int>(height, static_cast<int>(binding.height));
    }
  }
  int video_camera = cameras.empty() ? -1 : cameras.front().id;
  if (!options.video.empty() && video_camera < 0) {
    if (robot.robot.cameras.empty())
      Fail("--video", "the robot has no camera to film", "a robot camera");
    const auto& cam = robot.robot.cameras.front();
    video_camera = mj_name2id(model.get(), mjOBJ_CAMERA, cam.mjcf_name().c_str());
    if (width == 0) width = static_cast<int>(cam.width);
    if (height == 0) height = static_cast<int>(cam.height);
  }
  const sim::RendererChoice choice = options.renderer == "gpu"   ? sim::RendererChoice::kGpu
                                     : options.renderer == "cpu" ? sim::RendererChoice::kCpu
                                                                 : sim::RendererChoice::kAuto;
  std::unique_ptr<CameraFrames> frames;
  if (!cameras.empty() || video_camera >= 0) {
    frames =
        std::make_unique<CameraFrames>(*model, choice, sim::RenderOptions{width, height}, cameras);
  }
  std::unique_ptr<VideoWriter> video;
  std::unique_ptr<VideoRecorder> recorder;
  if (!options.video.empty()) {
    video = std::make_unique<VideoWriter>();
    video->Open(options.video, width, height, spec.control_hz);
    recorder =
        std::make_unique<VideoRecorder>(*video, frames->renderer(), video_camera, !cameras.empty());
  }

  // 5. Episodes.
  ChunkExecution chunks;
  if (skill) {
    chunks.chunk_size = static_cast<int>(skill->manifest.chunk_size);
    chunks.n_action_steps = static_cast<int>(skill->manifest.n_action_steps.value_or(0));
  }
  const int substeps = spec.Substeps(*model);
  const std::unique_ptr<sim::Task> task = task_entry.create(spec, *model);
  EpisodeRunner runner(
      *model, *task, actions, *policy, cameras.empty() ? nullptr : frames.get(),
      {.max_steps = static_cast<int>(spec.episode_steps), .substeps = substeps, .chunks = chunks});

  // The first seed: --seed, else the base seed of the suite for this task, else 1000 (ACT's).
  std::uint64_t first_seed = 1000;
  for (const auto& suite : manifest::LoadSuites(ws.suites_dir())) {
    if (suite.suite.embodiment == embodiment &&
        std::count(suite.suite.tasks.begin(), suite.suite.tasks.end(), task_name)) {
      first_seed = static_cast<std::uint64_t>(suite.suite.base_seed);
      break;
    }
  }
  if (options.seed) first_seed = *options.seed;

  const std::string who = skill ? skill->manifest.name : embodiment;
  out << "rsim run: " << who << " on " << embodiment << "/" << task_name << ", policy "
      << policy_entry.name << ", " << options.episodes << " episode(s) from seed " << first_seed
      << ", " << spec.episode_steps << " steps at " << spec.control_hz << " Hz";
  if (frames) out << ", renderer " << frames->context().gl_renderer();
  out << '\n';

  std::vector<EpisodeResult> results;
  int successes = 0;
  for (int i = 0; i < options.episodes; ++i) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    EpisodeResult r = runner.Run(seed, recorder.get());
    successes += r.success ? 1 : 0;
    const double steps = std::max(1, r.steps);
    out << "episode " << std::setw(3) << i + 1 << "/" << options.episodes << "  seed " << seed
        << "  " << (r.success ? "success" : "failure") << "  max reward " << r.max_reward
        << "  steps " << r.steps << "  " << OutcomeName(r.outcome) << std::fixed
        << std::setprecision(2) << "  ms/step physics " << r.total.physics_ms / steps << " render "
        << r.total.render_ms / steps << " policy " << r.total.policy_ms / steps
        << std::defaultfloat;
    if (r.clamped_values > 0) out << "  clamped " << r.clamped_values;
    if (!r.detail.empty()) out << "  (" << r.detail << ")";
    out << '\n';
    results.push_back(std::move(r));
  }
  if (video) video->Close();

  const Interval wilson = WilsonInterval(successes, options.episodes);
  double physics = 0, render = 0, policy_ms = 0, max_reward = 0;
  std::int64_t total_steps = 0;
  std::vector<double> calls;
  for (const auto& r : results) {
    physics += r.total.physics_ms;
    render += r.total.render_ms;
    policy_ms += r.total.policy_ms;
    total_steps += r.steps;
    max_reward += r.max_reward;
    calls.insert(calls.end(), r.policy_call_ms.begin(), r.policy_call_ms.end());
  }
  const double per_step = 1.0 / static_cast<double>(std::max<std::int64_t>(1, total_steps));
  out << std::fixed << std::setprecision(1) << "success " << successes << "/" << options.episodes
      << " = " << 100.0 * successes / options.episodes << "% (95% Wilson " << 100 * wilson.low
      << "-" << 100 * wilson.high << "%), avg max reward " << std::setprecision(2)
      << max_reward / options.episodes << ", ms per control step: physics " << physics * per_step
      << ", render " << render * per_step << ", policy " << policy_ms * per_step
      << std::defaultfloat << '\n';
  if (recorder && !recorder->error().empty())
    err << "rsim run: video stopped: " << recorder->error() << '\n';
  if (video)
    out << "video: " << options.video << " (" << video->frames() << " frames, " << video->codec()
        << ")\n";

  if (!options.json.empty()) {
    nlohmann::json j;
    j["rsim_version"] = RSIM_VERSION;
    j["git_revision"] = RSIM_GIT_REVISION;
    j["mujoco_version"] = sim::MujocoVersion();
    j["gl_renderer"] = frames ? frames->context().gl_renderer() : "none (no camera rendered)";
    j["command"] = options.command_line;
    j["skill"] = skill ? nlohmann::json(skill->manifest.name) : nlohmann::json(nullptr);
    j["embodiment"] = embodiment;
    j["task"] = task_name;
    j["policy"] = policy_entry.name;
    j["control_hz"] = spec.control_hz;
    j["max_steps"] = spec.episode_steps;
    j["episodes"] = nlohmann::json::array();
    for (const auto& r : results) {
      j["episodes"].push_back({{"seed", r.seed},
                               {"outcome", OutcomeName(r.outcome)},
                               {"success", r.success},
                               {"success_at_end", r.success_at_end},
                               {"max_reward", r.max_reward},
                               {"sum_reward", r.sum_reward},
                               {"steps", r.steps},
                               {"policy_calls", r.policy_calls},
                               {"clamped_values", r.clamped_values},
                               {"detail", r.detail},
                               {"timings_ms",
                                {{"physics", r.total.physics_ms},
                                 {"render", r.total.render_ms},
                                 {"policy", r.total.policy_ms}}}});
    }
    j["summary"] = {{"episodes", options.episodes},
                    {"successes", successes},
                    {"success_rate", static_cast<double>(successes) / options.episodes},
                    {"wilson_95", {wilson.low, wilson.high}},
                    {"avg_max_reward", max_reward / options.episodes},
                    {"ms_per_step",
                     {{"physics", physics * per_step},
                      {"render", render * per_step},
                      {"policy", policy_ms * per_step}}},
                    {"policy_call_ms_p50", Median(calls)}};
    std::ofstream file(options.json);
    file << j.dump(2) << '\n';
    if (!file) throw Error("cannot write " + options.json);
  }
  return kExitOk;
}

}  // namespace rsim::eval
