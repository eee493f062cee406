#include "eval/bench_command.h"

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <functional>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "eval/build_info.h"
#include "eval/command.h"
#include "eval/results.h"
#include "eval/session.h"
#include "nn/executor.h"
#include "nn/model.h"
#include "nn/npy.h"
#include "sim/egl_context.h"
#include "sim/mujoco_errors.h"
#include "sim/mujoco_ptr.h"
#include "sim/renderer.h"

namespace rsim::eval {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

double SecondsSince(Clock::time_point start) {
  return std::chrono::duration<double>(Clock::now() - start).count();
}

double Median(std::vector<double> values) {
  if (values.empty()) return 0;
  std::sort(values.begin(), values.end());
  const std::size_t n = values.size();
  return n % 2 == 1 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
}

}  // namespace

double RelativeSpread(const std::vector<double>& values) {
  if (values.size() < 2) return 0;
  const double median = Median(values);
  if (median == 0) return 0;
  const auto [low, high] = std::minmax_element(values.begin(), values.end());
  return (*high - *low) / median;
}

HostNoise MeasureHostNoise(const std::vector<double>& bare_1_thread,
                           const std::vector<double>& bare_2_threads,
                           const std::vector<double>& bare_render) {
  return {RelativeSpread(bare_1_thread), RelativeSpread(bare_2_threads),
          RelativeSpread(bare_render)};
}

bool HostWasBusy(const HostNoise& noise) {
  return noise.bare_1_thread > kBusyHostSpread || noise.bare_2_threads > kBusyHostSpread;
}

namespace {

// Sizes of one run: --quick fits in well under 5 minutes on a 2-core machine.
struct Plan {
  int repeats = 0;
  int episodes = 0;       // per repeat, per worker
  int frames = 0;         // per repeat, per renderer
  int onnx_calls = 0;     // per repeat, per runtime
  int peer_repeats = 0;   // gym-aloha: its episodes take a minute each on 2 cores
  int peer_steps = 0;     // control steps per gym-aloha episode (and per rsim one beside it)
  int peer_episodes = 0;  // per repeat, per side
};

// A command's whole standard output ("" if it could not run). Only rsim's own commands (git, the
// peer scripts) with shell-quoted paths pass through here, never text from a manifest.
std::string CommandOutput(const std::string& command) {
  std::string output;
  if (FILE* pipe = popen(command.c_str(), "r")) {
    std::array<char, 4096> buffer{};
    for (std::size_t n; (n = std::fread(buffer.data(), 1, buffer.size(), pipe)) > 0;) {
      output.append(buffer.data(), n);
    }
    pclose(pipe);
  }
  return output;
}

// The first line of a command's output, or "" (git revision, dirty state).
std::string FirstLine(const std::string& command) {
  std::string line = CommandOutput(command);
  line = line.substr(0, line.find('\n'));
  while (!line.empty() && line.back() == '\r') line.pop_back();
  return line;
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) quoted += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return quoted + "'";
}

json Machine() {
  json machine;
  std::string cpu = "unknown";
  std::ifstream cpuinfo("/proc/cpuinfo");
  for (std::string line; std::getline(cpuinfo, line);) {
    if (line.rfind("model name", 0) == 0) {
      const auto colon = line.find(':');
      if (colon != std::string::npos) cpu = line.substr(line.find_first_not_of(" \t", colon + 1));
      break;
    }
  }
  machine["cpu_model"] = cpu;
  machine["logical_cores"] = std::thread::hardware_concurrency();
  std::ifstream loadavg("/proc/loadavg");
  std::string load;
  std::getline(loadavg, load);
  machine["loadavg_at_start"] = load;
  return machine;
}

json Revision(const Workspace& ws) {
  const std::string git = "git -C " + ShellQuote(ws.root.string()) + " ";
  std::string head = FirstLine(git + "rev-parse --short=12 HEAD 2>/dev/null");
  if (head.empty()) head = BuildRevision();
  const bool dirty =
      !FirstLine(git + "status --porcelain --untracked-files=no 2>/dev/null").empty();
  return {{"git_revision", head}, {"dirty", dirty}, {"built_from", BuildRevision()}};
}

