#pragma once

// An ONNX graph built in code with the ONNX protobuf API: the executor's behavioural fingerprint
// (nn/executor_fingerprint.h) and the executor's tests build their probe graphs with it. Nothing
// is checked here; Build() runs the checks Model::FromBytes runs on a file.

#include <cstdint>
#include <string>
#include <vector>

#include <onnx/onnx_pb.h>

#include "nn/model.h"

namespace rsim::nn {

class GraphBuilder {
 public:
  explicit GraphBuilder(int opset = kMaxOpset);

  // Sets `v` to a tensor of `type` (TensorProto::DataType) and `dims`: a dim < 0 is unknown, and
  // a non-empty symbols[i] makes dimension i symbolic.
  static void SetType(onnx::ValueInfoProto* v, const std::string& name, int type,
                      const std::vector<std::int64_t>& dims,
                      const std::vector<std::string>& symbols = {});

  GraphBuilder& Input(const std::string& name, int type, const std::vector<std::int64_t>& dims,
                      const std::vector<std::string>& symbols = {});
  // An output of `type` with its shape left to shape inference.
  GraphBuilder& Output(const std::string& name, int type = onnx::TensorProto::FLOAT);
  onnx::NodeProto& Node(const std::string& op, const std::vector<std::string>& inputs,
                        const std::vector<std::string>& outputs, const std::string& name = {});
  GraphBuilder& Int64Initializer(const std::string& name, const std::vector<std::int64_t>& v);
  GraphBuilder& FloatInitializer(const std::string& name, const std::vector<std::int64_t>& dims,
                                 const std::vector<float>& v);

  // Attributes on a node returned by Node().
  static void SetInt(onnx::NodeProto& node, const std::string& name, std::int64_t value);
  static void SetInts(onnx::NodeProto& node, const std::string& name,
                      const std::vector<std::int64_t>& values);
  static void SetFloat(onnx::NodeProto& node, const std::string& name, float value);

  onnx::ModelProto& proto() { return model_; }
  // The graph as a loaded Model; `origin` names it in messages. Throws what Model::FromBytes
  // throws.
  Model Build(const std::string& origin) const;

 private:
  onnx::ModelProto model_;
};

}  // namespace rsim::nn
