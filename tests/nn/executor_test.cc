// The model loader, the executor and the op registry on small graphs built here with the ONNX
// protobuf API: load errors, the listing of unsupported ops, broadcasting, dynamic batch, input
// checks, constant folding, fusion, kernel errors, buffer reuse, the constant-weight MatMul and
// Gemm paths, Relu's special values, per-node profiling.

#include <onnx/onnx_pb.h>

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>

#include "core/error.h"
#include "nn/executor.h"
#include "nn/graph_builder.h"
#include "nn/kernel.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/ops/sgemm.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using ::testing::Not;

template <typename Fn>
std::string InputErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError";
  return "";
}

template <typename Fn>
std::string ErrorOf(Fn&& fn) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an rsim::Error";
  return "";
}

TEST(ModelTest, LoadErrorsNameTheFileAndTheProblem) {
  EXPECT_THAT(InputErrorOf([] { Model::Load("/nonexistent/m.onnx"); }),
              HasSubstr("/nonexistent/m.onnx: error: no such model file"));
  EXPECT_THAT(InputErrorOf([] { Model::FromBytes("\x01\x02garbage", "bad.onnx"); }),
              HasSubstr("bad.onnx: error: not an ONNX model"));
  GraphBuilder old(12);
  old.Input("x", onnx::TensorProto::FLOAT, {2}).Output("y").Node("Relu", {"x"}, {"y"});
  EXPECT_THAT(InputErrorOf([&] { old.Build("test.onnx"); }),
              AllOf(HasSubstr("test.onnx: error: unsupported opset of the default ONNX domain"),
                    HasSubstr("got 12; expected 13 to 17")));
  GraphBuilder newer(18);
  newer.Input("x", onnx::TensorProto::FLOAT, {2}).Output("y").Node("Relu", {"x"}, {"y"});
  EXPECT_THAT(InputErrorOf([&] { newer.Build("test.onnx"); }),
              HasSubstr("got 18; expected 13 to 17"));
  GraphBuilder ir(17);
  ir.proto().set_ir_version(2);
  EXPECT_THAT(InputErrorOf([&] { ir.Build("test.onnx"); }),
              HasSubstr("unsupported IR version; got 2; expected ir_version 3 to 10"));
  GraphBuilder no_opset(17);
  no_opset.proto().mutable_opset_import(0)->set_domain("ai.onnx.ml");
  EXPECT_THAT(InputErrorOf([&] { no_opset.Build("test.onnx"); }),
              HasSubstr("imports no opset of the default ONNX domain"));
  GraphBuilder meta(17);
  for (int i = 0; i < 2; ++i) {
    onnx::StringStringEntryProto* e = meta.proto().add_metadata_props();
    e->set_key("schedule");
    e->set_value("x");
  }
  EXPECT_THAT(InputErrorOf([&] { meta.Build("test.onnx"); }),
              HasSubstr("duplicate metadata_props key; got 'schedule'"));
}

// Values ONNX's own shape inference (libonnx 1.12) would divide by are refused first, with the
// node and the value: a zero stride was a SIGFPE inside the library (a fuzzer find, now in
// tests/fuzz/corpus/onnx_model/regress_conv_zero_stride.onnx).
TEST(ModelTest, WhatShapeInferenceDividesByIsCheckedFirst) {
  GraphBuilder conv;
  conv.Input("x", onnx::TensorProto::FLOAT, {1, 1, 8, 8}).Output("y");
  conv.FloatInitializer("w", {1, 1, 3, 3}, std::vector<float>(9, 1.0f));
  onnx::NodeProto& node = conv.Node("Conv", {"x", "w"}, {"y"}, "stem");
  onnx::AttributeProto* strides = node.add_attribute();
  strides->set_name("strides");
  strides->set_type(onnx::AttributeProto::INTS);
  strides->add_ints(0);
  strides->add_ints(2);
  EXPECT_THAT(InputErrorOf([&] { conv.Build("test.onnx"); }),
              AllOf(HasSubstr("test.onnx: error: node 'stem' (Conv): attribute strides has an "
                              "entry below 1"),
                    HasSubstr("got [0, 2]; expected every entry positive")));

  GraphBuilder split;
  split.Input("x", onnx::TensorProto::FLOAT, {4}).Output("x");
  split.Node("Split", {"x"}, {}, "nowhere");
  EXPECT_THAT(InputErrorOf([&] { split.Build("test.onnx"); }),
              HasSubstr("node 'nowhere' (Split) has no outputs; expected at least one output"));

  GraphBuilder reshape;
  reshape.Input("x", onnx::TensorProto::FLOAT, {4}).Output("y").Int64Initializer("s", {0, -1});
  onnx::NodeProto& r = reshape.Node("Reshape", {"x", "s"}, {"y"}, "flat");
  onnx::AttributeProto* allow = r.add_attribute();
  allow->set_name("allowzero");
  allow->set_type(onnx::AttributeProto::INT);
  allow->set_i(1);
  EXPECT_THAT(InputErrorOf([&] { reshape.Build("test.onnx"); }),
              HasSubstr("node 'flat' (Reshape): with allowzero=1 the shape 's' holds both 0 and "
                        "-1"));
  r.mutable_attribute(0)->set_i(0);  // a 0 that copies the input's dimension is fine
  EXPECT_NO_THROW(reshape.Build("test.onnx"));
}

TEST(ModelTest, ExposesInputsOutputsMetadataAndHistogram) {
  GraphBuilder b;
  b.Input("obs", onnx::TensorProto::FLOAT, {-1, 3}, {"batch"})
      .FloatInitializer("w", {3, 2}, {1, 2, 3, 4, 5, 6})
      .Output("y");
  GraphBuilder::SetType(b.proto().mutable_graph()->add_input(), "w", onnx::TensorProto::FLOAT,
                        {3, 2});  // IR < 4 style: the initializer is also listed as an input
  b.Node("MatMul", {"obs", "w"}, {"h"});
  b.Node("Relu", {"h"}, {"y"});
  onnx::StringStringEntryProto* e = b.proto().add_metadata_props();
  e->set_key("rsim.schedule");
  e->set_value("ddim");
  const Model model = b.Build("test.onnx");
  ASSERT_EQ(model.inputs().size(), 1u);  // the initializer listed as an input is not one
  EXPECT_EQ(model.inputs()[0].TypeString(), "float32[batch, 3]");
  // shape inference fills the output's shape
  EXPECT_EQ(model.outputs()[0].TypeString(), "float32[batch, 2]");
  EXPECT_EQ(model.metadata().at("rsim.schedule"), "ddim");
  EXPECT_EQ(model.op_histogram().at("MatMul"), 1);
  EXPECT_EQ(model.parameter_count(), 6);
  EXPECT_EQ(model.producer_name(), "rsim");
}

TEST(ExecutorTest, ListsEveryUnsupportedNodeAtOnce) {
  const std::filesystem::path file =
      std::filesystem::path(RSIM_TESTDATA_DIR) / "nn" / "unsupported_ops.onnx";
  const Model model = Model::Load(file);
  try {
    Executor executor(model);
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    ASSERT_EQ(e.diagnostics().size(), 3u) << e.what();
    EXPECT_THAT(e.what(), AllOf(HasSubstr("node 'det_node': unsupported op Det-11"),
                                HasSubstr("node 'nonzero_node': unsupported op NonZero-13"),
                                HasSubstr("node 'custom_node': unsupported op "
                                          "com.example.Frobnicate"),
                                HasSubstr(file.string()), Not(HasSubstr("relu_ok"))));
  }
}