// --- Physics -------------------------------------------------------------------------------

// A bare MuJoCo episode loop on the shared model: the task's reset (same initial state as rsim's
// episode with that seed), then steps x substeps mj_step with ctrl left at the reset's value.
class BareStepper {
 public:
  BareStepper(const Session& session)
      : model_(session.model()),
        task_(session.task().create(session.spec(), session.model())),
        data_(mj_makeData(&model_)),
        steps_(session.rollout().max_steps),
        substeps_(session.rollout().substeps) {}

  // Returns the physics steps taken.
  std::int64_t Run(std::uint64_t seed) {
    mjData* d = data_.get();
    task_->Reset(model_, *d, seed);
    for (int step = 0; step < steps_; ++step) {
      for (int s = 0; s < substeps_; ++s) mj_step(&model_, d);
    }
    return static_cast<std::int64_t>(steps_) * substeps_;
  }

 private:
  const mjModel& model_;
  std::unique_ptr<sim::Task> task_;
  sim::DataPtr data_;
  int steps_;
  int substeps_;
};

// Physics steps of rsim episodes (the runner's control steps times substeps).
std::int64_t RunRsim(Worker& worker, std::uint64_t seed, int substeps, std::string* fault) {
  const EpisodeResult r = worker.Run(seed);
  if (r.outcome != Outcome::kCompleted && fault->empty()) {
    *fault = std::string(OutcomeName(r.outcome)) + ": " + r.detail;
  }
  return static_cast<std::int64_t>(r.steps) * substeps;
}

// Physics steps per second of `threads` loops in parallel, each running `episodes` episodes
// through `run(thread, seed)`.
double Throughput(int threads, int episodes,
                  const std::function<std::int64_t(int, std::uint64_t)>& run) {
  std::vector<std::int64_t> steps(static_cast<std::size_t>(threads), 0);
  auto loop = [&](int t) {
    for (int e = 0; e < episodes; ++e) {
      steps[static_cast<std::size_t>(t)] += run(t, static_cast<std::uint64_t>(e));
    }
  };
  const auto start = Clock::now();
  std::vector<std::thread> pool;
  for (int t = 1; t < threads; ++t) pool.emplace_back(loop, t);
  loop(0);
  for (auto& th : pool) th.join();
  const double seconds = SecondsSince(start);
  std::int64_t total = 0;
  for (const auto s : steps) total += s;
  return static_cast<double>(total) / seconds;
}

// --- Rendering -----------------------------------------------------------------------------

// The bare mjr loop: its own scene and GL context on the current EGL context, MSAA, shadows and
// reflections off, mjv_updateScene + mjr_render + mjr_readPixels per frame.
class BareRenderer {
 public:
  BareRenderer(const mjModel& model, int width, int height)
      : model_(model), viewport_{0, 0, width, height} {
    mjv_defaultScene(&scene_);
    mjv_defaultCamera(&camera_);
    mjv_defaultOption(&option_);
    mjr_defaultContext(&context_);
    const sim::ModelPtr copy(mj_copyModel(nullptr, &model));
    if (copy == nullptr) throw Error("bench: could not copy the model");
    copy->vis.quality.offsamples = 0;
    mjv_makeScene(copy.get(), &scene_, 2000);
    mjr_makeContext(copy.get(), &context_, mjFONTSCALE_100);
    scene_.flags[mjRND_SHADOW] = 0;
    scene_.flags[mjRND_REFLECTION] = 0;
    rgb_.resize(static_cast<std::size_t>(width) * static_cast<std::size_t>(height) * 3);
  }
  ~BareRenderer() {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
  }
  BareRenderer(const BareRenderer&) = delete;
  BareRenderer& operator=(const BareRenderer&) = delete;

  void Bind(int camera_id) {
    mjr_setBuffer(mjFB_OFFSCREEN, &context_);
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = camera_id;
  }
  void Frame(mjData& data) {
    mjv_updateScene(&model_, &data, &option_, nullptr, &camera_, mjCAT_ALL, &scene_);
    mjr_render(viewport_, &scene_, &context_);
    mjr_readPixels(rgb_.data(), nullptr, viewport_, &context_);
  }

