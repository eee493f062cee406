// The kernel path (nn/kernel_path.h): names, RSIM_ISA's errors, the default, and the behavioural
// fingerprint (nn/executor_fingerprint.h). Then the comparison the records rely on: the AVX2 path
// against each other path this CPU offers on the shipped networks, printed either way: identical
// bits where BitsOf says so, and never without the fingerprint telling the paths apart when they
// differ.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <random>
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
    SetKernelPath(SupportedKernelPaths().back());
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

TEST_F(KernelPathTest, DefaultIsTheFastestPathAndRsimIsaChangesIt) {
  const KernelPath expected = KernelPathSupported(KernelPath::kAvx512) ? KernelPath::kAvx512
                              : KernelPathSupported(KernelPath::kAvx2) ? KernelPath::kAvx2
                                                                       : KernelPath::kScalar;
  EXPECT_EQ(ActiveKernelPath(), expected);
  EXPECT_EQ(ApplyKernelPathFromEnvironment(), expected);  // unset: unchanged
  setenv("RSIM_ISA", "scalar", 1);
  EXPECT_EQ(ApplyKernelPathFromEnvironment(), KernelPath::kScalar);
  EXPECT_EQ(ActiveKernelPath(), KernelPath::kScalar);
}

TEST_F(KernelPathTest, Avx512ComputesAvx2sBits) {
  EXPECT_EQ(BitsOf(KernelPath::kAvx512), KernelPath::kAvx2);
  EXPECT_EQ(BitsOf(KernelPath::kAvx2), KernelPath::kAvx2);
  EXPECT_EQ(BitsOf(KernelPath::kScalar), KernelPath::kScalar);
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
  EXPECT_EQ(ActiveKernelPath(), SupportedKernelPaths().back())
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
  // (`first` was the default path's: avx512, where the CPU has it, computes avx2's bits.)
  // Eigen's products sum in another order than the AVX2 sgemm: a probe that could not tell the
  // two apart would not see a kernel change either.
  EXPECT_NE(scalar, ExecutorFingerprint());
  EXPECT_EQ(ExecutorFingerprint(), first);
}

// A shipped network's first output, run under `path`: on the skill's recorded sample where it has
// one of the input's type, else on inputs drawn from a fixed seed (unknown dimensions 1, float
// inputs in [-1, 1], integer ones in [0, 10)).
Tensor NetworkOutput(const std::string& file, KernelPath path) {
  SetKernelPath(path);
  const std::filesystem::path root(RSIM_SOURCE_DIR);
  const Model model = Model::Load(root / file);
  Executor executor(model);
  std::vector<Tensor> values;
  std::mt19937 rng(7);
  for (const ValueInfo& in : executor.inputs()) {
    const std::filesystem::path sample =
        root / std::filesystem::path(file).parent_path() / "test_io" / (in.name + ".npy");
    if (std::filesystem::exists(sample)) {
      Tensor recorded = ReadNpy(sample);
      if (recorded.dtype() == in.dtype) {  // (diffusion-pusht's are the camera's uint8)
        values.push_back(std::move(recorded));
        continue;
      }
    }
    std::vector<std::int64_t> shape;
    for (const Dim& d : in.shape.value_or(std::vector<Dim>{})) {
      shape.push_back(d.known() ? d.value : 1);
    }
    Tensor t(in.dtype.value_or(DType::kFloat32), shape);
    if (t.dtype() == DType::kFloat32) {
      std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
      for (std::int64_t i = 0; i < t.size(); ++i) t.data<float>()[i] = dist(rng);
    } else if (t.dtype() == DType::kInt64) {
      for (std::int64_t i = 0; i < t.size(); ++i) t.data<std::int64_t>()[i] = rng() % 10;
    } else {
      ADD_FAILURE() << file << ": no sample for input " << in.name << " " << in.TypeString();
    }
    values.push_back(std::move(t));
  }
  std::vector<const Tensor*> inputs;
  for (const Tensor& t : values) inputs.push_back(&t);
  executor.Run(inputs);
  return executor.output(0);
}

// Every network rskills ships, and the test networks with the op kinds they lack (a UNet's
// transposed convolutions, a torch encoder's MultiheadAttention Gemm).
const char* const kShippedNetworks[] = {
    "rskills/act-aloha/act.onnx",           "rskills/act-aloha-gym/act.onnx",
    "rskills/diffusion-pusht/encoder.onnx", "rskills/diffusion-pusht/denoiser.onnx",
    "tests/testdata/nn/conv_unet.onnx",     "tests/testdata/nn/torch_encoder.onnx",
    "tests/testdata/nn/transformer.onnx",
};

TEST_F(KernelPathTest, Avx2AgainstEveryOtherPathThisCpuOffers) {
  if (!KernelPathSupported(KernelPath::kAvx2)) {
    GTEST_SKIP() << "this CPU lacks AVX2 and FMA: it offers the scalar path only, so there is no "
                    "AVX2 path to compare";
  }
  SetKernelPath(KernelPath::kAvx2);
  const std::string avx2_fingerprint = ExecutorFingerprint();
  for (const char* file : kShippedNetworks) {
    const Tensor avx2 = NetworkOutput(file, KernelPath::kAvx2);
    ASSERT_GT(avx2.size(), 0) << file;
    for (KernelPath other : SupportedKernelPaths()) {
      if (other == KernelPath::kAvx2) continue;
      const Tensor out = NetworkOutput(file, other);
      ASSERT_EQ(out.shape(), avx2.shape()) << file;
      int differing = 0;
      double max_relative = 0;
      for (std::int64_t i = 0; i < out.size(); ++i) {
        const float a = avx2.values<float>()[static_cast<std::size_t>(i)];
        const float b = out.values<float>()[static_cast<std::size_t>(i)];
        if (std::memcmp(&a, &b, sizeof(float)) == 0) continue;
        ++differing;
        max_relative =
            std::max(max_relative, std::abs(double{a} - b) / (std::abs(double{a}) + 1e-6));
      }
      const std::string name(KernelPathName(other));
      std::printf("avx2 vs %s on %s: %s (%d of %lld floats differ, max relative difference %.3g)\n",
                  name.c_str(), file, differing == 0 ? "identical bits" : "different bits",
                  differing, static_cast<long long>(out.size()), max_relative);
      // Either way both are the same network within the conformance tolerance.
      EXPECT_LE(max_relative, 1e-3) << name << " on " << file;
      // avx512 promises avx2's bits: records made on one replay on the other.
      if (BitsOf(other) == KernelPath::kAvx2) {
        EXPECT_EQ(differing, 0) << name << " on " << file;
      }
      // Records name their path and fingerprint; paths that compute other bits must not share one.
      SetKernelPath(other);
      if (differing > 0) {
        EXPECT_NE(ExecutorFingerprint(), avx2_fingerprint) << name;
      }
    }
  }
}

}  // namespace
}  // namespace rsim::nn
