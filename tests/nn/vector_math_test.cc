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

// The vector LayerNorm rows against the scalar formula in double, for row counts that fill the
// four-row groups and leave one to three over; a row's bits do not depend on its neighbours, and
// every vector path gives the same ones.
TEST(VectorMathTest, LayerNormRowsMatchTheScalarFormula) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(23);
  std::uniform_real_distribution<float> dist(-4.0f, 4.0f);
  for (const std::int64_t n : {1, 3, 4, 7, 16, 17, 33, 128}) {
    for (const std::int64_t rows : {1, 3, 4, 6, 9}) {
      const std::size_t count = static_cast<std::size_t>(rows * n);
      std::vector<float> x(count);
      std::vector<double> scale(static_cast<std::size_t>(n)), bias(scale.size());
      for (float& v : x) v = dist(rng);
      for (std::size_t i = 0; i < scale.size(); ++i) {
        scale[i] = dist(rng);
        bias[i] = dist(rng);
      }
      std::vector<float> first_path;
      ForEachVectorPath([&](const std::string& path) {
        for (const bool with_bias : {false, true}) {
          std::vector<float> y(count);
          std::vector<double> got_mean(static_cast<std::size_t>(rows));
          std::vector<double> got_inv(got_mean.size());
          LayerNormRows(x.data(), rows, n, scale.data(), with_bias ? bias.data() : nullptr, 1e-5,
                        y.data(), got_mean.data(), got_inv.data());
          for (std::int64_t r = 0; r < rows; ++r) {
            const float* row = x.data() + r * n;
            double sum = 0, var = 0;
            for (std::int64_t i = 0; i < n; ++i) sum += row[i];
            const double mean = sum / static_cast<double>(n);
            for (std::int64_t i = 0; i < n; ++i) var += (row[i] - mean) * (row[i] - mean);
            const double inv = 1.0 / std::sqrt(var / static_cast<double>(n) + 1e-5);
            const std::size_t rr = static_cast<std::size_t>(r);
            EXPECT_NEAR(got_mean[rr], mean, 1e-12) << path << " n=" << n << " row " << r;
            EXPECT_NEAR(got_inv[rr], inv, 1e-9 * inv) << path << " n=" << n << " row " << r;
            for (std::int64_t i = 0; i < n; ++i) {
              const double want = (row[i] - mean) * inv * scale[static_cast<std::size_t>(i)] +
                                  (with_bias ? bias[static_cast<std::size_t>(i)] : 0.0);
              EXPECT_NEAR(y[static_cast<std::size_t>(r * n + i)], want,
                          1e-6 * std::abs(want) + 1e-6)
                  << path << " n=" << n << " row " << r << " at " << i;
            }
            // alone, the row gives the same bits
            std::vector<float> alone(static_cast<std::size_t>(n));
            LayerNormRows(row, 1, n, scale.data(), with_bias ? bias.data() : nullptr, 1e-5,
                          alone.data(), nullptr, nullptr);
            EXPECT_EQ(std::memcmp(alone.data(), y.data() + r * n, alone.size() * sizeof(float)), 0)
                << path << " n=" << n << " row " << r << " of " << rows;
          }
          if (!with_bias) continue;
          if (first_path.empty()) {
            first_path = y;
          } else {
            EXPECT_EQ(std::memcmp(first_path.data(), y.data(), count * sizeof(float)), 0)
                << path << " gives other bits than the first vector path, n=" << n;
          }
        }
      });
    }
  }
}

}  // namespace
}  // namespace rsim::nn::ops
