#pragma once

// Conversions between ONNX TensorProto messages and rsim tensors. The second function is the
// public entry for the conformance data (serialized TensorProto files); the first is used inside
// nn/ only, since it exposes protobuf types.

#include <filesystem>
#include <string_view>

#include "nn/tensor.h"

namespace onnx {
class TensorProto;
}

namespace rsim::nn {

// The value of `proto`. `what` names it in messages (e.g. "initializer 'fc.weight'"). Throws
// rsim::Error for a data type rsim does not compute with (named), external or segmented data, a
// data field whose length does not match the dims, negative dims, or too many elements.
Tensor TensorFromProto(const onnx::TensorProto& proto, std::string_view what);

// Reads a file holding one serialized TensorProto (input_0.pb in the ONNX test data). Throws
// rsim::Error naming the file if it cannot be read or parsed, or for the reasons above.
Tensor ReadTensorProtoFile(const std::filesystem::path& file);

}  // namespace rsim::nn
