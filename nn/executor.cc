#include "nn/executor.h"

#include <onnx/onnx_pb.h>

#include <algorithm>
#include <chrono>
#include <limits>
#include <unordered_map>

#include "nn/proto_tensor.h"

namespace rsim::nn {
namespace {

bool IsDefaultDomain(const std::string& domain) { return domain.empty() || domain == "ai.onnx"; }

// The slot name of a node output the model leaves unnamed; no ONNX name starts with '\x01'.
std::string UnusedOutputName(int node, int output) {
  return "\x01unused_" + std::to_string(node) + "_" + std::to_string(output);
}

// Reads a node's attributes. Throws rsim::Error for a tensor attribute rsim cannot hold.
Attributes ReadAttributes(const onnx::NodeProto& node, const std::string& node_name) {
  Attributes attributes;
  for (const onnx::AttributeProto& a : node.attribute()) {
    Attribute value;
    switch (a.type()) {
      case onnx::AttributeProto::INT:
        value.kind = Attribute::Kind::kInt;
        value.i = a.i();
        break;
      case onnx::AttributeProto::FLOAT:
        value.kind = Attribute::Kind::kFloat;
        value.f = a.f();
        break;
      case onnx::AttributeProto::STRING:
        value.kind = Attribute::Kind::kString;
        value.s = a.s();
        break;
      case onnx::AttributeProto::INTS:
        value.kind = Attribute::Kind::kInts;
        value.ints.assign(a.ints().begin(), a.ints().end());
        break;
      case onnx::AttributeProto::FLOATS:
        value.kind = Attribute::Kind::kFloats;
        value.floats.assign(a.floats().begin(), a.floats().end());
        break;
      case onnx::AttributeProto::TENSOR:
        value.kind = Attribute::Kind::kTensor;
        value.t = TensorFromProto(a.t(), "node '" + node_name + "' attribute '" + a.name() + "'");
        break;
      default:
        value.kind = Attribute::Kind::kOther;  // graphs, sparse tensors, strings lists
        break;
    }
    attributes.Set(a.name(), std::move(value));
  }
  return attributes;
}

}  // namespace

Executor::~Executor() = default;

// Compiling a graph into an Executor, in named steps over shared bookkeeping: the slot of every
// value, which values are known at load or produced so far, the order, who reads what. Every
// problem found is collected, so that one InputError lists them all.
class Compilation {
 public:
  Compilation(Executor& ex, const Model& model, const ExecutorOptions& options)
      : ex_(ex), model_(model), graph_(model.proto().graph()), options_(options) {}

  // Fills ex_ (values, bindings, steps, outputs); returns every problem found.
  std::vector<Diagnostic> Run() {
    AssignSlots();
    BindInputs();
    LoadInitializers();
    OrderNodes();
    PrepareFusion();
    for (int n : order_) {
      if (!absorbed_[n]) CompileNode(n);
    }
    BindOutputs();
    return std::move(problems_);
  }

 private:
  using Step = Executor::Step;
  using InputBinding = Executor::InputBinding;

  void Problem(std::string path, std::string what, std::string expected = {},
               std::string hint = {}) {
    Diagnostic d;
    d.file = ex_.origin_;
    d.path = std::move(path);
    d.what = std::move(what);
    d.expected = std::move(expected);
    d.hint = std::move(hint);
    problems_.push_back(std::move(d));
  }
  int NewSlot(const std::string& name) {
    const int slot = static_cast<int>(slot_of_.size());
    slot_of_.emplace(name, slot);
    return slot;
  }

  // Every value name gets a slot: inputs, initializers, node outputs.
  void AssignSlots() {
    for (const ValueInfo& input : ex_.inputs_) {
      if (slot_of_.count(input.name) != 0) {
        Problem("graph.input '" + input.name + "'", "the input name is used twice");
        continue;
      }
      NewSlot(input.name);
    }
    for (const onnx::TensorProto& init : graph_.initializer()) {
      if (slot_of_.count(init.name()) == 0) NewSlot(init.name());
    }
    for (int n = 0; n < graph_.node_size(); ++n) {
      const onnx::NodeProto& node = graph_.node(n);
      node_names_.push_back(node.name().empty() ? node.op_type() + "_" + std::to_string(n)
                                                : node.name());
      for (int o = 0; o < node.output_size(); ++o) {
        const std::string& out = node.output(o);
        if (out.empty()) {
          // an output the graph does not use still gets a buffer, so kernels may always write it
          NewSlot(UnusedOutputName(n, o));
          continue;
        }
        if (slot_of_.count(out) != 0) {
          Problem("node '" + node_names_.back() + "'",
                  "output '" + out + "' is already produced elsewhere in the graph",
                  "each value produced once (SSA form)");
          continue;
        }
        NewSlot(out);
      }
    }
    ex_.values_.resize(slot_of_.size());
    ex_.current_.assign(slot_of_.size(), nullptr);
    known_.assign(slot_of_.size(), false);
    produced_.assign(slot_of_.size(), false);
  }