 private:
  const mjModel& model_;
  mjrRect viewport_;
  mjvScene scene_;
  mjvCamera camera_;
  mjvOption option_;
  mjrContext context_;
  std::vector<std::uint8_t> rgb_;
};

constexpr int kRenderWidth = 640;
constexpr int kRenderHeight = 480;

// --- Peers ---------------------------------------------------------------------------------

// The Python a peer runs under, and the version of the PyPI distribution it needs ("" when none
// imports it): --peer-python, else the first of .venv-peers (scripts/peers/setup_venv.sh),
// .venv-export and python3 that has it.
struct PeerPython {
  std::string python;
  std::string version;
};

PeerPython FindPeerPython(const Workspace& ws, const BenchOptions& options,
                          const std::string& distribution) {
  std::vector<std::string> candidates;
  if (!options.peer_python.empty()) {
    candidates.push_back(options.peer_python);
  } else {
    for (const char* venv : {".venv-peers", ".venv-export"}) {
      const std::filesystem::path python = ws.root / venv / "bin" / "python";
      if (std::filesystem::exists(python)) candidates.push_back(python.string());
    }
    candidates.push_back("python3");
  }
  for (const std::string& python : candidates) {
    const std::string version =
        FirstLine(ShellQuote(python) + " -c " +
                  ShellQuote("from importlib import metadata; print(metadata.version('" +
                             distribution + "'))") +
                  " 2>/dev/null");
    if (!version.empty()) return {python, version};
  }
  return {candidates.front(), ""};
}

// --- ONNX policy call ----------------------------------------------------------------------

// rsim's executor against ONNX Runtime on the in-tree ACT (rskills/act-aloha/act.onnx) and the
// sample input export_act.py wrote beside it, both single-threaded. ONNX Runtime runs in
// scripts/peers/onnxruntime_latency.py under a Python that imports it (the real PyPI package;
// rsim has no C API for it). Per repeat, each side's median ms over plan.onnx_calls calls; the
// two alternate which goes first.
struct OnnxComparison {
  json ratio = nullptr;  // median over repeats of rsim / onnxruntime; null when not measured
  std::string note;
  json raw = json::object();
};

