#include "eval/bench_peers.h"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "core/error.h"
#include "core/strings.h"
#include "eval/session.h"
#include "nn/executor.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim::eval::bench {

using nlohmann::json;

namespace {

namespace fs = std::filesystem;

// One model of a comparison: its file and a sample file per input.
struct OnnxModelSpec {
  std::string name;
  fs::path model;
  std::vector<std::pair<std::string, fs::path>> inputs;
  int calls = 0;  // per repeat, per runtime
};

// Peak resident memory (MiB) of a fresh `rsim policy run` of the model: before loading, loaded,
// after a few calls; empty when it printed none.
nlohmann::json RsimMemory(const OnnxModelSpec& spec) {
  std::string command = ShellQuote(fs::read_symlink("/proc/self/exe").string()) + " policy run " +
                        ShellQuote(spec.model.string()) + " --repeat 3 --input";
  for (const auto& [name, file] : spec.inputs)
    command += " " + ShellQuote(name + "=" + file.string());
  const std::string output = CommandOutput(command + " 2>/dev/null");
  const std::string marker = "memory    peak resident ";
  const std::size_t at = output.find(marker);
  if (at == std::string::npos) return nullptr;
  std::istringstream line(output.substr(at + marker.size()));
  double before = 0, loaded = 0, after = 0;
  std::string skip;
  line >> before >> skip >> skip >> skip >> loaded >> skip >> skip >> after;
  if (!line) return nullptr;
  return {{"before_load", before}, {"after_load", loaded}, {"after_calls", after}};
}

// The memory a load and a call add: after_load - before_load, after_calls - after_load.
nlohmann::json MemoryDeltas(const nlohmann::json& peak) {
  if (!peak.is_object() || !peak.contains("after_calls")) return nullptr;
  const double before = peak["before_load"], loaded = peak["after_load"],
               after = peak["after_calls"];
  return {{"load_mib", loaded - before}, {"call_mib", after - loaded}, {"peak_mib", peak}};
}

// rsim's executor against ONNX Runtime on one model, both one thread, paired repeats that
// alternate which side runs first; plus each side's memory. `ratio` stays null (with the reason
// in `note`) when the model, its inputs or onnxruntime are missing.
OnnxComparison CompareOnnxModel(const Workspace& ws, const OnnxModelSpec& spec,
                                const PeerPython& peer_python, int repeats, std::ostream& out) {
  OnnxComparison result;
  if (!fs::exists(spec.model)) {
    result.note = spec.model.string() + " does not exist: not measured";
    return result;
  }
  for (const auto& [name, file] : spec.inputs) {
    if (!fs::exists(file)) {
      result.note = file.string() + " does not exist: not measured";
      return result;
    }
  }
  const std::string& python = peer_python.python;
  const std::string& version = peer_python.version;
  if (version.empty()) {
    result.note = python +
                  " cannot import onnxruntime: not measured (bash scripts/peers/setup_venv.sh"
                  " installs the pinned one into .venv-peers; or pass --peer-python)";
    return result;
  }

  const nn::Model model = nn::Model::Load(spec.model);
  nn::Executor executor(model);
  std::vector<nn::Tensor> tensors;
  tensors.reserve(spec.inputs.size());  // `bound` points into it
  std::vector<const nn::Tensor*> bound(executor.inputs().size(), nullptr);
  const fs::path script = ws.root / "scripts/peers/onnxruntime_latency.py";
  std::string peer = ShellQuote(python) + " " + ShellQuote(script.string()) + " " +
                     ShellQuote(spec.model.string());
  for (const auto& [name, file] : spec.inputs) {
    const auto slot = executor.FindInput(name);
    if (!slot) throw Error("bench: " + spec.model.string() + " has no input '" + name + "'");
    tensors.push_back(nn::ReadNpy(file));
    bound[*slot] = &tensors.back();
    peer += " --input " + ShellQuote(name + "=" + file.string());
  }
  if (std::find(bound.begin(), bound.end(), nullptr) != bound.end()) {
    throw Error("bench: " + spec.model.string() + " takes inputs the comparison does not give");
  }
  peer += " --calls " + std::to_string(spec.calls) + " --threads 1";

  auto time_rsim = [&] {
    for (int i = 0; i < 3; ++i) executor.Run(bound);  // warm-up, as the peer does
    std::vector<double> ms;
    for (int c = 0; c < spec.calls; ++c) {
      const auto start = Clock::now();
      executor.Run(bound);
      ms.push_back(1000.0 * SecondsSince(start));
    }
    return Median(ms);
  };
  nlohmann::json peer_memory = nullptr;
  auto time_peer = [&] {
    const json report = json::parse(CommandOutput(peer + " 2>/dev/null"), nullptr, false);
    if (report.is_discarded() || !report.contains("ms") || report["ms"].empty()) {
      throw Error("bench: the onnxruntime peer printed no timings; run it by hand to see why: " +
                  peer);
    }
    if (peer_memory.is_null()) peer_memory = report.value("peak_rss_mib", json(nullptr));
    return Median(report["ms"].get<std::vector<double>>());
  };
  std::vector<double> rsim_ms, peer_ms, ratios;
  for (int r = 0; r < repeats; ++r) {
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
    out << "  onnx " << spec.name << " repeat " << r + 1 << "/" << repeats << ": rsim " << a
        << " ms/call, onnxruntime " << b << " ms/call\n";
  }
  result.ratio = Median(ratios);
  result.note = "ms per call of " + spec.name + " (" + spec.model.filename().string() +
                ") on its sample input, rsim's executor (kernel path " +
                std::string(nn::KernelPathName(nn::ActiveKernelPath())) + ") over onnxruntime " +
                version +
                " (CPU provider, default graph optimisations), both 1 thread; per repeat the "
                "median of " +
                std::to_string(spec.calls) + " calls each; lower is better";
  result.raw = {{"model", spec.model.string()},
                {"threads", 1},
                {"kernel_path", nn::KernelPathName(nn::ActiveKernelPath())},
                {"calls_per_repeat", spec.calls},
                {"rsim_ms_per_call", rsim_ms},
                {"onnxruntime_ms_per_call", peer_ms},
                {"ratios", ratios},
                {"rsim_median_ms", Median(rsim_ms)},
                {"onnxruntime_median_ms", Median(peer_ms)},
                {"rsim_memory", MemoryDeltas(RsimMemory(spec))},
                {"onnxruntime_memory", MemoryDeltas(peer_memory)},
                {"onnxruntime_version", version},
                {"python", python}};
  return result;
}

}  // namespace

