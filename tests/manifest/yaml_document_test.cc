#include "manifest/yaml_document.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/resource.h>

#include <filesystem>
#include <fstream>

#include "tests/manifest/test_util.h"
#include "tests/temp_path.h"

namespace rsim::manifest {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;
using testing::InputErrorFrom;

// Hostile documents must be refused by the loader's limits, not survived by luck: the whole
// suite runs under a 1 GiB address-space cap (and ctest's timeout).
class AddressSpaceCap : public ::testing::Environment {
 public:
  void SetUp() override {
// Sanitizers reserve terabytes of shadow memory: no cap under them (gcc defines
// __SANITIZE_*__, clang answers __has_feature).
#if defined(__has_feature)
#if __has_feature(address_sanitizer) || __has_feature(thread_sanitizer)
#define RSIM_UNDER_SANITIZER 1
#endif
#endif
#if !defined(__SANITIZE_ADDRESS__) && !defined(__SANITIZE_THREAD__) && \
    !defined(RSIM_UNDER_SANITIZER)
    rlimit cap{1ull << 30, 1ull << 30};
    ASSERT_EQ(setrlimit(RLIMIT_AS, &cap), 0);
#endif
  }
};
const auto* const kCap = ::testing::AddGlobalTestEnvironment(new AddressSpaceCap);

std::string LoadError(const std::string& text) {
  return InputErrorFrom([&] { LoadYamlString(text, "doc.yaml"); });
}

TEST(YamlDocumentTest, EmptyFile) {
  EXPECT_THAT(LoadError(""), HasSubstr("doc.yaml: error: empty file; expected a YAML mapping"));
  EXPECT_THAT(LoadError("# only a comment\n"), HasSubstr("empty file"));
}

TEST(YamlDocumentTest, RootMustBeAMapping) {
  EXPECT_THAT(LoadError("- 1\n- 2\n"),
              AllOf(HasSubstr("doc.yaml:1:1: error: the document is not a mapping"),
                    HasSubstr("expected a mapping")));
  EXPECT_THAT(LoadError("just text\n"), HasSubstr("got just text"));
}

TEST(YamlDocumentTest, SeveralDocumentsAreRefused) {
  EXPECT_THAT(LoadError("a: 1\n---\nb: 2\n"), HasSubstr("more than one YAML document"));
}

TEST(YamlDocumentTest, DuplicateKeysAreErrorsWithTheirPosition) {
  const std::string error = LoadError("name: a\nkind: vla\nsub:\n  x: 1\n  x: 2\nname: b\n");
  EXPECT_THAT(error, AllOf(HasSubstr("doc.yaml:5:3: error: duplicate key 'x'"),
                           HasSubstr("doc.yaml:6:1: error: duplicate key 'name'")));
  // The same key in sibling mappings is fine.
  EXPECT_NO_THROW(LoadYamlString("a: {x: 1}\nb: {x: 2}\n", "doc.yaml"));
}

TEST(YamlDocumentTest, SyntaxErrorsBecomeLocatedErrors) {
  EXPECT_THAT(LoadError("a: [1, 2\nb: 3\n"),
              AllOf(HasSubstr("doc.yaml:"), HasSubstr("invalid YAML")));
  EXPECT_THAT(LoadError("a: b: c\n"), HasSubstr("doc.yaml:1:"));
  EXPECT_THAT(LoadError("a: *undefined\n"), HasSubstr("invalid YAML"));
}

TEST(YamlDocumentTest, DeepNestingIsRefusedByTheDepthLimit) {
  const std::string deep = "a: " + std::string(10000, '[') + std::string(10000, ']') + "\n";
  EXPECT_THAT(LoadError(deep), AllOf(HasSubstr("doc.yaml:1:"), HasSubstr("nesting too deep"),
                                     HasSubstr("at most 32 levels")));
  std::string block = "a:\n";
  for (int i = 0; i < 40; ++i) block += std::string(2 * (i + 1), ' ') + "k:\n";
  EXPECT_THAT(LoadError(block), HasSubstr("nesting too deep"));
}

TEST(YamlDocumentTest, AliasBombIsRefusedByTheExpansionLimit) {
  // Nine levels of ten-fold aliases expand to 10^9 nodes.
  std::string bomb = "l0: &l0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int level = 1; level < 9; ++level) {
    const std::string prev = "*l" + std::to_string(level - 1);
    bomb += "l" + std::to_string(level) + ": &l" + std::to_string(level) + " [";
    for (int k = 0; k < 10; ++k) bomb += (k ? ", " : "") + prev;
    bomb += "]\n";
  }
  EXPECT_THAT(LoadError(bomb), AllOf(HasSubstr("too many nodes (alias expansion included)"),
                                     HasSubstr("at most 100000 nodes")));
  std::string many = "a: &a x\nb: [";
  for (int k = 0; k < 2000; ++k) many += (k ? ", " : "") + std::string("*a");
  many += "]\n";
  EXPECT_THAT(LoadError(many), HasSubstr("too many alias uses"));
}