OnnxComparison CompareOnnx(const Workspace& ws, const BenchOptions& options, const Plan& plan,
                           std::ostream& out) {
  namespace fs = std::filesystem;
  OnnxComparison result;
  const fs::path skill = ws.root / "rskills" / "act-aloha";
  const fs::path model_file = skill / "act.onnx";
  const std::vector<std::pair<std::string, fs::path>> inputs = {
      {"observation.state", skill / "test_io" / "observation.state.npy"},
      {"observation.images.top", skill / "test_io" / "observation.images.top.npy"}};
  for (const fs::path& file : {model_file, inputs[0].second, inputs[1].second}) {
    if (!fs::exists(file)) {
      result.note = file.string() + " does not exist: not measured";
      return result;
    }
  }
  const PeerPython peer_python = FindPeerPython(ws, options, "onnxruntime");
  const std::string& python = peer_python.python;
  const std::string& version = peer_python.version;
  if (version.empty()) {
    result.note = python +
                  " cannot import onnxruntime: not measured (bash scripts/peers/setup_venv.sh"
                  " installs the pinned one into .venv-peers; or pass --peer-python)";
    return result;
  }

  const nn::Model model = nn::Model::Load(model_file);
  nn::Executor executor(model);
  std::vector<nn::Tensor> tensors;
  tensors.reserve(inputs.size());  // `bound` points into it
  std::vector<const nn::Tensor*> bound(executor.inputs().size(), nullptr);
  std::string peer = ShellQuote(python) + " " +
                     ShellQuote((ws.root / "scripts/peers/onnxruntime_latency.py").string()) + " " +
                     ShellQuote(model_file.string());
  for (const auto& [name, file] : inputs) {
    const auto slot = executor.FindInput(name);
    if (!slot) throw Error("bench: " + model_file.string() + " has no input '" + name + "'");
    tensors.push_back(nn::ReadNpy(file));
    bound[*slot] = &tensors.back();
    peer += " --input " + ShellQuote(name + "=" + file.string());
  }
  if (std::find(bound.begin(), bound.end(), nullptr) != bound.end()) {
    throw Error("bench: " + model_file.string() + " takes inputs besides state and top camera");
  }
  peer += " --calls " + std::to_string(plan.onnx_calls) + " --threads 1";

  auto time_rsim = [&] {
    for (int i = 0; i < 3; ++i) executor.Run(bound);  // warm-up, as the peer does
    std::vector<double> ms;
    for (int c = 0; c < plan.onnx_calls; ++c) {
      const auto start = Clock::now();
      executor.Run(bound);
      ms.push_back(1000.0 * SecondsSince(start));
    }
    return Median(ms);
  };
  auto time_peer = [&] {
    const json report = json::parse(CommandOutput(peer + " 2>/dev/null"), nullptr, false);
    if (report.is_discarded() || !report.contains("ms") || report["ms"].empty()) {
      throw Error("bench: the onnxruntime peer printed no timings; run it by hand to see why: " +
                  peer);
    }
    return Median(report["ms"].get<std::vector<double>>());
  };
  std::vector<double> rsim_ms, peer_ms, ratios;
  for (int r = 0; r < plan.repeats; ++r) {
    double a = 0, b = 0;
    if (r % 2 == 0) {
      a = time_rsim();
      b = time_peer();
    } else {
      b = time_peer();
      a = time_rsim();
    }
    rsim_ms.push_back(a);
    peer_ms.push_back(b);
    ratios.push_back(a / b);
    out << "  onnx repeat " << r + 1 << "/" << plan.repeats << ": rsim " << a
        << " ms/call, onnxruntime " << b << " ms/call\n";
  }
  result.ratio = Median(ratios);
  result.note =
      "ms per call of rskills/act-aloha/act.onnx on its test_io sample, rsim's executor "
      "over onnxruntime " +
      version +
      " (CPU provider, default graph optimisations), both 1 thread; per repeat the "
      "median of " +
      std::to_string(plan.onnx_calls) + " calls each; lower is better";
  result.raw = {{"model", "rskills/act-aloha/act.onnx"},
                {"threads", 1},
                {"calls_per_repeat", plan.onnx_calls},
                {"rsim_ms_per_call", rsim_ms},
                {"onnxruntime_ms_per_call", peer_ms},
                {"rsim_median_ms", Median(rsim_ms)},
                {"onnxruntime_median_ms", Median(peer_ms)},
                {"onnxruntime_version", version},
                {"python", python}};
  return result;
}

// --- Peer harness: gym-aloha --------------------------------------------------------------

// Episodes per second of the transfer-cube task in rsim and in gym-aloha from PyPI under a
// LeRobot-style loop (scripts/peers/gym_aloha_episodes.py), both holding the first observed
// joint positions so that neither times a network. rsim runs as `rsim run --skill act-aloha`
// observes (the top camera at the 128x96 its model takes) and again with gym-aloha's camera (top
// at 640x480). Both run plan.peer_steps control steps per episode, the reset included.
struct GymAlohaComparison {
  json ratio = nullptr;                // rsim as users run it over gym-aloha; null: not measured
  json equal_cameras_ratio = nullptr;  // rsim rendering gym-aloha's camera over gym-aloha
  std::string note;
  json raw = json::object();
};

