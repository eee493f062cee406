// Hand-computed cases for the convolution-family kernels (nn/ops/conv.cc, pool.cc, batch_norm.cc,
// resize.cc, spatial.cc), each run as a one-node ONNX model through the executor, and
// the messages of bad nodes (they must name the node and the bad value).

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <onnx/onnx_pb.h>

#include <bit>
#include <cmath>
#include <functional>
#include <limits>

#include "core/error.h"
#include "nn/executor.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn {
namespace {

using ::testing::AllOf;
using ::testing::ElementsAreArray;
using ::testing::FloatNear;
using ::testing::HasSubstr;
using ::testing::Pointwise;

// One value of a test graph: a name and a tensor. Inputs are fed at run time with a fully
// symbolic shape (so ONNX shape inference checks nothing the kernel should check itself);
// initializers become constants.
struct Value {
  std::string name;
  Tensor tensor;
};

void ToProto(const std::string& name, const Tensor& t, onnx::TensorProto& p) {
  p.set_name(name);
  p.set_data_type(DTypeToOnnx(t.dtype()));
  for (std::int64_t d : t.shape()) p.add_dims(d);
  p.set_raw_data(std::string(reinterpret_cast<const char*>(t.raw()), t.bytes()));
}

void Declare(const std::string& name, DType dtype, std::size_t rank, onnx::ValueInfoProto& v) {
  v.set_name(name);
  onnx::TypeProto_Tensor* tt = v.mutable_type()->mutable_tensor_type();
  tt->set_elem_type(DTypeToOnnx(dtype));
  onnx::TensorShapeProto* shape = tt->mutable_shape();
  for (std::size_t d = 0; d < rank; ++d) shape->add_dim()->set_dim_param("d" + std::to_string(d));
}

// A one-node model: `op` named `node_name` over `inputs` (fed) then `constants`, in the order
// `order` gives (names; "" for an absent optional input), with `n_outputs` float32 outputs
// (`output_types` overrides their types), and attributes set by `attrs`.
struct NodeModel {
  std::string op;
  std::string node_name = "node0";
  std::vector<Value> inputs;
  std::vector<Value> constants;
  std::vector<std::string> order;
  int n_outputs = 1;
  std::vector<DType> output_types;
  std::function<void(onnx::NodeProto&)> attrs;
  int opset = 17;

  std::string Bytes() const {
    onnx::ModelProto m;
    m.set_ir_version(8);
    onnx::OperatorSetIdProto* opset_id = m.add_opset_import();
    opset_id->set_domain("");
    opset_id->set_version(opset);
    onnx::GraphProto* g = m.mutable_graph();
    g->set_name("test");
    onnx::NodeProto* node = g->add_node();
    node->set_op_type(op);
    node->set_name(node_name);
    for (const std::string& name : order) node->add_input(name);
    for (int o = 0; o < n_outputs; ++o) {
      const std::string name = "out" + std::to_string(o);
      node->add_output(name);
      const DType type =
          o < static_cast<int>(output_types.size()) ? output_types[o] : DType::kFloat32;
      onnx::ValueInfoProto* v = g->add_output();
      v->set_name(name);
      v->mutable_type()->mutable_tensor_type()->set_elem_type(DTypeToOnnx(type));
    }
    if (attrs) attrs(*node);
    for (const Value& v : inputs)
      Declare(v.name, v.tensor.dtype(), v.tensor.rank(), *g->add_input());
    for (const Value& v : constants) ToProto(v.name, v.tensor, *g->add_initializer());
    std::string bytes;
    m.SerializeToString(&bytes);
    return bytes;
  }

  // Runs the model once on its inputs and returns every output.
  std::vector<Tensor> Run() const {
    const Model model = Model::FromBytes(Bytes(), "inline.onnx");
    Executor executor(model);
    std::vector<const Tensor*> fed;
    for (const Value& v : inputs) fed.push_back(&v.tensor);
    executor.Run(fed);
    std::vector<Tensor> results;
    for (std::size_t i = 0; i < executor.outputs().size(); ++i)
      results.push_back(executor.output(i));
    return results;
  }
};

void SetInts(onnx::NodeProto& node, const std::string& name, std::vector<std::int64_t> values) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (std::int64_t v : values) a->add_ints(v);
}
void SetInt(onnx::NodeProto& node, const std::string& name, std::int64_t value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}
void SetString(onnx::NodeProto& node, const std::string& name, const std::string& value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::STRING);
  a->set_s(value);
}