TEST(ExecutorTest, UnsupportedAttributeIsListedWithTheNode) {
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {2}).Output("y", onnx::TensorProto::FLOAT16);
  onnx::NodeProto& cast = b.Node("Cast", {"x"}, {"y"}, "to_half");
  onnx::AttributeProto* to = cast.add_attribute();
  to->set_name("to");
  to->set_type(onnx::AttributeProto::INT);
  to->set_i(onnx::TensorProto::FLOAT16);
  const Model model = b.Build("test.onnx");
  EXPECT_THAT(InputErrorOf([&] { Executor executor(model); }),
              AllOf(HasSubstr("node 'to_half': unsupported Cast-13: cast to FLOAT16")));
}

TEST(ExecutorTest, BroadcastsLikeNumpy) {
  GraphBuilder b;
  b.Input("a", onnx::TensorProto::FLOAT, {2, 3, 4})
      .Input("b", onnx::TensorProto::FLOAT, {3, 1})
      .Input("c", onnx::TensorProto::BOOL, {4})
      .Output("sum")
      .Output("picked");
  b.Node("Add", {"a", "b"}, {"sum"});
  b.Node("Where", {"c", "a", "b"}, {"picked"});
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  std::vector<float> av(24);
  for (int i = 0; i < 24; ++i) av[static_cast<std::size_t>(i)] = static_cast<float>(i);
  const Tensor a = Tensor::From<float>({2, 3, 4}, std::span<const float>(av));
  const Tensor bt = Tensor::From<float>({3, 1}, {100, 200, 300});
  const Tensor c = Tensor::From<bool>({4}, {true, false, true, false});
  const std::map<std::string, Tensor> out = executor.Run({{"a", a}, {"b", bt}, {"c", c}});
  const Tensor& sum = out.at("sum");
  ASSERT_EQ(sum.shape(), std::vector<std::int64_t>({2, 3, 4}));
  for (std::int64_t n = 0; n < 2; ++n) {
    for (std::int64_t i = 0; i < 3; ++i) {
      for (std::int64_t j = 0; j < 4; ++j) {
        const std::int64_t k = (n * 3 + i) * 4 + j;
        EXPECT_EQ(sum.data<float>()[k], static_cast<float>(k) + 100.0f * static_cast<float>(i + 1));
        EXPECT_EQ(out.at("picked").data<float>()[k],
                  j % 2 == 0 ? static_cast<float>(k) : 100.0f * static_cast<float>(i + 1));
      }
    }
  }
  const Tensor bad = Tensor::From<float>({3, 2}, {1, 2, 3, 4, 5, 6});
  GraphBuilder d;
  d.Input("a", onnx::TensorProto::FLOAT, {-1, -1}).Input("b", onnx::TensorProto::FLOAT, {-1, -1});
  d.Output("s").Node("Add", {"a", "b"}, {"s"}, "adder");
  const Model dm = d.Build("test.onnx");
  Executor de(dm);
  const Tensor a2 = Tensor::From<float>({2, 3}, {1, 2, 3, 4, 5, 6});
  EXPECT_THAT(ErrorOf([&] {
                de.Run({{"a", a2}, {"b", bad}});
              }),
              AllOf(HasSubstr("node 'adder' (Add)"),
                    HasSubstr("shapes [2, 3] and [3, 2] do not broadcast")));
}

// Every permutation of a [37, 3, 21] input, against the index arithmetic: three of them take
// StridedCopy's blocked transpose (the last output dimension strided in the input, the one
// before it contiguous), with blocks of 16 left partial in both directions.
TEST(ExecutorTest, TransposeGivesEveryPermutation) {
  const std::vector<std::int64_t> shape = {37, 3, 21};
  std::vector<float> xv(37 * 3 * 21);
  for (std::size_t i = 0; i < xv.size(); ++i) xv[i] = static_cast<float>(i);
  const Tensor x = Tensor::From<float>(shape, std::span<const float>(xv));
  std::vector<std::int64_t> perm = {0, 1, 2};
  do {
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, shape).Output("y");
    GraphBuilder::SetInts(b.Node("Transpose", {"x"}, {"y"}), "perm", perm);
    const Model model = b.Build("test.onnx");
    Executor executor(model);
    const Tensor y = executor.Run({{"x", x}}).at("y");
    const std::vector<std::int64_t> want_shape = {shape[static_cast<std::size_t>(perm[0])],
                                                  shape[static_cast<std::size_t>(perm[1])],
                                                  shape[static_cast<std::size_t>(perm[2])]};
    ASSERT_EQ(y.shape(), want_shape) << "perm " << perm[0] << perm[1] << perm[2];
    std::int64_t o = 0;
    std::array<std::int64_t, 3> at{};
    for (at[0] = 0; at[0] < want_shape[0]; ++at[0]) {
      for (at[1] = 0; at[1] < want_shape[1]; ++at[1]) {
        for (at[2] = 0; at[2] < want_shape[2]; ++at[2], ++o) {
          std::array<std::int64_t, 3> in{};
          for (std::size_t d = 0; d < 3; ++d) in[static_cast<std::size_t>(perm[d])] = at[d];
          const std::int64_t i = (in[0] * 3 + in[1]) * 21 + in[2];
          ASSERT_EQ(y.data<float>()[o], static_cast<float>(i))
              << "perm " << perm[0] << perm[1] << perm[2] << " at output " << o;
        }
      }
    }
  } while (std::next_permutation(perm.begin(), perm.end()));
}

TEST(ExecutorTest, BatchedMatMulBroadcastsBatchDimensions) {
  GraphBuilder b;
  b.Input("a", onnx::TensorProto::FLOAT, {2, 1, 3, 4})
      .Input("b", onnx::TensorProto::FLOAT, {5, 4, 2})
      .Output("y");
  b.Node("MatMul", {"a", "b"}, {"y"});
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  std::vector<float> av(24), bv(40);
  for (std::size_t i = 0; i < av.size(); ++i) av[i] = 0.5f * static_cast<float>(i) - 3.0f;
  for (std::size_t i = 0; i < bv.size(); ++i) bv[i] = 0.25f * static_cast<float>(i % 7) - 1.0f;
  const Tensor a = Tensor::From<float>({2, 1, 3, 4}, std::span<const float>(av));
  const Tensor bt = Tensor::From<float>({5, 4, 2}, std::span<const float>(bv));
  const std::map<std::string, Tensor> out = executor.Run({{"a", a}, {"b", bt}});
  const Tensor& y = out.at("y");
  ASSERT_EQ(y.shape(), std::vector<std::int64_t>({2, 5, 3, 2}));
  for (int n = 0; n < 2; ++n) {
    for (int m = 0; m < 5; ++m) {
      for (int i = 0; i < 3; ++i) {
        for (int j = 0; j < 2; ++j) {
          float expect = 0;
          for (int k = 0; k < 4; ++k) expect += av[(n * 3 + i) * 4 + k] * bv[(m * 4 + k) * 2 + j];
          EXPECT_FLOAT_EQ(y.data<float>()[((n * 5 + m) * 3 + i) * 2 + j], expect);
        }
      }
    }
  }
}