  void BindInputs() {
    for (std::size_t i = 0; i < ex_.inputs_.size(); ++i) {
      const auto it = slot_of_.find(ex_.inputs_[i].name);
      InputBinding binding;
      binding.slot = it->second;
      produced_[it->second] = true;
      if (ex_.inputs_[i].shape) {
        for (const Dim& d : *ex_.inputs_[i].shape) {
          int symbol = -1;
          if (!d.known() && !d.symbol.empty()) {
            const auto found = std::find(ex_.symbols_.begin(), ex_.symbols_.end(), d.symbol);
            symbol = static_cast<int>(found - ex_.symbols_.begin());
            if (found == ex_.symbols_.end()) ex_.symbols_.push_back(d.symbol);
          }
          binding.dim_symbols.push_back(symbol);
        }
      }
      if (!ex_.inputs_[i].dtype) {
        Problem("graph.input '" + ex_.inputs_[i].name + "'",
                "input type " + ex_.inputs_[i].TypeString() + " is not supported",
                "one of float32, float64, int32, int64, uint8, bool");
      }
      ex_.input_bindings_.push_back(std::move(binding));
    }
    ex_.symbol_values_.assign(ex_.symbols_.size(), -1);
  }

  void LoadInitializers() {
    for (const onnx::TensorProto& init : graph_.initializer()) {
      const int slot = slot_of_.at(init.name());
      if (produced_[slot] && !known_[slot])
        continue;  // a graph input with a default: the input wins
      try {
        ex_.values_[slot] = TensorFromProto(init, "initializer '" + init.name() + "'");
        ex_.current_[slot] = &ex_.values_[slot];
        known_[slot] = produced_[slot] = true;
      } catch (const Error& e) {
        Problem("initializer '" + init.name() + "'", e.what());
        produced_[slot] = true;  // reported; do not cascade
      }
    }
  }

  // Topological order (Kahn): a node is ready when all its inputs are produced.
  void OrderNodes() {
    const int node_count = graph_.node_size();
    std::vector<int> pending(node_count, 0);
    std::unordered_map<int, std::vector<int>> consumers;  // slot -> nodes waiting for it
    std::vector<int> ready;
    for (int n = 0; n < node_count; ++n) {
      const onnx::NodeProto& node = graph_.node(n);
      for (const std::string& in : node.input()) {
        if (in.empty()) continue;
        const auto it = slot_of_.find(in);
        if (it == slot_of_.end()) {
          Problem("node '" + node_names_[n] + "'",
                  "input '" + in + "' is not a graph input, an initializer or any node's output",
                  "every value defined before use");
          pending[n] = -1;  // never runs
          break;
        }
        if (!produced_[it->second]) {
          ++pending[n];
          consumers[it->second].push_back(n);
        }
      }
      if (pending[n] == 0) ready.push_back(n);
    }
    for (std::size_t head = 0; head < ready.size(); ++head) {
      const int n = ready[head];
      order_.push_back(n);
      for (const std::string& out : graph_.node(n).output()) {
        if (out.empty()) continue;
        const int slot = slot_of_.at(out);
        for (int c : consumers[slot]) {
          if (pending[c] > 0 && --pending[c] == 0) ready.push_back(c);
        }
      }
    }
    if (order_.size() != static_cast<std::size_t>(node_count) && problems_.empty()) {
      std::string stuck;
      for (int n = 0; n < node_count; ++n) {
        if (pending[n] > 0) stuck += (stuck.empty() ? "" : ", ") + node_names_[n];
      }
      Problem("graph", "the graph has a cycle through nodes " + stuck, "an acyclic graph");
    }
  }

