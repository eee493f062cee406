#include "nn/ops/sgemm.h"

#include <algorithm>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RSIM_SGEMM_AVX2 1
#endif

namespace rsim::nn::ops {
namespace {

// The register tiles: with AVX2, 6 rows of A by 16 columns of B (12 accumulators of 8 floats);
// with AVX-512, 8 rows by 32 columns (16 accumulators of 16 floats).
constexpr std::int64_t kRows = 6;
constexpr std::int64_t kCols = 16;
constexpr std::int64_t kRows512 = 8;
constexpr std::int64_t kCols512 = 32;

bool HasAvx512() {
#ifdef RSIM_SGEMM_AVX2
  static const bool available = __builtin_cpu_supports("avx512f");
  return available;
#else
  return false;
#endif
}

#ifdef RSIM_SGEMM_AVX2
// C tile [rows, cols] = A panel [k][6] * B strip [k][16] (+ bias), rows <= 6, cols <= 16.
__attribute__((target("avx2,fma"))) void Tile(const float* a, const float* b, std::int64_t k,
                                              const float* bias, float* c, std::int64_t ldc,
                                              std::int64_t rows, std::int64_t cols) {
  __m256 c00 = _mm256_setzero_ps(), c01 = _mm256_setzero_ps();
  __m256 c10 = _mm256_setzero_ps(), c11 = _mm256_setzero_ps();
  __m256 c20 = _mm256_setzero_ps(), c21 = _mm256_setzero_ps();
  __m256 c30 = _mm256_setzero_ps(), c31 = _mm256_setzero_ps();
  __m256 c40 = _mm256_setzero_ps(), c41 = _mm256_setzero_ps();
  __m256 c50 = _mm256_setzero_ps(), c51 = _mm256_setzero_ps();
  for (std::int64_t p = 0; p < k; ++p, a += kRows, b += kCols) {
    const __m256 b0 = _mm256_loadu_ps(b);
    const __m256 b1 = _mm256_loadu_ps(b + 8);
    __m256 s = _mm256_broadcast_ss(a);
    c00 = _mm256_fmadd_ps(s, b0, c00);
    c01 = _mm256_fmadd_ps(s, b1, c01);
    s = _mm256_broadcast_ss(a + 1);
    c10 = _mm256_fmadd_ps(s, b0, c10);
    c11 = _mm256_fmadd_ps(s, b1, c11);
    s = _mm256_broadcast_ss(a + 2);
    c20 = _mm256_fmadd_ps(s, b0, c20);
    c21 = _mm256_fmadd_ps(s, b1, c21);
    s = _mm256_broadcast_ss(a + 3);
    c30 = _mm256_fmadd_ps(s, b0, c30);
    c31 = _mm256_fmadd_ps(s, b1, c31);
    s = _mm256_broadcast_ss(a + 4);
    c40 = _mm256_fmadd_ps(s, b0, c40);
    c41 = _mm256_fmadd_ps(s, b1, c41);
    s = _mm256_broadcast_ss(a + 5);
    c50 = _mm256_fmadd_ps(s, b0, c50);
    c51 = _mm256_fmadd_ps(s, b1, c51);
  }
  alignas(32) float tile[kRows][kCols];
  _mm256_store_ps(tile[0], c00);
  _mm256_store_ps(tile[0] + 8, c01);
  _mm256_store_ps(tile[1], c10);
  _mm256_store_ps(tile[1] + 8, c11);
  _mm256_store_ps(tile[2], c20);
  _mm256_store_ps(tile[2] + 8, c21);
  _mm256_store_ps(tile[3], c30);
  _mm256_store_ps(tile[3] + 8, c31);
  _mm256_store_ps(tile[4], c40);
  _mm256_store_ps(tile[4] + 8, c41);
  _mm256_store_ps(tile[5], c50);
  _mm256_store_ps(tile[5] + 8, c51);
  for (std::int64_t i = 0; i < rows; ++i) {
    const float add = bias == nullptr ? 0.0f : bias[i];
    float* row = c + i * ldc;
    for (std::int64_t j = 0; j < cols; ++j) row[j] = tile[i][j] + add;
  }
}

__attribute__((target("avx512f"))) void Tile512(const float* a, const float* b, std::int64_t k,
                                                const float* bias, float* c, std::int64_t ldc,
                                                std::int64_t rows, std::int64_t cols) {
  __m512 acc[kRows512][2];
  for (auto& row : acc) row[0] = row[1] = _mm512_setzero_ps();
  for (std::int64_t p = 0; p < k; ++p, a += kRows512, b += kCols512) {
    const __m512 b0 = _mm512_loadu_ps(b);
    const __m512 b1 = _mm512_loadu_ps(b + 16);
#pragma GCC unroll 8
    for (std::int64_t i = 0; i < kRows512; ++i) {
      const __m512 s = _mm512_set1_ps(a[i]);
      acc[i][0] = _mm512_fmadd_ps(s, b0, acc[i][0]);
      acc[i][1] = _mm512_fmadd_ps(s, b1, acc[i][1]);
    }
  }
  if (cols == kCols512) {
    for (std::int64_t i = 0; i < rows; ++i) {
      const __m512 add = _mm512_set1_ps(bias == nullptr ? 0.0f : bias[i]);
      _mm512_storeu_ps(c + i * ldc, _mm512_add_ps(acc[i][0], add));
      _mm512_storeu_ps(c + i * ldc + 16, _mm512_add_ps(acc[i][1], add));
    }
    return;
  }
  alignas(64) float tile[kRows512][kCols512];
  for (std::int64_t i = 0; i < kRows512; ++i) {
    _mm512_store_ps(tile[i], acc[i][0]);
    _mm512_store_ps(tile[i] + 16, acc[i][1]);
  }
  for (std::int64_t i = 0; i < rows; ++i) {
    const float add = bias == nullptr ? 0.0f : bias[i];
    float* row = c + i * ldc;
    for (std::int64_t j = 0; j < cols; ++j) row[j] = tile[i][j] + add;
  }
}
#endif

}  // namespace

bool PackedSgemm::Available() {
#ifdef RSIM_SGEMM_AVX2
  static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return available;
#else
  return false;
#endif
}

void PackedSgemm::PackA(const float* a, std::int64_t m, std::int64_t k, std::int64_t lda) {
  m_ = m;
  k_ = k;
  wide_ = HasAvx512();
  const std::int64_t rows = wide_ ? kRows512 : kRows;
  const std::int64_t panels = (m + rows - 1) / rows;
  packed_.resize(static_cast<std::size_t>(panels * k * rows));
  float* dst = packed_.data();
  for (std::int64_t panel = 0; panel < panels; ++panel) {
    const std::int64_t i0 = panel * rows;
    for (std::int64_t p = 0; p < k; ++p) {
      for (std::int64_t i = 0; i < rows; ++i) {
        *dst++ = i0 + i < m ? a[(i0 + i) * lda + p] : 0.0f;
      }
    }
  }
}

void PackedSgemm::Multiply(const float* b, std::int64_t n, std::int64_t ldb, const float* bias,
                           float* c, std::int64_t ldc, std::vector<float>& scratch) const {
#ifdef RSIM_SGEMM_AVX2
  const std::int64_t rows = wide_ ? kRows512 : kRows;
  const std::int64_t width = wide_ ? kCols512 : kCols;
  const auto tile = wide_ ? &Tile512 : &Tile;
  const std::int64_t panels = (m_ + rows - 1) / rows;
  scratch.resize(static_cast<std::size_t>(k_ * width));
  for (std::int64_t j0 = 0; j0 < n; j0 += width) {
    const std::int64_t cols = std::min(width, n - j0);
    // the strip of B, k rows of `width` columns, zero beyond n
    float* strip = scratch.data();
    for (std::int64_t p = 0; p < k_; ++p) {
      const float* src = b + p * ldb + j0;
      float* dst = strip + p * width;
      std::copy(src, src + cols, dst);
      std::fill(dst + cols, dst + width, 0.0f);
    }
    for (std::int64_t panel = 0; panel < panels; ++panel) {
      const std::int64_t i0 = panel * rows;
      tile(packed_.data() + panel * k_ * rows, strip, k_, bias == nullptr ? nullptr : bias + i0,
           c + i0 * ldc + j0, ldc, std::min(rows, m_ - i0), cols);
    }
  }
#else
  (void)b, (void)n, (void)ldb, (void)bias, (void)c, (void)ldc, (void)scratch;
#endif
}

}  // namespace rsim::nn::ops
