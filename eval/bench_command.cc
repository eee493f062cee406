#include "eval/bench_command.h"

#include <algorithm>
#include <cmath>
#include <ctime>
#include <memory>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "eval/bench_loops.h"
#include "eval/bench_peers.h"
#include "eval/bench_probe.h"
#include "eval/bench_remote.h"
#include "eval/build_info.h"
#include "eval/command.h"
#include "eval/results.h"
#include "eval/session.h"
#include "nn/kernel_path.h"
#include "sim/mujoco_errors.h"

// `rsim bench`, step 5: the report. Probing (eval/bench_probe.h), the bare loops
// (eval/bench_loops.h), the peers (eval/bench_peers.h) and the served path (eval/bench_remote.h)
// measure; this file runs them in order and writes one JSON report of ratios, notes, targets, raw
// numbers and host noise.

namespace rsim::eval {

using bench::Median;
using nlohmann::json;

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

std::string UtcIsoStamp() {
  const std::time_t now = std::time(nullptr);
  char stamp[32];
  std::strftime(stamp, sizeof(stamp), "%Y-%m-%dT%H:%M:%SZ", std::gmtime(&now));
  return stamp;
}

// Every report's identity: schema, date, command, build, machine.
json Identity(const Workspace& ws, const BenchOptions& options) {
  json report;
  report["schema"] = "rsim-bench/1";
  report["date"] = UtcIsoStamp();
  report["command"] = options.command_line;
  report["quick"] = options.quick;
  report["rsim_version"] = RsimVersion();
  report["revision"] = bench::Revision(ws);
  report["machine"] = bench::Machine();
  return report;
}

// Writes the report to --json, or prints it when none was given.
void Emit(const json& report, const BenchOptions& options, std::ostream& out, std::ostream& err) {
  if (!options.json.empty()) {
    WriteJsonAtomically(options.json, report);
    out << "wrote " << options.json << '\n';
  } else {
    err << "rsim bench: no --json FILE given; the report was printed only\n";
    out << report.dump(2) << '\n';
  }
}

// What was measured and on what: the run's identity and sizes.
json Header(const Workspace& ws, const BenchOptions& options, const Session& session,
            const bench::Sizes& sizes) {
  json report = Identity(ws, options);
  report["mujoco_version"] = sim::MujocoVersion();
  report["setup"] = {{"embodiment", "aloha"},
                     {"task", "transfer_cube"},
                     {"policy", "hold"},
                     {"timestep", session.model().opt.timestep},
                     {"substeps", session.rollout().substeps},
                     {"control_steps_per_episode", session.rollout().max_steps},
                     {"repeats", sizes.repeats},
                     {"episodes_per_repeat_per_worker", sizes.episodes},
                     {"frames_per_repeat", sizes.frames},
                     {"render",
                      {{"camera", "top"},
                       {"width", bench::kRenderWidth},
                       {"height", bench::kRenderHeight},
                       {"shadows", false},
                       {"msaa_samples", 0}}}};
  return report;
}

// The ratios, what each means, and the target each is held to.
void AddRatios(json& report, const bench::PhysicsRuns& physics, const bench::RenderRuns& render,
               const bench::OnnxComparison& onnx, const bench::GymAlohaComparison& gym) {
  const double scaling_median = Median(physics.scaling);
  const double bare_scaling_median = Median(physics.bare_scaling);
  report["ratios"] = {
      {"rollout_vs_bare_step", Median(physics.step_ratio)},
      {"render_vs_bare_render", Median(render.ratio)},
      {"scaling_2_workers", scaling_median},
      {"bare_scaling_2_threads", bare_scaling_median},
      {"scaling_vs_bare_scaling", scaling_median / bare_scaling_median},
      {"speedup_vs_gym_aloha", gym.ratio},
      {"speedup_vs_gym_aloha_equal_cameras", gym.equal_cameras_ratio},
      {"speedup_vs_gym_aloha_same_scene", gym.same_scene_ratio},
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
      {"speedup_vs_gym_aloha_same_scene",
       "the same on gym-aloha's own scene (task transfer_cube_gym_aloha, seeds 1000 + i): both "
       "sides load bimanual_viperx_transfer_cube.xml and render the top camera at 640x480 every "
       "step with 4x MSAA and shadows (dm_control's settings for this scene; rsim's own suites "
       "render with neither); rsim on MuJoCo 3.17.0, gym-aloha on its own 3.8.1"},
      {"onnx_vs_onnxruntime", onnx.note},
  };
  report["targets"] = {{"rollout_vs_bare_step", ">= 0.95"},
                       {"render_vs_bare_render", "<= 1.10"},
                       {"scaling_2_workers", ">= 0.95 * bare_scaling_2_threads"},
                       {"speedup_vs_gym_aloha", ">= 10"},
                       {"speedup_vs_gym_aloha_same_scene", ">= 10"},
                       {"onnx_vs_onnxruntime", "<= 1.0"}};
}

// The model set's ratios, notes and targets (lerobot's ACT at 480x640: <= 1.0), and its raw
// timings and memory, beside the in-tree ACT's.
void AddModelSet(json& report,
                 const std::vector<std::pair<std::string, bench::OnnxComparison>>& set) {
  for (const auto& [name, c] : set) {
    const std::string key = "onnx_vs_onnxruntime_" + name;
    report["ratios"][key] = c.ratio;
    report["ratio_notes"][key] = c.note;
    report["raw"]["onnx_model_set"][name] = c.raw;
    if (c.raw.contains("rsim_memory")) {
      report["memory"][name] = {{"rsim", c.raw["rsim_memory"]},
                                {"onnxruntime", c.raw["onnxruntime_memory"]}};
    }
  }
  if (!set.empty()) report["targets"]["onnx_vs_onnxruntime_lerobot_act_480x640"] = "<= 1.0";
  report["ratio_notes"]["memory"] =
      "peak resident MiB of a fresh process per side: load_mib = loaded - before loading (the "
      "runtime's and the model's memory), call_mib = after the calls - loaded (a call's working "
      "buffers)";
}

// `rsim bench --onnx-only`: the in-tree ACT and the model set against onnxruntime, nothing else.
int OnnxOnly(const Workspace& ws, const BenchOptions& options, const bench::Sizes& sizes,
             std::ostream& out, std::ostream& err) {
  out << "rsim bench --onnx-only" << (options.quick ? " --quick" : "") << ": kernel path "
      << nn::KernelPathName(nn::ActiveKernelPath()) << ", " << sizes.repeats << " repeats\n";
  json report = Identity(ws, options);
  report["kernel_path"] = nn::KernelPathName(nn::ActiveKernelPath());
  const bench::OnnxComparison onnx = bench::CompareOnnx(ws, options.peer_python, sizes, out);
  report["ratios"] = {{"onnx_vs_onnxruntime", onnx.ratio}};
  report["ratio_notes"] = {{"method",
                            "each ratio is the median over repeats of the per-repeat (paired) "
                            "ratio; rsim and onnxruntime alternate which runs first"},
                           {"onnx_vs_onnxruntime", onnx.note}};
  report["targets"] = {{"onnx_vs_onnxruntime", "<= 1.0"}};
  report["raw"] = {{"onnx_policy_call", onnx.raw}};
  AddModelSet(report, bench::CompareOnnxModelSet(ws, options.peer_python, sizes, out));
  out << "ratios (median of " << sizes.repeats << "): " << report["ratios"].dump() << '\n';
  Emit(report, options, out, err);
  return 0;
}

// Every repeat's raw number, and their medians.
json Raw(const bench::PhysicsRuns& physics, const bench::RenderRuns& render,
         const bench::OnnxComparison& onnx, const bench::GymAlohaComparison& gym) {
  return {
      {"rollout_steps_per_s",
       {{"rsim_1_thread", physics.rsim_1_thread}, {"bare_1_thread", physics.bare_1_thread}}},
      {"scaling_steps_per_s",
       {{"rsim_2_threads", physics.rsim_2_threads}, {"bare_2_threads", physics.bare_2_threads}}},
      {"render_ms_per_frame", {{"rsim", render.rsim_ms}, {"bare", render.bare_ms}}},
      {"onnx_policy_call", onnx.raw},
      {"gym_aloha_episodes", gym.raw},
      {"medians",
       {{"rsim_1_thread_steps_per_s", Median(physics.rsim_1_thread)},
        {"bare_1_thread_steps_per_s", Median(physics.bare_1_thread)},
        {"rsim_2_threads_steps_per_s", Median(physics.rsim_2_threads)},
        {"bare_2_threads_steps_per_s", Median(physics.bare_2_threads)},
        {"rsim_render_ms_per_frame", Median(render.rsim_ms)},
        {"bare_render_ms_per_frame", Median(render.bare_ms)}}},
  };
}

json HostNoiseJson(const HostNoise& noise) {
  return {{"bare_1_thread_spread", noise.bare_1_thread},
          {"bare_2_threads_spread", noise.bare_2_threads},
          {"bare_render_spread", noise.bare_render},
          {"busy_above", kBusyHostSpread},
          {"busy", HostWasBusy(noise)},
          {"note",
           "(max - min) / median of each bare loop's repeats; above busy_above for a physics "
           "loop the host was busy, and the physics ratios carry noise of that order"}};
}

}  // namespace