  // For fusion: which nodes read each value (once per use), and which values leave the graph.
  void PrepareFusion() {
    readers_.resize(slot_of_.size());
    for (int n = 0; n < graph_.node_size(); ++n) {
      for (const std::string& in : graph_.node(n).input()) {
        const auto it = slot_of_.find(in);
        if (!in.empty() && it != slot_of_.end()) readers_[it->second].push_back(n);
      }
    }
    leaves_graph_.assign(slot_of_.size(), false);
    for (const ValueInfo& output : ex_.outputs_) {
      const auto it = slot_of_.find(output.name);
      if (it != slot_of_.end()) leaves_graph_[it->second] = true;
    }
    absorbed_.assign(static_cast<std::size_t>(graph_.node_size()), false);
  }

  // The NodeInfo of node n; its constant_inputs point at values known at load.
  NodeInfo InfoOf(int n, int version) const {
    const onnx::NodeProto& node = graph_.node(n);
    NodeInfo info;
    info.name = node_names_[n];
    info.op = node.op_type();
    info.version = version;
    for (const std::string& in : node.input()) {
      info.inputs.push_back(in);
      const bool is_known = !in.empty() && known_[slot_of_.at(in)];
      info.constant_inputs.push_back(is_known ? ex_.current_[slot_of_.at(in)] : nullptr);
    }
    for (const std::string& out : node.output()) info.outputs.push_back(out);
    info.attributes = ReadAttributes(node, info.name);
    return info;
  }

  // Offers `step`'s kernel the node that alone reads its output, again and again while it takes
  // them: MatMul + bias Add + Relu become one step. A node is offered only if rsim could run it
  // on its own (default domain, a version in the registry's range) and each of its other inputs
  // is a constant or a value an earlier step produces (a residual), so dropping it changes
  // neither the order nor what is computed. The latter become inputs of the step, after its own.
  void FuseFollowers(Step& step) {
    if (!options_.fuse) return;
    while (step.outputs.size() == 1) {
      const int slot = step.outputs[0];
      if (leaves_graph_[slot] || readers_[slot].size() != 1) return;
      const int next = readers_[slot][0];
      const onnx::NodeProto& node = graph_.node(next);
      if (absorbed_[next] || !IsDefaultDomain(node.domain()) || node.output_size() != 1 ||
          node.output(0).empty()) {
        return;
      }
      const OpEntry* entry = FindOp(node.op_type());
      const int version = OpSchemaVersion(node.op_type(), model_.opset());
      if (entry == nullptr || version < entry->first_version || version > entry->last_version) {
        return;
      }
      std::size_t at = 0;
      int reads = 0;  // how often `next` reads this step's output
      std::vector<int> operands;
      for (int i = 0; i < node.input_size(); ++i) {
        const std::string& in = node.input(i);
        if (in.empty()) continue;
        const auto found = slot_of_.find(in);
        if (found == slot_of_.end()) return;  // an undefined input: reported with the node
        if (found->second == slot) {
          at = static_cast<std::size_t>(i);
          ++reads;
        } else if (!known_[found->second]) {
          if (!produced_[found->second]) return;  // computed later: the order would change
          operands.push_back(found->second);
        }
      }
      if (reads != 1) return;
      try {
        if (!step.kernel->Absorb(InfoOf(next, version), at)) return;
      } catch (const Error&) {
        return;  // a malformed attribute: the node is reported when it is compiled on its own
      }
      step.inputs.insert(step.inputs.end(), operands.begin(), operands.end());
      absorbed_[next] = true;
      const int out = slot_of_.at(node.output(0));
      step.outputs[0] = out;
      ex_.current_[out] = &ex_.values_[out];
      produced_[out] = true;
      step.op += "+" + node.op_type();
    }
  }

  // The registry entry that runs node n at the model's opset, or null after reporting why not.
  const OpEntry* Resolve(int n, const std::string& where, int* version) {
    const onnx::NodeProto& node = graph_.node(n);
    if (!IsDefaultDomain(node.domain())) {
      Problem(where,
              "unsupported op " + node.domain() + "." + node.op_type() + " (domain '" +
                  node.domain() + "')",
              "ops of the default ONNX domain, opset " + std::to_string(kMinOpset) + " to " +
                  std::to_string(kMaxOpset));
      return nullptr;
    }
    const OpEntry* entry = FindOp(node.op_type());
    *version = OpSchemaVersion(node.op_type(), model_.opset());
    if (entry == nullptr) {
      Problem(
          where,
          "unsupported op " + node.op_type() +
              (*version > 0 ? "-" + std::to_string(*version) : std::string(" (not an ONNX op)")),
          "an op in rsim's registry (the table in nn/ops/registry.cc)");
      return nullptr;
    }
    if (*version < entry->first_version || *version > entry->last_version) {
      Problem(where,
              "unsupported version " + std::to_string(*version) + " of op " + node.op_type() +
                  " (opset " + std::to_string(model_.opset()) + ")",
              "versions " + std::to_string(entry->first_version) + " to " +
                  std::to_string(entry->last_version));
      return nullptr;
    }
    return entry;
  }