OnnxComparison CompareOnnx(const Workspace& ws, const std::string& peer_python_flag,
                           const Sizes& sizes, std::ostream& out) {
  const fs::path skill = ws.root / "rskills" / "act-aloha";
  OnnxModelSpec spec{"act_aloha",
                     skill / "act.onnx",
                     {{"observation.state", skill / "test_io" / "observation.state.npy"},
                      {"observation.images.top", skill / "test_io" / "observation.images.top.npy"}},
                     sizes.onnx_calls};
  return CompareOnnxModel(ws, spec, FindPeerPython(ws, peer_python_flag, "onnxruntime"),
                          sizes.repeats, out);
}

std::vector<std::pair<std::string, OnnxComparison>> CompareOnnxModelSet(
    const Workspace& ws, const std::string& peer_python_flag, const Sizes& sizes,
    std::ostream& out) {
  const fs::path dir = ws.root / kBenchmarkModelsDir;
  const fs::path index = dir / "models.json";
  std::vector<std::pair<std::string, OnnxComparison>> results;
  if (!fs::exists(index)) {
    out << "  onnx model set: " << index.string()
        << " does not exist: not measured (.venv-lerobot/bin/python "
           "tests/benchmark/make_models.py makes it)\n";
    return results;
  }
  std::ifstream in(index);
  const json set = json::parse(in, nullptr, false);
  if (set.is_discarded() || !set.contains("models") || !set["models"].is_array()) {
    throw Error(index.string() +
                ": not a model set (expected {\"models\": [...]}, as "
                "tests/benchmark/make_models.py writes); remake it");
  }
  const PeerPython peer_python = FindPeerPython(ws, peer_python_flag, "onnxruntime");
  for (const json& entry : set["models"]) {
    OnnxModelSpec spec;
    spec.name = entry.value("name", "");
    spec.model = dir / entry.value("model", "");
    spec.calls = std::max(3, entry.value("calls", 10) * sizes.onnx_calls / 50);
    const json inputs = entry.value("inputs", json::object());
    for (const auto& [name, file] : inputs.items()) {
      spec.inputs.emplace_back(name, dir / file.get<std::string>());
    }
    OnnxComparison c = CompareOnnxModel(ws, spec, peer_python, sizes.repeats, out);
    c.raw["made_by"] = entry.value("made_by", "");
    results.emplace_back(spec.name, std::move(c));
  }
  return results;
}

