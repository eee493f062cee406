// The ONNX project's node conformance cases (Debian libonnx-testdata) for every op in rsim's
// registry: each case passes, or is listed in nn/conformance_skips.txt with its reason.

#include "nn/conformance.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "core/error.h"
#include "nn/kernel_path.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn {

// gtest prints a case by its name (found by argument-dependent lookup).
void PrintTo(const ConformanceCase& c, std::ostream* os) { *os << c.name; }

namespace {

const std::filesystem::path kSkipList =
    std::filesystem::path(RSIM_SOURCE_DIR) / "nn" / "conformance_skips.txt";

std::vector<ConformanceCase> Cases() {
  try {
    return FindConformanceCases(RSIM_ONNX_NODE_DATA);
  } catch (const Error&) {
    return {};  // DataIsInstalled reports it
  }
}

const std::map<std::string, std::string>& Skips() {
  static const std::map<std::string, std::string> skips = LoadSkipList(kSkipList);
  return skips;
}

TEST(ConformanceDataTest, DataIsInstalled) {
  const std::vector<ConformanceCase> cases = Cases();
  // several hundred cases concern rsim's ops; a handful would mean the data is missing
  EXPECT_GT(cases.size(), 300u) << "install Debian's libonnx-testdata (" << RSIM_ONNX_NODE_DATA
                                << ")";
}

TEST(ConformanceDataTest, SkipListNamesRealFailingCases) {
  std::map<std::string, const ConformanceCase*> by_name;
  const std::vector<ConformanceCase> cases = Cases();
  for (const ConformanceCase& c : cases) by_name[c.name] = &c;
  for (const auto& [name, reason] : Skips()) {
    const auto it = by_name.find(name);
    if (it == by_name.end()) {
      ADD_FAILURE() << kSkipList.string() << ": " << name
                    << " is not a conformance case of rsim's ops; remove it";
      continue;
    }
    // a skipped case that passes should lose its entry
    EXPECT_FALSE(RunConformanceCase(*it->second).passed)
        << name << " passes now; remove it from " << kSkipList.string();
  }
}

TEST(ConformanceDataTest, CommittedTableIsCurrent) {
  ConformanceReport report;
  report.skips = Skips();
  report.cases = Cases();
  for (const ConformanceCase& c : report.cases) report.outcomes.push_back(RunConformanceCase(c));
  const std::filesystem::path committed =
      std::filesystem::path(RSIM_SOURCE_DIR) / "docs" / "onnx_conformance.md";
  std::ifstream in(committed);
  const std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_EQ(text, ConformanceMarkdown(report, kDefaultConformanceDir))
      << committed.string()
      << " is stale: rsim policy conformance --markdown docs/onnx_conformance.md";
}

class ConformanceTest : public ::testing::TestWithParam<ConformanceCase> {};

TEST_P(ConformanceTest, Passes) {
  const ConformanceCase& c = GetParam();
  const auto skip = Skips().find(c.name);
  if (skip != Skips().end()) GTEST_SKIP() << skip->second;
  // on every kernel path this CPU offers: each has kernels of its own (AVX-512's padded-row
  // convolution, its vector MaxPool rows)
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {
    SetKernelPath(path);
    const CaseOutcome outcome = RunConformanceCase(c);
    EXPECT_TRUE(outcome.passed) << c.dir.string() << " on kernel path " << KernelPathName(path)
                                << ": " << outcome.detail;
    EXPECT_GT(outcome.data_sets, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(Onnx, ConformanceTest, ::testing::ValuesIn(Cases()),
                         [](const ::testing::TestParamInfo<ConformanceCase>& param) {
                           return param.param.name.substr(5);  // drop "test_"
                         });

}  // namespace
}  // namespace rsim::nn
