#include "nn/kernel.h"

#include <algorithm>

namespace rsim::nn {
namespace {

std::string_view KindName(Attribute::Kind kind) {
  switch (kind) {
    case Attribute::Kind::kInt:
      return "int";
    case Attribute::Kind::kFloat:
      return "float";
    case Attribute::Kind::kString:
      return "string";
    case Attribute::Kind::kInts:
      return "ints";
    case Attribute::Kind::kFloats:
      return "floats";
    case Attribute::Kind::kTensor:
      return "tensor";
    case Attribute::Kind::kOther:
      break;
  }
  return "other";
}

}  // namespace

const Attribute* Attributes::Find(std::string_view name, Attribute::Kind kind) const {
  const auto it = values_.find(name);
  if (it == values_.end()) return nullptr;
  if (it->second.kind != kind) {
    throw Error("attribute '" + std::string(name) + "' is of kind " +
                std::string(KindName(it->second.kind)) + "; expected " +
                std::string(KindName(kind)));
  }
  return &it->second;
}

std::int64_t Attributes::Int(std::string_view name, std::int64_t fallback) const {
  const Attribute* a = Find(name, Attribute::Kind::kInt);
  return a == nullptr ? fallback : a->i;
}

float Attributes::Float(std::string_view name, float fallback) const {
  const Attribute* a = Find(name, Attribute::Kind::kFloat);
  return a == nullptr ? fallback : a->f;
}

std::string Attributes::String(std::string_view name, std::string fallback) const {
  const Attribute* a = Find(name, Attribute::Kind::kString);
  return a == nullptr ? fallback : a->s;
}

std::vector<std::int64_t> Attributes::Ints(std::string_view name,
                                           std::vector<std::int64_t> fallback) const {
  const Attribute* a = Find(name, Attribute::Kind::kInts);
  return a == nullptr ? fallback : a->ints;
}

std::vector<float> Attributes::Floats(std::string_view name, std::vector<float> fallback) const {
  const Attribute* a = Find(name, Attribute::Kind::kFloats);
  return a == nullptr ? fallback : a->floats;
}

const Tensor* Attributes::TensorValue(std::string_view name) const {
  const Attribute* a = Find(name, Attribute::Kind::kTensor);
  return a == nullptr ? nullptr : &a->t;
}

const Tensor& RequireInput(std::span<const Tensor* const> inputs, std::size_t i) {
  if (i >= inputs.size() || inputs[i] == nullptr) {
    throw Error("required input " + std::to_string(i) + " is missing");
  }
  return *inputs[i];
}

std::int64_t NormalizeAxis(std::int64_t axis, std::size_t rank, std::string_view what) {
  const std::int64_t r = static_cast<std::int64_t>(rank);
  if (axis < -r || axis >= r) {
    throw Error(std::string(what) + " " + std::to_string(axis) + " is out of range for rank " +
                std::to_string(rank) + "; expected " + std::to_string(-r) + " to " +
                std::to_string(r - 1));
  }
  return axis < 0 ? axis + r : axis;
}

const OpEntry* FindOp(std::string_view op) {
  const std::vector<OpEntry>& ops = BuiltinOps();
  const auto it =
      std::lower_bound(ops.begin(), ops.end(), op,
                       [](const OpEntry& e, std::string_view name) { return e.op < name; });
  return it != ops.end() && it->op == op ? &*it : nullptr;
}

}  // namespace rsim::nn
