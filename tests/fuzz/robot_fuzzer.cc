// libFuzzer target: bytes -> LoadYamlString -> ParseRobot.

#include <cstddef>
#include <cstdint>

#include "manifest/robot_description.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsim::fuzz::RunOne(data, size, "fuzz/robot.yaml", [](const auto& document) {
    (void)rsim::manifest::ParseRobot(document);
  });
}
