// The ONNX policy calls of the two trained in-tree skills, single-threaded like every rsim worker,
// on the sample inputs their export wrote beside them (test_io/):
// - one forward pass of act-aloha (act.onnx: top camera 128x96 + 14-D state -> a 50x14 chunk)
//   through rsim's executor; `rsim bench` reports the same call against ONNX Runtime
//   (onnx_vs_onnxruntime);
// - one chunk of diffusion-pusht as rsim runs it: the encoder once, then the C++ DDIM sampler's
//   ten denoiser calls (96x96 image + 2-D state -> a 16x2 chunk). No peer runs this pipeline;
//   the number is there to catch slowdowns (a missing vzeroupper once made it 10x slower);
// - the max-pool of a ResNet-18 stem at lerobot ACT's 480x640 camera (3x3, stride 2, pad 1 over
//   64x240x320), one node alone: issue 22 measured it at 136 ms inside that model;
// - one call of each model of the executor benchmark's set (lerobot's ACT at 480x640 and
//   240x320, its ResNet-18 alone, lerobot's Diffusion U-Net) where tests/benchmark/make_models.py
//   has made it (BM_ModelSet/<name>); `rsim bench --onnx-only` times them against ONNX Runtime.

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "eval/bench_peers.h"
#include "eval/session.h"
#include "nn/executor.h"
#include "nn/graph_builder.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = RSIM_SOURCE_DIR;
const fs::path kSkill = kSource / "rskills/act-aloha";

void BM_ActAlohaOnnxCall(benchmark::State& state) {
  const nn::Model model = nn::Model::Load(kSkill / "act.onnx");
  nn::Executor executor(model);
  const nn::Tensor joints = nn::ReadNpy(kSkill / "test_io/observation.state.npy");
  const nn::Tensor image = nn::ReadNpy(kSkill / "test_io/observation.images.top.npy");
  std::vector<const nn::Tensor*> inputs(executor.inputs().size());
  inputs[*executor.FindInput("observation.state")] = &joints;
  inputs[*executor.FindInput("observation.images.top")] = &image;
  executor.Run(inputs);  // warm-up: buffers are sized on the first call
  for (auto _ : state) {
    executor.Run(inputs);
    benchmark::DoNotOptimize(executor.output(0));
  }
}
BENCHMARK(BM_ActAlohaOnnxCall)->Unit(benchmark::kMillisecond);

void BM_DiffusionPushtChunk(benchmark::State& state) {
  const fs::path skill = kSource / "rskills/diffusion-pusht";
  eval::Workspace tree;
  tree.root = kSource;
  eval::SessionOptions options;
  options.skill = (skill / "rskill.yaml").string();
  const auto session = eval::Session::Open(tree, options);
  const auto policy = session->policy().create(
      {session->model(), session->spec(), session->actions(), session->onnx_model(),
       &session->onnx_contract(), session->onnx_encoder()});
  const nn::Tensor joints = nn::ReadNpy(skill / "test_io/observation.state.npy");
  const nn::Tensor image = nn::ReadNpy(skill / "test_io/observation.image.npy");
  const std::vector<double> state_values(joints.data<float>(),
                                         joints.data<float>() + joints.size());
  const std::vector<policies::ImageView> images = {
      {"observation.image", 96, 96,
       std::span<const std::uint8_t>(image.data<std::uint8_t>(),
                                     static_cast<std::size_t>(image.size()))}};
  policies::Observation observation;
  observation.state = state_values;
  observation.images = images;
  policies::ActionChunk chunk;
  policy->Reset(1000);
  policy->Act(observation, chunk);  // warm-up
  for (auto _ : state) {
    policy->Act(observation, chunk);
    benchmark::DoNotOptimize(chunk.values.data());
  }
}
BENCHMARK(BM_DiffusionPushtChunk)->Unit(benchmark::kMillisecond);

void BM_ResNetStemMaxPool(benchmark::State& state) {
  nn::GraphBuilder graph;
  graph.Input("x", onnx::TensorProto::FLOAT, {1, 64, 240, 320}).Output("y");
  onnx::NodeProto& pool = graph.Node("MaxPool", {"x"}, {"y"});
  nn::GraphBuilder::SetInts(pool, "kernel_shape", {3, 3});
  nn::GraphBuilder::SetInts(pool, "strides", {2, 2});
  nn::GraphBuilder::SetInts(pool, "pads", {1, 1, 1, 1});
  const nn::Model model = graph.Build("resnet_stem_maxpool");
  nn::Executor executor(model);
  std::vector<float> values(64 * 240 * 320);
  for (std::size_t i = 0; i < values.size(); ++i) values[i] = static_cast<float>((i * 7919) % 1000);
  const nn::Tensor x = nn::Tensor::From<float>({1, 64, 240, 320}, values);
  const std::vector<const nn::Tensor*> inputs = {&x};
  executor.Run(inputs);
  for (auto _ : state) {
    executor.Run(inputs);
    benchmark::DoNotOptimize(executor.output(0));
  }
}
BENCHMARK(BM_ResNetStemMaxPool)->Unit(benchmark::kMillisecond);

// One call of a model of the executor benchmark's set (tests/benchmark/make_models.py) on its
// sample input; `rsim bench --onnx-only` times the same calls against ONNX Runtime.
void ModelSetCall(benchmark::State& state, const fs::path& model_file,
                  const std::vector<std::pair<std::string, fs::path>>& files) {
  const nn::Model model = nn::Model::Load(model_file);
  nn::Executor executor(model);
  std::vector<nn::Tensor> tensors;
  tensors.reserve(files.size());
  std::vector<const nn::Tensor*> inputs(executor.inputs().size());
  for (const auto& [name, file] : files) {
    tensors.push_back(nn::ReadNpy(file));
    inputs[*executor.FindInput(name)] = &tensors.back();
  }
  executor.Run(inputs);
  for (auto _ : state) {
    executor.Run(inputs);
    benchmark::DoNotOptimize(executor.output(0));
  }
}

// Registers ModelSetCall for each model of the set, when it has been made.
void RegisterModelSet() {
  const fs::path dir = kSource / eval::bench::kBenchmarkModelsDir;
  std::ifstream in(dir / "models.json");
  if (!in) return;
  const nlohmann::json set = nlohmann::json::parse(in, nullptr, false);
  if (set.is_discarded() || !set.contains("models")) return;
  for (const nlohmann::json& entry : set["models"]) {
    std::vector<std::pair<std::string, fs::path>> files;
    const nlohmann::json inputs = entry.value("inputs", nlohmann::json::object());
    for (const auto& [name, file] : inputs.items()) {
      files.emplace_back(name, dir / file.get<std::string>());
    }
    const fs::path model = dir / entry.value("model", "");
    benchmark::RegisterBenchmark(
        ("BM_ModelSet/" + entry.value("name", "")).c_str(),
        [model, files](benchmark::State& state) { ModelSetCall(state, model, files); })
        ->Unit(benchmark::kMillisecond);
  }
}

}  // namespace
}  // namespace rsim

int main(int argc, char** argv) {
  rsim::nn::ApplyKernelPathFromEnvironment();  // RSIM_ISA, as rsim's own main reads it
  rsim::RegisterModelSet();
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
