// The ONNX policy call: one forward pass of the in-tree ACT (rskills/act-aloha/act.onnx, top
// camera 128x96 + 14-D state -> a 50x14 chunk) through rsim's executor, on the sample input
// export_act.py wrote beside it (test_io/). Single-threaded, like every rsim worker.
// `rsim bench` reports the same call against ONNX Runtime (onnx_vs_onnxruntime).

#include <benchmark/benchmark.h>

#include <filesystem>
#include <vector>

#include "nn/executor.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim {
namespace {

const std::filesystem::path kSkill = std::filesystem::path(RSIM_SOURCE_DIR) / "rskills/act-aloha";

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

}  // namespace
}  // namespace rsim

BENCHMARK_MAIN();
