// The small convolutional models of policies/export/make_conv_test_models.py (a CNN and a 1-D
// conditional UNet block in the style of diffusion policy) run in rsim's executor must match the
// PyTorch outputs saved beside them: relative error max|rsim - torch| / max|torch| <= 1e-4, for
// the saved batch of 2 and for batch 1 (the dynamic batch axis).

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <string>

#include "nn/executor.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn {
namespace {

const std::filesystem::path kDir = std::filesystem::path(RSIM_TESTDATA_DIR) / "nn";

// max|a - b| / max|b| over float32 tensors of the same shape.
double RelativeError(const Tensor& a, const Tensor& b) {
  EXPECT_EQ(a.shape(), b.shape());
  if (a.shape() != b.shape()) return INFINITY;
  double diff = 0, scale = 0;
  const std::span<const float> x = a.values<float>();
  const std::span<const float> y = b.values<float>();
  for (std::size_t i = 0; i < x.size(); ++i) {
    diff = std::max(diff, std::fabs(static_cast<double>(x[i]) - static_cast<double>(y[i])));
    scale = std::max(scale, std::fabs(static_cast<double>(y[i])));
  }
  return scale > 0 ? diff / scale : diff;
}

// The first row of a tensor's batch axis, as a tensor of batch 1.
Tensor FirstRow(const Tensor& t) {
  std::vector<std::int64_t> shape = t.shape();
  shape[0] = 1;
  Tensor row(t.dtype(), shape);
  std::copy(t.raw(), t.raw() + row.bytes(), row.raw());
  return row;
}

// Runs `model` on the named .npy inputs and compares output 0 with `expected` (.npy), for the
// whole batch and for its first row.
void ExpectMatchesTorchOnThisPath(const std::string& model_file,
                                  const std::map<std::string, std::string>& inputs,
                                  const std::string& expected_file) {
  const Model model = Model::Load(kDir / model_file);
  Executor executor(model);
  std::map<std::string, Tensor> fed, fed_one;
  for (const auto& [name, file] : inputs) {
    fed[name] = ReadNpy(kDir / file);
    fed_one[name] = FirstRow(fed[name]);
  }
  const Tensor expected = ReadNpy(kDir / expected_file);
  const std::string output = executor.outputs().at(0).name;

  const double err = RelativeError(executor.Run(fed).at(output), expected);
  EXPECT_LE(err, 1e-4) << model_file << " batch " << expected.dim(0);
  const double err_one = RelativeError(executor.Run(fed_one).at(output), FirstRow(expected));
  EXPECT_LE(err_one, 1e-4) << model_file << " batch 1";
  // and again at the first batch size, on buffers sized for both
  EXPECT_LE(RelativeError(executor.Run(fed).at(output), expected), 1e-4) << model_file;
}

// The same on every kernel path this CPU offers (each has convolution kernels of its own).
void ExpectMatchesTorch(const std::string& model_file,
                        const std::map<std::string, std::string>& inputs,
                        const std::string& expected_file) {
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {
    SCOPED_TRACE("kernel path " + std::string(KernelPathName(path)));
    SetKernelPath(path);
    ExpectMatchesTorchOnThisPath(model_file, inputs, expected_file);
  }
}

TEST(ConvModelsTest, SmallCnnMatchesPyTorch) {
  ExpectMatchesTorch("conv_cnn.onnx", {{"x", "conv_cnn_x.npy"}}, "conv_cnn_y.npy");
}

TEST(ConvModelsTest, ConditionalUnet1dBlockMatchesPyTorch) {
  ExpectMatchesTorch("conv_unet.onnx",
                     {{"sample", "conv_unet_sample.npy"},
                      {"timestep", "conv_unet_timestep.npy"},
                      {"global_cond", "conv_unet_cond.npy"}},
                     "conv_unet_y.npy");
}

TEST(ConvModelsTest, ModelsUseTheOpsTheyAreMeantToCover) {
  // guards against an exporter change silently dropping an op from the comparison
  const Model cnn = Model::Load(kDir / "conv_cnn.onnx");
  for (const char* op : {"Conv", "BatchNormalization", "MaxPool", "GlobalAveragePool", "Relu"}) {
    EXPECT_EQ(cnn.op_histogram().count(op), 1u) << "conv_cnn.onnx has no " << op;
  }
  const Model unet = Model::Load(kDir / "conv_unet.onnx");
  for (const char* op :
       {"Conv", "ConvTranspose", "InstanceNormalization", "Softplus", "Tanh", "Sin", "Cos"}) {
    EXPECT_EQ(unet.op_histogram().count(op), 1u) << "conv_unet.onnx has no " << op;
  }
}

}  // namespace
}  // namespace rsim::nn