Tensor F(std::vector<std::int64_t> shape, std::vector<float> values) {
  return Tensor::From<float>(std::move(shape), std::span<const float>(values));
}
Tensor Iota(std::vector<std::int64_t> shape) {
  std::vector<float> v(static_cast<std::size_t>(ElementCount(shape)));
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>(i + 1);
  return F(std::move(shape), v);
}
std::vector<float> Values(const Tensor& t) {
  const std::span<const float> v = t.values<float>();
  return {v.begin(), v.end()};
}

// What() of the rsim::Error `fn` throws; a failure if it throws none.
std::string ErrorFrom(const std::function<void()>& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected rsim::Error, but nothing was thrown";
  return "";
}

NodeModel ConvModel(Tensor x, Tensor w, std::function<void(onnx::NodeProto&)> attrs = {}) {
  NodeModel m;
  m.op = "Conv";
  m.node_name = "conv1";
  m.inputs = {{"X", std::move(x)}};
  m.constants = {{"W", std::move(w)}};
  m.order = {"X", "W"};
  m.attrs = std::move(attrs);
  return m;
}

TEST(ConvTest, TwoByTwoKernelWithBias) {
  NodeModel m = ConvModel(Iota({1, 1, 3, 3}), F({1, 1, 2, 2}, {1, 1, 1, 1}));
  m.constants.push_back({"B", F({1}, {1})});
  m.order.push_back("B");
  const std::vector<Tensor> y = m.Run();
  EXPECT_EQ(y[0].shape(), (std::vector<std::int64_t>{1, 1, 2, 2}));
  EXPECT_THAT(Values(y[0]), ElementsAreArray({13.0f, 17.0f, 25.0f, 29.0f}));
}

TEST(ConvTest, StrideTwoWithPadding) {
  // 3x3 ones over 1..16 in 4x4 with one pixel of zero padding, every second position
  const NodeModel m = ConvModel(Iota({1, 1, 4, 4}), F({1, 1, 3, 3}, std::vector<float>(9, 1.0f)),
                                [](onnx::NodeProto& n) {
                                  SetInts(n, "pads", {1, 1, 1, 1});
                                  SetInts(n, "strides", {2, 2});
                                });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({14.0f, 30.0f, 57.0f, 99.0f}));
}

TEST(ConvTest, Float64UsesTheSameGeometry) {
  std::vector<double> x(16), w(9, 1.0);
  for (std::size_t i = 0; i < x.size(); ++i) x[i] = static_cast<double>(i + 1);
  NodeModel m = ConvModel(Tensor::From<double>({1, 1, 4, 4}, std::span<const double>(x)),
                          Tensor::From<double>({1, 1, 3, 3}, std::span<const double>(w)),
                          [](onnx::NodeProto& n) {
                            SetInts(n, "pads", {1, 1, 1, 1});
                            SetInts(n, "strides", {2, 2});
                          });
  m.output_types = {DType::kFloat64};
  const Tensor out = m.Run()[0];
  const std::span<const double> y = out.values<double>();
  EXPECT_THAT(std::vector<double>(y.begin(), y.end()), ElementsAreArray({14.0, 30.0, 57.0, 99.0}));
}

TEST(ConvTest, DepthwiseOneDimensional) {
  const NodeModel m =
      ConvModel(F({1, 2, 4}, {1, 2, 3, 4, 10, 20, 30, 40}), F({2, 1, 2}, {1, -1, 2, 1}),
                [](onnx::NodeProto& n) { SetInt(n, "group", 2); });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({-1.0f, -1.0f, -1.0f, 40.0f, 70.0f, 100.0f}));
}

TEST(ConvTest, DilatedSameUpper) {
  // taps at -2, 0, +2 with weights 1, 0, 1; SAME_UPPER pads 2 on each side
  const NodeModel m = ConvModel(Iota({1, 1, 5}), F({1, 1, 3}, {1, 0, 1}), [](onnx::NodeProto& n) {
    SetInts(n, "dilations", {2});
    SetString(n, "auto_pad", "SAME_UPPER");
  });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({3.0f, 4.0f, 6.0f, 2.0f, 3.0f}));
}

TEST(ConvTest, PointwiseKernelReadsTheInputInPlace) {
  // 1x1 kernel: y[m] = sum_c w[m, c] x[c], per pixel, batch of 2
  const NodeModel m =
      ConvModel(F({2, 2, 1, 2}, {1, 2, 3, 4, 5, 6, 7, 8}), F({3, 2, 1, 1}, {1, 0, 0, 1, 1, 1}));
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 2.0f, 3.0f, 4.0f, 4.0f, 6.0f, 5.0f, 6.0f,
                                                    7.0f, 8.0f, 12.0f, 14.0f}));
}

