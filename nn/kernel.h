#pragma once

// The interface between rsim's executor and its op kernels. To add an op: write its kernel in
// nn/ops/<family>.cc, declare its factory in nn/ops/ops.h, and add ONE line to the table in
// nn/ops/registry.cc. Kernels see no ONNX or protobuf types: a node arrives as a NodeInfo.

#include <cstdint>
#include <map>
#include <memory>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nn/tensor.h"

namespace rsim::nn {

// One attribute of a node, as written in the model.
struct Attribute {
  enum class Kind { kInt, kFloat, kString, kInts, kFloats, kTensor, kOther };
  Kind kind = Kind::kOther;
  std::int64_t i = 0;
  float f = 0.0f;
  std::string s;
  std::vector<std::int64_t> ints;
  std::vector<float> floats;
  Tensor t;
};

// A node's attributes by name. Each getter returns the default when the attribute is absent and
// throws rsim::Error naming the attribute if it is present with another kind.
class Attributes {
 public:
  void Set(std::string name, Attribute value) { values_[std::move(name)] = std::move(value); }
  bool Has(std::string_view name) const { return values_.find(name) != values_.end(); }
  std::int64_t Int(std::string_view name, std::int64_t fallback) const;
  float Float(std::string_view name, float fallback) const;
  std::string String(std::string_view name, std::string fallback) const;
  std::vector<std::int64_t> Ints(std::string_view name, std::vector<std::int64_t> fallback) const;
  std::vector<float> Floats(std::string_view name, std::vector<float> fallback) const;
  // nullptr when absent.
  const Tensor* TensorValue(std::string_view name) const;
  const std::map<std::string, Attribute, std::less<>>& all() const { return values_; }

 private:
  const Attribute* Find(std::string_view name, Attribute::Kind kind) const;
  std::map<std::string, Attribute, std::less<>> values_;
};

// What a kernel factory knows about its node when the model is compiled.
struct NodeInfo {
  std::string name;  // the node's name, or "<op>_<index>" where the model gives none
  std::string op;    // op_type, e.g. "MatMul"
  int version = 0;   // the op's schema version at the model's opset (Add at opset 17: 14)
  Attributes attributes;
  std::vector<std::string> inputs;   // value names; "" for an absent optional input
  std::vector<std::string> outputs;  // value names; "" for an absent optional output
  // Same length as `inputs`: the value where an input is known at load time (an initializer, a
  // Constant, or computed from those), else nullptr. Valid only during the factory call.
  std::vector<const Tensor*> constant_inputs;

  bool HasInput(std::size_t i) const { return i < inputs.size() && !inputs[i].empty(); }
  bool HasOutput(std::size_t i) const { return i < outputs.size() && !outputs[i].empty(); }
};

// Thrown by a factory for a node rsim does not implement (an attribute value, a mode, an input
// combination). The executor collects these over the whole graph and reports them together.
class UnsupportedError : public Error {
 public:
  using Error::Error;
};

// A compiled node. Run() is called once per execution, single-threaded.
class Kernel {
 public:
  virtual ~Kernel() = default;
  // `inputs[i]` is nullptr for an absent optional input. `outputs` has one tensor per output the
  // node declares, never nullptr (NodeInfo::HasOutput says whether the graph uses it). The kernel
  // Reset()s each output to its type and shape (storage is reused across calls, so the same
  // shapes allocate nothing) and fills it. Throws rsim::Error on
  // bad data (wrong type, out-of-range index, incompatible shapes); the executor prefixes the
  // node's name.
  virtual void Run(std::span<const Tensor* const> inputs, std::span<Tensor* const> outputs) = 0;

  // Fusion, at load. `next` is the one node that reads this kernel's output 0 (the output is not
  // a graph output), once; `input` is the index at which `next` reads it. Each other input of
  // `next` is a constant (in next.constant_inputs) or a value that earlier steps compute
  // (constant_inputs[i] null). A kernel that can compute next's result as part of its own (a
  // bias Add or a Relu applied as it stores its output) takes it over and returns true; the
  // executor then drops `next`, writes its output here, and passes next's non-constant inputs to
  // Run after this node's own inputs (the count of the node's inputs, absent ones included), in
  // next's order. The fused result must equal, bit for bit, what the two kernels give apart. By
  // default a kernel takes nothing.
  virtual bool Absorb(const NodeInfo& next, std::size_t input) {
    (void)next, (void)input;
    return false;
  }

  // True when Run gives the same result with outputs[0] and inputs[0] the same tensor (a Reshape,
  // which only relabels the shape). The executor then hands input 0's buffer to output 0 where
  // nothing reads input 0 later, and the copy disappears. By default a kernel needs its own.
  virtual bool RunsInPlace() const { return false; }
};

// Builds the kernel of one node. Throws UnsupportedError for what it does not implement and
// rsim::Error for an invalid node (a missing required input, a malformed attribute).
using KernelFactory = std::unique_ptr<Kernel> (*)(const NodeInfo& node);

// One registry line: an op of the default ONNX domain, the schema versions its kernel implements
// (inclusive), and its factory.
struct OpEntry {
  std::string_view op;
  int first_version;
  int last_version;
  KernelFactory create;
};

// Every op rsim implements, sorted by name (nn/ops/registry.cc).
const std::vector<OpEntry>& BuiltinOps();
// The entry for `op`, or nullptr.
const OpEntry* FindOp(std::string_view op);

// A Kernel made of a callable with Run's signature, for kernels whose state is their attributes.
template <typename Fn>
class LambdaKernel final : public Kernel {
 public:
  LambdaKernel(Fn fn, bool in_place) : fn_(std::move(fn)), in_place_(in_place) {}
  void Run(std::span<const Tensor* const> inputs, std::span<Tensor* const> outputs) override {
    fn_(inputs, outputs);
  }
  bool RunsInPlace() const override { return in_place_; }

 private:
  Fn fn_;
  bool in_place_;
};
template <typename Fn>
std::unique_ptr<Kernel> MakeKernel(Fn fn) {
  return std::make_unique<LambdaKernel<Fn>>(std::move(fn), false);
}
// The same, for a callable that accepts outputs[0] == inputs[0] (see Kernel::RunsInPlace).
template <typename Fn>
std::unique_ptr<Kernel> MakeInPlaceKernel(Fn fn) {
  return std::make_unique<LambdaKernel<Fn>>(std::move(fn), true);
}

// Shared checks for kernels; each throws rsim::Error with the reason.
// The input `i`, which must be present.
const Tensor& RequireInput(std::span<const Tensor* const> inputs, std::size_t i);
// `axis` in [-rank, rank) made non-negative; `what` names the attribute in the message.
std::int64_t NormalizeAxis(std::int64_t axis, std::size_t rank, std::string_view what);

}  // namespace rsim::nn
