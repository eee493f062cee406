#include "nn/executor_fingerprint.h"

#include <cstdint>
#include <map>
#include <vector>

#include "core/digest.h"
#include "nn/executor.h"
#include "nn/graph_builder.h"

namespace rsim::nn {
namespace {

// Deterministic values in [-scale, scale) from a 32-bit LCG (Numerical Recipes' constants): the
// same floats on every machine, with no libm call whose last bit could differ between glibcs.
class ProbeValues {
 public:
  std::vector<float> Next(std::size_t count, float scale) {
    std::vector<float> v(count);
    for (float& x : v) {
      state_ = state_ * 1664525u + 1013904223u;
      x = (static_cast<float>(state_ >> 8) * (1.0f / 8388608.0f) - 1.0f) * scale;
    }
    return v;
  }

 private:
  std::uint32_t state_ = 20261222u;
};

std::int64_t Count(const std::vector<std::int64_t>& dims) {
  std::int64_t n = 1;
  for (std::int64_t d : dims) n *= d;
  return n;
}

// The probe graph: x [1, 3, 16, 16] -> conv stem, pool, a residual block, a strided conv to 16
// tokens of 16 features, a transformer-like block, and two heads.
Model ProbeModel(ProbeValues& values) {
  GraphBuilder g;
  auto weight = [&](const std::string& name, const std::vector<std::int64_t>& dims, float scale) {
    g.FloatInitializer(name, dims, values.Next(static_cast<std::size_t>(Count(dims)), scale));
  };
  g.Input("x", onnx::TensorProto::FLOAT, {1, 3, 16, 16});
  g.Input("t", onnx::TensorProto::FLOAT, {1, 8});
  g.Output("tokens_head").Output("pooled_head");

  weight("w1", {8, 3, 3, 3}, 0.4f);
  weight("b1", {8}, 0.1f);
  GraphBuilder::SetInts(g.Node("Conv", {"x", "w1", "b1"}, {"c1"}), "pads", {1, 1, 1, 1});
  g.Node("Relu", {"c1"}, {"r1"});
  onnx::NodeProto& pool = g.Node("MaxPool", {"r1"}, {"p1"});
  GraphBuilder::SetInts(pool, "kernel_shape", {3, 3});
  GraphBuilder::SetInts(pool, "strides", {2, 2});
  GraphBuilder::SetInts(pool, "pads", {1, 1, 1, 1});
  weight("bn_scale", {8}, 1.0f);
  weight("bn_bias", {8}, 0.2f);
  weight("bn_mean", {8}, 0.1f);
  g.FloatInitializer("bn_var", {8}, {0.5f, 0.75f, 1.0f, 1.25f, 1.5f, 1.75f, 2.0f, 2.25f});
  g.Node("BatchNormalization", {"p1", "bn_scale", "bn_bias", "bn_mean", "bn_var"}, {"bn"});
  weight("w2", {8, 8, 1, 1}, 0.5f);
  weight("b2", {8}, 0.1f);
  g.Node("Conv", {"bn", "w2", "b2"}, {"c2"});
  g.Node("Add", {"bn", "c2"}, {"res"});
  g.Node("Relu", {"res"}, {"r2"});
  weight("w3", {16, 8, 3, 3}, 0.2f);
  onnx::NodeProto& strided = g.Node("Conv", {"r2", "w3"}, {"c3"});
  GraphBuilder::SetInts(strided, "strides", {2, 2});
  GraphBuilder::SetInts(strided, "pads", {1, 1, 1, 1});

  g.Int64Initializer("token_shape", {1, 16, 16});
  g.Node("Reshape", {"c3", "token_shape"}, {"flat"});
  GraphBuilder::SetInts(g.Node("Transpose", {"flat"}, {"tok"}), "perm", {0, 2, 1});
  weight("wq", {16, 32}, 0.3f);
  weight("bq", {32}, 0.1f);
  g.Node("MatMul", {"tok", "wq"}, {"q"});
  g.Node("Add", {"q", "bq"}, {"qb"});
  g.Node("Relu", {"qb"}, {"h"});
  weight("wo", {32, 16}, 0.3f);
  weight("bo", {16}, 0.1f);
  g.Node("MatMul", {"h", "wo"}, {"o"});
  g.Node("Add", {"o", "bo"}, {"ob"});
  g.Node("Add", {"tok", "ob"}, {"skip"});
  weight("ln_scale", {16}, 1.0f);
  weight("ln_bias", {16}, 0.1f);
  GraphBuilder::SetInt(g.Node("LayerNormalization", {"skip", "ln_scale", "ln_bias"}, {"ln"}),
                       "axis", -1);
  GraphBuilder::SetInts(g.Node("Transpose", {"ln"}, {"lnT"}), "perm", {0, 2, 1});
  g.Node("MatMul", {"ln", "lnT"}, {"scores"});
  g.FloatInitializer("quarter", {1}, {0.25f});
  g.Node("Mul", {"scores", "quarter"}, {"scaled"});
  GraphBuilder::SetInt(g.Node("Softmax", {"scaled"}, {"attn"}), "axis", -1);
  g.Node("MatMul", {"attn", "ln"}, {"ctx"});
  weight("wn", {16, 2}, 0.5f);
  g.Node("MatMul", {"ctx", "wn"}, {"narrow"});
  g.Node("Tanh", {"narrow"}, {"tokens_head"});

  // A diffusion-style timestep embedding joined to the pooled features through a Gemm.
  g.Node("Sin", {"t"}, {"t_sin"});
  g.Node("Cos", {"t"}, {"t_cos"});
  g.Node("GlobalAveragePool", {"c3"}, {"gap"});
  g.Int64Initializer("pooled_shape", {1, 16});
  g.Node("Reshape", {"gap", "pooled_shape"}, {"gap_flat"});
  GraphBuilder::SetInt(g.Node("Concat", {"gap_flat", "t_sin", "t_cos"}, {"joined"}), "axis", 1);
  weight("wg", {32, 12}, 0.3f);
  weight("bg", {12}, 0.1f);
  g.Node("Gemm", {"joined", "wg", "bg"}, {"gemm"});
  g.Node("Sigmoid", {"gemm"}, {"gate"});
  g.Node("Mul", {"gemm", "gate"}, {"silu"});
  g.Node("Erf", {"silu"}, {"erf"});
  g.Node("Exp", {"erf"}, {"pooled_head"});
  return g.Build("executor fingerprint probe");
}

}  // namespace

std::string ExecutorFingerprint() {
  ProbeValues values;
  const Model model = ProbeModel(values);
  Executor executor(model);
  std::map<std::string, Tensor> inputs;
  inputs["x"] = Tensor::From<float>({1, 3, 16, 16}, values.Next(3 * 16 * 16, 2.0f));
  inputs["t"] = Tensor::From<float>({1, 8}, values.Next(8, 3.0f));
  const std::map<std::string, Tensor> outputs = executor.Run(inputs);
  Fnv1a64 hash;
  for (const auto& [name, tensor] : outputs) {  // by name: a fixed order
    hash.AddBytes(name.data(), name.size());
    hash.Add(tensor.data<float>(), static_cast<std::size_t>(tensor.size()));
  }
  return Hex64(hash.value());
}

}  // namespace rsim::nn
