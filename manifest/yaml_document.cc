#include "manifest/yaml_document.h"

#include <fstream>
#include <map>
#include <optional>
#include <regex>
#include <set>
#include <sstream>
#include <vector>

#include <yaml-cpp/eventhandler.h>

#include "core/error.h"

namespace rsim::manifest {
namespace {

Diagnostic At(const std::string& file, const YAML::Mark& mark, std::string what,
              std::string expected = {}) {
  Diagnostic d;
  d.file = file;
  if (mark.line >= 0) {
    d.line = mark.line + 1;
    d.column = mark.column + 1;
  }
  d.what = std::move(what);
  d.expected = std::move(expected);
  return d;
}

// Strict UTF-8 (RFC 3629): no overlong forms, no surrogates, nothing past U+10FFFF. yaml-cpp
// passes raw bytes and escaped surrogates (backslash, u, D800) through unchecked, and JSON
// output (explain, results) would then throw far from the input.
bool IsValidUtf8(const std::string& s) {
  const auto byte = [&](std::size_t i) { return static_cast<unsigned char>(s[i]); };
  for (std::size_t i = 0; i < s.size();) {
    const unsigned char c = byte(i);
    int extra = 0;
    std::uint32_t cp = 0;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1Fu;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0Fu;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07u;
    } else {
      return false;
    }
    if (s.size() - i <= static_cast<std::size_t>(extra)) return false;
    for (int k = 1; k <= extra; ++k) {
      const unsigned char cc = byte(i + static_cast<std::size_t>(k));
      if ((cc & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (cc & 0x3Fu);
    }
    static constexpr std::uint32_t kMin[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kMin[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += static_cast<std::size_t>(extra) + 1;
  }
  return true;
}

// Thrown inside the pre-pass to stop parsing at the first limit that is broken.
struct LimitBroken {
  Diagnostic diagnostic;
};

// Streams the parser's events once to enforce YamlLimits and to find duplicate keys, which
// yaml-cpp's node API would silently keep.
class PrePass : public YAML::EventHandler {
 public:
  PrePass(const std::string& file, const YamlLimits& limits) : file_(file), limits_(limits) {}

  std::vector<Diagnostic> duplicates;

  void OnDocumentStart(const YAML::Mark&) override {}
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override { Leaf(mark, anchor, "~"); }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    if (++aliases_ > limits_.max_aliases) {
      Break(mark, "too many alias uses",
            "at most " + std::to_string(limits_.max_aliases) + " aliases");
    }
    auto it = anchor_sizes_.find(anchor);
    const std::uint64_t size = it == anchor_sizes_.end() ? 1 : it->second;
    Count(mark, size);
    KeyOrValue(mark, std::nullopt);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    if (!IsValidUtf8(value)) Break(mark, "text is not valid UTF-8", "UTF-8 (YAML 1.2)");
    Leaf(mark, anchor, value);
  }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    KeyOrValue(mark, std::nullopt);
    Open(mark, anchor, /*is_map=*/false);
  }
  void OnSequenceEnd() override { Close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    KeyOrValue(mark, std::nullopt);
    Open(mark, anchor, /*is_map=*/true);
  }
  void OnMapEnd() override { Close(); }

 private:
  struct Frame {
    bool is_map;
    bool expecting_key = true;
    std::set<std::string> keys;
    YAML::anchor_t anchor;
    std::uint64_t nodes_at_open;
  };

  [[noreturn]] void Break(const YAML::Mark& mark, std::string what, std::string expected) {
    throw LimitBroken{At(file_, mark, std::move(what), std::move(expected))};
  }

  void Count(const YAML::Mark& mark, std::uint64_t n) {
    if (n > limits_.max_nodes - nodes_) {
      Break(mark, "document expands to too many nodes (alias expansion included)",
            "at most " + std::to_string(limits_.max_nodes) + " nodes");
    }
    nodes_ += n;
  }

  // Tracks key/value alternation in the innermost mapping; `key` is the scalar text of a key.
  void KeyOrValue(const YAML::Mark& mark, const std::optional<std::string>& scalar) {
    if (stack_.empty() || !stack_.back().is_map) return;
    Frame& frame = stack_.back();
    if (frame.expecting_key) {
      if (scalar && !frame.keys.insert(*scalar).second) {
        Diagnostic d =
            At(file_, mark, "duplicate key '" + *scalar + "'", "each key once per mapping");
        duplicates.push_back(std::move(d));
      }
    }
    frame.expecting_key = !frame.expecting_key;
  }

  void Leaf(const YAML::Mark& mark, YAML::anchor_t anchor, const std::string& value) {
    Count(mark, 1);
    if (anchor != YAML::NullAnchor) anchor_sizes_[anchor] = 1;
    KeyOrValue(mark, value);
  }

  void Open(const YAML::Mark& mark, YAML::anchor_t anchor, bool is_map) {
    Count(mark, 1);
    if (static_cast<int>(stack_.size()) >= limits_.max_depth) {
      Break(mark, "nesting too deep",
            "at most " + std::to_string(limits_.max_depth) + " levels of mappings and sequences");
    }
    stack_.push_back(Frame{is_map, true, {}, anchor, nodes_ - 1});
  }

  void Close() {
    const Frame frame = std::move(stack_.back());
    stack_.pop_back();
    if (frame.anchor != YAML::NullAnchor)
      anchor_sizes_[frame.anchor] = nodes_ - frame.nodes_at_open;
  }

  const std::string& file_;
  const YamlLimits& limits_;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, std::uint64_t> anchor_sizes_;
  std::uint64_t nodes_ = 0;
  int aliases_ = 0;
};

YamlDocument Parse(const std::string& text, std::string file, const YamlLimits& limits) {
  if (text.size() > limits.max_bytes) {
    throw InputError({At(file, YAML::Mark::null_mark(), "file too large",
                         "at most " + std::to_string(limits.max_bytes) + " bytes; it has " +
                             std::to_string(text.size()))});
  }
  try {
    std::istringstream stream(text);
    YAML::Parser parser(stream);
    PrePass pre(file, limits);
    int documents = 0;
    while (parser.HandleNextDocument(pre)) {
      if (++documents > 1) {
        throw InputError({At(file, YAML::Mark::null_mark(), "more than one YAML document",
                             "exactly one document")});
      }
    }
    if (documents == 0) {
      throw InputError({At(file, YAML::Mark::null_mark(), "empty file", "a YAML mapping")});
    }
    if (!pre.duplicates.empty()) throw InputError(pre.duplicates);
    YamlDocument doc{std::move(file), YAML::Load(text)};
    if (!doc.root.IsMap()) {
      Diagnostic d = At(doc.file, doc.root.Mark(), "the document is not a mapping", "a mapping");
      d.got = Describe(doc.root);
      throw InputError({d});
    }
    return doc;
  } catch (const LimitBroken& broken) {
    throw InputError({broken.diagnostic});
  } catch (const YAML::Exception& e) {
    // yaml-cpp's message already holds "yaml-cpp: error at line L, column C: "; keep the reason.
    throw InputError({At(file, e.mark, "invalid YAML: " + e.msg)});
  }
}

}  // namespace

YamlDocument LoadYamlFile(const std::filesystem::path& path, const YamlLimits& limits) {
  const std::string file = path.string();
  std::error_code ec;
  if (!std::filesystem::is_regular_file(path, ec)) {
    throw InputError(
        {At(file, YAML::Mark::null_mark(),
            std::filesystem::exists(path, ec) ? "not a regular file" : "no such file")});
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > limits.max_bytes) {
    throw InputError({At(
        file, YAML::Mark::null_mark(), "file too large",
        "at most " + std::to_string(limits.max_bytes) + " bytes; it has " + std::to_string(size))});
  }
  std::ifstream in(path, std::ios::binary);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  if (!in.good() && !in.eof()) throw InputError({At(file, YAML::Mark::null_mark(), "cannot read")});
  return Parse(text, file, limits);
}

YamlDocument LoadYamlString(std::string_view text, std::string file, const YamlLimits& limits) {
  return Parse(std::string(text), std::move(file), limits);
}

ScalarKind ResolveScalar(const YAML::Node& scalar) {
  if (scalar.IsNull()) return ScalarKind::kNull;
  const std::string& tag = scalar.Tag();
  if (tag != "?") return ScalarKind::kString;  // quoted, block, or explicitly tagged
  static const std::regex kNull("^(~|null|Null|NULL|)$");
  static const std::regex kBool("^(true|True|TRUE|false|False|FALSE)$");
  static const std::regex kInt("^([-+]?[0-9]+|0o[0-7]+|0x[0-9a-fA-F]+)$");
  static const std::regex kFloat(
      "^([-+]?(\\.[0-9]+|[0-9]+(\\.[0-9]*)?)([eE][-+]?[0-9]+)?|[-+]?\\.(inf|Inf|INF)|"
      "\\.(nan|NaN|NAN))$");
  const std::string& text = scalar.Scalar();
  if (std::regex_match(text, kNull)) return ScalarKind::kNull;
  if (std::regex_match(text, kBool)) return ScalarKind::kBool;
  if (std::regex_match(text, kInt)) return ScalarKind::kInt;
  if (std::regex_match(text, kFloat)) return ScalarKind::kFloat;
  return ScalarKind::kString;
}

std::string_view ScalarKindName(ScalarKind kind) {
  switch (kind) {
    case ScalarKind::kNull:
      return "null";
    case ScalarKind::kBool:
      return "a boolean";
    case ScalarKind::kInt:
      return "an integer";
    case ScalarKind::kFloat:
      return "a float";
    case ScalarKind::kString:
      return "a string";
  }
  return "?";
}

std::string Describe(const YAML::Node& node) {
  constexpr std::size_t kMax = 80;
  std::string text;
  if (!node.IsDefined() || node.IsNull()) {
    text = "null";
  } else if (node.IsScalar()) {
    text = node.Tag() == "?" ? node.Scalar() : "\"" + node.Scalar() + "\"";
  } else {
    YAML::Emitter out;
    out << YAML::Flow << node;
    text = out.c_str();
  }
  if (text.size() > kMax) text = text.substr(0, kMax) + "...";
  return text;
}

}  // namespace rsim::manifest
