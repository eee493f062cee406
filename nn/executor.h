#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "nn/kernel.h"
#include "nn/model.h"
#include "nn/tensor.h"

namespace rsim::nn {

struct ExecutorOptions {
  // Fuse a node into the one before it where that kernel can compute both in one pass (a linear
  // layer's bias Add and Relu, a Relu after a Conv). Results are the same bits either way; off
  // only to compare the two.
  bool fuse = true;
};

// A model compiled for execution: nodes in topological order, each with its kernel from the op
// registry, initializers and constant subgraphs evaluated once, one buffer per intermediate value,
// and a bias Add or Relu fused into the kernel before it where that kernel can apply it as it
// stores. Single-threaded by design (one executor per worker; kernels use one thread), so results
// do not depend on how many workers run. Not thread-safe: give each thread its own Executor.
class Executor {
 public:
  // Compiles `model` (which may be destroyed afterwards). Throws InputError listing EVERY node
  // rsim cannot run (unknown op, op version outside the registry's range, unsupported attribute
  // or input combination, other domains), one diagnostic per node with its name; and InputError
  // for a malformed graph (a value used but never produced, a cycle, a missing graph output).
  explicit Executor(const Model& model, const ExecutorOptions& options = {});
  ~Executor();
  Executor(const Executor&) = delete;
  Executor& operator=(const Executor&) = delete;

  const std::vector<ValueInfo>& inputs() const { return inputs_; }
  const std::vector<ValueInfo>& outputs() const { return outputs_; }
  // Index of the input or output named `name`, or nullopt.
  std::optional<std::size_t> FindInput(std::string_view name) const;
  std::optional<std::size_t> FindOutput(std::string_view name) const;

  // Runs the graph on `inputs`, given in the order of inputs(); the tensors must stay alive until
  // Run returns. Results are read with output(i) and stay valid until the next Run. After a first
  // call, later calls with the same input shapes allocate nothing in the executor's buffers.
  // Throws InputError for a wrong input count, dtype, rank or dimension (symbolic dimensions are
  // bound on each call, consistently across inputs), and rsim::Error naming the node for a
  // failure inside a kernel.
  void Run(std::span<const Tensor* const> inputs);
  const Tensor& output(std::size_t i) const;

  // Convenience: inputs by name (every input required, unknown names refused), outputs copied
  // out by name. Throws as above.
  std::map<std::string, Tensor> Run(const std::map<std::string, Tensor>& inputs);

  // Steps in execution order (constant-folded nodes excluded, a fused group counted once), and
  // how many nodes were folded at load.
  std::size_t node_count() const { return steps_.size(); }
  std::size_t folded_count() const { return folded_; }
  // Bytes currently held by intermediate and output buffers (for the buffer-reuse tests).
  std::size_t buffer_bytes() const;

  // Per-node wall time of the calls made while profiling is on (`rsim policy run --profile`).
  // Off by default: then Run reads no clock. Turning it on clears what was accumulated.
  void set_profiling(bool on);
  struct NodeTime {
    std::string name, op;
    double total_ms = 0;
    long calls = 0;
  };
  std::vector<NodeTime> node_times() const;  // execution order

 private:
  friend class Compilation;  // builds the executor (executor.cc)
  struct Step {
    std::string name;
    std::string op;
    std::unique_ptr<Kernel> kernel;
    std::vector<int> inputs;              // value slots; -1 for an absent optional input
    std::vector<int> outputs;             // value slots (unused outputs get a hidden one)
    std::vector<Tensor*> output_tensors;  // where each output is written (a shared buffer)
    double profiled_ms = 0;
    long profiled_calls = 0;
  };
  struct InputBinding {
    int slot = -1;
    std::vector<int> dim_symbols;  // per dimension: a symbol id, or -1 for a fixed / unknown one
  };
  void CheckInputs(std::span<const Tensor* const> inputs);
  // Gives each value the steps compute a buffer from buffers_, shared between values whose
  // lifetimes do not overlap (graph outputs keep theirs), and points current_ and the steps at
  // them: the working set stays small enough to stay in cache.
  void ShareBuffers();

  std::string origin_;
  std::vector<ValueInfo> inputs_;
  std::vector<ValueInfo> outputs_;
  std::vector<InputBinding> input_bindings_;
  std::vector<std::string> symbols_;
  std::vector<std::int64_t> symbol_values_;  // per call, reused
  std::vector<Tensor> values_;               // per value slot: initializers, folded constants
  std::vector<Tensor> buffers_;              // what the steps write, shared (ShareBuffers)
  std::vector<const Tensor*> current_;       // slot -> the tensor holding it in this call
  std::vector<int> output_slots_;
  std::vector<Step> steps_;
  std::vector<const Tensor*> scratch_in_;
  std::vector<Tensor*> scratch_out_;
  std::size_t folded_ = 0;
  bool profiling_ = false;
};

}  // namespace rsim::nn
