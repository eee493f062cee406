// libFuzzer target: bytes -> nn::ParseNpy (-> SerializeNpy -> ParseNpy, which must round-trip).
// rsim::InputError is the only accepted failure.

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <string_view>

#include "core/error.h"
#include "nn/npy.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string_view bytes(reinterpret_cast<const char*>(data), size);
  try {
    // A 64 MiB cap keeps the fuzzer's memory bounded; the parser checks sizes before allocating.
    const rsim::nn::Tensor tensor = rsim::nn::ParseNpy(bytes, "fuzz.npy", std::int64_t{1} << 26);
    const rsim::nn::Tensor again =
        rsim::nn::ParseNpy(rsim::nn::SerializeNpy(tensor), "fuzz-roundtrip.npy");
    if (again.shape() != tensor.shape() || again.dtype() != tensor.dtype() ||
        std::memcmp(again.raw(), tensor.raw(), tensor.bytes()) != 0) {
      std::abort();  // a parsed array must survive its own serialization
    }
  } catch (const rsim::InputError&) {
  }
  return 0;
}