TEST(YamlDocumentTest, HugeFileIsRefusedBeforeReading) {
  const std::filesystem::path file =
      std::filesystem::path(rsim::testing::UniqueTempPath("rsim_10mb").string() + ".yaml");
  {
    std::ofstream out(file);
    const std::string line = "key_" + std::string(90, 'x') + ": 1\n";
    for (std::size_t written = 0; written < 10u * 1024 * 1024; written += line.size()) out << line;
  }
  const std::string error = InputErrorFrom([&] { LoadYamlFile(file); });
  EXPECT_THAT(error, AllOf(HasSubstr(file.string() + ": error: file too large"),
                           HasSubstr("at most 1048576 bytes")));
  std::filesystem::remove(file);
}

TEST(YamlDocumentTest, InvalidUtf8IsRefusedWithItsPosition) {
  EXPECT_THAT(LoadError("a: ok\nkey: \"\xF6\"\n"),
              AllOf(HasSubstr("doc.yaml:2:"), HasSubstr("UTF-8")));
  EXPECT_THAT(LoadError("key: \"\\uD800\"\n"),
              HasSubstr("doc.yaml:1:"));  // yaml-cpp: invalid unicode
}

TEST(YamlDocumentTest, MissingFile) {
  EXPECT_THAT(InputErrorFrom([] { LoadYamlFile("/nonexistent/rskill.yaml"); }),
              HasSubstr("/nonexistent/rskill.yaml: error: no such file"));
}

TEST(YamlDocumentTest, ScalarResolutionFollowsTheCoreSchema) {
  const YamlDocument doc = LoadYamlString(
      "i: 16\nf: 1.5\ne: 1e3\nb: true\nn: ~\ns: hello\nq: \"16\"\nnan: .nan\nt: !!str 7\n", "d");
  EXPECT_EQ(ResolveScalar(doc.root["i"]), ScalarKind::kInt);
  EXPECT_EQ(ResolveScalar(doc.root["f"]), ScalarKind::kFloat);
  EXPECT_EQ(ResolveScalar(doc.root["e"]), ScalarKind::kFloat);
  EXPECT_EQ(ResolveScalar(doc.root["b"]), ScalarKind::kBool);
  EXPECT_EQ(ResolveScalar(doc.root["n"]), ScalarKind::kNull);
  EXPECT_EQ(ResolveScalar(doc.root["s"]), ScalarKind::kString);
  EXPECT_EQ(ResolveScalar(doc.root["q"]), ScalarKind::kString);
  EXPECT_EQ(ResolveScalar(doc.root["nan"]), ScalarKind::kFloat);
  EXPECT_EQ(ResolveScalar(doc.root["t"]), ScalarKind::kString);
}

}  // namespace
}  // namespace rsim::manifest
