// libFuzzer target: bytes -> net::Decode, the msgpack-numpy decoder that reads policy servers'
// replies. rsim::net::DecodeError is the only accepted failure; every numeric array decoded must
// convert to doubles (its shape and data agree).

#include <cstddef>
#include <cstdint>
#include <cstdlib>
#include <span>

#include "net/msgpack_numpy.h"

namespace {

void Visit(const rsim::net::Value& v) {
  if (v.kind == rsim::net::Value::Kind::kNdArray && v.array.numeric()) {
    if (static_cast<std::int64_t>(v.array.ToDoubles().size()) != v.array.elements()) std::abort();
  }
  for (const auto& item : v.items) Visit(item);
  for (const auto& [key, value] : v.entries) Visit(value);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  rsim::net::DecodeLimits limits;
  limits.max_bytes = std::size_t{1} << 24;  // keeps the fuzzer's memory bounded
  try {
    Visit(rsim::net::Decode({reinterpret_cast<const std::byte*>(data), size}, limits));
  } catch (const rsim::net::DecodeError&) {
  }
  return 0;
}
