#pragma once

// Shared helpers for manifest-layer tests: inline YAML fixtures edited one key at a time, and
// the error text a call produced.

#include <gtest/gtest.h>

#include <sstream>
#include <string>
#include <vector>

#include "core/error.h"

namespace rsim::manifest::testing {

// The manifest layer takes its canonical embodiment tags from the caller (in rsim, the embodiment
// registry); parser tests name their own.
inline const std::vector<std::string> kEmbodiments = {"aloha",  "franka_panda",   "pusht",
                                                      "sawyer", "so100_follower", "widowx"};

// Returns `yaml` with the top-level line `key: ...` replaced by `replacement` (which may span
// several lines, or be empty to drop the key). Appends `replacement` when `key` is absent.
inline std::string WithKey(const std::string& yaml, const std::string& key,
                           const std::string& replacement) {
  std::istringstream in(yaml);
  std::ostringstream out;
  bool replaced = false;
  bool skipping_block = false;
  for (std::string line; std::getline(in, line);) {
    if (skipping_block) {
      if (!line.empty() && (line[0] == ' ' || line[0] == '-')) continue;
      skipping_block = false;
    }
    if (line.rfind(key + ":", 0) == 0) {
      if (!replacement.empty()) out << replacement << '\n';
      replaced = true;
      skipping_block = true;  // drop the old value's indented continuation lines
      continue;
    }
    out << line << '\n';
  }
  if (!replaced && !replacement.empty()) out << replacement << '\n';
  return out.str();
}

// what() of the InputError `fn` throws; records a failure when it throws nothing.
template <typename Fn>
std::string InputErrorFrom(Fn&& fn) {
  try {
    fn();
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected rsim::InputError, but nothing was thrown";
  return "";
}

}  // namespace rsim::manifest::testing
