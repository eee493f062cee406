#include "nn/proto_tensor.h"

#include <onnx/onnx_pb.h>

#include <bit>
#include <cstring>
#include <fstream>
#include <sstream>

namespace rsim::nn {
namespace {

static_assert(std::endian::native == std::endian::little,
              "raw_data in ONNX files is little-endian; rsim assumes a little-endian host");

[[noreturn]] void Fail(std::string_view what, const std::string& problem) {
  throw Error(std::string(what) + ": " + problem);
}

// Copies a typed repeated field into `out`, converting each element to T.
template <typename T, typename Field>
void CopyField(const Field& field, Tensor& out, std::string_view what, const char* field_name) {
  if (field.size() != out.size()) {
    Fail(what, std::string(field_name) + " holds " + std::to_string(field.size()) +
                   " values; expected " + std::to_string(out.size()) + " for dims " +
                   ShapeString(out.shape()));
  }
  T* dst = out.data<T>();
  for (int i = 0; i < field.size(); ++i) {
    if constexpr (std::is_same_v<T, bool>) {
      dst[i] = field.Get(i) != 0;
    } else {
      dst[i] = static_cast<T>(field.Get(i));
    }
  }
}

}  // namespace

Tensor TensorFromProto(const onnx::TensorProto& proto, std::string_view what) {
  const std::optional<DType> dtype = DTypeFromOnnx(proto.data_type());
  if (!dtype) {
    Fail(what, "data type " + OnnxTypeName(proto.data_type()) +
                   " is not supported; expected one of FLOAT, DOUBLE, INT32, INT64, UINT8, BOOL");
  }
  if (proto.data_location() == onnx::TensorProto::EXTERNAL) {
    Fail(what,
         "data is stored in an external file; rsim needs it inside the model (save the model "
         "with onnx.save_model(..., save_as_external_data=False))");
  }
  if (proto.has_segment()) Fail(what, "segmented tensors are not supported");
  std::vector<std::int64_t> dims(proto.dims().begin(), proto.dims().end());
  Tensor out(*dtype, dims);
  if (proto.has_raw_data()) {
    const std::string& raw = proto.raw_data();
    if (raw.size() != out.bytes()) {
      Fail(what, "raw_data holds " + std::to_string(raw.size()) + " bytes; expected " +
                     std::to_string(out.bytes()) + " for " + std::string(DTypeName(*dtype)) +
                     ShapeString(dims));
    }
    if (!raw.empty()) std::memcpy(out.raw(), raw.data(), raw.size());
    if (*dtype == DType::kBool) {
      // a bool must hold 0 or 1; normalise other bytes
      std::uint8_t* b = reinterpret_cast<std::uint8_t*>(out.raw());
      for (std::int64_t i = 0; i < out.size(); ++i) b[i] = b[i] != 0 ? 1 : 0;
    }
    return out;
  }
  switch (*dtype) {
    case DType::kFloat32:
      CopyField<float>(proto.float_data(), out, what, "float_data");
      break;
    case DType::kFloat64:
      CopyField<double>(proto.double_data(), out, what, "double_data");
      break;
    case DType::kInt64:
      CopyField<std::int64_t>(proto.int64_data(), out, what, "int64_data");
      break;
    case DType::kInt32:
      CopyField<std::int32_t>(proto.int32_data(), out, what, "int32_data");
      break;
    case DType::kUInt8:
      CopyField<std::uint8_t>(proto.int32_data(), out, what, "int32_data");
      break;
    case DType::kBool:
      CopyField<bool>(proto.int32_data(), out, what, "int32_data");
      break;
  }
  return out;
}

Tensor ReadTensorProtoFile(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw Error(file.string() + ": cannot open the tensor file");
  std::ostringstream buffer;
  buffer << in.rdbuf();
  onnx::TensorProto proto;
  if (!proto.ParseFromString(buffer.str())) {
    throw Error(file.string() + ": not a serialized onnx.TensorProto");
  }
  return TensorFromProto(proto, file.string());
}

}  // namespace rsim::nn
