#include "manifest/field_reader.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <memory>
#include <regex>
#include <sstream>
#include <tuple>

#include "manifest/yaml_document.h"

namespace rsim::manifest {
namespace {

std::string Quoted(std::string_view s) { return "'" + std::string(s) + "'"; }

// "got" text for a scalar, naming its YAML type when that is the problem.
std::string GotTyped(const YAML::Node& node) {
  if (!node.IsScalar()) return node.IsMap() ? "a mapping" : "a list";
  return Describe(node) + " (" + std::string(ScalarKindName(ResolveScalar(node))) + ")";
}

// Length in Unicode code points (the reference's limits count characters, not bytes).
std::size_t CodePoints(const std::string& s) {
  std::size_t n = 0;
  for (unsigned char c : s) n += (c & 0xC0) != 0x80;
  return n;
}

}  // namespace

// ---- Context ----

Context::Context(std::string file) : Context(std::move(file), false) {}
Context::Context(std::string file, bool schema_mode)
    : file_(std::move(file)), schema_mode_(schema_mode) {}
Context Context::ForSchema() { return Context("<schema>", true); }

Diagnostic Context::Make(const YAML::Mark& mark, std::string path, std::string what,
                         std::string got, std::string expected, std::string hint) const {
  Diagnostic d;
  d.file = file_;
  if (mark.line >= 0) {
    d.line = mark.line + 1;
    d.column = mark.column + 1;
  }
  d.path = std::move(path);
  d.what = std::move(what);
  d.got = std::move(got);
  d.expected = std::move(expected);
  d.hint = std::move(hint);
  return d;
}

void Context::Error(const YAML::Node& node, std::string path, std::string what, std::string got,
                    std::string expected, std::string hint) {
  const YAML::Mark mark = node.IsDefined() ? node.Mark() : MarkOf(path);
  diagnostics_.push_back(Make(mark, std::move(path), std::move(what), std::move(got),
                              std::move(expected), std::move(hint)));
}

void Context::ErrorAtPath(const std::string& path, std::string what, std::string got,
                          std::string expected, std::string hint) {
  diagnostics_.push_back(Make(MarkOf(path), path, std::move(what), std::move(got),
                              std::move(expected), std::move(hint)));
}

YAML::Mark Context::MarkOf(const std::string& path) const {
  std::string p = path;
  while (true) {
    if (auto it = marks_.find(p); it != marks_.end()) return it->second;
    const std::size_t cut = p.find_last_of(".[");
    if (cut == std::string::npos || cut == 0) break;
    p.resize(cut);
  }
  if (auto it = marks_.find(""); it != marks_.end()) return it->second;
  YAML::Mark start;
  start.line = 0;
  start.column = 0;
  return start;
}

void Context::SortByPosition() {
  std::stable_sort(diagnostics_.begin(), diagnostics_.end(),
                   [](const Diagnostic& a, const Diagnostic& b) {
                     return std::tie(a.line, a.column) < std::tie(b.line, b.column);
                   });
}

void Context::ThrowIfErrors() const {
  if (!diagnostics_.empty()) throw InputError(diagnostics_);
}

// ---- value specs ----

bool EnumSet::Contains(std::string_view value) const {
  return std::find(values.begin(), values.end(), value) != values.end();
}

// Reads a scalar that must resolve to a string (quoted, or plain text that is not a YAML
// number, boolean or null: `version: 1.0` is a float, not the string "1.0").
static std::optional<std::string> ReadStringScalar(Context& ctx, const YAML::Node& node,
                                                   const std::string& path,
                                                   const std::string& expected) {
  if (!node.IsScalar() || ResolveScalar(node) != ScalarKind::kString) {
    std::string hint;
    if (node.IsScalar()) hint = "quote it to make it a string";
    ctx.Error(node, path, "wrong type", GotTyped(node), expected, hint);
    return std::nullopt;
  }
  return node.Scalar();
}

Spec<std::string> String(StringRule rule) {
  Spec<std::string> spec;
  auto regex = rule.pattern.empty() ? nullptr : std::make_shared<std::regex>(rule.pattern);
  spec.read = [rule, regex](Context& ctx, const YAML::Node& node,
                            const std::string& path) -> std::optional<std::string> {
    std::string expected = rule.expected.empty() ? "a string" : rule.expected;
    if (!rule.constant.empty()) expected = "the string \"" + rule.constant + "\"";
    std::optional<std::string> value = ReadStringScalar(ctx, node, path, expected);
    if (!value) return std::nullopt;
    if (!rule.constant.empty() && *value != rule.constant) {
      ctx.Error(node, path, "unsupported value", Describe(node), expected);
      return std::nullopt;
    }
    const std::size_t length = CodePoints(*value);
    if (length < rule.min_length) {
      ctx.Error(node, path, value->empty() ? "empty string" : "too short", Describe(node),
                "at least " + std::to_string(rule.min_length) + " characters");
      return std::nullopt;
    }
    if (rule.max_length > 0 && length > rule.max_length) {
      ctx.Error(node, path, "too long", std::to_string(length) + " characters",
                "at most " + std::to_string(rule.max_length) + " characters");
      return std::nullopt;
    }
    if (regex && !std::regex_match(*value, *regex)) {
      ctx.Error(node, path, "malformed value", Describe(node), expected);
      return std::nullopt;
    }
    return value;
  };
  spec.schema = [rule](Context&) {
    nlohmann::json s = {{"type", "string"}};
    if (!rule.constant.empty()) s["const"] = rule.constant;
    if (!rule.pattern.empty()) s["pattern"] = rule.pattern;
    if (rule.min_length > 0) s["minLength"] = rule.min_length;
    if (rule.max_length > 0) s["maxLength"] = rule.max_length;
    if (!rule.expected.empty()) s["description"] = rule.expected;
    return s;
  };
  return spec;
}

Spec<std::string> Enum(const EnumSet& set) {
  Spec<std::string> spec;
  spec.read = [set](Context& ctx, const YAML::Node& node,
                    const std::string& path) -> std::optional<std::string> {
    const std::string expected = "one of " + JoinChoices(set.values);
    std::optional<std::string> value = ReadStringScalar(ctx, node, path, expected);
    if (!value) return std::nullopt;
    if (set.Contains(*value)) return value;
    std::string hint;
    std::string what = "unknown " + set.name;
    if (auto refused = set.refuse.find(*value); refused != set.refuse.end()) {
      what = "unsupported " + set.name;
      hint = refused->second;
    } else if (std::string near = ClosestMatch(*value, set.values); !near.empty()) {
      hint = "did you mean '" + near + "'?";
    }
    ctx.Error(node, path, what, Describe(node), expected, hint);
    return std::nullopt;
  };
  spec.schema = [set](Context&) {
    return nlohmann::json{{"type", "string"}, {"enum", set.values}};
  };
  return spec;
}

Spec<std::int64_t> Integer(IntegerRule rule) {
  Spec<std::int64_t> spec;
  spec.read = [rule](Context& ctx, const YAML::Node& node,
                     const std::string& path) -> std::optional<std::int64_t> {
    std::string expected = "an integer";
    if (rule.exclusive_minimum) expected += " > " + std::to_string(*rule.exclusive_minimum);
    if (rule.minimum) expected += " >= " + std::to_string(*rule.minimum);
    if (rule.maximum) expected += " <= " + std::to_string(*rule.maximum);
    if (!node.IsScalar() || ResolveScalar(node) != ScalarKind::kInt) {
      ctx.Error(node, path, "wrong type", GotTyped(node), expected);
      return std::nullopt;
    }
    std::int64_t value = 0;
    try {
      value = node.as<std::int64_t>();
    } catch (const YAML::Exception&) {
      ctx.Error(node, path, "integer out of range", Describe(node), expected);
      return std::nullopt;
    }
    if ((rule.exclusive_minimum && value <= *rule.exclusive_minimum) ||
        (rule.minimum && value < *rule.minimum) || (rule.maximum && value > *rule.maximum)) {
      ctx.Error(node, path, "out of range", Describe(node), expected);
      return std::nullopt;
    }
    return value;
  };
  spec.schema = [rule](Context&) {
    nlohmann::json s = {{"type", "integer"}};
    if (rule.exclusive_minimum) s["exclusiveMinimum"] = *rule.exclusive_minimum;
    if (rule.minimum) s["minimum"] = *rule.minimum;
    if (rule.maximum) s["maximum"] = *rule.maximum;
    return s;
  };
  return spec;
}

static std::string FormatNumber(double v) {
  std::ostringstream out;
  out << v;
  return out.str();
}

Spec<double> Number(NumberRule rule) {
  Spec<double> spec;
  spec.read = [rule](Context& ctx, const YAML::Node& node,
                     const std::string& path) -> std::optional<double> {
    std::string expected = "a number";
    if (rule.exclusive_minimum) expected += " > " + FormatNumber(*rule.exclusive_minimum);
    if (rule.minimum && rule.maximum) {
      expected =
          "a number in [" + FormatNumber(*rule.minimum) + ", " + FormatNumber(*rule.maximum) + "]";
    } else if (rule.minimum) {
      expected += " >= " + FormatNumber(*rule.minimum);
    } else if (rule.maximum) {
      expected += " <= " + FormatNumber(*rule.maximum);
    }
    const ScalarKind kind = node.IsScalar() ? ResolveScalar(node) : ScalarKind::kString;
    if (!node.IsScalar() || (kind != ScalarKind::kInt && kind != ScalarKind::kFloat)) {
      ctx.Error(node, path, "wrong type", GotTyped(node), expected);
      return std::nullopt;
    }
    double value = 0;
    try {
      value = node.as<double>();
    } catch (const YAML::Exception&) {
      ctx.Error(node, path, "not a number", Describe(node), expected);
      return std::nullopt;
    }
    if (std::isnan(value)) {
      ctx.Error(node, path, "NaN is not a value", Describe(node), expected);
      return std::nullopt;
    }
    if ((rule.exclusive_minimum && !(value > *rule.exclusive_minimum)) ||
        (rule.minimum && value < *rule.minimum) || (rule.maximum && value > *rule.maximum) ||
        std::isinf(value)) {
      ctx.Error(node, path, "out of range", Describe(node), expected);
      return std::nullopt;
    }
    return value;
  };
  spec.schema = [rule](Context&) {
    nlohmann::json s = {{"type", "number"}};
    if (rule.exclusive_minimum) s["exclusiveMinimum"] = *rule.exclusive_minimum;
    if (rule.minimum) s["minimum"] = *rule.minimum;
    if (rule.maximum) s["maximum"] = *rule.maximum;
    return s;
  };
  return spec;
}

Spec<bool> Boolean() {
  Spec<bool> spec;
  spec.read = [](Context& ctx, const YAML::Node& node,
                 const std::string& path) -> std::optional<bool> {
    if (!node.IsScalar() || ResolveScalar(node) != ScalarKind::kBool) {
      ctx.Error(node, path, "wrong type", GotTyped(node), "true or false");
      return std::nullopt;
    }
    return node.as<bool>();
  };
  spec.schema = [](Context&) { return nlohmann::json{{"type", "boolean"}}; };
  return spec;
}

// Converts a YAML node to JSON with the same scalar resolution as the typed readers.
static std::optional<nlohmann::json> ToJson(Context& ctx, const YAML::Node& node,
                                            const std::string& path) {
  if (node.IsMap()) {
    nlohmann::json object = nlohmann::json::object();
    for (const auto& kv : node) {
      if (!kv.first.IsScalar()) {
        ctx.Error(kv.first, path, "non-scalar key", Describe(kv.first), "a string key");
        return std::nullopt;
      }
      auto value = ToJson(ctx, kv.second, path + "." + kv.first.Scalar());
      if (!value) return std::nullopt;
      object[kv.first.Scalar()] = std::move(*value);
    }
    return object;
  }
  if (node.IsSequence()) {
    nlohmann::json array = nlohmann::json::array();
    for (std::size_t i = 0; i < node.size(); ++i) {
      auto value = ToJson(ctx, node[i], path + "[" + std::to_string(i) + "]");
      if (!value) return std::nullopt;
      array.push_back(std::move(*value));
    }
    return array;
  }
  switch (ResolveScalar(node)) {
    case ScalarKind::kNull:
      return nlohmann::json();
    case ScalarKind::kBool:
      return node.as<bool>();
    case ScalarKind::kInt:
      try {
        return node.as<std::int64_t>();
      } catch (const YAML::Exception&) {
        ctx.Error(node, path, "integer out of range", Describe(node), "a 64-bit integer");
        return std::nullopt;
      }
    case ScalarKind::kFloat: {
      const double v = node.as<double>();
      if (!std::isfinite(v)) {
        ctx.Error(node, path, "non-finite number", Describe(node), "a finite number");
        return std::nullopt;
      }
      return v;
    }
    case ScalarKind::kString:
      return node.Scalar();
  }
  return std::nullopt;
}

Spec<nlohmann::json> AnyMapping() {
  Spec<nlohmann::json> spec;
  spec.read = [](Context& ctx, const YAML::Node& node,
                 const std::string& path) -> std::optional<nlohmann::json> {
    if (!node.IsMap()) {
      ctx.Error(node, path, "wrong type", GotTyped(node), "a mapping");
      return std::nullopt;
    }
    return ToJson(ctx, node, path);
  };
  spec.schema = [](Context&) { return nlohmann::json{{"type", "object"}}; };
  return spec;
}

Spec<nlohmann::json> AnyScalar() {
  Spec<nlohmann::json> spec;
  spec.read = [](Context& ctx, const YAML::Node& node,
                 const std::string& path) -> std::optional<nlohmann::json> {
    if (!node.IsScalar()) {
      ctx.Error(node, path, "wrong type", GotTyped(node), "a boolean, number or string");
      return std::nullopt;
    }
    return ToJson(ctx, node, path);
  };
  spec.schema = [](Context&) {
    return nlohmann::json{{"type", nlohmann::json::array({"boolean", "number", "string"})}};
  };
  return spec;
}

// ---- ObjectReader ----

ObjectReader::ObjectReader(Context& ctx, const YAML::Node& node, std::string path)
    : ctx_(ctx), node_(node), path_(std::move(path)) {
  if (ctx_.schema_mode()) {
    schema_ = {{"type", "object"},
               {"properties", nlohmann::json::object()},
               {"additionalProperties", false}};
    return;
  }
  ctx_.RecordMark(path_, node_.Mark());
  for (const auto& kv : node_) {
    if (!kv.first.IsScalar()) {
      ctx_.Error(kv.first, path_, "non-scalar key", Describe(kv.first), "a string key");
      continue;
    }
    entries_.emplace(kv.first.Scalar(), Entry{kv.first, kv.second});
  }
}

std::string ObjectReader::FieldPath(std::string_view key) const {
  return path_.empty() ? std::string(key) : path_ + "." + std::string(key);
}

bool ObjectReader::Has(std::string_view key) const {
  auto it = entries_.find(key);
  return it != entries_.end() && !it->second.value.IsNull();
}

const YAML::Node* ObjectReader::Lookup(std::string_view key) {
  known_.emplace_back(key);
  auto it = entries_.find(key);
  if (it == entries_.end()) return nullptr;
  it->second.used = true;
  ctx_.RecordMark(FieldPath(key),
                  it->second.value.IsNull() ? it->second.key.Mark() : it->second.value.Mark());
  return &it->second.value;
}

void ObjectReader::DescribeField(std::string_view key, nlohmann::json schema, std::string_view doc,
                                 bool required) {
  if (!doc.empty()) schema["description"] = doc;
  schema_["properties"][std::string(key)] = std::move(schema);
  if (required) schema_["required"].push_back(std::string(key));
}

void ObjectReader::Finish() {
  if (ctx_.schema_mode()) return;
  for (const auto& [name, entry] : entries_) {
    if (entry.used) continue;
    std::string hint;
    if (std::string near = ClosestMatch(name, known_); !near.empty()) {
      hint = "did you mean '" + near + "'?";
    }
    std::vector<std::string> sorted = known_;
    std::sort(sorted.begin(), sorted.end());
    sorted.erase(std::unique(sorted.begin(), sorted.end()), sorted.end());
    // Short key lists are spelled out; long ones (the manifest's top level) point at the schema.
    const std::string expected =
        sorted.size() <= 12
            ? "one of " + JoinChoices(sorted)
            : "one of the " + std::to_string(sorted.size()) + " documented keys (rsim schema)";
    ctx_.Error(entry.key, FieldPath(name), "unknown key " + Quoted(name), {}, expected, hint);
  }
}

nlohmann::json ObjectReader::TakeSchema() { return std::move(schema_); }

}  // namespace rsim::manifest