GymAlohaComparison CompareGymAloha(const Workspace& ws, const BenchOptions& options,
                                   const Plan& plan, std::ostream& out) {
  GymAlohaComparison result;
  const PeerPython peer_python = FindPeerPython(ws, options, "gym-aloha");
  if (peer_python.version.empty()) {
    result.note = peer_python.python +
                  " cannot import gym-aloha: not measured (bash scripts/peers/setup_venv.sh "
                  "installs the pinned one into .venv-peers; or pass --peer-python)";
    return result;
  }
  const std::string peer = ShellQuote(peer_python.python) + " " +
                           ShellQuote((ws.root / "scripts/peers/gym_aloha_episodes.py").string()) +
                           " --episodes " + std::to_string(plan.peer_episodes) + " --steps " +
                           std::to_string(plan.peer_steps);

  // The two rsim sides: act-aloha's observation, and gym-aloha's camera.
  auto open = [&](int width, int height) {
    SessionOptions so;
    so.skill = "act-aloha";
    so.task = "transfer_cube";
    so.policy = "hold";
    so.width = width;
    so.height = height;
    so.max_steps = plan.peer_steps;
    return Session::Open(ws, so);
  };
  const std::unique_ptr<Session> users = open(128, 96);
  const std::unique_ptr<Session> equal = open(640, 480);
  Worker users_worker(*users), equal_worker(*equal);
  std::string fault;
  auto episodes_per_s = [&](Worker& worker, std::uint64_t seed0) {
    const auto start = Clock::now();
    for (int e = 0; e < plan.peer_episodes; ++e) {
      const EpisodeResult r = worker.Run(seed0 + static_cast<std::uint64_t>(e));
      if (r.outcome != Outcome::kCompleted && fault.empty()) {
        fault = std::string(OutcomeName(r.outcome)) + ": " + r.detail;
      }
    }
    return plan.peer_episodes / SecondsSince(start);
  };
  episodes_per_s(users_worker, 0);  // warm-up: contexts, buffers, caches
  episodes_per_s(equal_worker, 0);
  json peer_report;
  auto peer_episodes_per_s = [&] {
    peer_report = json::parse(CommandOutput(peer + " 2>/dev/null"), nullptr, false);
    if (peer_report.is_discarded() || !peer_report.contains("episode_seconds") ||
        peer_report["episode_seconds"].empty()) {
      throw Error("bench: the gym-aloha peer printed no timings; run it by hand to see why: " +
                  peer);
    }
    double seconds = 0;
    for (const auto& t : peer_report["episode_seconds"]) seconds += t.get<double>();
    return static_cast<double>(peer_report["episode_seconds"].size()) / seconds;
  };
  std::vector<double> rsim_eps, equal_eps, peer_eps, ratios, equal_ratios;
  for (int r = 0; r < plan.peer_repeats; ++r) {
    double a = 0, b = 0, g = 0;
    if (r % 2 == 0) {
      a = episodes_per_s(users_worker, 0);
      b = episodes_per_s(equal_worker, 0);
      g = peer_episodes_per_s();
    } else {
      g = peer_episodes_per_s();
      b = episodes_per_s(equal_worker, 0);
      a = episodes_per_s(users_worker, 0);
    }
    rsim_eps.push_back(a);
    equal_eps.push_back(b);
    peer_eps.push_back(g);
    ratios.push_back(a / g);
    equal_ratios.push_back(b / g);
    out << "  gym-aloha repeat " << r + 1 << "/" << plan.peer_repeats << ": rsim " << a
        << " episodes/s (128x96), " << b << " (640x480); gym-aloha " << g << " episodes/s\n";
  }
  if (!fault.empty()) throw Error("bench: an rsim episode did not complete: " + fault);
  result.ratio = Median(ratios);
  result.equal_cameras_ratio = Median(equal_ratios);
  result.note = "episodes/s of transfer_cube (" + std::to_string(plan.peer_steps) +
                " control steps, hold policy) in rsim as `rsim run --skill act-aloha` observes "
                "(top camera at 128x96) over gym-aloha " +
                peer_python.version +
                " as LeRobot runs it (obs_type pixels_agent_pos, top at 640x480, a LeRobot-style "
                "loop in Python); higher is better";
  result.raw = {{"steps_per_episode", plan.peer_steps},
                {"episodes_per_repeat", plan.peer_episodes},
                {"rsim_episodes_per_s", rsim_eps},
                {"rsim_equal_cameras_episodes_per_s", equal_eps},
                {"gym_aloha_episodes_per_s", peer_eps},
                {"rsim_median_episodes_per_s", Median(rsim_eps)},
                {"rsim_equal_cameras_median_episodes_per_s", Median(equal_eps)},
                {"gym_aloha_median_episodes_per_s", Median(peer_eps)},
                {"peer", peer_report.is_object() ? peer_report.value("versions", json()) : json()},
                {"mujoco_gl", peer_report.is_object() ? peer_report.value("mujoco_gl", "") : ""},
                {"python", peer_python.python}};
  return result;
}

}  // namespace

