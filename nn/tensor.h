#pragma once

#include <cstddef>
#include <cstdint>
#include <initializer_list>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <type_traits>
#include <utility>
#include <vector>

#include "core/error.h"

namespace rsim::nn {

// The element types rsim's executor computes with. `kBool` is stored one byte per element,
// always 0 or 1 (every reader normalises or refuses other bytes).
enum class DType : std::uint8_t { kFloat32, kFloat64, kInt32, kInt64, kUInt8, kBool };

// "float32", "float64", "int32", "int64", "uint8", "bool".
std::string_view DTypeName(DType dtype);
// Bytes per element: 4, 8, 4, 8, 1, 1.
std::size_t DTypeSize(DType dtype);
// The DType of an ONNX TensorProto::DataType value, or nullopt for one rsim does not compute with.
std::optional<DType> DTypeFromOnnx(int onnx_type);
// The ONNX TensorProto::DataType value of `dtype`.
int DTypeToOnnx(DType dtype);
// The ONNX name of an ONNX data type value ("FLOAT", "INT64", "FLOAT16", ...; "type N" if unknown).
std::string OnnxTypeName(int onnx_type);

// The C++ element type of each DType: DTypeOf<float>() == DType::kFloat32, and so on.
template <typename T>
constexpr DType DTypeOf();
template <>
constexpr DType DTypeOf<float>() {
  return DType::kFloat32;
}
template <>
constexpr DType DTypeOf<double>() {
  return DType::kFloat64;
}
template <>
constexpr DType DTypeOf<std::int32_t>() {
  return DType::kInt32;
}
template <>
constexpr DType DTypeOf<std::int64_t>() {
  return DType::kInt64;
}
template <>
constexpr DType DTypeOf<std::uint8_t>() {
  return DType::kUInt8;
}
template <>
constexpr DType DTypeOf<bool>() {
  return DType::kBool;
}

// The most elements one tensor may hold (2^31): a shape computed from data (Range, Expand,
// Reshape, a .npy header) beyond it is refused instead of exhausting memory.
inline constexpr std::int64_t kMaxTensorElements = std::int64_t{1} << 31;

// The element count of `shape`. Throws rsim::Error naming the shape if a dimension is negative
// or the product exceeds kMaxTensorElements.
std::int64_t ElementCount(std::span<const std::int64_t> shape);

// "[2, 3, 4]" ("[]" for a scalar).
std::string ShapeString(std::span<const std::int64_t> shape);

// A dense tensor: an element type, a shape (int64 dims, rank 0 = scalar) and contiguous
// row-major storage. Storage only grows: Reset() to a shape that fits the current capacity
// allocates nothing, which is what lets the executor reuse buffers across calls.
class Tensor {
 public:
  // A float32 scalar holding 0.
  Tensor();
  // Zero-filled. Throws rsim::Error if the shape is invalid (see ElementCount).
  Tensor(DType dtype, std::vector<std::int64_t> shape);

  // A tensor holding a copy of `values` with `shape`. Throws rsim::Error if the element count of
  // `shape` differs from values.size().
  template <typename T>
  static Tensor From(std::vector<std::int64_t> shape, std::span<const T> values);
  template <typename T>
  static Tensor From(std::vector<std::int64_t> shape, std::initializer_list<T> values) {
    return From<T>(std::move(shape), std::span<const T>(values.begin(), values.size()));
  }

  DType dtype() const { return dtype_; }
  const std::vector<std::int64_t>& shape() const { return shape_; }
  std::int64_t dim(std::size_t axis) const { return shape_[axis]; }
  std::size_t rank() const { return shape_.size(); }
  std::int64_t size() const { return size_; }
  std::size_t bytes() const { return static_cast<std::size_t>(size_) * DTypeSize(dtype_); }

  // Typed element access. Throws rsim::Error if T does not match dtype().
  template <typename T>
  T* data() {
    CheckType(DTypeOf<T>());
    return reinterpret_cast<T*>(storage_.data());
  }
  template <typename T>
  const T* data() const {
    CheckType(DTypeOf<T>());
    return reinterpret_cast<const T*>(storage_.data());
  }
  template <typename T>
  std::span<const T> values() const {
    return {data<T>(), static_cast<std::size_t>(size_)};
  }
  std::byte* raw() { return storage_.data(); }
  const std::byte* raw() const { return storage_.data(); }

  // Gives the tensor a new type and shape, keeping its storage when it is large enough. The
  // contents are unspecified afterwards (not zeroed; in practice a Reset to no more bytes leaves
  // them, which kernels that run in place rely on). `shape` may be this tensor's own shape().
  // Throws rsim::Error on an invalid shape.
  void Reset(DType dtype, std::span<const std::int64_t> shape);
  void Reset(DType dtype, std::initializer_list<std::int64_t> shape) {
    Reset(dtype, std::span<const std::int64_t>(shape.begin(), shape.size()));
  }
  // The element values converted to int64 (float values truncated toward zero), for shape
  // inputs such as Reshape's. Throws rsim::Error for a float value that is not finite or does
  // not fit.
  std::vector<std::int64_t> AsInt64() const;
  // Bytes of storage allocated, for the buffer-reuse tests.
  std::size_t capacity_bytes() const { return storage_.size(); }

 private:
  void CheckType(DType wanted) const;

  DType dtype_ = DType::kFloat32;
  std::vector<std::int64_t> shape_;
  std::int64_t size_ = 1;
  // operator new aligns it for every element type; objects of the element type live in it
  std::vector<std::byte> storage_;
};

// Calls fn(T{}) with T the element type of `dtype`, for the types in Ts; throws rsim::Error
// naming `what` and the dtype if it is not among them.
template <typename... Ts, typename Fn>
decltype(auto) VisitDType(DType dtype, std::string_view what, Fn&& fn);

std::string TypeListString(std::initializer_list<DType> types);

template <typename T, typename... Ts>
constexpr bool kOneOf = (std::is_same_v<T, Ts> || ...);

namespace detail {
template <typename... Ts, typename Fn>
decltype(auto) VisitImpl(DType dtype, std::string_view what, Fn&& fn) {
  if (dtype == DType::kFloat32) {
    if constexpr (kOneOf<float, Ts...>) return fn(float{});
  } else if (dtype == DType::kFloat64) {
    if constexpr (kOneOf<double, Ts...>) return fn(double{});
  } else if (dtype == DType::kInt32) {
    if constexpr (kOneOf<std::int32_t, Ts...>) return fn(std::int32_t{});
  } else if (dtype == DType::kInt64) {
    if constexpr (kOneOf<std::int64_t, Ts...>) return fn(std::int64_t{});
  } else if (dtype == DType::kUInt8) {
    if constexpr (kOneOf<std::uint8_t, Ts...>) return fn(std::uint8_t{});
  } else if (dtype == DType::kBool) {
    if constexpr (kOneOf<bool, Ts...>) return fn(bool{});
  }
  throw Error(std::string(what) + ": element type " + std::string(DTypeName(dtype)) +
              " is not supported; expected one of " + TypeListString({DTypeOf<Ts>()...}));
}
}  // namespace detail

template <typename... Ts, typename Fn>
decltype(auto) VisitDType(DType dtype, std::string_view what, Fn&& fn) {
  return detail::VisitImpl<Ts...>(dtype, what, std::forward<Fn>(fn));
}

}  // namespace rsim::nn
