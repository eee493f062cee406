#include "nn/tensor.h"

#include <onnx/onnx_pb.h>

#include <cmath>
#include <cstring>
#include <limits>

namespace rsim::nn {

std::string_view DTypeName(DType dtype) {
  switch (dtype) {
    case DType::kFloat32:
      return "float32";
    case DType::kFloat64:
      return "float64";
    case DType::kInt32:
      return "int32";
    case DType::kInt64:
      return "int64";
    case DType::kUInt8:
      return "uint8";
    case DType::kBool:
      return "bool";
  }
  return "?";
}

std::size_t DTypeSize(DType dtype) {
  switch (dtype) {
    case DType::kFloat64:
    case DType::kInt64:
      return 8;
    case DType::kFloat32:
    case DType::kInt32:
      return 4;
    case DType::kUInt8:
    case DType::kBool:
      return 1;
  }
  return 1;
}

std::optional<DType> DTypeFromOnnx(int onnx_type) {
  switch (onnx_type) {
    case onnx::TensorProto::FLOAT:
      return DType::kFloat32;
    case onnx::TensorProto::DOUBLE:
      return DType::kFloat64;
    case onnx::TensorProto::INT32:
      return DType::kInt32;
    case onnx::TensorProto::INT64:
      return DType::kInt64;
    case onnx::TensorProto::UINT8:
      return DType::kUInt8;
    case onnx::TensorProto::BOOL:
      return DType::kBool;
    default:
      return std::nullopt;
  }
}

int DTypeToOnnx(DType dtype) {
  switch (dtype) {
    case DType::kFloat32:
      return onnx::TensorProto::FLOAT;
    case DType::kFloat64:
      return onnx::TensorProto::DOUBLE;
    case DType::kInt32:
      return onnx::TensorProto::INT32;
    case DType::kInt64:
      return onnx::TensorProto::INT64;
    case DType::kUInt8:
      return onnx::TensorProto::UINT8;
    case DType::kBool:
      return onnx::TensorProto::BOOL;
  }
  return onnx::TensorProto::UNDEFINED;
}

std::string OnnxTypeName(int onnx_type) {
  if (onnx::TensorProto::DataType_IsValid(onnx_type)) {
    return onnx::TensorProto::DataType_Name(static_cast<onnx::TensorProto::DataType>(onnx_type));
  }
  return "type " + std::to_string(onnx_type);
}

std::string TypeListString(std::initializer_list<DType> types) {
  std::string text;
  for (DType t : types) {
    if (!text.empty()) text += ", ";
    text += DTypeName(t);
  }
  return text;
}

std::string ShapeString(std::span<const std::int64_t> shape) {
  std::string text = "[";
  for (std::size_t i = 0; i < shape.size(); ++i) {
    if (i > 0) text += ", ";
    text += std::to_string(shape[i]);
  }
  return text + "]";
}

std::int64_t ElementCount(std::span<const std::int64_t> shape) {
  std::int64_t count = 1;
  bool zero = false;
  for (std::int64_t d : shape) {
    if (d < 0) {
      throw Error("invalid tensor shape " + ShapeString(shape) + ": dimension " +
                  std::to_string(d) + " is negative; expected dimensions >= 0");
    }
    if (d == 0) zero = true;
  }
  if (zero) return 0;
  for (std::int64_t d : shape) {
    // checked before multiplying, so the product never overflows
    if (d > kMaxTensorElements / count) {
      throw Error("tensor shape " + ShapeString(shape) + " holds more than " +
                  std::to_string(kMaxTensorElements) + " elements (rsim's limit per tensor)");
    }
    count *= d;
  }
  return count;
}

Tensor::Tensor() : storage_(sizeof(float)) {}

Tensor::Tensor(DType dtype, std::vector<std::int64_t> shape) {
  Reset(dtype, shape);
  if (!storage_.empty()) std::memset(storage_.data(), 0, storage_.size());
}

template <typename T>
Tensor Tensor::From(std::vector<std::int64_t> shape, std::span<const T> values) {
  Tensor t(DTypeOf<T>(), std::move(shape));
  if (static_cast<std::size_t>(t.size()) != values.size()) {
    throw Error("tensor of shape " + ShapeString(t.shape()) + " needs " + std::to_string(t.size()) +
                " values; got " + std::to_string(values.size()));
  }
  if (!values.empty()) std::memcpy(t.raw(), values.data(), values.size() * sizeof(T));
  return t;
}

template Tensor Tensor::From<float>(std::vector<std::int64_t>, std::span<const float>);
template Tensor Tensor::From<double>(std::vector<std::int64_t>, std::span<const double>);
template Tensor Tensor::From<std::int32_t>(std::vector<std::int64_t>,
                                           std::span<const std::int32_t>);
template Tensor Tensor::From<std::int64_t>(std::vector<std::int64_t>,
                                           std::span<const std::int64_t>);
template Tensor Tensor::From<std::uint8_t>(std::vector<std::int64_t>,
                                           std::span<const std::uint8_t>);
template Tensor Tensor::From<bool>(std::vector<std::int64_t>, std::span<const bool>);

void Tensor::Reset(DType dtype, std::span<const std::int64_t> shape) {
  const std::int64_t count = ElementCount(shape);
  const std::size_t bytes = static_cast<std::size_t>(count) * DTypeSize(dtype);
  // never shrink: a later call with the earlier shape then allocates nothing
  if (bytes > storage_.size()) storage_.resize(bytes);
  if (storage_.empty()) storage_.resize(sizeof(std::uint64_t));
  dtype_ = dtype;
  // Reset(t.dtype(), t.shape()) on t itself (a kernel run in place) keeps the shape it names
  if (shape.data() != shape_.data()) shape_.assign(shape.begin(), shape.end());
  size_ = count;
}

void Tensor::CheckType(DType wanted) const {
  if (wanted != dtype_) {
    throw Error("tensor element type is " + std::string(DTypeName(dtype_)) + "; accessed as " +
                std::string(DTypeName(wanted)));
  }
}

std::vector<std::int64_t> Tensor::AsInt64() const {
  std::vector<std::int64_t> out(static_cast<std::size_t>(size_));
  VisitDType<float, double, std::int32_t, std::int64_t, std::uint8_t, bool>(
      dtype_, "integer values", [&](auto tag) {
        using T = decltype(tag);
        const T* v = data<T>();
        for (std::int64_t i = 0; i < size_; ++i) {
          if constexpr (std::is_floating_point_v<T>) {
            const double x = static_cast<double>(v[i]);
            if (!std::isfinite(x) || std::fabs(x) >= 9.2e18) {
              throw Error("value " + std::to_string(x) + " does not fit an int64");
            }
            out[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(x);
          } else {
            out[static_cast<std::size_t>(i)] = static_cast<std::int64_t>(v[i]);
          }
        }
      });
  return out;
}

}  // namespace rsim::nn