// x [batch, 4] -> Reshape(x, [0, 2, 2]) -> ReduceSum over the last axis, with a shape subgraph.
GraphBuilder DynamicBatchGraph() {
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {-1, 4}, {"batch"})
      .Input("m", onnx::TensorProto::FLOAT, {-1, 1}, {"batch"})
      .Int64Initializer("shape", {0, 2, 2})
      .Int64Initializer("axes", {-1})
      .Output("y");
  b.Node("Reshape", {"x", "shape"}, {"r"});
  b.Node("ReduceSum", {"r", "axes"}, {"s"}, "sum");
  b.Node("Flatten", {"s"}, {"f"});
  b.Node("Mul", {"f", "m"}, {"y"});
  return b;
}

TEST(ExecutorTest, DynamicBatchBindsAtRunTimeAndChecksInputs) {
  const Model model = DynamicBatchGraph().Build("test.onnx");
  Executor executor(model);
  for (std::int64_t batch : {1, 5, 2}) {
    std::vector<float> xv(static_cast<std::size_t>(batch * 4));
    for (std::size_t i = 0; i < xv.size(); ++i) xv[i] = static_cast<float>(i);
    const Tensor x = Tensor::From<float>({batch, 4}, std::span<const float>(xv));
    const std::vector<float> mv(static_cast<std::size_t>(batch), 2.0f);
    const Tensor m = Tensor::From<float>({batch, 1}, std::span<const float>(mv));
    const std::map<std::string, Tensor> out = executor.Run({{"x", x}, {"m", m}});
    const Tensor& y = out.at("y");
    ASSERT_EQ(y.shape(), std::vector<std::int64_t>({batch, 2}));
    for (std::int64_t i = 0; i < batch * 2; ++i) {
      EXPECT_EQ(y.data<float>()[i], 2.0f * static_cast<float>(4 * i + 1));
    }
  }
  const Tensor x = Tensor(DType::kFloat32, {2, 4});
  const Tensor m3 = Tensor(DType::kFloat32, {3, 1});
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", x}, {"m", m3}});
              }),
              AllOf(HasSubstr("test.onnx: input 'm': error: dimension 0 ('batch') is 3"),
                    HasSubstr("expected 2, the value another input binds 'batch' to")));
  const Tensor wrong_dim = Tensor(DType::kFloat32, {2, 5});
  const Tensor m2 = Tensor(DType::kFloat32, {2, 1});
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", wrong_dim}, {"m", m2}});
              }),
              AllOf(HasSubstr("input 'x': error: dimension 1 is 5"),
                    HasSubstr("expected 4 (float32[batch, 4])")));
  const Tensor wrong_type = Tensor(DType::kInt64, {2, 4});
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", wrong_type}, {"m", m2}});
              }),
              HasSubstr("input 'x': error: wrong element type; got int64; expected float32"));
  const Tensor wrong_rank = Tensor(DType::kFloat32, {8});
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", wrong_rank}, {"m", m2}});
              }),
              HasSubstr("wrong rank; got float32[8]; expected float32[batch, 4]"));
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", x}});
              }),
              HasSubstr("input 'm': error: missing input"));
  EXPECT_THAT(InputErrorOf([&] {
                executor.Run({{"x", x}, {"m", m2}, {"z", m2}});
              }),
              HasSubstr("the model has no input named 'z'; expected one of: x, m"));
}

TEST(ExecutorTest, ReusesBuffersForRepeatedShapes) {
  const Model model = DynamicBatchGraph().Build("test.onnx");
  Executor executor(model);
  const Tensor x8 = Tensor(DType::kFloat32, {8, 4});
  const Tensor m8 = Tensor(DType::kFloat32, {8, 1});
  const Tensor x2 = Tensor(DType::kFloat32, {2, 4});
  const Tensor m2 = Tensor(DType::kFloat32, {2, 1});
  const Tensor* big[] = {&x8, &m8};
  const Tensor* small[] = {&x2, &m2};
  executor.Run(big);
  const std::size_t bytes = executor.buffer_bytes();
  const float* before = executor.output(0).data<float>();
  for (int i = 0; i < 3; ++i) {
    executor.Run(small);
    executor.Run(big);
  }
  EXPECT_EQ(executor.buffer_bytes(), bytes);
  EXPECT_EQ(executor.output(0).data<float>(), before) << "the output buffer moved";
}

// Values whose lifetimes do not overlap share a buffer; a value still to be read, or a graph
// output, is never overwritten by a later step.
TEST(ExecutorTest, SharesBuffersOnlyBetweenValuesThatAreNotAliveTogether) {
  constexpr int kN = 1000;
  GraphBuilder chain;
  chain.Input("x", onnx::TensorProto::FLOAT, {kN}).Output("y");
  chain.Node("Neg", {"x"}, {"a"});
  chain.Node("Neg", {"a"}, {"b"});
  chain.Node("Neg", {"b"}, {"c"});
  chain.Node("Neg", {"c"}, {"d"});
  chain.Node("Neg", {"d"}, {"y"});
  const Model chain_model = chain.Build("test.onnx");
  Executor chained(chain_model);
  std::vector<float> xv(kN);
  for (int i = 0; i < kN; ++i) xv[i] = static_cast<float>(i);
  const Tensor x = Tensor::From<float>({kN}, std::span<const float>(xv));
  const Tensor* inputs[] = {&x};
  chained.Run(inputs);
  EXPECT_EQ(chained.output(0).data<float>()[7], -7.0f);
  // a..d alternate between two buffers, y has its own: 3 buffers of kN floats, not 5
  EXPECT_LT(chained.buffer_bytes(), 4u * kN * sizeof(float));

  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {kN}).Output("kept").Output("y");
  b.Node("Relu", {"x"}, {"kept"});  // a graph output, computed first
  b.Node("Neg", {"x"}, {"long"});   // read again at the end
  b.Node("Neg", {"long"}, {"t1"});
  b.Node("Neg", {"t1"}, {"t2"});
  b.Node("Neg", {"t2"}, {"t3"});
  b.Node("Add", {"t3", "long"}, {"y"});  // x + (-x) = 0 only if `long` survived
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  executor.Run(inputs);
  for (int i = 0; i < kN; ++i) {
    ASSERT_EQ(executor.output(0).data<float>()[i], xv[i]) << "the graph output was overwritten";
    ASSERT_EQ(executor.output(1).data<float>()[i], 0.0f) << "a live value was overwritten";
  }
}

