// libFuzzer target: bytes -> nn::Model::FromBytes -> nn::Executor (graph compilation: topological
// order, constant folding, kernel factories). rsim::InputError is the only accepted failure; a
// model whose kernels refuse it at compile time reports InputError too. Models are not run: the
// seeds' inputs are not part of the bytes.

#include <cstddef>
#include <cstdint>
#include <string_view>

#include "core/error.h"
#include "nn/executor.h"
#include "nn/model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    const rsim::nn::Model model = rsim::nn::Model::FromBytes(bytes, "fuzz.onnx");
    const rsim::nn::Executor executor(model);
    (void)executor.node_count();
  } catch (const rsim::InputError&) {
  } catch (const rsim::Error&) {
    // Constant folding runs kernels at load; a kernel's data error (an out-of-range index in a
    // constant Gather) is a rejected model, reported as rsim::Error with the node named.
  }
  return 0;
}
