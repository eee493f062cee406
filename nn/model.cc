#include "nn/model.h"

#include <onnx/defs/schema.h>
#include <onnx/onnx_pb.h>
#include <onnx/shape_inference/implementation.h>

#include <cstring>
#include <fstream>
#include <set>
#include <sstream>

namespace rsim::nn {
namespace {

bool IsDefaultDomain(const std::string& domain) { return domain.empty() || domain == "ai.onnx"; }

[[noreturn]] void Fail(const std::string& origin, std::string what, std::string expected = {},
                       std::string got = {}) {
  ThrowInputError(origin, std::move(what), std::move(expected), {}, std::move(got));
}

ValueInfo ReadValueInfo(const onnx::ValueInfoProto& proto) {
  ValueInfo info;
  info.name = proto.name();
  if (!proto.type().has_tensor_type()) return info;
  const onnx::TypeProto::Tensor& tensor = proto.type().tensor_type();
  info.onnx_type = tensor.elem_type();
  info.dtype = DTypeFromOnnx(tensor.elem_type());
  if (tensor.has_shape()) {
    std::vector<Dim> dims;
    for (const onnx::TensorShapeProto::Dimension& d : tensor.shape().dim()) {
      Dim dim;
      if (d.has_dim_value()) dim.value = d.dim_value();
      if (d.has_dim_param()) dim.symbol = d.dim_param();
      dims.push_back(std::move(dim));
    }
    info.shape = std::move(dims);
  }
  return info;
}

std::string IntsString(const onnx::AttributeProto& a) {
  std::string text = "[";
  for (int i = 0; i < a.ints_size(); ++i) text += (i > 0 ? ", " : "") + std::to_string(a.ints(i));
  return text + "]";
}

// libonnx 1.12 (Debian 12's) divides by some attribute and dimension values in its shape
// inference without checking them: a zero there is a SIGFPE inside the library, not an
// exception, so the values it divides by are checked first, in subgraphs too. The fuzzer found
// a Conv with strides [0, 2]; the others are the same division in other ops: pooling strides,
// SpaceToDepth's blocksize, Split by its output count, a Reshape (allowzero=1) to a shape
// holding both 0 and -1. The ONNX spec forbids each of them.
void CheckWhatShapeInferenceDividesBy(const onnx::GraphProto& graph, const std::string& where) {
  for (const onnx::NodeProto& node : graph.node()) {
    const std::string name = "node '" + node.name() + "' (" + node.op_type() + ")";
    for (const onnx::AttributeProto& a : node.attribute()) {
      if (a.has_g()) CheckWhatShapeInferenceDividesBy(a.g(), where);
      for (const onnx::GraphProto& g : a.graphs()) CheckWhatShapeInferenceDividesBy(g, where);
    }
    if (!IsDefaultDomain(node.domain())) continue;
    if (node.output_size() == 0) Fail(where, name + " has no outputs", "at least one output");
    for (const onnx::AttributeProto& a : node.attribute()) {
      if (a.name() != "strides" && a.name() != "dilations" && a.name() != "kernel_shape" &&
          a.name() != "blocksize") {
        continue;
      }
      bool positive = !a.has_i() || a.i() > 0;
      for (std::int64_t v : a.ints()) positive = positive && v > 0;
      if (!positive) {
        Fail(where, name + ": attribute " + a.name() + " has an entry below 1",
             "every entry positive", a.has_i() ? std::to_string(a.i()) : IntsString(a));
      }
    }
    bool allow_zero = false;
    for (const onnx::AttributeProto& a : node.attribute()) {
      if (a.name() == "allowzero") allow_zero = a.i() != 0;
    }
    // (with allowzero 0, a 0 copies the input's dimension, which is 0 only in an empty tensor)
    if (node.op_type() == "Reshape" && allow_zero && node.input_size() > 1) {
      for (const onnx::TensorProto& init : graph.initializer()) {
        if (init.name() != node.input(1) || init.data_type() != onnx::TensorProto::INT64) continue;
        bool zero = false, minus_one = false;
        const auto see = [&](std::int64_t v) {
          zero = zero || v == 0;
          minus_one = minus_one || v == -1;
        };
        for (std::int64_t v : init.int64_data()) see(v);
        const std::string& raw = init.raw_data();
        for (std::size_t i = 0; i + sizeof(std::int64_t) <= raw.size(); i += sizeof(std::int64_t)) {
          std::int64_t v = 0;
          std::memcpy(&v, raw.data() + i, sizeof v);
          see(v);
        }
        if (zero && minus_one) {
          Fail(where,
               name + ": with allowzero=1 the shape '" + init.name() + "' holds both 0 and -1",
               "a shape with at most one of them (-1 cannot be inferred next to a 0)");
        }
      }
    }
  }
}

}  // namespace

std::string ValueInfo::TypeString() const {
  std::string text;
  if (dtype) {
    text = std::string(DTypeName(*dtype));
  } else if (onnx_type != 0) {
    text = OnnxTypeName(onnx_type);
  } else {
    text = "(not a tensor)";
  }
  if (!shape) return text + " (rank unknown)";
  text += '[';
  for (std::size_t i = 0; i < shape->size(); ++i) {
    if (i > 0) text += ", ";
    const Dim& d = (*shape)[i];
    text += d.known() ? std::to_string(d.value) : (d.symbol.empty() ? "?" : d.symbol);
  }
  return text + ']';
}

Model::Model() : proto_(std::make_unique<onnx::ModelProto>()) {}
Model::Model(Model&&) noexcept = default;
Model& Model::operator=(Model&&) noexcept = default;
Model::~Model() = default;

std::int64_t Model::parameter_count() const {
  std::int64_t total = 0;
  for (const Initializer& init : initializers_) {
    std::int64_t n = 1;
    for (std::int64_t d : init.shape) n *= d;
    total += n;
  }
  return total;
}

Model Model::Load(const std::filesystem::path& file) {
  const std::string origin = file.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(file, ec)) {
    Fail(origin, "no such model file", "a readable .onnx file");
  }
  const std::uintmax_t size = std::filesystem::file_size(file, ec);
  if (ec) Fail(origin, "cannot read the model file's size: " + ec.message());
  if (size > static_cast<std::uintmax_t>(kMaxModelBytes)) {
    Fail(origin, "model file too large", "at most " + std::to_string(kMaxModelBytes) + " bytes",
         std::to_string(size) + " bytes");
  }
  std::ifstream in(file, std::ios::binary);
  if (!in) Fail(origin, "cannot open the model file");
  std::string bytes(static_cast<std::size_t>(size), '\0');
  in.read(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  if (!in) Fail(origin, "cannot read the model file");
  return FromBytes(bytes, origin);
}

Model Model::FromBytes(std::string_view bytes, std::string origin) {
  Model model;
  model.origin_ = std::move(origin);
  const std::string& where = model.origin_;
  if (bytes.size() > static_cast<std::size_t>(kMaxModelBytes)) {
    Fail(where, "model too large", "at most " + std::to_string(kMaxModelBytes) + " bytes");
  }
  onnx::ModelProto& proto = *model.proto_;
  if (!proto.ParseFromArray(bytes.data(), static_cast<int>(bytes.size()))) {
    Fail(where, "not an ONNX model (the protobuf ModelProto does not parse)",
         "a file written by onnx.save or torch.onnx.export");
  }
  if (!proto.has_graph()) Fail(where, "the model has no graph", "a ModelProto with a graph");

  model.ir_version_ = proto.ir_version();
  if (model.ir_version_ < kMinIrVersion || model.ir_version_ > kMaxIrVersion) {
    Fail(where, "unsupported IR version",
         "ir_version " + std::to_string(kMinIrVersion) + " to " + std::to_string(kMaxIrVersion),
         std::to_string(model.ir_version_));
  }
  std::string other_domains;
  for (const onnx::OperatorSetIdProto& op_set : proto.opset_import()) {
    if (IsDefaultDomain(op_set.domain())) {
      model.opset_ = static_cast<int>(op_set.version());
    }
  }
  if (model.opset_ == 0) {
    Fail(where, "the model imports no opset of the default ONNX domain",
         "an opset_import for domain \"\" (ai.onnx), version " + std::to_string(kMinOpset) +
             " to " + std::to_string(kMaxOpset));
  }
  if (model.opset_ < kMinOpset || model.opset_ > kMaxOpset) {
    Fail(where, "unsupported opset of the default ONNX domain",
         std::to_string(kMinOpset) + " to " + std::to_string(kMaxOpset) +
             " (re-export with opset_version=17)",
         std::to_string(model.opset_));
  }
  model.producer_name_ = proto.producer_name();
  model.producer_version_ = proto.producer_version();
  for (const onnx::StringStringEntryProto& entry : proto.metadata_props()) {
    if (!model.metadata_.emplace(entry.key(), entry.value()).second) {
      Fail(where, "duplicate metadata_props key", "each key once", "'" + entry.key() + "'");
    }
  }

  const onnx::GraphProto& graph = proto.graph();
  model.graph_name_ = graph.name();
  std::set<std::string> initializer_names;
  for (const onnx::TensorProto& init : graph.initializer()) {
    if (init.data_location() == onnx::TensorProto::EXTERNAL) {
      Fail(where, "initializer '" + init.name() + "' stores its data in an external file",
           "the weights inside the .onnx file (onnx.save_model(..., "
           "save_as_external_data=False))");
    }
    initializer_names.insert(init.name());
    model.initializers_.push_back(
        {init.name(), init.data_type(), {init.dims().begin(), init.dims().end()}});
  }
  if (graph.sparse_initializer_size() > 0) {
    Fail(where, "the graph has sparse initializers, which rsim does not support",
         "dense initializers");
  }
  for (const onnx::NodeProto& node : graph.node()) {
    const std::string key =
        IsDefaultDomain(node.domain()) ? node.op_type() : node.domain() + "." + node.op_type();
    ++model.op_histogram_[key];
  }

  // Shape inference: fills value_info and the output shapes. Node-level problems are left to
  // the executor (an unsupported op is reported there, with every other); a contradiction
  // between declared and inferred shapes is an error of the file.
  CheckWhatShapeInferenceDividesBy(graph, where);
  try {
    onnx::shape_inference::InferShapes(proto);
  } catch (const std::exception& e) {
    Fail(where, std::string("ONNX shape inference failed: ") + e.what(),
         "a model whose declared shapes are consistent");
  }

  for (const onnx::ValueInfoProto& input : graph.input()) {
    if (initializer_names.count(input.name()) != 0) continue;  // IR < 4 style: a weight
    model.inputs_.push_back(ReadValueInfo(input));
  }
  for (const onnx::ValueInfoProto& output : graph.output()) {
    model.outputs_.push_back(ReadValueInfo(output));
  }
  return model;
}

int OpSchemaVersion(const std::string& op, int opset) {
  const onnx::OpSchema* schema = onnx::OpSchemaRegistry::Schema(op, opset, "");
  return schema == nullptr ? 0 : schema->SinceVersion();
}

}  // namespace rsim::nn