// A Reshape (Flatten, Squeeze, Unsqueeze, Identity) whose input nothing reads afterwards takes
// that input's buffer and only relabels the shape. An input still to be read, a graph output and
// a graph input are copied instead, and keep their values.
TEST(ExecutorTest, ReshapeTakesOverTheBufferOfAnInputNothingReadsLater) {
  constexpr int kN = 1200;
  std::vector<float> xv(kN);
  for (int i = 0; i < kN; ++i) xv[i] = static_cast<float>(i) - 100.0f;
  const Tensor x = Tensor::From<float>({kN}, std::span<const float>(xv));
  const Tensor* inputs[] = {&x};

  GraphBuilder chain;
  chain.Input("x", onnx::TensorProto::FLOAT, {kN}).Output("y");
  chain.Int64Initializer("s1", {10, -1}).Int64Initializer("axes", {0});
  chain.Node("Neg", {"x"}, {"a"});
  chain.Node("Reshape", {"a", "s1"}, {"b"});
  chain.Node("Unsqueeze", {"b", "axes"}, {"c"});
  chain.Node("Squeeze", {"c", "axes"}, {"d"});
  chain.Node("Flatten", {"d"}, {"e"});
  chain.Node("Identity", {"e"}, {"y"});
  const Model chain_model = chain.Build("test.onnx");
  Executor chained(chain_model);
  chained.Run(inputs);
  ASSERT_EQ(chained.output(0).shape(), (std::vector<std::int64_t>{10, kN / 10}));
  for (int i = 0; i < kN; ++i) ASSERT_EQ(chained.output(0).data<float>()[i], -xv[i]) << i;
  // a..y are one buffer; with copies they alternate between two
  EXPECT_LT(chained.buffer_bytes(), 2u * kN * sizeof(float));
  chained.Run(inputs);  // and again, from the relabelled buffer
  EXPECT_EQ(chained.output(0).data<float>()[kN - 1], -xv[kN - 1]);

  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {kN}).Output("kept").Output("y").Output("z");
  b.Int64Initializer("s1", {2, -1}).Int64Initializer("s2", {-1});
  b.Node("Neg", {"x"}, {"kept"});  // a graph output, reshaped below
  b.Node("Reshape", {"kept", "s1"}, {"k2"});
  b.Node("Neg", {"k2"}, {"long"});  // read again at the end
  b.Node("Reshape", {"long", "s2"}, {"l2"});
  b.Node("Neg", {"l2"}, {"t"});
  b.Node("Reshape", {"t", "s1"}, {"t2"});  // t is not read later: in place
  b.Node("Add", {"t2", "long"}, {"y"});    // -long + long = 0 only if `long` survived
  b.Node("Reshape", {"x", "s1"}, {"z"});   // the caller's tensor: copied
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  executor.Run(inputs);
  for (int i = 0; i < kN; ++i) {
    ASSERT_EQ(executor.output(0).data<float>()[i], -xv[i]) << "the graph output was overwritten";
    ASSERT_EQ(executor.output(1).data<float>()[i], 0.0f) << "a live value was overwritten";
    ASSERT_EQ(executor.output(2).data<float>()[i], xv[i]);
  }
  EXPECT_EQ(executor.output(0).shape(), (std::vector<std::int64_t>{kN}));
  EXPECT_EQ(x.shape(), (std::vector<std::int64_t>{kN}));

  // A bad shape is still an error naming both element counts, in place or not.
  GraphBuilder bad;
  bad.Input("x", onnx::TensorProto::FLOAT, {kN}).Output("y");
  bad.Int64Initializer("s", {7, 3});
  bad.Node("Neg", {"x"}, {"a"});
  bad.Node("Reshape", {"a", "s"}, {"y"}, "to_7x3");
  const Model bad_model = bad.Build("test.onnx");
  Executor refusing(bad_model);
  try {
    refusing.Run(inputs);
    ADD_FAILURE() << "reshaping 1200 elements to [7, 3] was accepted";
  } catch (const Error& e) {
    EXPECT_THAT(e.what(), HasSubstr("node 'to_7x3' (Reshape): cannot reshape [1200] (1200 "
                                    "elements) to [7, 3] (21)"));
  }
}

// Elementwise ops and Softmax run in place on an input nothing reads later: a chain of them is
// one buffer. An input 0 that broadcasts to a larger output is copied aside first.
TEST(ExecutorTest, ElementwiseOpsAndSoftmaxRunInPlaceOnAValueNothingReadsLater) {
  constexpr int kRows = 4, kN = 300;
  std::vector<float> xv(kRows * kN);
  for (std::size_t i = 0; i < xv.size(); ++i) xv[i] = 0.01f * static_cast<float>(i % 97) - 0.3f;
  const Tensor x = Tensor::From<float>({kRows, kN}, std::span<const float>(xv));
  GraphBuilder chain;
  chain.Input("x", onnx::TensorProto::FLOAT, {kRows, kN}).Output("y");
  chain.FloatInitializer("half", {kRows, 1}, {0.5f, 0.5f, 0.5f, 0.5f});
  chain.Node("Neg", {"x"}, {"a"});
  chain.Node("Mul", {"a", "half"}, {"b"});  // a row scale, as a spatial softmax's sharpness
  chain.Node("Softmax", {"b"}, {"c"});
  chain.Node("Relu", {"c"}, {"y"});
  const Model chain_model = chain.Build("test.onnx");
  Executor chained(chain_model);
  const Tensor* inputs[] = {&x};
  chained.Run(inputs);
  for (int r = 0; r < kRows; ++r) {
    double sum = 0;
    for (int j = 0; j < kN; ++j) sum += std::exp(-0.5 * xv[r * kN + j]);
    for (int j = 0; j < kN; ++j) {
      ASSERT_NEAR(chained.output(0).data<float>()[r * kN + j],
                  std::exp(-0.5 * xv[r * kN + j]) / sum, 1e-6)
          << r << ", " << j;
    }
  }
  EXPECT_LT(chained.buffer_bytes(), 2u * kRows * kN * sizeof(float));

  GraphBuilder b;
  b.Input("u", onnx::TensorProto::FLOAT, {3}).Input("v", onnx::TensorProto::FLOAT, {2, 3});
  b.Output("y");
  b.Node("Neg", {"u"}, {"a"});
  b.Node("Sub", {"a", "v"}, {"y"});  // a [3] broadcasts to [2, 3]
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  const Tensor u = Tensor::From<float>({3}, {1.0f, 2.0f, 3.0f});
  const Tensor v = Tensor::From<float>({2, 3}, {10.0f, 20.0f, 30.0f, 40.0f, 50.0f, 60.0f});
  const Tensor* uv[] = {&u, &v};
  for (int call = 0; call < 2; ++call) {
    executor.Run(uv);
    ASSERT_EQ(executor.output(0).shape(), (std::vector<std::int64_t>{2, 3}));
    EXPECT_THAT(executor.output(0).values<float>(),
                ::testing::ElementsAre(-11.0f, -22.0f, -33.0f, -41.0f, -52.0f, -63.0f))
        << "call " << call;
  }
}

