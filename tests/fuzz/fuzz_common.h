#pragma once

// Shared by the libFuzzer targets: the bytes become one in-memory YAML document, parsed with the
// default limits. rsim::InputError is the only accepted failure; anything else escaping (another
// exception, a crash, a sanitizer report) is a finding.

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>
#include <vector>

#include "core/error.h"
#include "manifest/yaml_document.h"

namespace rsim::fuzz {

// The canonical embodiment tags the parsers are fuzzed with (in rsim they come from the registry).
inline const std::vector<std::string> kEmbodiments = {"aloha", "franka_panda", "pusht", "sawyer"};

template <typename Parse>
int RunOne(const std::uint8_t* data, std::size_t size, const char* label, Parse&& parse) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const manifest::YamlDocument document = manifest::LoadYamlString(text, label);
    parse(document);
  } catch (const rsim::InputError&) {
    // Rejected input, reported as diagnostics: the expected outcome for most inputs.
  }
  return 0;
}

}  // namespace rsim::fuzz
