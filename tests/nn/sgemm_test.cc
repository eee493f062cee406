// The AVX2/AVX-512 products (nn/ops/sgemm.cc) against a double-precision reference, at sizes
// that leave ragged tiles, with each part of the epilogue.

#include "nn/ops/sgemm.h"

#include <gtest/gtest.h>

#include <array>
#include <bit>
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "nn/kernel_path.h"
#include "tests/nn/kernel_path_guard.h"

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

// The last one is deep enough that RightPackedSgemm takes B's 100 columns a strip at a time (32
// columns on AVX-512, 16 on AVX2), the last one partial.
const std::vector<std::array<std::int64_t, 3>> kSizes = {
    {7, 5, 19},     {1, 1, 1},     {12, 33, 32}, {6, 0, 3},
    {65, 128, 256}, {50, 256, 14}, {16, 75, 96}, {20, 2100, 100}};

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
      // (the depth by value: clang 14 cannot capture a structured binding)
      ExpectProduct(c, m, k, n, ldc, e, [&, depth = k](std::int64_t i, std::int64_t j) {
        return Reference(a, depth, b, ldb, depth, i, j, e);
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
      ExpectProduct(c, m, k, n, ldc, e, [&, depth = k, width = n](std::int64_t i, std::int64_t j) {
        return Reference(a, lda, b, width, depth, i, j, e);
      });
      EXPECT_EQ(c.back(), 99.0f) << "wrote past the last row";
    }
  }
}

// Each element is one k-ordered chain of FMAs whatever the tile, so both products give the same
// bits on every SIMD kernel path: AVX2's 6 x 16 tile, AVX-512's 8 x 32 and its shorter tiles for a
// last panel of 1 to 7 rows (the sizes' m leave 7, 1, 4, 1, 2, 0 and 4).
TEST(PackedSgemmTest, EveryKernelPathGivesTheSameBits) {
  if (!PackedSgemm::Available()) GTEST_SKIP() << "this CPU has no AVX2/FMA";
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  std::mt19937 rng(9);
  for (const auto& [m, k, n] : kSizes) {
    const std::vector<float> a = Random(static_cast<std::size_t>(m * k), rng);
    const std::vector<float> b = Random(static_cast<std::size_t>(k * n), rng);
    const std::vector<float> column_bias = Random(static_cast<std::size_t>(n), rng);
    const Epilogue e{nullptr, column_bias.data(), true};
    std::vector<std::vector<float>> results;  // per path: the right-packed, then the left-packed C
    for (KernelPath path : SupportedKernelPaths()) {
      if (path == KernelPath::kScalar) continue;
      SetKernelPath(path);
      RightPackedSgemm right;
      right.PackB(b.data(), k, n, n);
      results.emplace_back(static_cast<std::size_t>(m * n), 99.0f);
      right.Multiply(a.data(), m, k, e, results.back().data(), n);
      PackedSgemm left;
      left.PackA(a.data(), m, k, k);
      std::vector<float> scratch;
      results.emplace_back(static_cast<std::size_t>(m * n), 99.0f);
      left.Multiply(RowMajorStrips(b.data(), k, n), n, e, results.back().data(), n, scratch);
    }
    for (std::size_t r = 2; r < results.size(); ++r) {
      for (std::size_t i = 0; i < results[r].size(); ++i) {
        ASSERT_EQ(std::bit_cast<std::uint32_t>(results[r][i]),
                  std::bit_cast<std::uint32_t>(results[r % 2][i]))
            << (r % 2 == 0 ? "right" : "left") << "-packed m=" << m << " k=" << k << " n=" << n
            << " element " << i;
      }
    }
  }
}

