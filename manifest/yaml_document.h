#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include <yaml-cpp/yaml.h>

namespace rsim::manifest {

// Bounds that keep a hostile file from costing unbounded time or memory. They are checked by a
// streaming pre-pass before any node tree is built, so a violation is reported, never suffered.
struct YamlLimits {
  std::uintmax_t max_bytes = 1 << 20;  // rSkill manifests are a few KiB
  int max_depth = 32;                  // nesting of mappings and sequences
  std::uint64_t max_nodes = 100'000;   // nodes after alias expansion
  int max_aliases = 1'000;             // alias uses
};

// A parsed, single-document YAML file whose root is known to be a mapping.
struct YamlDocument {
  std::string file;  // as given, used in every diagnostic
  YAML::Node root;
};

// Reads and parses `path`. Throws rsim::InputError (file:line:col) when the file is missing,
// too large, not valid YAML, holds zero or several documents, breaks a limit, repeats a key in
// a mapping, or its root is not a mapping.
YamlDocument LoadYamlFile(const std::filesystem::path& path, const YamlLimits& limits = {});

// The same for text already in memory; `file` labels diagnostics.
YamlDocument LoadYamlString(std::string_view text, std::string file, const YamlLimits& limits = {});

// How a scalar resolves under the YAML 1.2 core schema (plain scalars) or as a string (quoted,
// block or explicitly tagged !!str).
enum class ScalarKind { kNull, kBool, kInt, kFloat, kString };
ScalarKind ResolveScalar(const YAML::Node& scalar);
std::string_view ScalarKindName(ScalarKind kind);  // "null", "boolean", "integer", ...

// Writes the node back as compact YAML-ish text for "got ..." in messages (truncated).
std::string Describe(const YAML::Node& node);

}  // namespace rsim::manifest