// A MatMul by a constant 2-D weight takes the sgemm path where the CPU has AVX2 (a linear layer,
// N = 19), or dot products four columns at a time when N is under a tile (N = 7: a block of four
// and one of three; N = 2: a spatial softmax's grid). Every path must give numpy's matmul, for a
// batched and for a 1-D left operand, with K off the kernels' block sizes.
TEST(ExecutorTest, MatMulByAConstantWeightIsNumpysMatmul) {
  constexpr int kK = 37;
  for (const int kN : {19, 7, 2}) {
    std::vector<float> w(kK * kN);
    for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.125f * static_cast<float>(i % 11) - 0.5f;
    for (const std::vector<std::int64_t>& shape :
         {std::vector<std::int64_t>{2, 7, kK}, std::vector<std::int64_t>{kK}}) {
      GraphBuilder b;
      b.Input("x", onnx::TensorProto::FLOAT, shape).FloatInitializer("w", {kK, kN}, w).Output("y");
      b.Node("MatMul", {"x", "w"}, {"y"});
      const Model model = b.Build("test.onnx");
      Executor executor(model);
      std::int64_t rows = 1;
      for (std::size_t d = 0; d + 1 < shape.size(); ++d) rows *= shape[d];
      std::vector<float> xv(static_cast<std::size_t>(rows * kK));
      for (std::size_t i = 0; i < xv.size(); ++i) xv[i] = 0.01f * static_cast<float>(i) - 1.0f;
      const std::map<std::string, Tensor> out =
          executor.Run({{"x", Tensor::From<float>(shape, std::span<const float>(xv))}});
      const Tensor& y = out.at("y");
      std::vector<std::int64_t> expected_shape = shape;
      expected_shape.back() = kN;
      ASSERT_EQ(y.shape(), expected_shape);
      for (std::int64_t r = 0; r < rows; ++r) {
        for (int j = 0; j < kN; ++j) {
          double expect = 0;
          for (int k = 0; k < kK; ++k) expect += double(xv[r * kK + k]) * w[k * kN + j];
          EXPECT_NEAR(y.data<float>()[r * kN + j], expect, 1e-5)
              << "N " << kN << " row " << r << " col " << j;
        }
      }
    }
  }
}

// A Gemm by a constant weight (transB, as torch exports a linear layer) with a bias of [n] or
// [1, n] is x W^T + b for 1 and 7 rows (Eigen's product) and for 8 and 33 (the sgemm), on every
// kernel path; the vector paths give one set of bits (nn::BitsOf).
TEST(ExecutorTest, GemmByAConstantWeightIsXTimesWTransposedPlusBias) {
  constexpr int kK = 37, kN = 21;
  std::vector<float> w(kK * kN), bias(kN);
  for (std::size_t i = 0; i < w.size(); ++i) w[i] = 0.125f * static_cast<float>(i % 11) - 0.5f;
  for (std::size_t j = 0; j < bias.size(); ++j) bias[j] = 0.25f * static_cast<float>(j) - 2.0f;
  const rsim::testing::KernelPathGuard restore;
  for (const std::vector<std::int64_t>& bias_shape :
       {std::vector<std::int64_t>{kN}, std::vector<std::int64_t>{1, kN}}) {
    for (const std::int64_t rows : {1, 7, 8, 33}) {
      std::vector<float> xv(static_cast<std::size_t>(rows * kK));
      for (std::size_t i = 0; i < xv.size(); ++i) xv[i] = 0.01f * static_cast<float>(i) - 1.0f;
      std::vector<float> vector_bits;
      for (KernelPath path : SupportedKernelPaths()) {
        SetKernelPath(path);
        GraphBuilder b;
        b.Input("x", onnx::TensorProto::FLOAT, {rows, kK})
            .FloatInitializer("w", {kN, kK}, w)
            .FloatInitializer("b", bias_shape, bias)
            .Output("y");
        GraphBuilder::SetInt(b.Node("Gemm", {"x", "w", "b"}, {"y"}), "transB", 1);
        const Model model = b.Build("test.onnx");
        Executor executor(model);
        const std::map<std::string, Tensor> out =
            executor.Run({{"x", Tensor::From<float>({rows, kK}, std::span<const float>(xv))}});
        const Tensor& y = out.at("y");
        ASSERT_EQ(y.shape(), std::vector<std::int64_t>({rows, kN}));
        for (std::int64_t r = 0; r < rows; ++r) {
          for (int j = 0; j < kN; ++j) {
            double expect = bias[static_cast<std::size_t>(j)];
            for (int k = 0; k < kK; ++k) expect += double(xv[r * kK + k]) * w[j * kK + k];
            EXPECT_NEAR(y.data<float>()[r * kN + j], expect, 1e-5 + 1e-6 * std::abs(expect))
                << KernelPathName(path) << ", " << rows << " rows, row " << r << " col " << j;
          }
        }
        if (path == KernelPath::kScalar) continue;
        const std::vector<float> bits(y.data<float>(), y.data<float>() + y.size());
        if (vector_bits.empty()) {
          vector_bits = bits;
        } else {
          EXPECT_EQ(std::memcmp(bits.data(), vector_bits.data(), bits.size() * sizeof(float)), 0)
              << KernelPathName(path) << " gives other bits, " << rows << " rows";
        }
      }
    }
  }
}

TEST(ExecutorTest, ReluKeepsNanAndInfinities) {
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {7}).Output("y");
  b.Node("Relu", {"x"}, {"y"});
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  const float inf = std::numeric_limits<float>::infinity();
  const std::vector<float> xv = {-inf, -1.5f, -0.0f, 0.0f, 2.5f, std::nanf(""), inf};
  const std::map<std::string, Tensor> out =
      executor.Run({{"x", Tensor::From<float>({7}, std::span<const float>(xv))}});
  const float* y = out.at("y").data<float>();
  EXPECT_EQ(y[0], 0.0f);
  EXPECT_EQ(y[1], 0.0f);
  EXPECT_EQ(y[2], 0.0f);
  EXPECT_EQ(y[3], 0.0f);
  EXPECT_EQ(y[4], 2.5f);
  EXPECT_TRUE(std::isnan(y[5]));
  EXPECT_EQ(y[6], inf);
}

TEST(ExecutorTest, ProfilingCountsEveryNodeOnlyWhileOn) {
  const Model model = DynamicBatchGraph().Build("test.onnx");
  Executor executor(model);
  const Tensor x = Tensor(DType::kFloat32, {2, 4});
  const Tensor m = Tensor(DType::kFloat32, {2, 1});
  const Tensor* inputs[] = {&x, &m};
  executor.Run(inputs);
  for (const auto& node : executor.node_times()) EXPECT_EQ(node.calls, 0) << node.name;
  executor.set_profiling(true);
  for (int i = 0; i < 3; ++i) executor.Run(inputs);
  const std::vector<Executor::NodeTime> times = executor.node_times();
  ASSERT_EQ(times.size(), executor.node_count());
  for (const auto& node : times) {
    EXPECT_EQ(node.calls, 3) << node.name;
    EXPECT_GE(node.total_ms, 0.0) << node.name;
    EXPECT_FALSE(node.op.empty());
  }
  executor.set_profiling(false);
  executor.Run(inputs);
  for (const auto& node : executor.node_times()) EXPECT_EQ(node.calls, 0) << node.name;
}