GymAlohaComparison CompareGymAloha(const Workspace& ws, const std::string& peer_python_flag,
                                   const Sizes& sizes, std::ostream& out) {
  GymAlohaComparison result;
  const PeerPython peer_python = FindPeerPython(ws, peer_python_flag, "gym-aloha");
  if (peer_python.version.empty()) {
    result.note = peer_python.python +
                  " cannot import gym-aloha: not measured (bash scripts/peers/setup_venv.sh "
                  "installs the pinned one into .venv-peers; or pass --peer-python)";
    return result;
  }
  const std::string peer = ShellQuote(peer_python.python) + " " +
                           ShellQuote((ws.root / "scripts/peers/gym_aloha_episodes.py").string()) +
                           " --episodes " + std::to_string(sizes.peer_episodes) + " --steps " +
                           std::to_string(sizes.peer_steps);

  // The three rsim sides: act-aloha's observation and gym-aloha's camera on rsim's scene, and
  // gym-aloha's camera on gym-aloha's scene rendered as dm_control renders it.
  auto open = [&](const std::string& task, int width, int height, bool as_dm_control) {
    SessionOptions so;
    so.skill = "act-aloha";
    so.task = task;
    so.policy = "hold";
    so.width = width;
    so.height = height;
    so.shadows = as_dm_control;               // the scene's one shadow-casting light
    so.msaa_samples = as_dm_control ? 4 : 0;  // its <quality offsamples="4"/>
    so.max_steps = sizes.peer_steps;
    return Session::Open(ws, so);
  };
  const std::unique_ptr<Session> users = open("transfer_cube", 128, 96, false);
  const std::unique_ptr<Session> equal = open("transfer_cube", 640, 480, false);
  const std::unique_ptr<Session> same = open("transfer_cube_gym_aloha", 640, 480, true);
  Worker users_worker(*users), equal_worker(*equal), same_worker(*same);
  std::string fault;
  auto episodes_per_s = [&](Worker& worker, std::uint64_t seed0) {
    const auto start = Clock::now();
    for (int e = 0; e < sizes.peer_episodes; ++e) {
      const EpisodeResult r = worker.Run(seed0 + static_cast<std::uint64_t>(e));
      if (r.outcome != Outcome::kCompleted && fault.empty()) {
        fault = std::string(OutcomeName(r.outcome)) + ": " + r.detail;
      }
    }
    return sizes.peer_episodes / SecondsSince(start);
  };
  episodes_per_s(users_worker, 0);  // warm-up: contexts, buffers, caches
  episodes_per_s(equal_worker, 0);
  episodes_per_s(same_worker, 1000);  // gym-aloha's seeds: NumPy's RandomState takes 32 bits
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
  std::vector<double> rsim_eps, equal_eps, same_eps, peer_eps, ratios, equal_ratios, same_ratios;
  for (int r = 0; r < sizes.peer_repeats; ++r) {
    double a = 0, b = 0, c = 0, g = 0;
    if (r % 2 == 0) {
      a = episodes_per_s(users_worker, 0);
      b = episodes_per_s(equal_worker, 0);
      c = episodes_per_s(same_worker, 1000);
      g = peer_episodes_per_s();
    } else {
      g = peer_episodes_per_s();
      c = episodes_per_s(same_worker, 1000);
      b = episodes_per_s(equal_worker, 0);
      a = episodes_per_s(users_worker, 0);
    }
    rsim_eps.push_back(a);
    equal_eps.push_back(b);
    same_eps.push_back(c);
    peer_eps.push_back(g);
    ratios.push_back(a / g);
    equal_ratios.push_back(b / g);
    same_ratios.push_back(c / g);
    out << "  gym-aloha repeat " << r + 1 << "/" << sizes.peer_repeats << ": rsim " << a
        << " episodes/s (128x96), " << b << " (640x480), " << c
        << " (gym-aloha's scene, 640x480, MSAA 4, shadows); gym-aloha " << g << " episodes/s\n";
  }
  if (!fault.empty()) throw Error("bench: an rsim episode did not complete: " + fault);
  result.ratio = Median(ratios);
  result.equal_cameras_ratio = Median(equal_ratios);
  result.same_scene_ratio = Median(same_ratios);
  result.note = "episodes/s of transfer_cube (" + std::to_string(sizes.peer_steps) +
                " control steps, hold policy) in rsim as `rsim run --skill act-aloha` observes "
                "(top camera at 128x96) over gym-aloha " +
                peer_python.version +
                " as LeRobot runs it (obs_type pixels_agent_pos, top at 640x480, a LeRobot-style "
                "loop in Python); higher is better";
  result.raw = {{"steps_per_episode", sizes.peer_steps},
                {"episodes_per_repeat", sizes.peer_episodes},
                {"rsim_episodes_per_s", rsim_eps},
                {"rsim_equal_cameras_episodes_per_s", equal_eps},
                {"rsim_same_scene_episodes_per_s", same_eps},
                {"gym_aloha_episodes_per_s", peer_eps},
                {"rsim_median_episodes_per_s", Median(rsim_eps)},
                {"rsim_equal_cameras_median_episodes_per_s", Median(equal_eps)},
                {"rsim_same_scene_median_episodes_per_s", Median(same_eps)},
                {"gym_aloha_median_episodes_per_s", Median(peer_eps)},
                {"peer", peer_report.is_object() ? peer_report.value("versions", json()) : json()},
                {"mujoco_gl", peer_report.is_object() ? peer_report.value("mujoco_gl", "") : ""},
                {"python", peer_python.python}};
  return result;
}

}  // namespace rsim::eval::bench