TEST(ConvTest, KernelShapeMismatchNamesNodeAndValues) {
  const NodeModel m =
      ConvModel(Iota({1, 1, 3, 3}), F({1, 1, 2, 2}, {1, 1, 1, 1}), [](onnx::NodeProto& n) {
        SetInts(n, "kernel_shape", {3, 3});
      });
  EXPECT_THAT(
      ErrorFrom([&] { m.Run(); }),
      AllOf(HasSubstr("node 'conv1'"), HasSubstr("kernel_shape' [3, 3]"), HasSubstr("[2, 2]")));
}

TEST(ConvTest, GroupNotDividingOutputChannelsNamesNodeAndGroup) {
  const NodeModel m = ConvModel(Iota({1, 4, 2, 2}), F({3, 2, 1, 1}, {1, 1, 1, 1, 1, 1}),
                                [](onnx::NodeProto& n) { SetInt(n, "group", 2); });
  EXPECT_THAT(
      ErrorFrom([&] { m.Run(); }),
      AllOf(HasSubstr("node 'conv1'"), HasSubstr("3 output channels"), HasSubstr("group 2")));
}

TEST(ConvTest, InputChannelMismatchAtRunNamesNodeAndCounts) {
  const NodeModel m = ConvModel(Iota({1, 3, 2, 2}), F({4, 2, 1, 1}, std::vector<float>(8, 1.0f)));
  EXPECT_THAT(
      ErrorFrom([&] { m.Run(); }),
      AllOf(HasSubstr("node 'conv1' (Conv)"), HasSubstr("has 3 channels"), HasSubstr("expects 2")));
}

TEST(ConvTest, UnknownAutoPadIsRefusedWithItsValue) {
  const NodeModel m = ConvModel(Iota({1, 1, 3, 3}), F({1, 1, 2, 2}, {1, 1, 1, 1}),
                                [](onnx::NodeProto& n) { SetString(n, "auto_pad", "SAME"); });
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'conv1'"), HasSubstr("'SAME'"), HasSubstr("SAME_UPPER")));
}

TEST(ConvTest, KernelLargerThanPaddedInputIsRefused) {
  const NodeModel m = ConvModel(Iota({1, 1, 2}), F({1, 1, 3}, {1, 1, 1}));
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'conv1'"), HasSubstr("is 2"), HasSubstr("extent 3")));
}

NodeModel ConvTransposeModel(Tensor x, Tensor w, std::function<void(onnx::NodeProto&)> attrs) {
  NodeModel m = ConvModel(std::move(x), std::move(w), std::move(attrs));
  m.op = "ConvTranspose";
  return m;
}

TEST(ConvTransposeTest, StrideTwoScattersAndOverlaps) {
  const NodeModel m = ConvTransposeModel(F({1, 1, 3}, {1, 2, 3}), F({1, 1, 3}, {1, 1, 1}),
                                         [](onnx::NodeProto& n) { SetInts(n, "strides", {2}); });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 1.0f, 3.0f, 2.0f, 5.0f, 3.0f, 3.0f}));
}

TEST(ConvTransposeTest, PadsAndOutputPaddingAsPyTorchUpsamples) {
  const NodeModel m =
      ConvTransposeModel(F({1, 1, 3}, {1, 2, 3}), F({1, 1, 3}, {1, 1, 1}), [](onnx::NodeProto& n) {
        SetInts(n, "strides", {2});
        SetInts(n, "pads", {1, 1});
        SetInts(n, "output_padding", {1});
      });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 3.0f, 2.0f, 5.0f, 3.0f, 3.0f}));
}

TEST(ConvTransposeTest, GroupsKeepChannelsApart) {
  // two groups of one channel each; W [C=2, M/g=1, 2]
  const NodeModel m = ConvTransposeModel(F({1, 2, 2}, {1, 2, 10, 20}), F({2, 1, 2}, {1, 1, 1, -1}),
                                         [](onnx::NodeProto& n) { SetInt(n, "group", 2); });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 3.0f, 2.0f, 10.0f, 10.0f, -20.0f}));
}

TEST(ConvTransposeTest, WeightChannelMismatchNamesNode) {
  const NodeModel m =
      ConvTransposeModel(F({1, 3, 2}, {1, 2, 3, 4, 5, 6}), F({2, 1, 2}, {1, 1, 1, 1}), {});
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'conv1' (ConvTranspose)"), HasSubstr("has 3 channels"),
                    HasSubstr("expects 2")));
}

NodeModel Unary(const std::string& op, Tensor x, std::function<void(onnx::NodeProto&)> attrs) {
  NodeModel m;
  m.op = op;
  m.inputs = {{"X", std::move(x)}};
  m.order = {"X"};
  m.attrs = std::move(attrs);
  return m;
}