TEST(ExecutorTest, FoldsConstantSubgraphsAtLoad) {
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {-1, 6}, {"batch"})
      .FloatInitializer("w", {2, 3}, {1, 2, 3, 4, 5, 6})
      .Int64Initializer("zero", {0})
      .Output("y");
  b.Node("Shape", {"w"}, {"ws"});                 // folded
  b.Node("Gather", {"ws", "zero"}, {"rows"});     // folded
  b.Node("Concat", {"rows", "rows"}, {"shape"});  // folded (needs axis)
  onnx::AttributeProto* axis = b.proto().mutable_graph()->mutable_node(2)->add_attribute();
  axis->set_name("axis");
  axis->set_type(onnx::AttributeProto::INT);
  axis->set_i(0);
  b.Node("Shape", {"x"}, {"xs"});  // depends on the input: runs
  b.Node("Identity", {"x"}, {"y"});
  const Model model = b.Build("test.onnx");
  const Executor executor(model);
  EXPECT_EQ(executor.folded_count(), 3u);
  EXPECT_EQ(executor.node_count(), 2u);
}

// Values in [-1, 1) that leave about half of each product negative, for the fused Relu.
std::vector<float> Wave(std::size_t n, float phase) {
  std::vector<float> v(n);
  for (std::size_t i = 0; i < n; ++i) v[i] = std::sin(0.7f * static_cast<float>(i) + phase);
  return v;
}

// Runs `model` fused and unfused on x; returns {fused steps, unfused steps} and checks that the
// output is the same bits both ways.
std::pair<std::size_t, std::size_t> FusedAndUnfused(const Model& model,
                                                    std::vector<const Tensor*> inputs,
                                                    std::vector<std::string>* fused_ops = nullptr) {
  Executor fused(model);
  Executor unfused(model, ExecutorOptions{.fuse = false});
  fused.Run(inputs);
  unfused.Run(inputs);
  const Tensor& a = fused.output(0);
  const Tensor& b = unfused.output(0);
  EXPECT_EQ(a.shape(), b.shape());
  EXPECT_EQ(std::memcmp(a.raw(), b.raw(), std::min(a.bytes(), b.bytes())), 0)
      << "the fused result differs from the unfused one";
  if (fused_ops != nullptr) {
    fused.set_profiling(true);
    for (const Executor::NodeTime& t : fused.node_times()) fused_ops->push_back(t.op);
  }
  return {fused.node_count(), unfused.node_count()};
}
std::pair<std::size_t, std::size_t> FusedAndUnfused(const Model& model, const Tensor& x,
                                                    std::vector<std::string>* fused_ops = nullptr) {
  return FusedAndUnfused(model, std::vector<const Tensor*>{&x}, fused_ops);
}

TEST(ExecutorTest, FusesALinearLayersBiasAndReluIntoTheProduct) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  constexpr int kK = 37, kN = 19;
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {-1, kK}, {"rows"})
      .FloatInitializer("w", {kK, kN}, Wave(kK * kN, 0.0f))
      .FloatInitializer("bias", {kN}, Wave(kN, 1.0f))
      .Output("y");
  b.Node("MatMul", {"x", "w"}, {"xw"});
  b.Node("Add", {"bias", "xw"}, {"z"});  // bias first, as torch exports it
  b.Node("Relu", {"z"}, {"y"});
  const Model model = b.Build("test.onnx");
  const Tensor x = Tensor::From<float>({5, kK}, Wave(5 * kK, 2.0f));
  std::vector<std::string> ops;
  EXPECT_EQ(FusedAndUnfused(model, x, &ops), std::make_pair(std::size_t{1}, std::size_t{3}));
  EXPECT_EQ(ops, std::vector<std::string>{"MatMul+Add+Relu"});
  // and the values are the product's: relu(x w + bias), with some zeros
  Executor executor(model);
  const Tensor* inputs[] = {&x};
  executor.Run(inputs);
  const std::vector<float> w = Wave(kK * kN, 0.0f), bias = Wave(kN, 1.0f);
  const std::vector<float> xv = Wave(5 * kK, 2.0f);
  int zeros = 0;
  for (int i = 0; i < 5; ++i) {
    for (int j = 0; j < kN; ++j) {
      double want = bias[j];
      for (int p = 0; p < kK; ++p) want += double{xv[i * kK + p]} * double{w[p * kN + j]};
      want = std::max(want, 0.0);
      zeros += want == 0.0;
      EXPECT_NEAR(executor.output(0).data<float>()[i * kN + j], want, 1e-4) << i << "," << j;
    }
  }
  EXPECT_GT(zeros, 10) << "the test should exercise the ReLU";
}

TEST(ExecutorTest, FusesAReluIntoTheConvolutionBeforeIt) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {1, 2, 9, 11})
      .FloatInitializer("w", {4, 2, 3, 3}, Wave(4 * 2 * 9, 0.5f))
      .FloatInitializer("bias", {4}, Wave(4, 3.0f))
      .Output("y");
  onnx::NodeProto& conv = b.Node("Conv", {"x", "w", "bias"}, {"c"});
  onnx::AttributeProto* strides = conv.add_attribute();
  strides->set_name("strides");
  strides->set_type(onnx::AttributeProto::INTS);
  strides->add_ints(2);
  strides->add_ints(2);
  onnx::AttributeProto* pads = conv.add_attribute();
  pads->set_name("pads");
  pads->set_type(onnx::AttributeProto::INTS);
  for (int p : {1, 1, 1, 1}) pads->add_ints(p);
  b.Node("Relu", {"c"}, {"y"});
  std::vector<std::string> ops;
  EXPECT_EQ(FusedAndUnfused(b.Build("test.onnx"),
                            Tensor::From<float>({1, 2, 9, 11}, Wave(198, 1.5f)), &ops),
            std::make_pair(std::size_t{1}, std::size_t{2}));
  EXPECT_EQ(ops, std::vector<std::string>{"Conv+Relu"});
}

// A ResNet block as lerobot's backbone exports it: a frozen batch norm as Mul and Add with
// per-channel constants, the residual Add of a value computed before, then Relu, all applied as
// the product stores.
TEST(ExecutorTest, FusesABatchNormTheResidualAndReluIntoTheConvolution) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  auto block = [](const std::vector<std::int64_t>& scale_dims, bool residual_first) {
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, {1, 3, 9, 11})
        .FloatInitializer("w0", {4, 3, 1, 1}, Wave(12, 0.1f))
        .FloatInitializer("w1", {4, 4, 3, 3}, Wave(144, 0.5f))
        .FloatInitializer("scale", scale_dims, Wave(scale_dims.back() == 1 ? 4 : 11, 2.0f))
        .FloatInitializer("shift", {4, 1, 1}, Wave(4, 4.0f))
        .Output("y");
    b.Node("Conv", {"x", "w0"}, {"skip"});  // read twice: stays a step of its own
    GraphBuilder::SetInts(b.Node("Conv", {"skip", "w1"}, {"c"}), "pads", {1, 1, 1, 1});
    b.Node("Mul", {"c", "scale"}, {"scaled"});
    b.Node("Add", {"shift", "scaled"}, {"shifted"});
    b.Node("Add",
           residual_first ? std::vector<std::string>{"skip", "shifted"}
                          : std::vector<std::string>{"shifted", "skip"},
           {"sum"});
    b.Node("Relu", {"sum"}, {"y"});
    return b.Build("test.onnx");
  };
  const Tensor x = Tensor::From<float>({1, 3, 9, 11}, Wave(297, 1.5f));
  using Steps = std::pair<std::size_t, std::size_t>;
  for (bool residual_first : {false, true}) {
    std::vector<std::string> ops;
    EXPECT_EQ(FusedAndUnfused(block({1, 4, 1, 1}, residual_first), x, &ops), Steps(2, 6));
    EXPECT_EQ(ops, (std::vector<std::string>{"Conv", "Conv+Mul+Add+Add+Relu"}));
  }
  // a scale per column, not per channel, stays a node, and so do the nodes after it
  std::vector<std::string> ops;
  EXPECT_EQ(FusedAndUnfused(block({1, 1, 1, 11}, false), x, &ops), Steps(6, 6));
  EXPECT_EQ(ops, (std::vector<std::string>{"Conv", "Conv", "Mul", "Add", "Add", "Relu"}));
}

