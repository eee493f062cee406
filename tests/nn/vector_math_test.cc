// The AVX2 softmax row against a double-precision reference.

#include "nn/ops/vector_math.h"

#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

namespace rsim::nn::ops {
namespace {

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
      std::vector<float> y(x.size(), -1.0f);
      SoftmaxRow(x.data(), y.data(), n);
      double sum = 0;
      for (std::size_t i = 0; i < y.size(); ++i) {
        sum += y[i];
        EXPECT_NEAR(y[i], want[i], 1e-6 * want[i] + 1e-30)
            << "n=" << n << " spread=" << spread << " at " << i << " (x=" << x[i] << ")";
      }
      EXPECT_NEAR(sum, 1.0, 1e-5) << "n=" << n;
    }
  }
}

TEST(VectorMathTest, SoftmaxRowInPlaceAndOfEqualValues) {
  if (!VectorMathAvailable()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::vector<float> x(13, 42.0f);
  SoftmaxRow(x.data(), x.data(), 13);
  for (float v : x) EXPECT_FLOAT_EQ(v, 1.0f / 13);
}

}  // namespace
}  // namespace rsim::nn::ops
