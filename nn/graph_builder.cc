#include "nn/graph_builder.h"

namespace rsim::nn {

GraphBuilder::GraphBuilder(int opset) {
  model_.set_ir_version(8);
  model_.set_producer_name("rsim");
  onnx::OperatorSetIdProto* id = model_.add_opset_import();
  id->set_domain("");
  id->set_version(opset);
  model_.mutable_graph()->set_name("g");
}

void GraphBuilder::SetType(onnx::ValueInfoProto* v, const std::string& name, int type,
                           const std::vector<std::int64_t>& dims,
                           const std::vector<std::string>& symbols) {
  v->set_name(name);
  onnx::TypeProto::Tensor* t = v->mutable_type()->mutable_tensor_type();
  t->set_elem_type(type);
  onnx::TensorShapeProto* shape = t->mutable_shape();
  for (std::size_t i = 0; i < dims.size(); ++i) {
    onnx::TensorShapeProto::Dimension* d = shape->add_dim();
    if (i < symbols.size() && !symbols[i].empty()) {
      d->set_dim_param(symbols[i]);
    } else if (dims[i] >= 0) {
      d->set_dim_value(dims[i]);
    }
  }
}

GraphBuilder& GraphBuilder::Input(const std::string& name, int type,
                                  const std::vector<std::int64_t>& dims,
                                  const std::vector<std::string>& symbols) {
  SetType(model_.mutable_graph()->add_input(), name, type, dims, symbols);
  return *this;
}

GraphBuilder& GraphBuilder::Output(const std::string& name, int type) {
  onnx::ValueInfoProto* v = model_.mutable_graph()->add_output();
  v->set_name(name);
  v->mutable_type()->mutable_tensor_type()->set_elem_type(type);
  return *this;
}

onnx::NodeProto& GraphBuilder::Node(const std::string& op, const std::vector<std::string>& inputs,
                                    const std::vector<std::string>& outputs,
                                    const std::string& name) {
  onnx::NodeProto* n = model_.mutable_graph()->add_node();
  n->set_op_type(op);
  n->set_name(name);
  for (const auto& i : inputs) n->add_input(i);
  for (const auto& o : outputs) n->add_output(o);
  return *n;
}

GraphBuilder& GraphBuilder::Int64Initializer(const std::string& name,
                                             const std::vector<std::int64_t>& v) {
  onnx::TensorProto* t = model_.mutable_graph()->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::INT64);
  t->add_dims(static_cast<std::int64_t>(v.size()));
  for (std::int64_t x : v) t->add_int64_data(x);
  return *this;
}

GraphBuilder& GraphBuilder::FloatInitializer(const std::string& name,
                                             const std::vector<std::int64_t>& dims,
                                             const std::vector<float>& v) {
  onnx::TensorProto* t = model_.mutable_graph()->add_initializer();
  t->set_name(name);
  t->set_data_type(onnx::TensorProto::FLOAT);
  for (std::int64_t d : dims) t->add_dims(d);
  for (float x : v) t->add_float_data(x);
  return *this;
}

void GraphBuilder::SetInt(onnx::NodeProto& node, const std::string& name, std::int64_t value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INT);
  a->set_i(value);
}

void GraphBuilder::SetInts(onnx::NodeProto& node, const std::string& name,
                           const std::vector<std::int64_t>& values) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::INTS);
  for (std::int64_t v : values) a->add_ints(v);
}

void GraphBuilder::SetFloat(onnx::NodeProto& node, const std::string& name, float value) {
  onnx::AttributeProto* a = node.add_attribute();
  a->set_name(name);
  a->set_type(onnx::AttributeProto::FLOAT);
  a->set_f(value);
}

Model GraphBuilder::Build(const std::string& origin) const {
  return Model::FromBytes(model_.SerializeAsString(), origin);
}

}  // namespace rsim::nn