TEST(PoolTest, MaxPoolCeilModeAndIndices) {
  NodeModel m = Unary("MaxPool", Iota({1, 1, 3, 3}), [](onnx::NodeProto& n) {
    SetInts(n, "kernel_shape", {2, 2});
    SetInts(n, "strides", {2, 2});
    SetInt(n, "ceil_mode", 1);
  });
  m.n_outputs = 2;
  m.output_types = {DType::kFloat32, DType::kInt64};
  const std::vector<Tensor> y = m.Run();
  EXPECT_THAT(Values(y[0]), ElementsAreArray({5.0f, 6.0f, 8.0f, 9.0f}));
  const std::span<const std::int64_t> idx = y[1].values<std::int64_t>();
  EXPECT_THAT(std::vector<std::int64_t>(idx.begin(), idx.end()), ElementsAreArray({4, 5, 7, 8}));
}

// A 2-D MaxPool without indices takes the plane loop (pool.cc's MaxPool2dPlane, with AVX-512
// rows for stride 2 on that kernel path); asking for the indices takes the general one. All must
// give the same bits on every geometry ResNet-like stems and odd shapes use, NaN and -0 included
// (the first valid tap, then any larger one), on every kernel path. Rows of 75 leave interior
// columns for more than two 16-wide vectors at stride 2.
TEST(PoolTest, MaxPoolPlaneLoopEqualsTheGeneralLoopBitForBit) {
  std::vector<float> v(2 * 3 * 9 * 75);
  for (std::size_t i = 0; i < v.size(); ++i) v[i] = static_cast<float>((i * 37) % 23) - 11.0f;
  for (std::size_t i : {5, 40, 180, 181, 333, 1000, 2047}) {
    v[i] = std::numeric_limits<float>::quiet_NaN();
  }
  for (std::size_t i = 41; i < v.size(); i += 97) v[i] = -0.0f;
  for (std::size_t i = 42; i < v.size(); i += 97) v[i] = 0.0f;
  const Tensor x = F({2, 3, 9, 75}, v);
  struct Geometry {
    std::vector<std::int64_t> kernel, strides, pads;
    int ceil = 0;
  };
  const std::vector<Geometry> geometries = {
      {{3, 3}, {2, 2}, {1, 1, 1, 1}},    {{3, 3}, {1, 1}, {0, 0, 0, 0}},
      {{2, 3}, {2, 1}, {1, 0, 0, 2}},    {{3, 2}, {3, 2}, {2, 1, 2, 1}, 1},
      {{2, 2}, {2, 2}, {0, 0, 0, 0}, 1}, {{5, 5}, {2, 3}, {2, 2, 2, 2}}};
  for (const Geometry& g : geometries) {
    const rsim::testing::KernelPathGuard restore;  // each turn's path undone
    auto model = [&](int outputs) {
      NodeModel m = Unary("MaxPool", x, [&](onnx::NodeProto& n) {
        SetInts(n, "kernel_shape", g.kernel);
        SetInts(n, "strides", g.strides);
        SetInts(n, "pads", g.pads);
        SetInt(n, "ceil_mode", g.ceil);
      });
      m.n_outputs = outputs;
      if (outputs == 2) m.output_types = {DType::kFloat32, DType::kInt64};
      return m.Run()[0];
    };
    const Tensor general = model(2);
    for (KernelPath path : SupportedKernelPaths()) {
      SetKernelPath(path);
      const Tensor plane = model(1);
      ASSERT_EQ(plane.shape(), general.shape());
      const std::span<const float> a = plane.values<float>(), b = general.values<float>();
      for (std::size_t i = 0; i < a.size(); ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(a[i]), std::bit_cast<std::uint32_t>(b[i]))
            << "output " << i << " of kernel " << g.kernel[0] << "x" << g.kernel[1]
            << " on kernel path " << KernelPathName(path);
      }
    }
  }
}

TEST(PoolTest, MaxPoolFloorModeDropsThePartialWindow) {
  const NodeModel m = Unary("MaxPool", Iota({1, 1, 3, 3}), [](onnx::NodeProto& n) {
    SetInts(n, "kernel_shape", {2, 2});
    SetInts(n, "strides", {2, 2});
  });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({5.0f}));
}

TEST(PoolTest, AveragePoolCountIncludePad) {
  auto model = [](int include) {
    return Unary("AveragePool", Iota({1, 1, 2, 2}), [include](onnx::NodeProto& n) {
      SetInts(n, "kernel_shape", {2, 2});
      SetInts(n, "strides", {2, 2});
      SetInts(n, "pads", {1, 1, 1, 1});
      SetInt(n, "count_include_pad", include);
    });
  };
  // every window holds one real pixel and three padding ones
  EXPECT_THAT(Values(model(0).Run()[0]), ElementsAreArray({1.0f, 2.0f, 3.0f, 4.0f}));
  EXPECT_THAT(Values(model(1).Run()[0]), ElementsAreArray({0.25f, 0.5f, 0.75f, 1.0f}));
}

