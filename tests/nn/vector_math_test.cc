// The AVX2 and AVX-512 loops (nn/ops/vector_math.cc) against double-precision references, on
// every kernel path the CPU offers that runs them.

#include "nn/ops/vector_math.h"

#include <gtest/gtest.h>

#include <bit>
#include <cmath>
#include <cstring>
#include <functional>
#include <random>
#include <string>
#include <vector>

#include "nn/kernel_path.h"
#include "tests/nn/kernel_path_guard.h"

namespace rsim::nn::ops {
namespace {

// Runs `body` once on each kernel path of this CPU that runs the vector loops, with its name.
void ForEachVectorPath(const std::function<void(const std::string&)>& body) {
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  for (KernelPath path : SupportedKernelPaths()) {
    if (path == KernelPath::kScalar) continue;
    SetKernelPath(path);
    body(std::string(KernelPathName(path)));
  }
}

// x - max is rounded to float first, as any float softmax does (that rounding alone is a relative
// error of |x - max| * 6e-8 in the result); the exponential and the sum are then exact.
std::vector<double> Reference(const std::vector<float>& x) {
  float max = -INFINITY;
  for (float v : x) max = std::max(max, v);
  std::vector<double> y(x.size());
  double sum = 0;
  for (std::size_t i = 0; i < x.size(); ++i)
    sum += y[i] = std::exp(static_cast<double>(x[i] - max));
  for (double& v : y) v /= sum;
  return y;
}

TEST(VectorMathTest, SoftmaxRowMatchesDoublePrecisionAtEveryLength) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(11);
  // Spreads up to 300: arguments far below the clamp come out as (almost) nothing. The
  // polynomial's own error is below 2e-7; 1e-6 leaves room for the sum and the scaling.
  for (const float spread : {1.0f, 20.0f, 300.0f}) {
    std::uniform_real_distribution<float> dist(-spread, spread);
    for (const std::int64_t n : {1, 7, 8, 9, 16, 50, 12288}) {
      std::vector<float> x(static_cast<std::size_t>(n));
      for (float& v : x) v = dist(rng);
      const std::vector<double> want = Reference(x);
      ForEachVectorPath([&](const std::string& path) {
        std::vector<float> y(x.size(), -1.0f);
        SoftmaxRow(x.data(), y.data(), n);
        double sum = 0;
        for (std::size_t i = 0; i < y.size(); ++i) {
          sum += y[i];
          EXPECT_NEAR(y[i], want[i], 1e-6 * want[i] + 1e-30)
              << path << " n=" << n << " spread=" << spread << " at " << i << " (x=" << x[i] << ")";
        }
        EXPECT_NEAR(sum, 1.0, 1e-5) << path << " n=" << n;
      });
    }
  }
}

TEST(VectorMathTest, SoftmaxRowInPlaceAndOfEqualValues) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  ForEachVectorPath([](const std::string& path) {
    for (const std::int64_t n : {13, 40}) {
      std::vector<float> x(static_cast<std::size_t>(n), 42.0f);
      SoftmaxRow(x.data(), x.data(), n);
      for (float v : x) EXPECT_FLOAT_EQ(v, 1.0f / static_cast<float>(n)) << path << " n=" << n;
    }
  });
}

TEST(VectorMathTest, SoftmaxRowWithANanIsNan) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  ForEachVectorPath([](const std::string& path) {
    for (const std::int64_t n : {5, 40}) {
      for (const std::size_t at : {std::size_t{3}, static_cast<std::size_t>(n - 1)}) {
        std::vector<float> x(static_cast<std::size_t>(n), 1.0f);
        x[at] = std::nanf("");
        std::vector<float> y(x.size());
        SoftmaxRow(x.data(), y.data(), n);
        for (std::size_t i = 0; i < y.size(); ++i)
          EXPECT_TRUE(std::isnan(y[i])) << path << " n=" << n << " NaN at " << at << ", " << i;
      }
    }
  });
}

// The AVX-512 path's softmax sums in AVX2's order: the same bits at every length (blocks of 16,
// an odd block of 8, a tail), with signed zeros and arguments below the clamp.
TEST(VectorMathTest, SoftmaxRowGivesTheSameBitsOnEveryKernelPath) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(5);
  std::uniform_real_distribution<float> dist(-30.0f, 30.0f);
  for (const std::int64_t n : {1, 7, 8, 15, 16, 17, 24, 31, 65, 200, 12288}) {
    std::vector<float> x(static_cast<std::size_t>(n));
    for (float& v : x) v = dist(rng);
    x[0] = -0.0f;
    if (n > 2) x[2] = -200.0f;
    std::vector<std::vector<float>> outputs;
    ForEachVectorPath([&](const std::string&) {
      outputs.emplace_back(x.size());
      SoftmaxRow(x.data(), outputs.back().data(), n);
    });
    for (std::size_t p = 1; p < outputs.size(); ++p) {
      for (std::size_t i = 0; i < x.size(); ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(outputs[p][i]),
                  std::bit_cast<std::uint32_t>(outputs[0][i]))
            << "n=" << n << " at " << i << ": " << outputs[p][i] << " vs " << outputs[0][i];
      }
    }
  }
}

// The vector LayerNorm rows against the scalar formula in double.
TEST(VectorMathTest, LayerNormRowMatchesTheScalarFormula) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> dist(-4.0f, 4.0f);
  for (const std::int64_t n : {1, 3, 4, 7, 16, 17, 33, 128}) {
    std::vector<float> x(static_cast<std::size_t>(n));
    std::vector<double> scale(x.size()), bias(x.size());
    for (float& v : x) v = dist(rng);
    for (std::size_t i = 0; i < x.size(); ++i) {
      scale[i] = dist(rng);
      bias[i] = dist(rng);
    }
    double sum = 0, var = 0;
    for (float v : x) sum += v;
    const double mean = sum / static_cast<double>(n);
    for (float v : x) var += (v - mean) * (v - mean);
    const double inv = 1.0 / std::sqrt(var / static_cast<double>(n) + 1e-5);
    ForEachVectorPath([&](const std::string& path) {
      for (const bool with_bias : {false, true}) {
        std::vector<float> y(x.size());
        double got_mean = 0, got_inv = 0;
        LayerNormRow(x.data(), n, scale.data(), with_bias ? bias.data() : nullptr, 1e-5, y.data(),
                     got_mean, got_inv);
        EXPECT_NEAR(got_mean, mean, 1e-12) << path << " n=" << n;
        EXPECT_NEAR(got_inv, inv, 1e-9 * inv) << path << " n=" << n;
        for (std::size_t i = 0; i < x.size(); ++i) {
          const double want = (x[i] - mean) * inv * scale[i] + (with_bias ? bias[i] : 0.0);
          EXPECT_NEAR(y[i], want, 1e-6 * std::abs(want) + 1e-6)
              << path << " n=" << n << " at " << i;
        }
      }
    });
  }
}

}  // namespace
}  // namespace rsim::nn::ops