  // Resolves node n's kernel; folds it when all its inputs are known at load, else appends it
  // (with the followers it absorbs) to the steps.
  void CompileNode(int n) {
    const onnx::NodeProto& node = graph_.node(n);
    const std::string& name = node_names_[n];
    const std::string where = "node '" + name + "'";
    int version = 0;
    const OpEntry* entry = Resolve(n, where, &version);
    if (entry == nullptr) return;
    bool inputs_known = true;
    bool inputs_present = true;
    for (const std::string& in : node.input()) {
      if (in.empty()) continue;
      const int slot = slot_of_.at(in);
      if (!known_[slot]) inputs_known = false;
      if (ex_.current_[slot] == nullptr && !known_[slot] && !produced_[slot])
        inputs_present = false;
    }
    Step step;
    step.name = name;
    step.op = node.op_type();
    try {
      step.kernel = entry->create(InfoOf(n, version));
    } catch (const UnsupportedError& e) {
      Problem(where, std::string("unsupported ") + node.op_type() + "-" + std::to_string(version) +
                         ": " + e.what());
      return;
    } catch (const Error& e) {
      Problem(where, std::string("invalid ") + node.op_type() + ": " + e.what());
      return;
    }
    for (const std::string& in : node.input()) {
      step.inputs.push_back(in.empty() ? -1 : slot_of_.at(in));
    }
    for (int o = 0; o < node.output_size(); ++o) {
      const std::string& out = node.output(o);
      const int slot = slot_of_.at(out.empty() ? UnusedOutputName(n, o) : out);
      step.outputs.push_back(slot);
      ex_.current_[slot] = &ex_.values_[slot];
      produced_[slot] = true;
    }
    if (inputs_known && inputs_present && problems_.empty()) {
      // constant subgraph: evaluate once now
      std::vector<const Tensor*> in;
      std::vector<Tensor*> out;
      for (int slot : step.inputs) in.push_back(slot < 0 ? nullptr : ex_.current_[slot]);
      for (int slot : step.outputs) out.push_back(&ex_.values_[slot]);
      try {
        step.kernel->Run(in, out);
        for (int slot : step.outputs) known_[slot] = true;
        ++ex_.folded_;
        return;
      } catch (const Error& e) {
        Problem(where, std::string(node.op_type()) + " fails on its constant inputs: " + e.what());
        return;
      }
    }
    FuseFollowers(step);
    ex_.steps_.push_back(std::move(step));
  }

  void BindOutputs() {
    for (const ValueInfo& output : ex_.outputs_) {
      const auto it = slot_of_.find(output.name);
      if (it == slot_of_.end()) {
        Problem("graph.output '" + output.name + "'", "no node, input or initializer produces it");
        continue;
      }
      ex_.output_slots_.push_back(it->second);
    }
  }

