#pragma once

// The one place that turns YAML into typed values. Every document type (manifest, robot, suite)
// is described once, by a parse function over an ObjectReader; the same function run in schema
// mode emits the JSON Schema, so the schema cannot drift from the parser.
//
//   void ParseSensor(ObjectReader& r, SensorRequirement& s) {
//     r.Required("modality", s.modality, Enum(kSensorModalities));
//     r.Optional("min_width", s.min_width, Integer({.exclusive_minimum = 0}));
//   }
//
// In read mode each call looks its key up, checks the value and stores it, recording a
// Diagnostic (file:line:col, path, got, expected) instead of throwing; Finish() reports the keys
// nobody asked for, with a "did you mean" for near misses.

#include <cstdint>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <type_traits>
#include <vector>

#include <yaml-cpp/yaml.h>
#include <nlohmann/json.hpp>

#include "core/error.h"
#include "core/strings.h"

namespace rsim::manifest {

// Collects diagnostics and source positions for one document, or the $defs of a schema.
class Context {
 public:
  // Read mode, for the document named `file`.
  explicit Context(std::string file);
  // Schema mode: parse functions record their fields instead of reading.
  static Context ForSchema();

  bool schema_mode() const { return schema_mode_; }
  const std::string& file() const { return file_; }

  // Records an error located at `node` (or at the position recorded for `path`).
  void Error(const YAML::Node& node, std::string path, std::string what, std::string got = {},
             std::string expected = {}, std::string hint = {});
  void ErrorAtPath(const std::string& path, std::string what, std::string got = {},
                   std::string expected = {}, std::string hint = {});

  void RecordMark(const std::string& path, const YAML::Mark& mark) { marks_[path] = mark; }
  // The mark of `path`, else of its closest recorded parent, else of the document start.
  YAML::Mark MarkOf(const std::string& path) const;

  bool ok() const { return diagnostics_.empty(); }
  const std::vector<Diagnostic>& diagnostics() const { return diagnostics_; }
  // Orders the diagnostics recorded so far by line and column.
  void SortByPosition();
  // Throws InputError with every diagnostic if there is any.
  void ThrowIfErrors() const;

  nlohmann::json& defs() { return defs_; }

 private:
  Context(std::string file, bool schema_mode);
  Diagnostic Make(const YAML::Mark& mark, std::string path, std::string what, std::string got,
                  std::string expected, std::string hint) const;

  std::string file_;
  bool schema_mode_;
  std::vector<Diagnostic> diagnostics_;
  std::map<std::string, YAML::Mark> marks_;
  nlohmann::json defs_ = nlohmann::json::object();
};

// How to read one value of type T and how to describe it in JSON Schema.
template <typename T>
struct Spec {
  // Returns the value, or nullopt after recording a diagnostic. `node` is defined and not null.
  std::function<std::optional<T>(Context&, const YAML::Node&, const std::string& path)> read;
  std::function<nlohmann::json(Context&)> schema;
};

struct StringRule {
  std::string pattern;   // ECMAScript regular expression the whole string must match
  std::string expected;  // the rule in words, for messages ("a SemVer version such as 1.2.3")
  std::size_t min_length = 0;
  std::size_t max_length = 0;  // 0: unbounded
  std::string constant;        // non-empty: the only accepted value
};
struct IntegerRule {
  std::optional<std::int64_t> minimum;
  std::optional<std::int64_t> exclusive_minimum;
  std::optional<std::int64_t> maximum;
};
struct NumberRule {
  std::optional<double> minimum;
  std::optional<double> exclusive_minimum;
  std::optional<double> maximum;
};
struct ListRule {
  std::size_t min_items = 0;
};

// A closed set of strings. `refuse` maps values that are known elsewhere but not accepted here
// to the reason shown in the error (e.g. OpenRAL embodiment tags rsim has no scene for).
struct EnumSet {
  std::string name;
  std::vector<std::string> values;
  std::map<std::string, std::string> refuse = {};
  bool Contains(std::string_view value) const;
};

Spec<std::string> String(StringRule rule = {});
Spec<std::string> Enum(const EnumSet& set);
Spec<std::int64_t> Integer(IntegerRule rule = {});
Spec<double> Number(NumberRule rule = {});
Spec<bool> Boolean();
// Any mapping, kept as JSON (free-form blocks such as policy_extras).
Spec<nlohmann::json> AnyMapping();
// A scalar of any type (bool, number or string), kept as JSON.
Spec<nlohmann::json> AnyScalar();

template <typename T>
Spec<std::vector<T>> ListOf(Spec<T> item, ListRule rule = {});
template <typename T>
Spec<std::map<std::string, T>> MapOf(Spec<std::string> key, Spec<T> value);

class ObjectReader;
template <typename T>
using ParseFn = void (*)(ObjectReader&, T&);

// A nested object described by its own parse function; `def_name` names it in the schema's $defs.
template <typename T>
Spec<T> ObjectOf(std::string def_name, ParseFn<T> parse);

class ObjectReader {
 public:
  // Read mode: `node` must be a mapping. Schema mode: `node` is ignored.
  ObjectReader(Context& ctx, const YAML::Node& node, std::string path);