TEST(PoolTest, GlobalPools) {
  const Tensor x = F({1, 2, 2}, {1, 5, -3, -1});
  EXPECT_THAT(Values(Unary("GlobalAveragePool", x, {}).Run()[0]), ElementsAreArray({3.0f, -2.0f}));
  EXPECT_THAT(Values(Unary("GlobalMaxPool", x, {}).Run()[0]), ElementsAreArray({5.0f, -1.0f}));
}

TEST(PoolTest, MissingKernelShapeNamesNode) {
  NodeModel m = Unary("MaxPool", Iota({1, 1, 3, 3}), {});
  m.node_name = "pool7";
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'pool7'"), HasSubstr("'kernel_shape' is required")));
}

TEST(NormTest, BatchNormalizationInference) {
  NodeModel m = Unary("BatchNormalization", F({1, 2, 1, 2}, {1, 2, 3, 4}), [](onnx::NodeProto& n) {
    onnx::AttributeProto* a = n.add_attribute();
    a->set_name("epsilon");
    a->set_type(onnx::AttributeProto::FLOAT);
    a->set_f(0.0f);
  });
  m.constants = {{"scale", F({2}, {1, 2})},
                 {"B", F({2}, {0, 1})},
                 {"mean", F({2}, {1, 3})},
                 {"var", F({2}, {4, 1})}};
  m.order = {"X", "scale", "B", "mean", "var"};
  for (int opset : {13, 15, 17}) {  // BatchNormalization-9, -15, -15
    m.opset = opset;
    EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({0.0f, 0.5f, 1.0f, 3.0f})) << opset;
  }
}

TEST(NormTest, BatchNormalizationChannelMismatchNamesInput) {
  NodeModel m = Unary("BatchNormalization", F({1, 2, 1, 2}, {1, 2, 3, 4}), {});
  m.node_name = "bn";
  m.constants = {{"scale", F({3}, {1, 1, 1})},
                 {"B", F({2}, {0, 1})},
                 {"mean", F({2}, {1, 3})},
                 {"var", F({2}, {4, 1})}};
  m.order = {"X", "scale", "B", "mean", "var"};
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'bn'"), HasSubstr("scale has shape [3]"), HasSubstr("[2]")));
}

TEST(NormTest, InstanceNormalization) {
  NodeModel m = Unary("InstanceNormalization", F({1, 1, 4}, {1, 2, 3, 4}), [](onnx::NodeProto& n) {
    onnx::AttributeProto* a = n.add_attribute();
    a->set_name("epsilon");
    a->set_type(onnx::AttributeProto::FLOAT);
    a->set_f(0.0f);
  });
  m.constants = {{"scale", F({1}, {2})}, {"B", F({1}, {1})}};
  m.order = {"X", "scale", "B"};
  const float s = 2.0f / std::sqrt(1.25f);
  const std::vector<float> y = Values(m.Run()[0]);
  const std::vector<float> want = {1 - 1.5f * s, 1 - 0.5f * s, 1 + 0.5f * s, 1 + 1.5f * s};
  for (std::size_t i = 0; i < want.size(); ++i) EXPECT_NEAR(y[i], want[i], 1e-6f) << i;
}

TEST(NormTest, LpNormalization) {
  const NodeModel m = Unary("LpNormalization", F({2, 2}, {3, 4, 0, 0}), {});
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({0.6f, 0.8f, 0.0f, 0.0f}));
}

NodeModel PadModel(const std::string& mode, std::vector<std::int64_t> pads, float value) {
  NodeModel m = Unary("Pad", F({1, 3}, {1, 2, 3}),
                      [mode](onnx::NodeProto& n) { SetString(n, "mode", mode); });
  m.constants = {{"pads", Tensor::From<std::int64_t>({4}, std::span<const std::int64_t>(pads))},
                 {"value", F({}, {value})}};
  m.order = {"X", "pads", "value"};
  return m;
}

TEST(PadTest, Modes) {
  EXPECT_THAT(Values(PadModel("reflect", {0, 2, 0, 2}, 0).Run()[0]),
              ElementsAreArray({3.0f, 2.0f, 1.0f, 2.0f, 3.0f, 2.0f, 1.0f}));
  EXPECT_THAT(Values(PadModel("edge", {0, 2, 0, 2}, 0).Run()[0]),
              ElementsAreArray({1.0f, 1.0f, 1.0f, 2.0f, 3.0f, 3.0f, 3.0f}));
  // a negative pad crops
  EXPECT_THAT(Values(PadModel("constant", {1, 1, 0, -1}, 9).Run()[0]),
              ElementsAreArray({9.0f, 9.0f, 9.0f, 9.0f, 1.0f, 2.0f}));
}