// A product deeper than two blocks runs in blocks of k on the AVX-512 path, its partial sums
// kept in C between them (PackedSgemm::MultiplyBlocked): the same bits as AVX2's unblocked
// product, with the whole epilogue applied once, after the last block, through a strip of each
// width (n = 45: one full strip and one of 13 columns), with row counts that leave 5 and 0 over.
TEST(PackedSgemmTest, ABlockedDeepProductGivesTheUnblockedBits) {
  if (!KernelPathSupported(KernelPath::kAvx512)) GTEST_SKIP() << "this CPU has no AVX-512";
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  std::mt19937 rng(17);
  for (const auto& [m, k, n] :
       std::vector<std::array<std::int64_t, 3>>{{13, 2100, 45}, {16, 1537, 32}}) {
    const std::vector<float> a = Random(static_cast<std::size_t>(m * k), rng);
    const std::vector<float> b = Random(static_cast<std::size_t>(k * n), rng);
    const std::vector<float> bias = Random(static_cast<std::size_t>(m), rng);
    const std::vector<float> scale = Random(static_cast<std::size_t>(m), rng);
    const std::vector<float> shift = Random(static_cast<std::size_t>(m), rng);
    const std::vector<float> addend = Random(static_cast<std::size_t>(m * n), rng);
    const Epilogue e{bias.data(),  nullptr,       true, scale.data(),
                     shift.data(), addend.data(), n,    false};
    std::vector<std::vector<float>> results;
    for (KernelPath path : {KernelPath::kAvx2, KernelPath::kAvx512}) {
      SetKernelPath(path);
      PackedSgemm gemm;
      gemm.PackA(a.data(), m, k, k);
      std::vector<float> scratch;
      results.emplace_back(static_cast<std::size_t>(m * n), 99.0f);
      gemm.Multiply(RowMajorStrips(b.data(), k, n), n, e, results.back().data(), n, scratch);
    }
    for (std::size_t i = 0; i < results[0].size(); ++i) {
      ASSERT_EQ(std::bit_cast<std::uint32_t>(results[1][i]),
                std::bit_cast<std::uint32_t>(results[0][i]))
          << "m=" << m << " k=" << k << " element " << i << ": " << results[1][i] << " vs "
          << results[0][i];
    }
    // and the product itself is right (a sum of k terms: a tolerance that grows with k)
    for (std::int64_t i = 0; i < m; ++i) {
      for (std::int64_t j = 0; j < n; ++j) {
        double v = Reference(a, k, b, n, k, i, j, Epilogue{bias.data(), nullptr, false});
        v = v * scale[static_cast<std::size_t>(i)] + shift[static_cast<std::size_t>(i)] +
            addend[static_cast<std::size_t>(i * n + j)];
        ASSERT_NEAR(results[1][static_cast<std::size_t>(i * n + j)], v < 0 ? 0.0 : v, 2e-3)
            << "m=" << m << " k=" << k << " at " << i << "," << j;
      }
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
  const rsim::testing::KernelPathGuard restore;  // the path this test found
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
}

// A stride-1 convolution's B read in place from its padded input (MultiplyPadded, and
// ChannelTiledConv with the channels across the vector) gives the bits of the same B written out
// as an im2col matrix and multiplied strip by strip (Multiply), with the whole epilogue: output
// rows narrower and wider than a tile, dilation, uneven pads; for the channel tiles, 1 to 4
// vectors of channels (m = 10, 16, 33, 48, 64, 80: a last group of 16 after a full 64), rows
// that leave a shorter last tile or split evenly (20 as 4 x 5), k = 1080 (two blocks of k), and
// 64 channels as two halves of 32 (rows of 30 and 26, weights larger than L1).
TEST(PackedSgemmTest, PaddedRowsAndChannelTilesGiveTheBitsOfTheIm2colProduct) {
  if (!KernelPathSupported(KernelPath::kAvx512)) GTEST_SKIP() << "this CPU has no AVX-512";
  const rsim::testing::KernelPathGuard restore;  // the path this test found
  SetKernelPath(KernelPath::kAvx512);
  struct Geometry {
    std::int64_t channels, m, in_h, in_w, kh, kw, dilation, pad_top, pad_left, pad_bottom,
        pad_right;
  };
  std::mt19937 rng(13);
  for (const Geometry& g :
       {Geometry{3, 10, 7, 5, 3, 3, 1, 1, 1, 1, 1}, Geometry{4, 16, 6, 45, 3, 3, 1, 1, 1, 1, 1},
        Geometry{2, 9, 9, 11, 3, 2, 2, 2, 0, 1, 3}, Geometry{5, 8, 4, 70, 1, 5, 1, 0, 2, 0, 2},
        Geometry{120, 80, 5, 11, 3, 3, 1, 1, 1, 1, 1}, Geometry{16, 48, 6, 21, 3, 3, 1, 1, 1, 1, 1},
        Geometry{3, 33, 8, 30, 5, 5, 1, 2, 2, 2, 2}, Geometry{8, 64, 3, 20, 3, 3, 1, 1, 1, 1, 1},
        Geometry{32, 64, 4, 30, 3, 3, 1, 1, 1, 1, 1},
        Geometry{120, 64, 3, 26, 3, 3, 1, 1, 1, 1, 1}}) {
    const std::int64_t pitch = g.in_w + g.pad_left + g.pad_right;
    const std::int64_t height = g.in_h + g.pad_top + g.pad_bottom;
    const std::int64_t out_h = height - (g.kh - 1) * g.dilation;
    const std::int64_t out_w = pitch - (g.kw - 1) * g.dilation;
    const std::int64_t k = g.channels * g.kh * g.kw, n = out_h * out_w;
    // the padded input, with its tail (PaddedRowsB's bound), and the im2col matrix it stands for
    const std::vector<float> x =
        Random(static_cast<std::size_t>(g.channels * g.in_h * g.in_w), rng);
    std::vector<float> padded(
        static_cast<std::size_t>(g.channels * height * pitch + (g.kw - 1) * g.dilation + 32), 0.0f);
    for (std::int64_t c = 0; c < g.channels; ++c) {
      for (std::int64_t h = 0; h < g.in_h; ++h) {
        for (std::int64_t w = 0; w < g.in_w; ++w) {
          padded[static_cast<std::size_t>((c * height + h + g.pad_top) * pitch + w + g.pad_left)] =
              x[static_cast<std::size_t>((c * g.in_h + h) * g.in_w + w)];
        }
      }
    }
    std::vector<std::int32_t> offsets;
    std::vector<float> im2col(static_cast<std::size_t>(k * n));
    for (std::int64_t c = 0; c < g.channels; ++c) {
      for (std::int64_t i = 0; i < g.kh; ++i) {
        for (std::int64_t j = 0; j < g.kw; ++j) {
          const std::int64_t offset = (c * height + i * g.dilation) * pitch + j * g.dilation;
          for (std::int64_t oh = 0; oh < out_h; ++oh) {
            for (std::int64_t ow = 0; ow < out_w; ++ow) {
              im2col[static_cast<std::size_t>(static_cast<std::int64_t>(offsets.size()) * n +
                                              oh * out_w + ow)] =
                  padded[static_cast<std::size_t>(offset + oh * pitch + ow)];
            }
          }
          offsets.push_back(static_cast<std::int32_t>(offset));
        }
      }
    }
    const std::vector<float> a = Random(static_cast<std::size_t>(g.m * k), rng);
    const std::vector<float> bias = Random(static_cast<std::size_t>(g.m), rng);
    const std::vector<float> scale = Random(static_cast<std::size_t>(g.m), rng);
    const std::vector<float> shift = Random(static_cast<std::size_t>(g.m), rng);
    const std::int64_t ldc = n + 3;
    const std::vector<float> addend = Random(static_cast<std::size_t>(g.m * ldc), rng);
    PackedSgemm gemm;
    gemm.PackA(a.data(), g.m, k, k);
    ASSERT_TRUE(gemm.PaddedAvailable());
    ChannelTiledConv channels;
    channels.Pack(a.data(), g.m, k);
    ASSERT_TRUE(ChannelTiledConv::Available());
    for (bool whole : {false, true}) {
      Epilogue e{bias.data(), nullptr, whole};
      if (whole)
        e = {bias.data(), nullptr, true, scale.data(), shift.data(), addend.data(), ldc, true};
      std::vector<float> want(static_cast<std::size_t>(g.m * ldc), 99.0f), got = want, tiled = want,
                                                                           scratch;
      gemm.Multiply(RowMajorStrips(im2col.data(), k, n), n, e, want.data(), ldc, scratch);
      const PaddedRowsB b{padded.data(), offsets.data(), pitch, out_h, out_w};
      gemm.MultiplyPadded(b, e, got.data(), ldc);
      channels.Multiply(b, e, tiled.data(), ldc, scratch);
      for (std::size_t i = 0; i < want.size(); ++i) {
        ASSERT_EQ(std::memcmp(&got[i], &want[i], sizeof(float)), 0)
            << "padded rows, element " << i << " of [" << g.m << ", " << ldc << "] (out " << out_h
            << "x" << out_w << "): " << got[i] << " vs " << want[i];
        ASSERT_EQ(std::memcmp(&tiled[i], &want[i], sizeof(float)), 0)
            << "channel tiles, element " << i << " of [" << g.m << ", " << ldc << "] (out " << out_h
            << "x" << out_w << "): " << tiled[i] << " vs " << want[i];
      }
    }
  }
}

}  // namespace
}  // namespace rsim::nn::ops
