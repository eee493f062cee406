// libFuzzer target: bytes -> LoadYamlString -> ParseManifest (-> ExplainManifest when valid).

#include <cstddef>
#include <cstdint>

#include "manifest/manifest.h"
#include "tests/fuzz/fuzz_common.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return rsim::fuzz::RunOne(data, size, "fuzz/rskill.yaml", [](const auto& document) {
    rsim::manifest::ManifestContext context;
    context.suite_ids = {"rsim_aloha_insertion", "rsim_aloha_transfer_cube"};
    context.embodiments = rsim::fuzz::kEmbodiments;
    context.skill_dir = "/nonexistent/rsim-fuzz-skill";
    context.require_local_weights = false;
    const rsim::manifest::LoadedManifest loaded = rsim::manifest::ParseManifest(document, context);
    (void)rsim::manifest::ExplainManifest(loaded).dump();
  });
}
