// The AVX2/AVX-512 products (nn/ops/sgemm.cc) against a double-precision reference, at sizes
// that leave ragged tiles, with each part of the epilogue.

#include "nn/ops/sgemm.h"

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "nn/kernel_path.h"

namespace rsim::nn::ops {
namespace {

std::vector<float> Random(std::size_t n, std::mt19937& rng) {
  std::uniform_real_distribution<float> dist(-1.0f, 1.0f);
  std::vector<float> v(n);
  for (float& x : v) x = dist(rng);
  return v;
}

// The reference element: sum_p a[i][p] b[p][j] + the row and column biases, then the ReLU.
double Reference(const std::vector<float>& a, std::int64_t lda, const std::vector<float>& b,
                 std::int64_t ldb, std::int64_t k, std::int64_t i, std::int64_t j,
                 const Epilogue& e) {
  double sum = 0;
  for (std::int64_t p = 0; p < k; ++p) {
    sum += static_cast<double>(a[static_cast<std::size_t>(i * lda + p)]) *
           static_cast<double>(b[static_cast<std::size_t>(p * ldb + j)]);
  }
  if (e.row_bias != nullptr) sum += e.row_bias[i];
  if (e.column_bias != nullptr) sum += e.column_bias[j];
  return e.relu && sum < 0 ? 0.0 : sum;
}

// C [m, n] (leading dimension ldc, filled with 99 before the product) holds want(i, j) within
// 1e-4, and its columns past n still hold 99.
template <typename Want>
void ExpectProduct(const std::vector<float>& c, std::int64_t m, std::int64_t k, std::int64_t n,
                   std::int64_t ldc, const Epilogue& e, Want want) {
  for (std::int64_t i = 0; i < m; ++i) {
    for (std::int64_t j = 0; j < ldc; ++j) {
      const float got = c[static_cast<std::size_t>(i * ldc + j)];
      if (j >= n) {
        ASSERT_EQ(got, 99.0f) << "wrote past column " << n << " at " << i << "," << j;
        continue;
      }
      ASSERT_NEAR(got, want(i, j), 1e-4)
          << "m=" << m << " k=" << k << " n=" << n << " relu=" << e.relu << " at " << i << "," << j;
    }
  }
}

const std::vector<std::array<std::int64_t, 3>> kSizes = {
    {7, 5, 19}, {1, 1, 1}, {12, 33, 32}, {6, 0, 3}, {65, 128, 256}, {50, 256, 14}, {16, 75, 96}};

TEST(PackedSgemmTest, LeftPackedMatchesANaiveProductWithEachEpilogue) {
  if (!PackedSgemm::Available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(3);
  for (const auto& [m, k, n] : kSizes) {
    const std::int64_t ldb = n + 5, ldc = n + 2;
    const std::vector<float> a = Random(static_cast<std::size_t>(m * k), rng);
    const std::vector<float> b = Random(static_cast<std::size_t>(k * ldb), rng);
    const std::vector<float> row_bias = Random(static_cast<std::size_t>(m), rng);
    const std::vector<float> column_bias = Random(static_cast<std::size_t>(n), rng);
    PackedSgemm gemm;
    gemm.PackA(a.data(), m, k, k);
    for (const Epilogue& e : {Epilogue{}, Epilogue{row_bias.data(), nullptr, false},
                              Epilogue{row_bias.data(), column_bias.data(), true}}) {
      std::vector<float> c(static_cast<std::size_t>(m * ldc), 99.0f), scratch;
      gemm.Multiply(RowMajorStrips(b.data(), k, ldb), n, e, c.data(), ldc, scratch);
      ExpectProduct(c, m, k, n, ldc, e, [&](std::int64_t i, std::int64_t j) {
        return Reference(a, k, b, ldb, k, i, j, e);
      });
    }
  }
}

// The MatMul-by-a-constant path: A read in place (leading dimension wider than k), and nothing
// written past C's rows or its leading dimension.
TEST(PackedSgemmTest, RightPackedMatchesANaiveProductWithEachEpilogue) {
  if (!PackedSgemm::Available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  std::mt19937 rng(5);
  for (const auto& [m, k, n] : kSizes) {
    const std::int64_t lda = k + 3, ldc = n + 2;
    const std::vector<float> a = Random(static_cast<std::size_t>(m * lda), rng);
    const std::vector<float> b = Random(static_cast<std::size_t>(k * n), rng);
    const std::vector<float> column_bias = Random(static_cast<std::size_t>(n), rng);
    RightPackedSgemm gemm;
    gemm.PackB(b.data(), k, n, n);
    for (const Epilogue& e : {Epilogue{}, Epilogue{nullptr, column_bias.data(), false},
                              Epilogue{nullptr, column_bias.data(), true}}) {
      std::vector<float> c(static_cast<std::size_t>(m * ldc + 1), 99.0f);
      gemm.Multiply(a.data(), m, lda, e, c.data(), ldc);
      ExpectProduct(c, m, k, n, ldc, e, [&](std::int64_t i, std::int64_t j) {
        return Reference(a, lda, b, n, k, i, j, e);
      });
      EXPECT_EQ(c.back(), 99.0f) << "wrote past the last row";
    }
  }
}

// The fused ReLU must give what the Relu op gives: NaN stays NaN, negatives become +0. (A sum
// that starts at +0 is never -0.) A 1 x 1 x n product, on a full AVX-512 tile (32 columns) and a
// partial one.
TEST(PackedSgemmTest, FusedReluKeepsNanAsTheReluOpDoes) {
  if (!PackedSgemm::Available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  const float nan = std::numeric_limits<float>::quiet_NaN();
  for (const std::int64_t n : {32, 5}) {
    std::vector<float> b(static_cast<std::size_t>(n), 0.0f);
    b[0] = nan;
    b[1] = -2.5f;
    b[2] = 1.5f;
    const float one = 1.0f;
    RightPackedSgemm gemm;
    gemm.PackB(b.data(), 1, n, n);
    std::vector<float> c(static_cast<std::size_t>(n), 99.0f);
    gemm.Multiply(&one, 1, 1, Epilogue{nullptr, nullptr, true}, c.data(), n);
    EXPECT_TRUE(std::isnan(c[0])) << "n=" << n;
    EXPECT_TRUE(c[1] == 0.0f && !std::signbit(c[1])) << "n=" << n << ": " << c[1];
    EXPECT_EQ(c[2], 1.5f) << "n=" << n;
  }
}

// The steps a fused batch norm and residual add (scale, shift, addend in either order, ReLU)
// give the bits of the plain product followed by each step rounded to float, as the separate
// Mul, Add and Relu ops compute them: on every SIMD kernel path, full tiles and ragged ones.
TEST(PackedSgemmTest, ScaleShiftAddendAndReluAreTheSeparateOpsBits) {
  if (!PackedSgemm::Available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  const KernelPath before = ActiveKernelPath();
  std::mt19937 rng(11);
  for (KernelPath path : SupportedKernelPaths()) {
    if (path == KernelPath::kScalar) continue;
    SetKernelPath(path);
    for (const auto& [m, k, n] : kSizes) {
      const std::int64_t ldc = n + 2;
      const std::vector<float> a = Random(static_cast<std::size_t>(m * k), rng);
      const std::vector<float> b = Random(static_cast<std::size_t>(k * n), rng);
      const std::vector<float> scale = Random(static_cast<std::size_t>(m), rng);
      const std::vector<float> shift = Random(static_cast<std::size_t>(m), rng);
      const std::vector<float> addend = Random(static_cast<std::size_t>(m * ldc), rng);
      PackedSgemm gemm;
      gemm.PackA(a.data(), m, k, k);
      std::vector<float> plain(static_cast<std::size_t>(m * ldc), 99.0f), scratch;
      gemm.Multiply(RowMajorStrips(b.data(), k, n), n, Epilogue{}, plain.data(), ldc, scratch);
      for (bool addend_first : {false, true}) {
        Epilogue e{nullptr,      nullptr,       true, scale.data(),
                   shift.data(), addend.data(), ldc,  addend_first};
        std::vector<float> c(static_cast<std::size_t>(m * ldc), 99.0f);
        gemm.Multiply(RowMajorStrips(b.data(), k, n), n, e, c.data(), ldc, scratch);
        for (std::int64_t i = 0; i < m; ++i) {
          for (std::int64_t j = 0; j < n; ++j) {
            const std::size_t at = static_cast<std::size_t>(i * ldc + j);
            float want = plain[at] * scale[static_cast<std::size_t>(i)];
            want = want + shift[static_cast<std::size_t>(i)];
            want = addend_first ? addend[at] + want : want + addend[at];
            want = want < 0.0f ? 0.0f : want;
            ASSERT_EQ(c[at], want) << KernelPathName(path) << " m=" << m << " k=" << k << " n=" << n
                                   << " at " << i << "," << j;
          }
          ASSERT_EQ(c[static_cast<std::size_t>(i * ldc + n)], 99.0f) << "wrote past column n";
        }
      }
    }
  }
  SetKernelPath(before);
}

}  // namespace
}  // namespace rsim::nn::ops
