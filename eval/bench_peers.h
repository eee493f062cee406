#pragma once

// `rsim bench`, step 3: the peers users would otherwise run, where their PyPI packages import:
// ONNX Runtime for the policy call, gym-aloha for whole episodes. A peer that does not import is
// "not measured" (a null ratio and a note saying how to install it), never a failure.

#include <ostream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bench_probe.h"
#include "eval/workspace.h"

namespace rsim::eval::bench {

// rsim's executor against ONNX Runtime on the in-tree ACT (rskills/act-aloha/act.onnx) and the
// sample input export_act.py wrote beside it, both single-threaded. ONNX Runtime runs in
// scripts/peers/onnxruntime_latency.py under a Python that imports it (the real PyPI package;
// rsim has no C API for it). Per repeat, each side's median ms over plan.onnx_calls calls; the
// two alternate which goes first.
struct OnnxComparison {
  nlohmann::json ratio =
      nullptr;  // median over repeats of rsim / onnxruntime; null when not measured
  std::string note;
  nlohmann::json raw = nlohmann::json::object();
};

OnnxComparison CompareOnnx(const Workspace& ws, const std::string& peer_python_flag,
                           const Sizes& sizes, std::ostream& out);

// Where tests/benchmark/make_models.py writes the executor benchmark's model set (models.json
// and a folder per model), relative to the checkout.
inline constexpr const char* kBenchmarkModelsDir = "tests/benchmark/models";

// The same comparison on each model of that set (lerobot's ACT at 480x640 and 240x320, its
// ResNet-18 encoder alone, lerobot's Diffusion U-Net), named as models.json names them; each
// model's calls per repeat scaled by sizes (fewer with --quick). Each raw entry also holds both
// sides' peak resident memory: before loading, loaded, after the calls, and the differences.
// Empty (with a line on `out` saying how to make it) when the set has not been made; throws
// rsim::Error for a models.json that is not one.
std::vector<std::pair<std::string, OnnxComparison>> CompareOnnxModelSet(
    const Workspace& ws, const std::string& peer_python_flag, const Sizes& sizes,
    std::ostream& out);

// Episodes per second of the transfer-cube task in rsim and in gym-aloha from PyPI under a
// LeRobot-style loop (scripts/peers/gym_aloha_episodes.py), both holding the first observed
// joint positions so that neither times a network. rsim runs as `rsim run --skill act-aloha`
// observes (the top camera at the 128x96 its model takes) and again with gym-aloha's camera (top
// at 640x480), both on rsim's own scene; and on gym-aloha's own scene (task
// transfer_cube_gym_aloha, held equal to gym-aloha's episodes by the parity test) with its camera
// and its render settings (top at 640x480, 4x MSAA, shadows: what dm_control renders it with). All
// run plan.peer_steps control steps per episode, the reset included.
struct GymAlohaComparison {
  nlohmann::json ratio = nullptr;  // rsim as users run it over gym-aloha; null: not measured
  nlohmann::json equal_cameras_ratio = nullptr;  // rsim rendering gym-aloha's camera over gym-aloha
  nlohmann::json same_scene_ratio = nullptr;     // gym-aloha's scene, camera and render settings
  std::string note;
  nlohmann::json raw = nlohmann::json::object();
};

GymAlohaComparison CompareGymAloha(const Workspace& ws, const std::string& peer_python_flag,
                                   const Sizes& sizes, std::ostream& out);

}  // namespace rsim::eval::bench