int BenchCommand(const Workspace& ws, const BenchOptions& options, std::ostream& out,
                 std::ostream& err) {
  const bench::Sizes sizes = bench::SizesFor(options.quick);
  if (options.onnx_only) return OnnxOnly(ws, options, sizes, out, err);
  SessionOptions so;
  so.embodiment = "aloha";
  so.task = "transfer_cube";
  so.policy = "hold";
  const std::unique_ptr<Session> session = Session::Open(ws, so);
  out << "rsim bench" << (options.quick ? " --quick" : "") << ": aloha/transfer_cube, "
      << session->rollout().max_steps << " control steps x " << session->rollout().substeps
      << " substeps, " << sizes.repeats << " repeats\n";

  json report = Header(ws, options, *session, sizes);
  const bench::PhysicsRuns physics = bench::MeasurePhysics(*session, sizes, out);
  const bench::RenderRuns render = bench::MeasureRendering(*session, sizes, out);
  report["gl"] = render.gl;
  const bench::OnnxComparison onnx = bench::CompareOnnx(ws, options.peer_python, sizes, out);
  const bench::GymAlohaComparison gym = bench::CompareGymAloha(ws, options.peer_python, sizes, out);
  const bench::RemoteComparison remote = bench::CompareRemote(ws, sizes, out);
  AddRatios(report, physics, render, onnx, gym);
  report["raw"] = Raw(physics, render, onnx, gym);
  report["ratios"]["remote_vs_in_process"] = remote.ratio;
  report["ratio_notes"]["remote_vs_in_process"] = remote.note;
  report["remote_overhead_ms"] = remote.overhead_ms;
  report["targets"]["remote_overhead_ms"] = "<= 1.0";
  report["raw"]["remote_policy_call"] = remote.raw;
  report["kernel_path"] = nn::KernelPathName(nn::ActiveKernelPath());
  AddModelSet(report, bench::CompareOnnxModelSet(ws, options.peer_python, sizes, out));
  const HostNoise noise =
      MeasureHostNoise(physics.bare_1_thread, physics.bare_2_threads, render.bare_ms);
  report["host_noise"] = HostNoiseJson(noise);

  out << "ratios (median of " << sizes.repeats << "): " << report["ratios"].dump() << '\n';
  if (HostWasBusy(noise)) {
    err << "rsim bench: warning: the bare physics loops' own repeats spread by "
        << std::lround(100 * std::max(noise.bare_1_thread, noise.bare_2_threads))
        << " % (quiet runs: under " << std::lround(100 * kBusyHostSpread)
        << " %): the host was busy, so rollout_vs_bare_step and the scaling ratios are noise of "
           "that order; rerun on a quiet machine\n";
  }
  Emit(report, options, out, err);
  return 0;
}

void AddBenchFlags(CLI::App& c, BenchOptions& o) {
  c.add_flag("--quick", o.quick, "Fewer repeats and episodes (minutes on 2 cores)");
  c.add_option("--json", o.json, "Write the report as JSON");
  c.add_flag("--onnx-only", o.onnx_only,
             "Only the ONNX comparisons: the in-tree ACT and the model set of "
             "tests/benchmark/make_models.py against onnxruntime (on the kernel path RSIM_ISA "
             "selects)");
  c.add_option("--peer-python", o.peer_python,
               "Python for the peers (onnxruntime, gym-aloha); default: the first of .venv-peers, "
               ".venv-export and python3 that imports each");
}

}  // namespace rsim::eval