  Executor& ex_;
  const Model& model_;
  const onnx::GraphProto& graph_;
  const ExecutorOptions& options_;
  std::vector<Diagnostic> problems_;
  std::unordered_map<std::string, int> slot_of_;
  std::vector<std::string> node_names_;
  std::vector<bool> known_;     // value available at load time
  std::vector<bool> produced_;  // value produced by an input, initializer or earlier step
  std::vector<int> order_;
  std::vector<std::vector<int>> readers_;
  std::vector<bool> leaves_graph_;
  std::vector<bool> absorbed_;  // computed by the kernel of an earlier node
};

Executor::Executor(const Model& model, const ExecutorOptions& options)
    : origin_(model.origin()), inputs_(model.inputs()), outputs_(model.outputs()) {
  std::vector<Diagnostic> problems = Compilation(*this, model, options).Run();
  if (!problems.empty()) throw InputError(std::move(problems));
  ShareBuffers();
  std::size_t max_in = 0, max_out = 0;
  for (const Step& s : steps_) {
    max_in = std::max(max_in, s.inputs.size());
    max_out = std::max(max_out, s.outputs.size());
  }
  scratch_in_.resize(max_in);
  scratch_out_.resize(max_out);
}

void Executor::ShareBuffers() {
  constexpr std::size_t kNever = std::numeric_limits<std::size_t>::max();
  const std::size_t slots = values_.size();
  // the last step reading each value; graph outputs are read after the last step
  std::vector<std::size_t> last_read(slots, kNever);
  std::vector<bool> read(slots, false);
  for (std::size_t s = 0; s < steps_.size(); ++s) {
    for (int in : steps_[s].inputs) {
      if (in < 0) continue;
      last_read[static_cast<std::size_t>(in)] = s;
      read[static_cast<std::size_t>(in)] = true;
    }
  }
  std::vector<bool> exclusive(slots, false);
  for (int slot : output_slots_) exclusive[static_cast<std::size_t>(slot)] = true;
  // Greedy, in execution order: an output takes the buffer freed last (the one most likely
  // still in cache), and a value's buffer is freed after the step that reads it last. A step's
  // outputs never share with its own inputs (they are freed only once the step has run), except
  // that a kernel that runs in place (a Reshape) takes over input 0's buffer for output 0 when
  // this step is input 0's only remaining reader.
  std::vector<int> buffer_of(slots, -1);
  std::vector<int> free_buffers;
  int buffer_count = 0;
  for (std::size_t s = 0; s < steps_.size(); ++s) {
    const Step& step = steps_[s];
    if (step.kernel->RunsInPlace() && !step.inputs.empty() && step.inputs[0] >= 0 &&
        !step.outputs.empty()) {
      const std::size_t in = static_cast<std::size_t>(step.inputs[0]);
      const bool read_once_here =
          std::count(step.inputs.begin(), step.inputs.end(), step.inputs[0]) == 1;
      if (buffer_of[in] >= 0 && last_read[in] == s && !exclusive[in] && read_once_here) {
        buffer_of[static_cast<std::size_t>(step.outputs[0])] = buffer_of[in];
        last_read[in] = kNever;  // handed over, not freed
      }
    }
    for (int out : step.outputs) {
      if (buffer_of[static_cast<std::size_t>(out)] >= 0) continue;  // taken over in place
      if (free_buffers.empty()) {
        buffer_of[static_cast<std::size_t>(out)] = buffer_count++;
      } else {
        buffer_of[static_cast<std::size_t>(out)] = free_buffers.back();
        free_buffers.pop_back();
      }
    }
    for (int in : step.inputs) {
      if (in < 0) continue;
      const std::size_t slot = static_cast<std::size_t>(in);
      if (buffer_of[slot] >= 0 && last_read[slot] == s && !exclusive[slot]) {
        free_buffers.push_back(buffer_of[slot]);
        last_read[slot] = kNever;  // an input read twice by this step is freed once
      }
    }
    for (int out : step.outputs) {
      const std::size_t slot = static_cast<std::size_t>(out);
      if (!read[slot] && !exclusive[slot]) free_buffers.push_back(buffer_of[slot]);
    }
  }
  buffers_.resize(static_cast<std::size_t>(buffer_count));
  for (std::size_t slot = 0; slot < slots; ++slot) {
    if (buffer_of[slot] >= 0) current_[slot] = &buffers_[static_cast<std::size_t>(buffer_of[slot])];
  }
  for (Step& step : steps_) {
    step.output_tensors.clear();
    for (int out : step.outputs) {
      step.output_tensors.push_back(
          &buffers_[static_cast<std::size_t>(buffer_of[static_cast<std::size_t>(out)])]);
    }
  }
}

std::optional<std::size_t> Executor::FindInput(std::string_view name) const {
  for (std::size_t i = 0; i < inputs_.size(); ++i) {
    if (inputs_[i].name == name) return i;
  }
  return std::nullopt;
}

std::optional<std::size_t> Executor::FindOutput(std::string_view name) const {
  for (std::size_t i = 0; i < outputs_.size(); ++i) {
    if (outputs_[i].name == name) return i;
  }
  return std::nullopt;
}

void Executor::CheckInputs(std::span<const Tensor* const> inputs) {
  if (inputs.size() != inputs_.size()) {
    ThrowInputError(origin_, "wrong number of inputs",
                    std::to_string(inputs_.size()) + " (the model's inputs)", {},
                    std::to_string(inputs.size()));
  }
  std::fill(symbol_values_.begin(), symbol_values_.end(), -1);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    const ValueInfo& info = inputs_[i];
    // built only on failure: a successful check allocates nothing
    const auto where = [&] { return origin_ + ": input '" + info.name + "'"; };
    if (inputs[i] == nullptr) ThrowInputError(where(), "missing input", info.TypeString());
    const Tensor& t = *inputs[i];
    if (info.dtype && t.dtype() != *info.dtype) {
      ThrowInputError(where(), "wrong element type", std::string(DTypeName(*info.dtype)), {},
                      std::string(DTypeName(t.dtype())));
    }
    if (!info.shape) continue;
    const std::vector<Dim>& dims = *info.shape;
    if (t.rank() != dims.size()) {
      ThrowInputError(where(), "wrong rank", info.TypeString(), {},
                      std::string(DTypeName(t.dtype())) + ShapeString(t.shape()));
    }
    for (std::size_t d = 0; d < dims.size(); ++d) {
      const std::int64_t got = t.dim(d);
      if (dims[d].known() && got != dims[d].value) {
        ThrowInputError(where(), "dimension " + std::to_string(d) + " is " + std::to_string(got),
                        std::to_string(dims[d].value) + " (" + info.TypeString() + ")", {},
                        ShapeString(t.shape()));
      }
      const int symbol = input_bindings_[i].dim_symbols[d];
      if (symbol < 0) continue;
      std::int64_t& bound = symbol_values_[static_cast<std::size_t>(symbol)];
      if (bound < 0) {
        bound = got;
      } else if (bound != got) {
        ThrowInputError(
            where(),
            "dimension " + std::to_string(d) + " ('" + symbols_[symbol] + "') is " +
                std::to_string(got),
            std::to_string(bound) + ", the value another input binds '" + symbols_[symbol] + "' to",
            {}, ShapeString(t.shape()));
      }
    }
  }
}

