// Whole models against PyTorch: the small models of policies/export/make_test_models.py and the
// shipped rskills/act-aloha/act.onnx, run by rsim's executor on the committed inputs and compared
// with PyTorch's committed outputs.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>

#include "nn/executor.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"
#include "tests/counting_allocator.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn {
namespace {

const std::filesystem::path kData = std::filesystem::path(RSIM_TESTDATA_DIR) / "nn";

// max |actual - expected| / max |expected|: the relative error of the whole output.
double RelativeError(const Tensor& actual, const Tensor& expected) {
  double diff = 0.0, scale = 0.0;
  const float* a = actual.data<float>();
  const float* e = expected.data<float>();
  for (std::int64_t i = 0; i < expected.size(); ++i) {
    diff = std::max(diff, std::fabs(static_cast<double>(a[i]) - e[i]));
    scale = std::max(scale, std::fabs(static_cast<double>(e[i])));
  }
  return diff / std::max(scale, 1e-12);
}

class TorchModelTest : public ::testing::TestWithParam<std::string> {};

TEST_P(TorchModelTest, MatchesPyTorchAtEveryBatchSize) {
  const std::string name = GetParam();
  const Model model = Model::Load(kData / (name + ".onnx"));
  EXPECT_EQ(model.opset(), 17);
  EXPECT_EQ(model.metadata().at("rsim.test_model"), name);
  ASSERT_EQ(model.inputs().size(), 1u);
  ASSERT_TRUE(model.inputs()[0].shape);
  EXPECT_EQ((*model.inputs()[0].shape)[0].symbol, "batch");
  Executor executor(model);  // one executor serves both batch sizes
  for (int batch : {3, 1, 3}) {
    const std::string stem = name + "_b" + std::to_string(batch);
    const Tensor input = ReadNpy(kData / (stem + "_input.npy"));
    const Tensor expected = ReadNpy(kData / (stem + "_output.npy"));
    const Tensor* inputs[] = {&input};
    executor.Run(inputs);
    const Tensor& output = executor.output(0);
    ASSERT_EQ(output.shape(), expected.shape()) << stem;
    const double error = RelativeError(output, expected);
    EXPECT_LE(error, 1e-4) << stem;
    RecordProperty("relative_error_b" + std::to_string(batch), std::to_string(error));
  }
}

INSTANTIATE_TEST_SUITE_P(Exported, TorchModelTest,
                         ::testing::Values("mlp", "transformer", "torch_encoder"));

TEST(TorchModelTest, NoAllocationAfterWarmUpAndLatency) {
  const Model model = Model::Load(kData / "transformer.onnx");
  Executor executor(model);
  const Tensor big = ReadNpy(kData / "transformer_b3_input.npy");
  const Tensor small = ReadNpy(kData / "transformer_b1_input.npy");
  const Tensor* big_in[] = {&big};
  const Tensor* small_in[] = {&small};
  executor.Run(big_in);  // warm-up sizes every buffer for batch 3
  const std::size_t bytes = executor.buffer_bytes();
  const long before = rsim::testing::HeapAllocations();
  executor.Run(big_in);
  executor.Run(small_in);  // a smaller batch fits the same buffers
  executor.Run(big_in);
  EXPECT_EQ(rsim::testing::HeapAllocations() - before, 0)
      << "heap allocations in Run after warm-up";
  EXPECT_EQ(executor.buffer_bytes(), bytes);

  // per-call latency at batch 1 (the control loop's case), single thread
  std::vector<double> ms;
  for (int i = 0; i < 200; ++i) {
    const auto start = std::chrono::steady_clock::now();
    executor.Run(small_in);
    ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - start)
                     .count());
  }
  std::sort(ms.begin(), ms.end());
  RecordProperty("transformer_b1_median_ms", std::to_string(ms[ms.size() / 2]));
  std::printf("transformer batch 1: median %.4f ms, min %.4f ms per call (%zu nodes)\n",
              ms[ms.size() / 2], ms.front(), executor.node_count());
}

// The in-tree ACTs as they ship (rsim's scene, gym-aloha's): export_act.py wrote PyTorch's output
// for a sample input beside each.
class ShippedActTest : public ::testing::TestWithParam<std::string> {};

void ExpectShippedActMatches(const Model& model, const std::filesystem::path& skill);

TEST_P(ShippedActTest, MatchesPyTorch) {
  const std::filesystem::path skill =
      std::filesystem::path(RSIM_SOURCE_DIR) / "rskills" / GetParam();
  const Model model = Model::Load(skill / "act.onnx");
  EXPECT_EQ(model.metadata().at("rsim.policy"), "act");
  EXPECT_EQ(model.metadata().at("rsim.chunk_size"), "50");
  const rsim::testing::KernelPathGuard restore;     // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {  // each path has kernels of its own
    SCOPED_TRACE("kernel path " + std::string(KernelPathName(path)));
    SetKernelPath(path);
    ExpectShippedActMatches(model, skill);
  }
}

void ExpectShippedActMatches(const Model& model, const std::filesystem::path& skill) {
  Executor executor(model);
  const Tensor state = ReadNpy(skill / "test_io/observation.state.npy");
  const Tensor image = ReadNpy(skill / "test_io/observation.images.top.npy");
  const Tensor expected = ReadNpy(skill / "test_io/action.npy");
  std::vector<const Tensor*> inputs(2);
  inputs[*executor.FindInput("observation.state")] = &state;
  inputs[*executor.FindInput("observation.images.top")] = &image;
  executor.Run(inputs);
  const long before = rsim::testing::HeapAllocations();
  executor.Run(inputs);
  EXPECT_EQ(rsim::testing::HeapAllocations() - before, 0)
      << "heap allocations in Run after warm-up";
  const Tensor& action = executor.output(*executor.FindOutput("action"));
  ASSERT_EQ(action.shape(), std::vector<std::int64_t>({1, 50, 14}));
  const double error = RelativeError(action, expected);
  EXPECT_LE(error, 1e-4);
  ::testing::Test::RecordProperty(
      "relative_error_" + std::string(KernelPathName(ActiveKernelPath())), std::to_string(error));
}

std::string SkillTestName(const ::testing::TestParamInfo<std::string>& skill) {
  std::string name = skill.param;
  std::replace(name.begin(), name.end(), '-', '_');
  return name;
}

INSTANTIATE_TEST_SUITE_P(Skills, ShippedActTest, ::testing::Values("act-aloha", "act-aloha-gym"),
                         SkillTestName);

}  // namespace
}  // namespace rsim::nn