TEST(PadTest, WrongPadCountNamesValues) {
  NodeModel m = Unary("Pad", F({1, 3}, {1, 2, 3}), {});
  m.node_name = "pad0";
  const std::vector<std::int64_t> pads = {1, 1};
  m.constants = {{"pads", Tensor::From<std::int64_t>({2}, std::span<const std::int64_t>(pads))}};
  m.order = {"X", "pads"};
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'pad0'"), HasSubstr("[1, 1]"), HasSubstr("expected 4")));
}

NodeModel ResizeModel(Tensor x, std::vector<float> scales,
                      std::function<void(onnx::NodeProto&)> attrs) {
  NodeModel m = Unary("Resize", std::move(x), std::move(attrs));
  const std::int64_t n = static_cast<std::int64_t>(scales.size());
  m.constants = {{"scales", Tensor::From<float>({n}, std::span<const float>(scales))}};
  m.order = {"X", "", "scales"};
  return m;
}

TEST(ResizeTest, NearestAsPyTorchUpsampleExportsIt) {
  const NodeModel m = ResizeModel(F({1, 1, 1, 2}, {1, 2}), {1, 1, 1, 2}, [](onnx::NodeProto& n) {
    SetString(n, "mode", "nearest");
    SetString(n, "coordinate_transformation_mode", "asymmetric");
    SetString(n, "nearest_mode", "floor");
  });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 1.0f, 2.0f, 2.0f}));
}

TEST(ResizeTest, LinearHalfPixelClampsAtTheEdges) {
  const NodeModel m = ResizeModel(F({1, 1, 1, 2}, {1, 3}), {1, 1, 1, 2},
                                  [](onnx::NodeProto& n) { SetString(n, "mode", "linear"); });
  EXPECT_THAT(Values(m.Run()[0]), ElementsAreArray({1.0f, 1.5f, 2.5f, 3.0f}));
}

TEST(ResizeTest, AlignCornersLinear) {
  // 3 -> 6 samples: the corners stay, the inner ones land at 2/5 steps
  const NodeModel m = ResizeModel(F({1, 3}, {0, 5, 10}), {1, 2}, [](onnx::NodeProto& n) {
    SetString(n, "mode", "linear");
    SetString(n, "coordinate_transformation_mode", "align_corners");
  });
  EXPECT_THAT(Values(m.Run()[0]),
              Pointwise(FloatNear(1e-5f), std::vector<float>{0, 2, 4, 6, 8, 10}));
}

TEST(ResizeTest, UnknownModeNamesValue) {
  NodeModel m = ResizeModel(F({1, 2}, {1, 2}), {1, 2},
                            [](onnx::NodeProto& n) { SetString(n, "mode", "bilinear"); });
  m.node_name = "up";
  EXPECT_THAT(ErrorFrom([&] { m.Run(); }),
              AllOf(HasSubstr("node 'up'"), HasSubstr("'bilinear'"), HasSubstr("linear")));
}

TEST(SpatialTest, DepthToSpaceAndBack) {
  const Tensor x = Iota({1, 4, 1, 1});
  const std::vector<float> dcr = Values(
      Unary("DepthToSpace", x, [](onnx::NodeProto& n) { SetInt(n, "blocksize", 2); }).Run()[0]);
  EXPECT_THAT(dcr, ElementsAreArray({1.0f, 2.0f, 3.0f, 4.0f}));
  const Tensor x2 = Iota({1, 8, 1, 1});
  const NodeModel crd = Unary("DepthToSpace", x2, [](onnx::NodeProto& n) {
    SetInt(n, "blocksize", 2);
    SetString(n, "mode", "CRD");
  });
  const NodeModel dcr2 =
      Unary("DepthToSpace", x2, [](onnx::NodeProto& n) { SetInt(n, "blocksize", 2); });
  EXPECT_THAT(Values(crd.Run()[0]),
              ElementsAreArray({1.0f, 2.0f, 3.0f, 4.0f, 5.0f, 6.0f, 7.0f, 8.0f}));
  EXPECT_THAT(Values(dcr2.Run()[0]),
              ElementsAreArray({1.0f, 3.0f, 5.0f, 7.0f, 2.0f, 4.0f, 6.0f, 8.0f}));
  const Tensor space = Iota({1, 1, 2, 4});
  const NodeModel s2d =
      Unary("SpaceToDepth", space, [](onnx::NodeProto& n) { SetInt(n, "blocksize", 2); });
  const Tensor depth = s2d.Run()[0];
  EXPECT_EQ(depth.shape(), (std::vector<std::int64_t>{1, 4, 1, 2}));
  EXPECT_THAT(Values(depth), ElementsAreArray({1.0f, 3.0f, 2.0f, 4.0f, 5.0f, 7.0f, 6.0f, 8.0f}));
}