void Executor::Run(std::span<const Tensor* const> inputs) {
  CheckInputs(inputs);
  for (std::size_t i = 0; i < inputs.size(); ++i) current_[input_bindings_[i].slot] = inputs[i];
  for (Step& step : steps_) {
    const std::size_t n_in = step.inputs.size();
    const std::size_t n_out = step.outputs.size();
    for (std::size_t i = 0; i < n_in; ++i) {
      scratch_in_[i] = step.inputs[i] < 0 ? nullptr : current_[step.inputs[i]];
    }
    for (std::size_t i = 0; i < n_out; ++i) {
      scratch_out_[i] = step.output_tensors[i];
    }
    using Clock = std::chrono::steady_clock;
    const Clock::time_point start = profiling_ ? Clock::now() : Clock::time_point{};
    try {
      step.kernel->Run(std::span<const Tensor* const>(scratch_in_.data(), n_in),
                       std::span<Tensor* const>(scratch_out_.data(), n_out));
    } catch (const Error& e) {
      throw Error(origin_ + ": node '" + step.name + "' (" + step.op + "): " + e.what());
    }
    if (profiling_) {
      step.profiled_ms += std::chrono::duration<double, std::milli>(Clock::now() - start).count();
      ++step.profiled_calls;
    }
  }
}

void Executor::set_profiling(bool on) {
  profiling_ = on;
  for (Step& step : steps_) {
    step.profiled_ms = 0;
    step.profiled_calls = 0;
  }
}

std::vector<Executor::NodeTime> Executor::node_times() const {
  std::vector<NodeTime> times;
  times.reserve(steps_.size());
  for (const Step& step : steps_) {
    times.push_back({step.name, step.op, step.profiled_ms, step.profiled_calls});
  }
  return times;
}

const Tensor& Executor::output(std::size_t i) const { return *current_[output_slots_.at(i)]; }

std::map<std::string, Tensor> Executor::Run(const std::map<std::string, Tensor>& inputs) {
  std::vector<const Tensor*> ordered(inputs_.size(), nullptr);
  for (const auto& [name, tensor] : inputs) {
    const std::optional<std::size_t> index = FindInput(name);
    if (!index) {
      std::string names;
      for (const ValueInfo& v : inputs_) names += (names.empty() ? "" : ", ") + v.name;
      ThrowInputError(origin_, "the model has no input named '" + name + "'", "one of: " + names);
    }
    ordered[*index] = &tensor;
  }
  Run(ordered);
  std::map<std::string, Tensor> results;
  for (std::size_t i = 0; i < outputs_.size(); ++i) results[outputs_[i].name] = output(i);
  return results;
}

std::size_t Executor::buffer_bytes() const {
  std::size_t total = 0;
  for (const Tensor& t : values_) total += t.capacity_bytes();
  for (const Tensor& t : buffers_) total += t.capacity_bytes();
  return total;
}

}  // namespace rsim::nn
