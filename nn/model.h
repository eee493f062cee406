#pragma once

#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "nn/tensor.h"

namespace onnx {
class ModelProto;
}

namespace rsim::nn {

// The default-domain opsets rsim's executor implements.
inline constexpr int kMinOpset = 13;
inline constexpr int kMaxOpset = 17;
// The IR versions it reads (3, from ONNX 1.0, to 10, from ONNX 1.16); the opset decides the ops.
inline constexpr std::int64_t kMinIrVersion = 3;
inline constexpr std::int64_t kMaxIrVersion = 10;
// The largest .onnx file it loads.
inline constexpr std::int64_t kMaxModelBytes = std::int64_t{1} << 30;

// One dimension of a declared shape: a number, a symbol (dim_param, e.g. "batch"), or unknown.
struct Dim {
  std::int64_t value = -1;  // >= 0 when known
  std::string symbol;       // set for a symbolic dimension
  bool known() const { return value >= 0; }
};

// A graph input or output as the model declares it (after shape inference for outputs).
struct ValueInfo {
  std::string name;
  int onnx_type = 0;           // TensorProto::DataType; 0 when not a tensor or not declared
  std::optional<DType> dtype;  // nullopt for a type rsim does not compute with
  std::optional<std::vector<Dim>> shape;  // nullopt when the rank is unknown

  // "float32[batch, 10]", "FLOAT16[?, 3]", "int64 (rank unknown)".
  std::string TypeString() const;
};

// A loaded and checked ONNX model. Thread-compatible: const access from several threads is safe.
class Model {
 public:
  // Reads and checks `file`. Throws InputError naming the file and what is wrong: missing or
  // unreadable, larger than kMaxModelBytes, not a ModelProto, an IR version outside
  // [kMinIrVersion, kMaxIrVersion], a default-domain opset outside [kMinOpset, kMaxOpset] (or
  // none), initializers with external data, duplicate metadata keys, a graph whose shapes are
  // inconsistent (ONNX shape inference).
  static Model Load(const std::filesystem::path& file);
  // The same from the serialized bytes; `origin` names them in messages.
  static Model FromBytes(std::string_view bytes, std::string origin);

  Model(Model&&) noexcept;
  Model& operator=(Model&&) noexcept;
  ~Model();

  const std::string& origin() const { return origin_; }
  std::int64_t ir_version() const { return ir_version_; }
  int opset() const { return opset_; }
  const std::string& producer_name() const { return producer_name_; }
  const std::string& producer_version() const { return producer_version_; }
  const std::string& graph_name() const { return graph_name_; }
  // Inputs the caller feeds (graph inputs that are not initializers), in model order.
  const std::vector<ValueInfo>& inputs() const { return inputs_; }
  const std::vector<ValueInfo>& outputs() const { return outputs_; }
  // metadata_props, key -> value (the diffusion schedule travels there).
  const std::map<std::string, std::string>& metadata() const { return metadata_; }
  // Node count per op type ("Conv", or "domain.Op" outside the default domain).
  const std::map<std::string, int>& op_histogram() const { return op_histogram_; }
  // Initializer names with their dtype names and shapes, and the total element count.
  struct Initializer {
    std::string name;
    int onnx_type = 0;
    std::vector<std::int64_t> shape;
  };
  const std::vector<Initializer>& initializers() const { return initializers_; }
  std::int64_t parameter_count() const;

  // The model after shape inference (for the executor).
  const onnx::ModelProto& proto() const { return *proto_; }

 private:
  Model();
  std::unique_ptr<onnx::ModelProto> proto_;
  std::string origin_;
  std::int64_t ir_version_ = 0;
  int opset_ = 0;
  std::string producer_name_;
  std::string producer_version_;
  std::string graph_name_;
  std::vector<ValueInfo> inputs_;
  std::vector<ValueInfo> outputs_;
  std::map<std::string, std::string> metadata_;
  std::map<std::string, int> op_histogram_;
  std::vector<Initializer> initializers_;
};

// The schema version of `op` (default domain) at `opset`, or 0 if ONNX defines no such op.
int OpSchemaVersion(const std::string& op, int opset);

}  // namespace rsim::nn
