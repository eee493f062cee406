// libFuzzer target: bytes -> LoadYamlString -> ParseSuite.

#include <cstddef>
#include <cstdint>

#include "manifest/suite.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsim::fuzz::RunOne(data, size, "fuzz/rsim_fuzz.yaml", [](const auto& document) {
    (void)rsim::manifest::ParseSuite(document, rsim::fuzz::kEmbodiments);
  });
}