// Values in [-1, 1) from integer arithmetic: sums of their products round differently in
// different orders, so equal bits mean the same order.
Tensor Pattern(std::vector<std::int64_t> shape, std::size_t seed) {
  std::vector<float> v(static_cast<std::size_t>(ElementCount(shape)));
  for (std::size_t i = 0; i < v.size(); ++i) {
    v[i] = static_cast<float>(static_cast<int>((i * 7919 + seed * 104729) % 2003) - 1001) / 1001.0f;
  }
  return F(std::move(shape), v);
}

void ExpectSameBits(const Tensor& a, const Tensor& b, const std::string& what) {
  ASSERT_EQ(a.shape(), b.shape()) << what;
  const std::span<const float> x = a.values<float>(), y = b.values<float>();
  for (std::size_t i = 0; i < x.size(); ++i) {
    ASSERT_EQ(std::bit_cast<std::uint32_t>(x[i]), std::bit_cast<std::uint32_t>(y[i]))
        << what << ", output " << i << ": " << x[i] << " vs " << y[i];
  }
}

// On the AVX-512 path a strided convolution reads B from its input's phase planes (conv.cc's
// PreparePadded) instead of gathering im2col strips, and must give their bits: the AVX2 path's
// product (strips, another tile) sums each output in the same k order. Odd sizes, output
// channels that leave a partial tile, mixed and odd strides, dilation, even and 1x1 kernels. The
// next three take the channel tiles (conv.cc's ChooseProduct): a 7x7 stem of 40 channels, one
// of 24 whose padded grid is more than 5 % wider, and 2 groups of 32. The last three have no
// pads and 32 channels or more, so the channel tiles read their input in place: a strided 1x1
// downsampling, a 3x3 at strides 1 and 2, a dilated 2x2 at strides 3 and 1.
TEST(ConvTest, PhasePlanesGiveTheBitsOfTheIm2colStrips) {
  struct Geometry {
    std::vector<std::int64_t> x, w, strides, pads, dilations;
    std::int64_t group = 1;
  };
  const std::vector<Geometry> geometries = {
      {{1, 5, 13, 70}, {9, 5, 3, 3}, {2, 2}, {1, 1, 1, 1}, {1, 1}},
      {{1, 3, 20, 66}, {16, 3, 5, 5}, {2, 2}, {2, 2, 2, 2}, {1, 1}},
      {{1, 3, 19, 64}, {8, 3, 7, 7}, {2, 2}, {3, 3, 3, 3}, {1, 1}},
      {{2, 6, 10, 64}, {11, 6, 1, 1}, {2, 2}, {0, 0, 0, 0}, {1, 1}},
      {{1, 4, 9, 40}, {8, 4, 3, 3}, {2, 1}, {1, 0, 1, 2}, {1, 1}},
      {{1, 2, 12, 97}, {8, 2, 3, 3}, {3, 3}, {1, 1, 1, 1}, {1, 1}},
      {{1, 3, 14, 68}, {8, 3, 3, 3}, {2, 2}, {2, 2, 2, 2}, {2, 2}},
      {{1, 4, 10, 64}, {8, 4, 2, 2}, {2, 2}, {0, 0, 0, 0}, {1, 1}},
      {{1, 3, 24, 130}, {40, 3, 7, 7}, {2, 2}, {3, 3, 3, 3}, {1, 1}},
      {{1, 16, 14, 18}, {24, 16, 3, 3}, {2, 2}, {1, 1, 1, 1}, {1, 1}},
      {{1, 8, 10, 12}, {64, 4, 3, 3}, {1, 1}, {1, 1, 1, 1}, {1, 1}, 2},
      {{1, 8, 12, 40}, {40, 8, 1, 1}, {2, 2}, {0, 0, 0, 0}, {1, 1}},
      {{1, 4, 11, 30}, {64, 4, 3, 3}, {1, 2}, {0, 0, 0, 0}, {1, 1}},
      {{1, 3, 13, 45}, {32, 3, 2, 2}, {3, 1}, {0, 0, 0, 0}, {2, 2}},
  };
  if (!KernelPathSupported(KernelPath::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  for (const Geometry& g : geometries) {
    const rsim::testing::KernelPathGuard restore;  // each turn's path undone
    NodeModel m = ConvModel(Pattern(g.x, 1), Pattern(g.w, 2), [&](onnx::NodeProto& n) {
      SetInts(n, "strides", g.strides);
      SetInts(n, "pads", g.pads);
      SetInts(n, "dilations", g.dilations);
      if (g.group != 1) SetInt(n, "group", g.group);
    });
    m.constants.push_back({"B", Pattern({g.w[0]}, 3)});
    m.order.push_back("B");
    const std::string what = "x " + ShapeString(g.x) + ", w " + ShapeString(g.w) + ", strides " +
                             ShapeString(g.strides) + ", group " + std::to_string(g.group);
    SetKernelPath(KernelPath::kScalar);
    const Tensor eigen = m.Run()[0];
    SetKernelPath(KernelPath::kAvx2);
    const Tensor strips = m.Run()[0];
    EXPECT_THAT(Values(strips), Pointwise(FloatNear(1e-5f), Values(eigen))) << what;
    for (KernelPath path : SupportedKernelPaths()) {
      if (path == KernelPath::kScalar) continue;
      SetKernelPath(path);
      ExpectSameBits(m.Run()[0], strips, what + " on " + std::string(KernelPathName(path)));
    }
  }
}

// A convolution deeper than one block of k of the AVX-512 channel tiles (120 channels x 9 taps
// > 1024) sums in two blocks, its partial sums kept between them (ChannelTiledConv): the bits of
// AVX2's unblocked product. Rows of 20 outputs make the padded grid 10 % wider, so the AVX-512
// path takes the channel tiles.
TEST(ConvTest, ADeepConvolutionGivesTheSameBitsOnEveryKernelPath) {
  NodeModel m =
      ConvModel(Pattern({1, 120, 9, 20}, 6), Pattern({13, 120, 3, 3}, 7), [](onnx::NodeProto& n) {
        SetInts(n, "pads", {1, 1, 1, 1});
      });
  m.constants.push_back({"B", Pattern({13}, 8)});
  m.order.push_back("B");
  if (!KernelPathSupported(KernelPath::kAvx2)) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  SetKernelPath(KernelPath::kScalar);
  const Tensor eigen = m.Run()[0];
  SetKernelPath(KernelPath::kAvx2);
  const Tensor avx2 = m.Run()[0];
  EXPECT_THAT(Values(avx2), Pointwise(FloatNear(1e-4f), Values(eigen)));
  for (KernelPath path : SupportedKernelPaths()) {
    if (path == KernelPath::kScalar) continue;
    SetKernelPath(path);
    ExpectSameBits(m.Run()[0], avx2, "on " + std::string(KernelPathName(path)));
  }
}

// Inputs of 63 and 64 columns pad to the same 65 under SAME_UPPER at stride 2 (pads 1 + 1 and
// 0 + 1): one executor fed both in turn must not keep the first one's values where the second
// one pads.
TEST(ConvTest, AnInputOfAnotherSizeWithTheSamePaddedSizeIsPaddedAfresh) {
  auto model = [](std::int64_t width) {
    return ConvModel(Pattern({1, 2, 40, width}, 4), Pattern({8, 2, 3, 3}, 5),
                     [](onnx::NodeProto& n) {
                       SetInts(n, "strides", {2, 2});
                       SetString(n, "auto_pad", "SAME_UPPER");
                     });
  };
  const NodeModel narrow = model(63), wide = model(64);
  const Model shared = Model::FromBytes(wide.Bytes(), "inline.onnx");
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {
    SetKernelPath(path);
    Executor executor(shared);
    for (const NodeModel* m : {&wide, &narrow, &wide}) {
      const Tensor* fed[] = {&m->inputs[0].tensor};
      executor.Run(fed);
      ExpectSameBits(executor.output(0), m->Run()[0],
                     "width " + std::to_string(m->inputs[0].tensor.dim(3)) + " on " +
                         std::string(KernelPathName(path)));
    }
  }
}

TEST(ConvTest, RepeatedRunsReuseBuffersAndRepeatResults) {
  const NodeModel m = ConvModel(Iota({2, 3, 9, 11}), Iota({4, 3, 3, 3}), [](onnx::NodeProto& n) {
    SetInts(n, "pads", {1, 0, 1, 2});
    SetInts(n, "strides", {2, 1});
  });
  const Model model = Model::FromBytes(m.Bytes(), "inline.onnx");
  Executor executor(model);
  const Tensor* fed[] = {&m.inputs[0].tensor};
  executor.Run(fed);
  const std::vector<float> first = Values(executor.output(0));
  const std::size_t bytes = executor.buffer_bytes();
  executor.Run(fed);
  EXPECT_EQ(executor.buffer_bytes(), bytes);
  EXPECT_EQ(Values(executor.output(0)), first);
}

}  // namespace
}  // namespace rsim::nn
