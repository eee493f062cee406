#include "eval/bench_peers.h"

#include <filesystem>
#include <memory>

#include "core/error.h"
#include "core/strings.h"
#include "eval/session.h"
#include "nn/executor.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim::eval::bench {

using nlohmann::json;

OnnxComparison CompareOnnx(const Workspace& ws, const std::string& peer_python_flag,
                           const Sizes& sizes, std::ostream& out) {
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
  const PeerPython peer_python = FindPeerPython(ws, peer_python_flag, "onnxruntime");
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
  peer += " --calls " + std::to_string(sizes.onnx_calls) + " --threads 1";

  auto time_rsim = [&] {
    for (int i = 0; i < 3; ++i) executor.Run(bound);  // warm-up, as the peer does
    std::vector<double> ms;
    for (int c = 0; c < sizes.onnx_calls; ++c) {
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
  for (int r = 0; r < sizes.repeats; ++r) {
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
    out << "  onnx repeat " << r + 1 << "/" << sizes.repeats << ": rsim " << a
        << " ms/call, onnxruntime " << b << " ms/call\n";
  }
  result.ratio = Median(ratios);
  result.note =
      "ms per call of rskills/act-aloha/act.onnx on its test_io sample, rsim's executor "
      "over onnxruntime " +
      version +
      " (CPU provider, default graph optimisations), both 1 thread; per repeat the "
      "median of " +
      std::to_string(sizes.onnx_calls) + " calls each; lower is better";
  result.raw = {{"model", "rskills/act-aloha/act.onnx"},
                {"threads", 1},
                {"calls_per_repeat", sizes.onnx_calls},
                {"rsim_ms_per_call", rsim_ms},
                {"onnxruntime_ms_per_call", peer_ms},
                {"rsim_median_ms", Median(rsim_ms)},
                {"onnxruntime_median_ms", Median(peer_ms)},
                {"onnxruntime_version", version},
                {"python", python}};
  return result;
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