// A MaxPool that only the convolution feeds (ResNet's stem: Conv, frozen batch norm, Relu,
// MaxPool) is absorbed too: the convolution's rows are computed a band at a time and pooled
// while in cache (conv.cc's ComputePooled). The same bits as the separate ops on every kernel
// path: 64 channels over rows of 64 make bands of 16 of its 40 rows (the channel tiles on
// AVX-512), 16 channels at stride 1 bands of 64 of 160 (the padded rows), and 2 groups with
// ceil_mode a last pooled row partly in padding. A pool with dilations or an Indices output
// stays a node of its own.
TEST(ExecutorTest, FusesAMaxPoolIntoTheConvolutionThatFeedsIt) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  struct Stem {
    std::int64_t in_channels, out_channels, height, width, kernel, stride, group;
    std::vector<std::int64_t> pool_kernel, pool_strides, pool_pads;
    std::int64_t ceil_mode = 0;
  };
  auto model = [](const Stem& s, bool dilated, bool indices) {
    const std::int64_t pad = s.kernel / 2;
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, {1, s.in_channels, s.height, s.width})
        .FloatInitializer("w", {s.out_channels, s.in_channels / s.group, s.kernel, s.kernel},
                          Wave(static_cast<std::size_t>(s.out_channels * s.in_channels / s.group *
                                                        s.kernel * s.kernel),
                               0.3f))
        .FloatInitializer("bias", {s.out_channels}, Wave(s.out_channels, 1.0f))
        .FloatInitializer("scale", {1, s.out_channels, 1, 1}, Wave(s.out_channels, 2.0f))
        .FloatInitializer("shift", {1, s.out_channels, 1, 1}, Wave(s.out_channels, 4.0f))
        .Output("y");
    onnx::NodeProto& conv = b.Node("Conv", {"x", "w", "bias"}, {"c"});
    GraphBuilder::SetInts(conv, "strides", {s.stride, s.stride});
    GraphBuilder::SetInts(conv, "pads", {pad, pad, pad, pad});
    GraphBuilder::SetInt(conv, "group", s.group);
    b.Node("Mul", {"c", "scale"}, {"scaled"});
    b.Node("Add", {"scaled", "shift"}, {"shifted"});
    b.Node("Relu", {"shifted"}, {"r"});
    onnx::NodeProto& pool =
        b.Node("MaxPool", {"r"},
               indices ? std::vector<std::string>{"y", "at"} : std::vector<std::string>{"y"});
    GraphBuilder::SetInts(pool, "kernel_shape", s.pool_kernel);
    GraphBuilder::SetInts(pool, "strides", s.pool_strides);
    GraphBuilder::SetInts(pool, "pads", s.pool_pads);
    GraphBuilder::SetInt(pool, "ceil_mode", s.ceil_mode);
    if (dilated) GraphBuilder::SetInts(pool, "dilations", {2, 2});
    return b.Build("test.onnx");
  };
  const std::vector<Stem> stems = {
      {3, 64, 80, 128, 7, 2, 1, {3, 3}, {2, 2}, {1, 1, 1, 1}},
      {16, 16, 160, 64, 3, 1, 1, {3, 3}, {2, 2}, {1, 1, 1, 1}},
      {4, 8, 23, 19, 3, 1, 2, {2, 2}, {2, 2}, {0, 0, 0, 0}, 1},
  };
  using Steps = std::pair<std::size_t, std::size_t>;
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {
    if (path == KernelPath::kScalar) continue;  // nothing is absorbed off the sgemm
    SetKernelPath(path);
    for (const Stem& s : stems) {
      const std::string what = std::string(KernelPathName(path)) + ", " +
                               std::to_string(s.out_channels) + " channels of " +
                               std::to_string(s.height) + "x" + std::to_string(s.width);
      const Tensor x = Tensor::From<float>(
          {1, s.in_channels, s.height, s.width},
          Wave(static_cast<std::size_t>(s.in_channels * s.height * s.width), 1.5f));
      std::vector<std::string> ops;
      EXPECT_EQ(FusedAndUnfused(model(s, false, false), x, &ops), Steps(1, 5)) << what;
      EXPECT_EQ(ops, std::vector<std::string>{"Conv+Mul+Add+Relu+MaxPool"}) << what;
      EXPECT_EQ(FusedAndUnfused(model(s, true, false), x), Steps(2, 5)) << what << ", dilated";
    }
  }
  // with Indices, the pool's second output: the fused step would have two
  const Stem& s = stems[0];
  const Tensor x = Tensor::From<float>({1, 3, 80, 128}, Wave(3 * 80 * 128, 1.5f));
  EXPECT_EQ(FusedAndUnfused(model(s, false, true), x), Steps(2, 5));
}

// A residual that broadcasts ([1, C, 1, 1], or one that makes the sum larger than the
// convolution) is added after the product, as the Add op would; one computed after the
// convolution is not fused at all.
TEST(ExecutorTest, FusesAResidualThatBroadcastsAndLeavesOneComputedLater) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  auto graph = [](const std::vector<std::int64_t>& t_dims, bool t_later) {
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, {1, 2, 5, 6})
        .Input("t", onnx::TensorProto::FLOAT, t_dims)
        .FloatInitializer("w", {4, 2, 3, 3}, Wave(72, 0.5f))
        .FloatInitializer("bias", {4}, Wave(4, 3.0f))
        .Output("y");
    if (!t_later) b.Node("Neg", {"t"}, {"r"});
    GraphBuilder::SetInts(b.Node("Conv", {"x", "w", "bias"}, {"c"}), "pads", {1, 1, 1, 1});
    if (t_later) b.Node("Neg", {"t"}, {"r"});
    b.Node("Add", {"c", "r"}, {"sum"});
    b.Node("Relu", {"sum"}, {"y"});
    return b.Build("test.onnx");
  };
  const Tensor x = Tensor::From<float>({1, 2, 5, 6}, Wave(60, 1.5f));
  using Steps = std::pair<std::size_t, std::size_t>;
  for (const std::vector<std::int64_t>& dims :
       {std::vector<std::int64_t>{1, 4, 1, 1}, std::vector<std::int64_t>{3, 4, 5, 6}}) {
    std::int64_t count = 1;
    for (std::int64_t d : dims) count *= d;
    const Tensor t = Tensor::From<float>(dims, Wave(static_cast<std::size_t>(count), 0.2f));
    std::vector<std::string> ops;
    EXPECT_EQ(FusedAndUnfused(graph(dims, false), {&x, &t}, &ops), Steps(2, 4));
    EXPECT_EQ(ops, (std::vector<std::string>{"Neg", "Conv+Add+Relu"}));
  }
  const Tensor t = Tensor::From<float>({1, 4, 5, 6}, Wave(120, 0.2f));
  std::vector<std::string> ops;
  EXPECT_EQ(FusedAndUnfused(graph({1, 4, 5, 6}, true), {&x, &t}, &ops), Steps(4, 4));
  EXPECT_EQ(ops, (std::vector<std::string>{"Conv", "Neg", "Add", "Relu"}));
}

