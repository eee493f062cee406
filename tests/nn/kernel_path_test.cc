// The kernel path (nn/kernel_path.h): names, RSIM_ISA's errors, the default, and the behavioural
// fingerprint (nn/executor_fingerprint.h). Then the comparison the records rely on: whether the
// AVX2 path and each other path this CPU offers give identical bits on the shipped ACT, printed
// either way, and never without the fingerprint telling the paths apart when they differ.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>

#include "core/error.h"
#include "nn/executor.h"
#include "nn/executor_fingerprint.h"
#include "nn/kernel_path.h"
#include "nn/model.h"
#include "nn/npy.h"

namespace rsim::nn {
namespace {

using ::testing::HasSubstr;
using ::testing::MatchesRegex;

// Restores the default path and RSIM_ISA after each test.
class KernelPathTest : public ::testing::Test {
 protected:
  void TearDown() override {
    unsetenv("RSIM_ISA");
    SetKernelPath(KernelPathSupported(KernelPath::kAvx2) ? KernelPath::kAvx2 : KernelPath::kScalar);
  }
};

std::string ErrorOf(void (*fn)()) {
  try {
    fn();
  } catch (const Error& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an rsim::Error";
  return "";
}

TEST_F(KernelPathTest, NamesRoundTripAndScalarIsAlwaysThere) {
  for (KernelPath p : {KernelPath::kScalar, KernelPath::kAvx2, KernelPath::kAvx512}) {
    EXPECT_EQ(ParseKernelPath(KernelPathName(p)), p);
  }
  EXPECT_EQ(ParseKernelPath("AVX2"), std::nullopt);
  EXPECT_EQ(ParseKernelPath(""), std::nullopt);
  ASSERT_FALSE(SupportedKernelPaths().empty());
  EXPECT_EQ(SupportedKernelPaths().front(), KernelPath::kScalar);
  EXPECT_TRUE(KernelPathSupported(KernelPath::kScalar));
}

TEST_F(KernelPathTest, DefaultIsAvx2WhereTheCpuHasItAndRsimIsaChangesIt) {
  const KernelPath expected =
      KernelPathSupported(KernelPath::kAvx2) ? KernelPath::kAvx2 : KernelPath::kScalar;
  EXPECT_EQ(ActiveKernelPath(), expected);
  EXPECT_EQ(ApplyKernelPathFromEnvironment(), expected);  // unset: unchanged
  setenv("RSIM_ISA", "scalar", 1);
  EXPECT_EQ(ApplyKernelPathFromEnvironment(), KernelPath::kScalar);
  EXPECT_EQ(ActiveKernelPath(), KernelPath::kScalar);
}

TEST_F(KernelPathTest, RsimIsaErrorsNameTheValueAndTheChoices) {
  setenv("RSIM_ISA", "avx3", 1);
  EXPECT_EQ(ErrorOf([] { ApplyKernelPathFromEnvironment(); }),
            "RSIM_ISA='avx3' is not a kernel path; expected scalar, avx2 or avx512; did you mean "
            "'avx2'?");
  std::optional<KernelPath> missing;
  for (KernelPath p : {KernelPath::kAvx2, KernelPath::kAvx512}) {
    if (!KernelPathSupported(p)) missing = p;
  }
  if (!missing) GTEST_SKIP() << "this CPU has every kernel path: none to be refused";
  setenv("RSIM_ISA", std::string(KernelPathName(*missing)).c_str(), 1);
  EXPECT_THAT(ErrorOf([] { ApplyKernelPathFromEnvironment(); }),
              MatchesRegex("RSIM_ISA: kernel path avx(2|512) is not available on this CPU; it "
                           "offers scalar.*"));
  EXPECT_EQ(ActiveKernelPath(),
            KernelPathSupported(KernelPath::kAvx2) ? KernelPath::kAvx2 : KernelPath::kScalar)
      << "a refused RSIM_ISA must leave the path as it was";
}

TEST_F(KernelPathTest, ExecutorFingerprintIsStableAndSeesThePath) {
  const std::string first = ExecutorFingerprint();
  EXPECT_THAT(first, MatchesRegex("[0-9a-f]{16}"));
  EXPECT_EQ(ExecutorFingerprint(), first);
  if (!KernelPathSupported(KernelPath::kAvx2)) GTEST_SKIP() << "only the scalar path here";
  SetKernelPath(KernelPath::kScalar);
  const std::string scalar = ExecutorFingerprint();
  SetKernelPath(KernelPath::kAvx2);
  // Eigen's products sum in another order than the AVX2 sgemm: a probe that could not tell the
  // two apart would not see a kernel change either.
  EXPECT_NE(scalar, ExecutorFingerprint());
  EXPECT_EQ(ExecutorFingerprint(), first);
}

// The shipped ACT on its recorded sample input, run under `path`.
Tensor ActOutput(KernelPath path) {
  SetKernelPath(path);
  const std::filesystem::path skill = std::filesystem::path(RSIM_SOURCE_DIR) / "rskills/act-aloha";
  const Model model = Model::Load(skill / "act.onnx");
  Executor executor(model);
  const Tensor state = ReadNpy(skill / "test_io/observation.state.npy");
  const Tensor image = ReadNpy(skill / "test_io/observation.images.top.npy");
  std::vector<const Tensor*> inputs(2);
  inputs[*executor.FindInput("observation.state")] = &state;
  inputs[*executor.FindInput("observation.images.top")] = &image;
  executor.Run(inputs);
  return executor.output(*executor.FindOutput("action"));
}

TEST_F(KernelPathTest, Avx2AgainstEveryOtherPathThisCpuOffers) {
  if (!KernelPathSupported(KernelPath::kAvx2)) {
    GTEST_SKIP() << "this CPU lacks AVX2 and FMA: it offers the scalar path only, so there is no "
                    "AVX2 path to compare";
  }
  const Tensor avx2 = ActOutput(KernelPath::kAvx2);
  EXPECT_EQ(ActOutput(KernelPath::kAvx2).values<float>()[0], avx2.values<float>()[0]);
  SetKernelPath(KernelPath::kAvx2);
  const std::string avx2_fingerprint = ExecutorFingerprint();
  for (KernelPath other : SupportedKernelPaths()) {
    if (other == KernelPath::kAvx2) continue;
    const Tensor out = ActOutput(other);
    ASSERT_EQ(out.shape(), avx2.shape());
    int differing = 0;
    double max_relative = 0;
    for (std::int64_t i = 0; i < out.size(); ++i) {
      const float a = avx2.values<float>()[static_cast<std::size_t>(i)];
      const float b = out.values<float>()[static_cast<std::size_t>(i)];
      if (std::memcmp(&a, &b, sizeof(float)) == 0) continue;
      ++differing;
      max_relative = std::max(max_relative, std::abs(double{a} - b) / (std::abs(double{a}) + 1e-6));
    }
    const std::string name(KernelPathName(other));
    std::printf(
        "avx2 vs %s on rskills/act-aloha/act.onnx: %s (%d of %lld floats differ, max "
        "relative difference %.3g)\n",
        name.c_str(), differing == 0 ? "identical bits" : "different bits", differing,
        static_cast<long long>(out.size()), max_relative);
    RecordProperty("avx2_vs_" + name, differing == 0 ? "identical" : "different");
    // Either way both are the same network within the conformance tolerance.
    EXPECT_LE(max_relative, 1e-3) << name;
    // Records name their path and fingerprint; paths that compute other bits must not share one.
    SetKernelPath(other);
    if (differing > 0) {
      EXPECT_NE(ExecutorFingerprint(), avx2_fingerprint) << name;
    }
  }
}

}  // namespace
}  // namespace rsim::nn
