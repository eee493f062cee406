#include "eval/run_command.h"

#include <algorithm>
#include <chrono>
#include <cstdlib>
#include <iomanip>
#include <memory>

#include <nlohmann/json.hpp>

#include "eval/cli.h"
#include "eval/command.h"
#include "eval/interrupt.h"
#include "eval/results.h"
#include "eval/rollout.h"
#include "eval/session.h"
#include "eval/video_writer.h"
#include "eval/watchdog.h"
#include "manifest/suite.h"

namespace rsim::eval {
namespace {

// Writes the video camera every control step. When the policy observes that camera, the video
// is the observed frames themselves (no second render); otherwise it renders its own. A video
// fault never ends the episode: it stops the video and is reported.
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
  const std::string& error() const { return error_; }

 private:
  template <typename Fn>
  void Guard(Fn&& fn) {
    try {
      fn();
    } catch (const Error& e) {
      error_ = e.what();
    }
  }

  VideoWriter& writer_;
  sim::Renderer& renderer_;
  int camera_id_;
  bool observed_;
  std::vector<std::uint8_t> frame_;
  std::string error_;
};

// One line per episode: its seed, outcome, reward, steps and ms per step.
void PrintEpisode(std::ostream& out, int i, int episodes, const EpisodeResult& r) {
  const double steps = std::max(1, r.steps);
  out << "episode " << std::setw(3) << i + 1 << "/" << episodes << "  seed " << r.seed << "  "
      << (r.success ? "success" : "failure") << "  max reward " << r.max_reward << "  steps "
      << r.steps << "  " << OutcomeName(r.outcome) << std::fixed << std::setprecision(2)
      << "  ms/step physics " << r.total.physics_ms / steps << " render "
      << r.total.render_ms / steps << " policy " << r.total.policy_ms / steps << std::defaultfloat;
  if (r.clamped_values > 0) out << "  clamped " << r.clamped_values;
  if (!r.detail.empty()) out << "  (" << r.detail << ")";
  out << '\n';
}

void PrintRunSummary(std::ostream& out, const nlohmann::json& summary, std::size_t episodes) {
  const auto& w = summary["success_rate_wilson95"];
  out << std::fixed << std::setprecision(1) << "success " << summary["successes"].get<int>() << "/"
      << episodes << " = " << 100 * summary["success_rate"].get<double>() << "% (95% Wilson "
      << 100 * w[0].get<double>() << "-" << 100 * w[1].get<double>() << "%), avg max reward "
      << std::setprecision(2) << summary["avg_max_reward"].get<double>()
      << ", ms per control step: physics " << summary["step_ms"]["physics"].get<double>()
      << ", render " << summary["step_ms"]["render"].get<double>() << ", policy "
      << summary["step_ms"]["policy"].get<double>() << std::defaultfloat << '\n';
}

// `rsim run --json`: the run's episodes and summary in the results format.
nlohmann::json RunResult(const Session& session, const RunOptions& options,
                         const std::vector<EpisodeRecord>& records, const nlohmann::json& summary,
                         const std::string& gl_renderer, bool partial) {
  nlohmann::json j;
  j["kind"] = "run";
  if (partial) j["partial"] = true;
  j["provenance"] = BaseProvenance(options.command_line);
  j["provenance"]["gl_renderer"] = gl_renderer;
  j["skill"] = session.skill() ? nlohmann::json(session.skill()->manifest.name) : nullptr;
  j["embodiment"] = session.embodiment();
  j["tasks"] = {session.spec().name};
  j["policy"] = session.policy().name;
  j["control_hz"] = session.spec().control_hz;
  j["max_steps"] = session.rollout().max_steps;
  j["latency"] = LatencyToJson(session.rollout().latency);
  j["episodes"] = nlohmann::json::array();
  for (const auto& rec : records) j["episodes"].push_back(EpisodeToJson(rec));
  j["summary"] = summary;
  return j;
}

}  // namespace

// The first seed: --seed, else the base seed of the suite that holds this task, else 1000 (ACT).
std::uint64_t DefaultSeed(const Workspace& ws, const std::string& embodiment,
                          const std::string& task) {
  for (const auto& suite : manifest::LoadSuites(ws.suites_dir(), ws.embodiments().names())) {
    if (suite.suite.embodiment == embodiment &&
        std::count(suite.suite.tasks.begin(), suite.suite.tasks.end(), task)) {
      return static_cast<std::uint64_t>(suite.suite.base_seed);
    }
  }
  return 1000;
}