int BenchCommand(const Workspace& ws, const BenchOptions& options, std::ostream& out,
                 std::ostream& err) {
  const Plan plan = options.quick ? Plan{.repeats = 5,
                                         .episodes = 2,
                                         .frames = 20,
                                         .onnx_calls = 20,
                                         .peer_repeats = 5,
                                         .peer_steps = 50,
                                         .peer_episodes = 1}
                                  : Plan{.repeats = 11,
                                         .episodes = 5,
                                         .frames = 60,
                                         .onnx_calls = 50,
                                         .peer_repeats = 5,
                                         .peer_steps = 400,
                                         .peer_episodes = 1};
  SessionOptions so;
  so.embodiment = "aloha";
  so.task = "transfer_cube";
  so.policy = "hold";
  const std::unique_ptr<Session> session = Session::Open(ws, so);
  const mjModel& model = session->model();
  const int substeps = session->rollout().substeps;
  const std::uint64_t seed0 = 0;
  out << "rsim bench" << (options.quick ? " --quick" : "") << ": aloha/transfer_cube, "
      << session->rollout().max_steps << " control steps x " << substeps << " substeps, "
      << plan.repeats << " repeats\n";

  json report;
  report["schema"] = "rsim-bench/1";
  {
    const std::time_t now = std::time(nullptr);
    char stamp[32];
    std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
    report["date"] = stamp;
  }
  report["command"] = options.command_line;
  report["quick"] = options.quick;
  report["rsim_version"] = RsimVersion();
  report["revision"] = Revision(ws);
  report["mujoco_version"] = sim::MujocoVersion();
  report["machine"] = Machine();
  report["setup"] = {{"embodiment", "aloha"},
                     {"task", "transfer_cube"},
                     {"policy", "hold"},
                     {"timestep", model.opt.timestep},
                     {"substeps", substeps},
                     {"control_steps_per_episode", session->rollout().max_steps},
                     {"repeats", plan.repeats},
                     {"episodes_per_repeat_per_worker", plan.episodes},
                     {"frames_per_repeat", plan.frames},
                     {"render",
                      {{"camera", "top"},
                       {"width", kRenderWidth},
                       {"height", kRenderHeight},
                       {"shadows", false},
                       {"msaa_samples", 0}}}};

  std::string fault;
  // 1 and 2 workers of each kind, built up front (physics only: no EGL context needed).
  std::vector<std::unique_ptr<Worker>> workers;
  std::vector<std::unique_ptr<BareStepper>> bares;
  for (int t = 0; t < 2; ++t) {
    workers.push_back(std::make_unique<Worker>(*session));
    bares.push_back(std::make_unique<BareStepper>(*session));
  }
  auto rsim_run = [&](int t, std::uint64_t e) {
    return RunRsim(*workers[static_cast<std::size_t>(t)], seed0 + e, substeps, &fault);
  };
  auto bare_run = [&](int t, std::uint64_t e) {
    return bares[static_cast<std::size_t>(t)]->Run(seed0 + e);
  };
  // Warm-up: page in the model, the caches and the runners' buffers.
  Throughput(1, 1, rsim_run);
  Throughput(1, 1, bare_run);

  // Rollout vs bare, one thread, interleaved (alternating which goes first).
  std::vector<double> rsim1, bare1, rsim2, bare2, step_ratio, scaling, bare_scaling;
  for (int r = 0; r < plan.repeats; ++r) {
    double a = 0, b = 0;
    if (r % 2 == 0) {
      a = Throughput(1, plan.episodes, rsim_run);
      b = Throughput(1, plan.episodes, bare_run);
    } else {
      b = Throughput(1, plan.episodes, bare_run);
      a = Throughput(1, plan.episodes, rsim_run);
    }
    const double a2 = Throughput(2, plan.episodes, rsim_run);
    const double b2 = Throughput(2, plan.episodes, bare_run);
    rsim1.push_back(a);
    bare1.push_back(b);
    rsim2.push_back(a2);
    bare2.push_back(b2);
    step_ratio.push_back(a / b);
    scaling.push_back(a2 / a);
    bare_scaling.push_back(b2 / b);
    out << "  physics repeat " << r + 1 << "/" << plan.repeats << ": rsim " << a
        << " steps/s, bare " << b << " (1 thread); rsim " << a2 << ", bare " << b2
        << " (2 threads)\n";
  }
  if (!fault.empty()) throw Error("bench: an rsim episode did not complete: " + fault);

  // Rendering: both renderers on one EGL context, same state, same camera.
  std::vector<double> rsim_ms, bare_ms, render_ratio;
  json gl;
  {
    const auto context = sim::EglContext::Create(ParseRendererChoice("auto"));
    gl = {{"renderer", context->gl_renderer()},
          {"vendor", context->gl_vendor()},
          {"version", context->gl_version()},
          {"platform", context->platform()},
          {"is_gpu", context->is_gpu()}};
    const int camera = mj_name2id(&model, mjOBJ_CAMERA, "top");
    if (camera < 0) throw Error("bench: the aloha scene has no camera 'top'");
    sim::Renderer renderer(
        model,
        {.width = kRenderWidth, .height = kRenderHeight, .shadows = false, .msaa_samples = 0});
    BareRenderer bare(model, kRenderWidth, kRenderHeight);
    std::vector<std::uint8_t> rgb(renderer.frame_bytes());
    const sim::DataPtr data(mj_makeData(&model));
    const auto task = session->task().create(session->spec(), model);
    task->Reset(model, *data, seed0);
    for (int s = 0; s < 50; ++s) mj_step(&model, data.get());
    auto time_rsim = [&] {
      const auto start = Clock::now();
      for (int f = 0; f < plan.frames; ++f) renderer.Render(*data, camera, rgb);
      return 1000.0 * SecondsSince(start) / plan.frames;
    };
    auto time_bare = [&] {
      bare.Bind(camera);
      const auto start = Clock::now();
      for (int f = 0; f < plan.frames; ++f) bare.Frame(*data);
      return 1000.0 * SecondsSince(start) / plan.frames;
    };
    for (int f = 0; f < 3; ++f) renderer.Render(*data, camera, rgb);  // warm-up
    bare.Bind(camera);
    for (int f = 0; f < 3; ++f) bare.Frame(*data);
    for (int r = 0; r < plan.repeats; ++r) {
      double a = 0, b = 0;
      if (r % 2 == 0) {
        a = time_rsim();
        b = time_bare();
      } else {
        b = time_bare();
        a = time_rsim();
      }
      rsim_ms.push_back(a);
      bare_ms.push_back(b);
      render_ratio.push_back(a / b);
      out << "  render repeat " << r + 1 << "/" << plan.repeats << ": rsim " << a
          << " ms/frame, bare " << b << " ms/frame\n";
    }
  }
  report["gl"] = gl;

  const OnnxComparison onnx = CompareOnnx(ws, options, plan, out);
  const GymAlohaComparison gym = CompareGymAloha(ws, options, plan, out);

  const double scaling_median = Median(scaling);
  const double bare_scaling_median = Median(bare_scaling);
  report["ratios"] = {
      {"rollout_vs_bare_step", Median(step_ratio)},
      {"render_vs_bare_render", Median(render_ratio)},
      {"scaling_2_workers", scaling_median},
      {"bare_scaling_2_threads", bare_scaling_median},
      {"scaling_vs_bare_scaling", scaling_median / bare_scaling_median},
      {"speedup_vs_gym_aloha", gym.ratio},
      {"speedup_vs_gym_aloha_equal_cameras", gym.equal_cameras_ratio},
      {"onnx_vs_onnxruntime", onnx.ratio},
  };
  report["ratio_notes"] = {
      {"method",
       "each ratio is the median over repeats of the per-repeat (paired) ratio; rsim and bare "
       "alternate which runs first in each repeat"},
      {"rollout_vs_bare_step",
       "physics steps/s of rsim EpisodeRunner episodes (hold policy, no cameras) over a bare "
       "mj_step loop with the same task reset, model and substeps; higher is better"},
      {"render_vs_bare_render",
       "ms/frame of sim::Renderer::Render over a bare mjv_updateScene + mjr_render + "
       "mjr_readPixels loop; lower is better"},
      {"scaling_2_workers",
       "physics-only evaluation throughput of 2 EpisodeRunner workers in 2 threads sharing one "
       "mjModel over 1 worker"},
      {"bare_scaling_2_threads", "the same for two bare mj_step loops over one"},
      {"speedup_vs_gym_aloha", gym.note},
      {"speedup_vs_gym_aloha_equal_cameras",
       "the same, with rsim rendering gym-aloha's camera (top at 640x480) every step"},
      {"onnx_vs_onnxruntime", onnx.note},
  };
  report["targets"] = {{"rollout_vs_bare_step", ">= 0.95"},
                       {"render_vs_bare_render", "<= 1.10"},
                       {"scaling_2_workers", ">= 0.95 * bare_scaling_2_threads"},
                       {"speedup_vs_gym_aloha", ">= 10"},
                       {"onnx_vs_onnxruntime", "<= 1.5"}};
  report["raw"] = {
      {"rollout_steps_per_s", {{"rsim_1_thread", rsim1}, {"bare_1_thread", bare1}}},
      {"scaling_steps_per_s", {{"rsim_2_threads", rsim2}, {"bare_2_threads", bare2}}},
      {"render_ms_per_frame", {{"rsim", rsim_ms}, {"bare", bare_ms}}},
      {"onnx_policy_call", onnx.raw},
      {"gym_aloha_episodes", gym.raw},
      {"medians",
       {{"rsim_1_thread_steps_per_s", Median(rsim1)},
        {"bare_1_thread_steps_per_s", Median(bare1)},
        {"rsim_2_threads_steps_per_s", Median(rsim2)},
        {"bare_2_threads_steps_per_s", Median(bare2)},
        {"rsim_render_ms_per_frame", Median(rsim_ms)},
        {"bare_render_ms_per_frame", Median(bare_ms)}}},
  };

  const HostNoise noise = MeasureHostNoise(bare1, bare2, bare_ms);
  report["host_noise"] = {
      {"bare_1_thread_spread", noise.bare_1_thread},
      {"bare_2_threads_spread", noise.bare_2_threads},
      {"bare_render_spread", noise.bare_render},
      {"busy_above", kBusyHostSpread},
      {"busy", HostWasBusy(noise)},
      {"note",
       "(max - min) / median of each bare loop's repeats; above busy_above for a physics loop "
       "the host was busy, and the physics ratios carry noise of that order"}};

  out << "ratios (median of " << plan.repeats << "): " << report["ratios"].dump() << '\n';
  if (HostWasBusy(noise)) {
    err << "rsim bench: warning: the bare physics loops' own repeats spread by "
        << std::lround(100 * std::max(noise.bare_1_thread, noise.bare_2_threads))
        << " % (quiet runs: under " << std::lround(100 * kBusyHostSpread)
        << " %): the host was busy, so rollout_vs_bare_step and the scaling ratios are noise of "
           "that order; rerun on a quiet machine\n";
  }
  if (!options.json.empty()) {
    WriteJsonAtomically(options.json, report);
    out << "wrote " << options.json << '\n';
  } else {
    err << "rsim bench: no --json FILE given; the report was printed only\n";
    out << report.dump(2) << '\n';
  }
  return 0;
}

namespace {

class BenchCliCommand : public Command {
 public:
  CLI::App* Register(CLI::App& app) override {
    CLI::App* c = app.add_subcommand(
        "bench", "Measure rsim's overheads against bare MuJoCo (physics, rendering, 2 workers)");
    c->add_flag("--quick", options_.quick, "Fewer repeats and episodes (minutes on 2 cores)");
    c->add_option("--json", options_.json, "Write the report as JSON");
    c->add_option("--peer-python", options_.peer_python,
                  "Python for the peers (onnxruntime, gym-aloha); default: the first of "
                  ".venv-peers, .venv-export and python3 that imports each");
    return c;
  }
  int Run(const Workspace& ws, const std::string& command_line, std::ostream& out,
          std::ostream& err) override {
    options_.command_line = command_line;
    return BenchCommand(ws, options_, out, err);
  }

 private:
  BenchOptions options_;
};

}  // namespace

std::unique_ptr<Command> MakeBenchCommand() { return std::make_unique<BenchCliCommand>(); }

}  // namespace rsim::eval