// Fusion must not change what the graph computes or exposes: an intermediate that is a graph
// output or read twice stays, a non-constant or reshaping addend stays a node, and a bias Add
// after the Relu is not moved before it.
TEST(ExecutorTest, DoesNotFuseWhereTheGraphNeedsTheNodesApart) {
  if (!ops::PackedSgemm::Available()) GTEST_SKIP() << "fusion rides on the AVX2/FMA sgemm";
  constexpr int kK = 8, kN = 16;
  const Tensor x = Tensor::From<float>({3, kK}, Wave(3 * kK, 0.3f));
  auto graph = [&](const std::vector<std::int64_t>& bias_dims) {
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, {3, kK})
        .FloatInitializer("w", {kK, kN}, Wave(kK * kN, 0.0f))
        .FloatInitializer("bias", bias_dims, Wave(kN, 1.0f))
        .Output("y");
    b.Node("MatMul", {"x", "w"}, {"xw"});
    return b;
  };
  using Steps = std::pair<std::size_t, std::size_t>;
  {  // the product is also a graph output
    GraphBuilder b = graph({kN});
    b.Node("Add", {"xw", "bias"}, {"y"});
    b.Output("xw");
    EXPECT_EQ(FusedAndUnfused(b.Build("test.onnx"), x), Steps(2, 2));
  }
  {  // read by two nodes
    GraphBuilder b = graph({kN});
    b.Node("Add", {"xw", "bias"}, {"z"});
    b.Node("Mul", {"xw", "z"}, {"y"});
    EXPECT_EQ(FusedAndUnfused(b.Build("test.onnx"), x), Steps(3, 3));
  }
  {  // a bias of rank 2 (would broadcast the output's rank up)
    GraphBuilder b = graph({1, kN});
    b.Node("Add", {"xw", "bias"}, {"y"});
    EXPECT_EQ(FusedAndUnfused(b.Build("test.onnx"), x), Steps(2, 2));
  }
  {  // Relu first: it fuses, the Add after it does not
    GraphBuilder b = graph({kN});
    b.Node("Relu", {"xw"}, {"r"});
    b.Node("Add", {"r", "bias"}, {"y"});
    std::vector<std::string> ops;
    EXPECT_EQ(FusedAndUnfused(b.Build("test.onnx"), x, &ops), Steps(2, 3));
    EXPECT_EQ(ops, (std::vector<std::string>{"MatMul+Relu", "Add"}));
  }
  {  // the addend is defined nowhere: the graph is refused, not fused (a fuzzer found this)
    GraphBuilder b = graph({kN});
    b.Node("Add", {"xw", "nowhere"}, {"y"}, "add");
    EXPECT_THAT(InputErrorOf([&] { Executor executor(b.Build("test.onnx")); }),
                AllOf(HasSubstr("node 'add'"), HasSubstr("input 'nowhere' is not a graph input")));
  }
  {  // the addend is a graph input, not a constant
    GraphBuilder b;
    b.Input("x", onnx::TensorProto::FLOAT, {3, kK})
        .Input("t", onnx::TensorProto::FLOAT, {kN})
        .FloatInitializer("w", {kK, kN}, Wave(kK * kN, 0.0f))
        .Output("y");
    b.Node("MatMul", {"x", "w"}, {"xw"});
    b.Node("Add", {"xw", "t"}, {"y"});
    const Model model = b.Build("test.onnx");
    EXPECT_EQ(Executor(model).node_count(), 2u);
  }
}

TEST(ExecutorTest, KernelErrorsNameTheNode) {
  GraphBuilder b;
  b.Input("data", onnx::TensorProto::FLOAT, {3}).Input("idx", onnx::TensorProto::INT64, {1});
  b.Output("y").Node("Gather", {"data", "idx"}, {"y"}, "pick");
  const Model model = b.Build("test.onnx");
  Executor executor(model);
  const Tensor data = Tensor::From<float>({3}, {1, 2, 3});
  const Tensor idx = Tensor::From<std::int64_t>({1}, {7});
  EXPECT_THAT(ErrorOf([&] {
                executor.Run({{"data", data}, {"idx", idx}});
              }),
              AllOf(HasSubstr("test.onnx: node 'pick' (Gather)"),
                    HasSubstr("index 7 is out of range for axis 0 of size 3")));
  const Tensor neg = Tensor::From<std::int64_t>({1}, {-1});
  EXPECT_EQ(executor.Run({{"data", data}, {"idx", neg}}).at("y").data<float>()[0], 3.0f);
}

TEST(ExecutorTest, MalformedGraphs) {
  GraphBuilder b;
  b.Input("x", onnx::TensorProto::FLOAT, {2}).Output("y");
  b.Node("Relu", {"nowhere"}, {"y"}, "orphan");
  const Model model = b.Build("test.onnx");
  EXPECT_THAT(InputErrorOf([&] { Executor executor(model); }),
              HasSubstr("node 'orphan': input 'nowhere' is not a graph input, an initializer or "
                        "any node's output"));
  GraphBuilder c;
  c.Input("x", onnx::TensorProto::FLOAT, {2}).Output("missing");
  c.Node("Relu", {"x"}, {"y"});
  const Model cm = c.Build("test.onnx");
  EXPECT_THAT(InputErrorOf([&] { Executor executor(cm); }),
              HasSubstr("graph.output 'missing': no node, input or initializer produces it"));
}

TEST(RegistryTest, VersionRangesMatchOnnxSchemas) {
  const std::vector<OpEntry>& ops = BuiltinOps();
  ASSERT_FALSE(ops.empty());
  for (std::size_t i = 0; i < ops.size(); ++i) {
    const OpEntry& e = ops[i];
    if (i > 0) {
      EXPECT_LT(ops[i - 1].op, e.op) << "sorted and unique";
    }
    EXPECT_NE(FindOp(e.op), nullptr);
    EXPECT_LE(e.first_version, e.last_version) << e.op;
    // every opset rsim loads resolves the op to a version its kernel implements
    bool exists = false;
    for (int opset = kMinOpset; opset <= kMaxOpset; ++opset) {
      const int v = OpSchemaVersion(std::string(e.op), opset);
      if (v == 0) continue;  // not defined yet at this opset (LayerNormalization before 17)
      exists = true;
      EXPECT_GE(v, e.first_version) << e.op << " at opset " << opset;
      EXPECT_LE(v, e.last_version) << e.op << " at opset " << opset;
    }
    EXPECT_TRUE(exists) << e.op << " is no ONNX op at opsets 13-17";
  }
  EXPECT_EQ(FindOp("NoSuchOp"), nullptr);
}

}  // namespace
}  // namespace rsim::nn