  Context& context() { return ctx_; }
  const std::string& path() const { return path_; }
  bool schema_mode() const { return ctx_.schema_mode(); }
  // True when `key` is present with a non-null value (read mode only).
  bool Has(std::string_view key) const;
  std::string FieldPath(std::string_view key) const;

  template <typename T>
  void Required(std::string_view key, T& out, const Spec<T>& spec, std::string_view doc = {});
  template <typename T>
  void Optional(std::string_view key, std::optional<T>& out, const Spec<T>& spec,
                std::string_view doc = {});
  // Like Optional, but `out` already holds the default, which the schema reports.
  template <typename T>
  void Default(std::string_view key, T& out, const Spec<T>& spec, std::string_view doc = {});

  // Reports every key no call asked for. Call once, after the last field.
  void Finish();
  // The finished object's schema (schema mode).
  nlohmann::json TakeSchema();

 private:
  struct Entry {
    YAML::Node key;
    YAML::Node value;
    bool used = false;
  };
  // The value node for `key`, or an undefined node; marks the key as known.
  const YAML::Node* Lookup(std::string_view key);
  void DescribeField(std::string_view key, nlohmann::json schema, std::string_view doc,
                     bool required);

  Context& ctx_;
  YAML::Node node_;
  std::string path_;
  std::map<std::string, Entry, std::less<>> entries_;
  std::vector<std::string> known_;
  nlohmann::json schema_;
};

// ---- implementation of the templates ----

template <typename T>
Spec<std::vector<T>> ListOf(Spec<T> item, ListRule rule) {
  Spec<std::vector<T>> spec;
  spec.read = [item, rule](Context& ctx, const YAML::Node& node,
                           const std::string& path) -> std::optional<std::vector<T>> {
    if (!node.IsSequence()) {
      ctx.Error(node, path, "wrong type", std::string(node.IsMap() ? "a mapping" : "a scalar"),
                "a list");
      return std::nullopt;
    }
    if (node.size() < rule.min_items) {
      ctx.Error(node, path, "too few entries", std::to_string(node.size()),
                "at least " + std::to_string(rule.min_items));
      return std::nullopt;
    }
    std::vector<T> values;
    bool ok = true;
    for (std::size_t i = 0; i < node.size(); ++i) {
      const YAML::Node element = node[i];
      const std::string element_path = path + "[" + std::to_string(i) + "]";
      ctx.RecordMark(element_path, element.Mark());
      if (element.IsNull()) {
        ctx.Error(element, element_path, "empty entry", "null", "a value");
        ok = false;
        continue;
      }
      std::optional<T> value = item.read(ctx, element, element_path);
      if (value) {
        values.push_back(std::move(*value));
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return values;
  };
  spec.schema = [item, rule](Context& ctx) {
    nlohmann::json s = {{"type", "array"}, {"items", item.schema(ctx)}};
    if (rule.min_items > 0) s["minItems"] = rule.min_items;
    return s;
  };
  return spec;
}

template <typename T>
Spec<std::map<std::string, T>> MapOf(Spec<std::string> key, Spec<T> value) {
  Spec<std::map<std::string, T>> spec;
  spec.read = [key, value](Context& ctx, const YAML::Node& node,
                           const std::string& path) -> std::optional<std::map<std::string, T>> {
    if (!node.IsMap()) {
      ctx.Error(node, path, "wrong type", std::string(node.IsSequence() ? "a list" : "a scalar"),
                "a mapping");
      return std::nullopt;
    }
    std::map<std::string, T> values;
    bool ok = true;
    for (const auto& kv : node) {
      const std::string key_path =
          path + "." + (kv.first.IsScalar() ? kv.first.Scalar() : std::string("?"));
      std::optional<std::string> k = key.read(ctx, kv.first, key_path);
      if (!k) {
        ok = false;
        continue;
      }
      const std::string entry_path = path + "." + *k;
      ctx.RecordMark(entry_path, kv.second.Mark());
      if (kv.second.IsNull()) {
        ctx.Error(kv.second, entry_path, "missing value", "null", "a value");
        ok = false;
        continue;
      }
      std::optional<T> v = value.read(ctx, kv.second, entry_path);
      if (v) {
        values.emplace(*k, std::move(*v));
      } else {
        ok = false;
      }
    }
    if (!ok) return std::nullopt;
    return values;
  };
  spec.schema = [key, value](Context& ctx) {
    return nlohmann::json{{"type", "object"},
                          {"propertyNames", key.schema(ctx)},
                          {"additionalProperties", value.schema(ctx)}};
  };
  return spec;
}

template <typename T>
Spec<T> ObjectOf(std::string def_name, ParseFn<T> parse) {
  Spec<T> spec;
  spec.read = [parse](Context& ctx, const YAML::Node& node,
                      const std::string& path) -> std::optional<T> {
    if (!node.IsMap()) {
      ctx.Error(node, path, "wrong type", std::string(node.IsSequence() ? "a list" : "a scalar"),
                "a mapping");
      return std::nullopt;
    }
    const std::size_t errors_before = ctx.diagnostics().size();
    T value{};
    ObjectReader reader(ctx, node, path);
    parse(reader, value);
    reader.Finish();
    if (ctx.diagnostics().size() != errors_before) return std::nullopt;
    return value;
  };
  spec.schema = [def_name, parse](Context& ctx) {
    if (!ctx.defs().contains(def_name)) {
      ctx.defs()[def_name] = nlohmann::json::object();  // placeholder stops recursion
      T value{};
      ObjectReader reader(ctx, YAML::Node(), def_name);
      parse(reader, value);
      ctx.defs()[def_name] = reader.TakeSchema();
    }
    return nlohmann::json{{"$ref", "#/$defs/" + def_name}};
  };
  return spec;
}

namespace detail {
template <typename T>
constexpr bool kHasJsonDefault = std::is_arithmetic_v<T> || std::is_same_v<T, std::string> ||
                                 std::is_same_v<T, std::vector<std::string>>;
}  // namespace detail

template <typename T>
void ObjectReader::Required(std::string_view key, T& out, const Spec<T>& spec,
                            std::string_view doc) {
  if (schema_mode()) {
    DescribeField(key, spec.schema(ctx_), doc, /*required=*/true);
    return;
  }
  const YAML::Node* value = Lookup(key);
  const std::string path = FieldPath(key);
  if (value == nullptr) {
    ctx_.Error(node_, path_, "missing required key '" + std::string(key) + "'");
    return;
  }
  if (value->IsNull()) {
    ctx_.Error(*value, path, "missing value", "null", "a value");
    return;
  }
  if (std::optional<T> v = spec.read(ctx_, *value, path)) out = std::move(*v);
}

template <typename T>
void ObjectReader::Optional(std::string_view key, std::optional<T>& out, const Spec<T>& spec,
                            std::string_view doc) {
  if (schema_mode()) {
    DescribeField(key, spec.schema(ctx_), doc, /*required=*/false);
    return;
  }
  const YAML::Node* value = Lookup(key);
  if (value == nullptr || value->IsNull()) return;
  if (std::optional<T> v = spec.read(ctx_, *value, FieldPath(key))) out = std::move(*v);
}

template <typename T>
void ObjectReader::Default(std::string_view key, T& out, const Spec<T>& spec,
                           std::string_view doc) {
  if (schema_mode()) {
    nlohmann::json s = spec.schema(ctx_);
    if constexpr (detail::kHasJsonDefault<T>) s["default"] = out;
    DescribeField(key, std::move(s), doc, /*required=*/false);
    return;
  }
  const YAML::Node* value = Lookup(key);
  if (value == nullptr || value->IsNull()) return;
  if (std::optional<T> v = spec.read(ctx_, *value, FieldPath(key))) out = std::move(*v);
}

}  // namespace rsim::manifest