int RunCommand(const Workspace& ws, const RunOptions& options, std::ostream& out,
               std::ostream& err) {
  if (options.skill.empty() && options.embodiment.empty()) {
    err << "rsim run: give --skill S or --embodiment E\n";
    return kExitBadInput;
  }
  if (options.episodes < 1) {
    err << "rsim run: --episodes must be at least 1\n";
    return kExitBadInput;
  }
  SessionOptions so;
  so.skill = options.skill;
  so.embodiment = options.embodiment;
  so.task = options.task;
  so.policy = options.policy;
  so.policy_mapping = options.policy_mapping;
  so.max_steps = options.max_steps;
  so.width = options.width;
  so.height = options.height;
  so.renderer = options.renderer;
  const std::unique_ptr<Session> session = Session::Open(ws, so);
  const sim::TaskSpec& spec = session->spec();
  const bool video_wanted = !options.video.empty();
  if (video_wanted && session->robot().robot.cameras.empty()) {
    err << "rsim run: --video: the robot has no camera to film\n";
    return kExitBadInput;
  }
  Worker worker(*session, /*need_renderer=*/video_wanted);

  std::unique_ptr<VideoWriter> video;
  std::unique_ptr<VideoRecorder> recorder;
  if (video_wanted) {
    const bool observed = !session->cameras().empty();
    const auto& first = session->robot().robot.cameras.front();
    const int camera = observed
                           ? session->cameras().front().id
                           : mj_name2id(&session->model(), mjOBJ_CAMERA, first.mjcf_name().c_str());
    video = std::make_unique<VideoWriter>();
    video->Open(options.video, session->render().width, session->render().height, spec.control_hz);
    recorder =
        std::make_unique<VideoRecorder>(*video, worker.frames()->renderer(), camera, observed);
  }

  const std::uint64_t first_seed =
      options.seed.value_or(DefaultSeed(ws, session->embodiment(), spec.name));
  const std::string who =
      session->skill() ? session->skill()->manifest.name : session->embodiment();
  out << "rsim run: " << who << " on " << session->embodiment() << "/" << spec.name << ", policy "
      << session->policy().name << ", " << options.episodes << " episode(s) from seed "
      << first_seed << ", " << session->rollout().max_steps << " steps at " << spec.control_hz
      << " Hz";
  if (worker.frames()) out << ", renderer " << worker.frames()->context().gl_renderer();
  out << '\n';

  // SIGINT: the episode in flight stops; the finished ones are reported, marked partial.
  InterruptScope interrupt;
  worker.runner().set_stop(&InterruptScope::flag());
  // A policy call that never returns ends the process, as in `rsim eval` (nothing to journal).
  const double hard_ms = session->rollout().latency.HardLimitMs(false);
  Watchdog watchdog(1, std::chrono::milliseconds(kWatchdogMarginMs),
                    [&err, hard_ms](int, std::chrono::milliseconds running) {
                      err << "rsim run: watchdog: a policy call has not returned after "
                          << running.count() << " ms (hard limit " << hard_ms << " ms + margin "
                          << kWatchdogMarginMs << " ms); stopping with exit code " << kExitWatchdog
                          << '\n'
                          << std::flush;
                      std::_Exit(kExitWatchdog);
                    });
  worker.runner().set_watch(watchdog.slot(0));
  std::vector<EpisodeRecord> records;
  const auto start = std::chrono::steady_clock::now();
  for (int i = 0; i < options.episodes && !InterruptScope::flag(); ++i) {
    const std::uint64_t seed = first_seed + static_cast<std::uint64_t>(i);
    EpisodeRecord rec{spec.name, i, worker.Run(seed, recorder.get())};
    if (rec.result.interrupted) break;
    PrintEpisode(out, i, options.episodes, rec.result);
    records.push_back(std::move(rec));
  }
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (video) video->Close();

  const bool partial = static_cast<int>(records.size()) < options.episodes;
  if (partial) {
    out << "interrupted: " << records.size() << " of " << options.episodes
        << " episodes finished\n";
  }
  const nlohmann::json summary = Aggregate(records, wall_s);
  PrintRunSummary(out, summary, records.size());
  if (recorder && !recorder->error().empty()) {
    err << "rsim run: video stopped: " << recorder->error() << '\n';
  }
  if (video) {
    out << "video: " << options.video << " (" << video->frames() << " frames, " << video->codec()
        << ")\n";
  }
  if (!options.json.empty()) {
    const std::string gl =
        worker.frames() ? worker.frames()->context().gl_renderer() : "none (no camera rendered)";
    WriteJsonAtomically(options.json, RunResult(*session, options, records, summary, gl, partial));
  }
  return partial ? kExitInterrupted : kExitOk;
}

void AddRunFlags(CLI::App& c, RunOptions& o) {
  c.add_option("--skill", o.skill, "Skill name under rskills/, folder or rskill.yaml");
  c.add_option("--embodiment", o.embodiment, "Embodiment (default: the skill's)");
  c.add_option("--task", o.task, "Task (default: the skill's evaluated task)");
  c.add_option("--policy", o.policy,
               "Registered policy instead of the skill's own (scripted, hold, random, zero), or "
               "ws://HOST:PORT for a policy served over openpi's WebSocket protocol");
  AddPolicyMappingOption(c, o.policy_mapping);
  c.add_option("--episodes", o.episodes, "Number of episodes")->capture_default_str();
  c.add_option("--max-steps", o.max_steps, "Control steps per episode (default: the task's)")
      ->check(CLI::PositiveNumber);
  c.add_option("--seed", o.seed, "Seed of the first episode (episode i: seed + i)");
  c.add_option("--video", o.video, "Write an H.264 mp4 of the observed camera");
  c.add_option("--json", o.json, "Write per-episode results and the summary as JSON");
  AddRendererOption(c, o.renderer);
  c.add_option("--width", o.width, "Render width (default: the cameras' own)");
  c.add_option("--height", o.height, "Render height (default: the cameras' own)");
}

}  // namespace rsim::eval
