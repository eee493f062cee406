#include "nn/ops/vector_math.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "nn/kernel_path.h"

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RSIM_VECTOR_MATH_AVX2 1
#endif

namespace rsim::nn::ops {

bool VectorMathAvailable() {
#ifdef RSIM_VECTOR_MATH_AVX2
  return ActiveKernelPath() != KernelPath::kScalar;
#else
  return false;
#endif
}

#ifdef RSIM_VECTOR_MATH_AVX2
namespace {

// exp(x) for x <= 0: x = m ln2 + r with |r| <= ln2 / 2, exp(r) by Cephes' degree-6 polynomial
// (coefficients from the Cephes library's expf), times 2^m built in the exponent bits. Below
// -87.3 the result would be denormal; the clamp at -87.3 and m >= -126 keep it a normal float
// that the caller's sum makes negligible. A NaN stays NaN (max_ps returns its second operand
// when either is NaN), so a NaN in a row makes the whole row NaN, as in ONNX's reference.
__attribute__((target("avx2,fma"))) inline __m256 ExpNonPositive(__m256 x) {
  x = _mm256_max_ps(_mm256_set1_ps(-87.3f), x);
  const __m256 m = _mm256_round_ps(_mm256_mul_ps(x, _mm256_set1_ps(1.44269504088896341f)),
                                   _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m256 r = _mm256_fnmadd_ps(m, _mm256_set1_ps(0.693359375f), x);
  r = _mm256_fnmadd_ps(m, _mm256_set1_ps(-2.12194440e-4f), r);
  __m256 p = _mm256_set1_ps(1.9875691500e-4f);
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.3981999507e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(8.3334519073e-3f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(4.1665795894e-2f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(1.6666665459e-1f));
  p = _mm256_fmadd_ps(p, r, _mm256_set1_ps(5.0000001201e-1f));
  p = _mm256_fmadd_ps(p, _mm256_mul_ps(r, r), _mm256_add_ps(r, _mm256_set1_ps(1.0f)));
  const __m256i exponent =
      _mm256_slli_epi32(_mm256_add_epi32(_mm256_cvtps_epi32(m), _mm256_set1_epi32(127)), 23);
  return _mm256_mul_ps(p, _mm256_castsi256_ps(exponent));
}

__attribute__((target("avx2,fma"))) float HorizontalMax(__m256 v) {
  __m128 h = _mm_max_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  h = _mm_max_ps(h, _mm_movehl_ps(h, h));
  h = _mm_max_ss(h, _mm_shuffle_ps(h, h, 1));
  return _mm_cvtss_f32(h);
}

__attribute__((target("avx2,fma"))) float HorizontalSum(__m256 v) {
  __m128 h = _mm_add_ps(_mm256_castps256_ps128(v), _mm256_extractf128_ps(v, 1));
  h = _mm_add_ps(h, _mm_movehl_ps(h, h));
  h = _mm_add_ss(h, _mm_shuffle_ps(h, h, 1));
  return _mm_cvtss_f32(h);
}

// The sum of a softmax row whose first `full` (a multiple of 8) exponentials are in y and summed
// in sum8: the 8 lanes added up, then the last n % 8 exponentials, written to y and added one by
// one. The padding lanes of the tail are computed and dropped.
__attribute__((target("avx2,fma"))) float SoftmaxSum(const float* x, float* y, std::int64_t full,
                                                     std::int64_t n, float max, __m256 sum8) {
  float sum = HorizontalSum(sum8);
  if (full < n) {
    alignas(32) float tail[8];
    for (std::int64_t i = 0; i < 8; ++i) tail[i] = full + i < n ? x[full + i] - max : -100.0f;
    _mm256_store_ps(tail, ExpNonPositive(_mm256_load_ps(tail)));
    for (std::int64_t i = full; i < n; ++i) {
      y[i] = tail[i - full];
      sum += y[i];
    }
  }
  return sum;
}

__attribute__((target("avx2,fma"))) void SoftmaxRowAvx2(const float* x, float* y, std::int64_t n) {
  const std::int64_t full = n - n % 8;
  __m256 max8 = _mm256_set1_ps(-std::numeric_limits<float>::infinity());
  for (std::int64_t i = 0; i < full; i += 8) max8 = _mm256_max_ps(max8, _mm256_loadu_ps(x + i));
  float max = HorizontalMax(max8);
  for (std::int64_t i = full; i < n; ++i) max = std::max(max, x[i]);
  const __m256 shift = _mm256_set1_ps(max);
  __m256 sum8 = _mm256_setzero_ps();
  for (std::int64_t i = 0; i < full; i += 8) {
    const __m256 e = ExpNonPositive(_mm256_sub_ps(_mm256_loadu_ps(x + i), shift));
    _mm256_storeu_ps(y + i, e);
    sum8 = _mm256_add_ps(sum8, e);
  }
  const float sum = SoftmaxSum(x, y, full, n, max, sum8);
  const __m256 scale = _mm256_set1_ps(1.0f / sum);
  for (std::int64_t i = 0; i < full; i += 8) {
    _mm256_storeu_ps(y + i, _mm256_mul_ps(_mm256_loadu_ps(y + i), scale));
  }
  const float inv = 1.0f / sum;
  for (std::int64_t i = full; i < n; ++i) y[i] *= inv;
}

// ExpNonPositive on 16 lanes: the same operations in the same order, lane by lane, so the same
// bits. maskz_max keeps max_ps's NaN rule (GCC 12 may swap the operands of _mm512_max_ps); the
// other maskz forms with a full mask avoid GCC 12's false uninitialised-value warnings.
__attribute__((target("avx512f"))) inline __m512 ExpNonPositive512(__m512 x) {
  x = _mm512_maskz_max_ps(0xFFFF, _mm512_set1_ps(-87.3f), x);
  const __m512 m =
      _mm512_maskz_roundscale_ps(0xFFFF, _mm512_mul_ps(x, _mm512_set1_ps(1.44269504088896341f)),
                                 _MM_FROUND_TO_NEAREST_INT | _MM_FROUND_NO_EXC);
  __m512 r = _mm512_fnmadd_ps(m, _mm512_set1_ps(0.693359375f), x);
  r = _mm512_fnmadd_ps(m, _mm512_set1_ps(-2.12194440e-4f), r);
  __m512 p = _mm512_set1_ps(1.9875691500e-4f);
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.3981999507e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(8.3334519073e-3f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(4.1665795894e-2f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(1.6666665459e-1f));
  p = _mm512_fmadd_ps(p, r, _mm512_set1_ps(5.0000001201e-1f));
  p = _mm512_fmadd_ps(p, _mm512_mul_ps(r, r), _mm512_add_ps(r, _mm512_set1_ps(1.0f)));
  const __m512i exponent = _mm512_maskz_slli_epi32(
      0xFFFF, _mm512_add_epi32(_mm512_maskz_cvtps_epi32(0xFFFF, m), _mm512_set1_epi32(127)), 23);
  return _mm512_mul_ps(p, _mm512_castsi512_ps(exponent));
}

// SoftmaxRowAvx2's bits at twice the width: the exponentials 16 at a time, their sum still in
// the 8 lanes and the order SoftmaxRowAvx2 adds them in (each 16-block's low half, then its high
// half), then the same tail. The max of a row is the same whatever the order it is taken in (and
// a NaN reaches the sum either way). act-aloha's spatial softmax over 16 x 12288: 81 to 45 us.
__attribute__((target("avx512f"))) void SoftmaxRowAvx512(const float* x, float* y, std::int64_t n) {
  const std::int64_t full = n - n % 8, full16 = n - n % 16;
  __m512 max16 = _mm512_set1_ps(-std::numeric_limits<float>::infinity());
  for (std::int64_t i = 0; i < full16; i += 16) {
    max16 = _mm512_maskz_max_ps(0xFFFF, max16, _mm512_loadu_ps(x + i));
  }
  alignas(64) float lanes[16];
  _mm512_store_ps(lanes, max16);
  float max = lanes[0];
  for (float lane : lanes) max = std::max(max, lane);
  for (std::int64_t i = full16; i < n; ++i) max = std::max(max, x[i]);
  const __m512 shift = _mm512_set1_ps(max);
  __m256 sum8 = _mm256_setzero_ps();
  for (std::int64_t i = 0; i < full16; i += 16) {
    const __m512 e = ExpNonPositive512(_mm512_sub_ps(_mm512_loadu_ps(x + i), shift));
    _mm512_storeu_ps(y + i, e);
    sum8 = _mm256_add_ps(
        sum8, _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xFF, _mm512_castps_pd(e), 0)));
    sum8 = _mm256_add_ps(
        sum8, _mm256_castpd_ps(_mm512_maskz_extractf64x4_pd(0xFF, _mm512_castps_pd(e), 1)));
  }
  if (full16 < full) {  // one block of 8 left before the tail
    const __m256 e =
        ExpNonPositive(_mm256_sub_ps(_mm256_loadu_ps(x + full16), _mm256_set1_ps(max)));
    _mm256_storeu_ps(y + full16, e);
    sum8 = _mm256_add_ps(sum8, e);
  }
  const float sum = SoftmaxSum(x, y, full, n, max, sum8);
  const __m512 scale = _mm512_set1_ps(1.0f / sum);
  for (std::int64_t i = 0; i < full16; i += 16) {
    _mm512_storeu_ps(y + i, _mm512_mul_ps(_mm512_loadu_ps(y + i), scale));
  }
  const float inv = 1.0f / sum;
  for (std::int64_t i = full16; i < n; ++i) y[i] *= inv;
}

// Eight outputs per two loads: shuffle_ps keeps the even lanes of each 128-bit half of a and
// b, the 64-bit permute puts the halves in order.
__attribute__((target("avx2,fma"))) void CopyEveryOtherAvx2(const float* x, float* y,
                                                            std::int64_t n) {
  std::int64_t i = 0;
  // A block reads x[2i .. 2i + 15]; in the last full block x[2i + 15] = x[2n - 1] is past the
  // last element the contract allows (x[2n - 2]), so that lane is masked off, never read.
  const __m256i all_but_last = _mm256_setr_epi32(-1, -1, -1, -1, -1, -1, -1, 0);
  for (; i + 8 <= n; i += 8) {
    const __m256 a = _mm256_loadu_ps(x + 2 * i);
    const __m256 b = i + 8 < n ? _mm256_loadu_ps(x + 2 * i + 8)
                               : _mm256_maskload_ps(x + 2 * i + 8, all_but_last);
    const __m256 even = _mm256_shuffle_ps(a, b, _MM_SHUFFLE(2, 0, 2, 0));
    _mm256_storeu_ps(y + i, _mm256_castpd_ps(_mm256_permute4x64_pd(_mm256_castps_pd(even),
                                                                   _MM_SHUFFLE(3, 1, 2, 0))));
  }
  for (; i < n; ++i) y[i] = x[2 * i];
}

__attribute__((target("avx2,fma"))) double HorizontalSum(__m256d v) {
  const __m128d h = _mm_add_pd(_mm256_castpd256_pd128(v), _mm256_extractf128_pd(v, 1));
  return _mm_cvtsd_f64(_mm_add_sd(h, _mm_unpackhi_pd(h, h)));
}

// kRows rows of n floats at once, each summed exactly as one 4-lane chain of adds (then lanes
// (0 + 2) + (1 + 3), then the last n % 4 in order) would sum it alone: the bits of every vector
// path. Interleaving the rows' chains keeps kRows adds in flight (act-aloha's [65, 128]: 7.5 us
// row by row, 6.6 four rows at a time).
template <int kRows>
__attribute__((target("avx2,fma"))) void LayerNormRowsAvx2(const float* x, std::int64_t n,
                                                           const double* scale, const double* bias,
                                                           double epsilon, float* y, double* mean,
                                                           double* inv) {
  const std::int64_t full = n - n % 4;
  __m256d acc[kRows];
  for (int r = 0; r < kRows; ++r) acc[r] = _mm256_setzero_pd();
  for (std::int64_t i = 0; i < full; i += 4) {
    for (int r = 0; r < kRows; ++r) {
      acc[r] = _mm256_add_pd(acc[r], _mm256_cvtps_pd(_mm_loadu_ps(x + r * n + i)));
    }
  }
  __m256d mean4[kRows];
  for (int r = 0; r < kRows; ++r) {
    double sum = HorizontalSum(acc[r]);
    for (std::int64_t i = full; i < n; ++i) sum += static_cast<double>(x[r * n + i]);
    mean[r] = n > 0 ? sum / static_cast<double>(n) : 0.0;
    mean4[r] = _mm256_set1_pd(mean[r]);
    acc[r] = _mm256_setzero_pd();
  }
  for (std::int64_t i = 0; i < full; i += 4) {
    for (int r = 0; r < kRows; ++r) {
      const __m256d d = _mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(x + r * n + i)), mean4[r]);
      acc[r] = _mm256_add_pd(acc[r], _mm256_mul_pd(d, d));
    }
  }
  for (int r = 0; r < kRows; ++r) {
    const float* row = x + r * n;
    float* out = y + r * n;
    double var = HorizontalSum(acc[r]);
    for (std::int64_t i = full; i < n; ++i) {
      const double d = static_cast<double>(row[i]) - mean[r];
      var += d * d;
    }
    var = n > 0 ? var / static_cast<double>(n) : 0.0;
    inv[r] = 1.0 / std::sqrt(var + epsilon);
    // ((x - mean) * inv) * scale + bias, each step rounded as the scalar loop rounds it (no FMA)
    const __m256d inv4 = _mm256_set1_pd(inv[r]);
    for (std::int64_t i = 0; i < full; i += 4) {
      const __m256d d = _mm256_sub_pd(_mm256_cvtps_pd(_mm_loadu_ps(row + i)), mean4[r]);
      __m256d v = _mm256_mul_pd(_mm256_mul_pd(d, inv4), _mm256_loadu_pd(scale + i));
      if (bias != nullptr) v = _mm256_add_pd(v, _mm256_loadu_pd(bias + i));
      _mm_storeu_ps(out + i, _mm256_cvtpd_ps(v));
    }
    for (std::int64_t i = full; i < n; ++i) {
      double v = (static_cast<double>(row[i]) - mean[r]) * inv[r] * scale[i];
      if (bias != nullptr) v += bias[i];
      out[i] = static_cast<float>(v);
    }
  }
}

// Four rows as LayerNormRowsAvx2<4> sums them, two rows to a 512-bit vector (row 2 r in lanes
// 0-3, row 2 r + 1 in lanes 4-7: each lane the same chain as in AVX2's 4 lanes), and the output
// 8 elements at a time (elementwise: the same roundings at any width). The same bits in fewer
// instructions: act-aloha's [65, 128] in 3.3 to 3.5 us (4.5 for the 16-lane sums this path had
// before).
__attribute__((target("avx512f"))) inline __m512d TwoRows(const float* a, const float* b) {
  // (the maskz forms: GCC 12's unmasked ones warn of an uninitialised value under -Werror)
  return _mm512_maskz_cvtps_pd(
      0xFF, _mm256_insertf128_ps(_mm256_castps128_ps256(_mm_loadu_ps(a)), _mm_loadu_ps(b), 1));
}

__attribute__((target("avx512f"))) inline __m512d TwoValues(double a, double b) {
  return _mm512_set_pd(b, b, b, b, a, a, a, a);
}

// Lanes (0 + 2) + (1 + 3) of each half, as HorizontalSum adds AVX2's 4 lanes.
__attribute__((target("avx512f"))) void HalfSums(__m512d v, double& first, double& second) {
  alignas(64) double lanes[8];
  _mm512_store_pd(lanes, v);
  first = (lanes[0] + lanes[2]) + (lanes[1] + lanes[3]);
  second = (lanes[4] + lanes[6]) + (lanes[5] + lanes[7]);
}

__attribute__((target("avx512f"))) void LayerNormFourRowsAvx512(const float* x, std::int64_t n,
                                                                const double* scale,
                                                                const double* bias, double epsilon,
                                                                float* y, double* mean,
                                                                double* inv) {
  const std::int64_t full = n - n % 4;
  const float* r0 = x;
  const float* r1 = x + n;
  const float* r2 = x + 2 * n;
  const float* r3 = x + 3 * n;
  __m512d s01 = _mm512_setzero_pd(), s23 = _mm512_setzero_pd();
  for (std::int64_t i = 0; i < full; i += 4) {
    s01 = _mm512_add_pd(s01, TwoRows(r0 + i, r1 + i));
    s23 = _mm512_add_pd(s23, TwoRows(r2 + i, r3 + i));
  }
  double sum[4];
  HalfSums(s01, sum[0], sum[1]);
  HalfSums(s23, sum[2], sum[3]);
  for (int r = 0; r < 4; ++r) {
    for (std::int64_t i = full; i < n; ++i) sum[r] += static_cast<double>(x[r * n + i]);
    mean[r] = n > 0 ? sum[r] / static_cast<double>(n) : 0.0;
  }
  const __m512d m01 = TwoValues(mean[0], mean[1]), m23 = TwoValues(mean[2], mean[3]);
  s01 = s23 = _mm512_setzero_pd();
  for (std::int64_t i = 0; i < full; i += 4) {
    const __m512d d01 = _mm512_sub_pd(TwoRows(r0 + i, r1 + i), m01);
    const __m512d d23 = _mm512_sub_pd(TwoRows(r2 + i, r3 + i), m23);
    s01 = _mm512_add_pd(s01, _mm512_mul_pd(d01, d01));
    s23 = _mm512_add_pd(s23, _mm512_mul_pd(d23, d23));
  }
  double var[4];
  HalfSums(s01, var[0], var[1]);
  HalfSums(s23, var[2], var[3]);
  const std::int64_t full8 = n - n % 8;
  for (int r = 0; r < 4; ++r) {
    const float* row = x + r * n;
    float* out = y + r * n;
    for (std::int64_t i = full; i < n; ++i) {
      const double d = static_cast<double>(row[i]) - mean[r];
      var[r] += d * d;
    }
    var[r] = n > 0 ? var[r] / static_cast<double>(n) : 0.0;
    inv[r] = 1.0 / std::sqrt(var[r] + epsilon);
    const __m512d mean8 = _mm512_set1_pd(mean[r]), inv8 = _mm512_set1_pd(inv[r]);
    for (std::int64_t i = 0; i < full8; i += 8) {
      const __m512d d = _mm512_sub_pd(_mm512_maskz_cvtps_pd(0xFF, _mm256_loadu_ps(row + i)), mean8);
      __m512d v = _mm512_mul_pd(_mm512_mul_pd(d, inv8), _mm512_loadu_pd(scale + i));
      if (bias != nullptr) v = _mm512_add_pd(v, _mm512_loadu_pd(bias + i));
      _mm256_storeu_ps(out + i, _mm512_maskz_cvtpd_ps(0xFF, v));
    }
    for (std::int64_t i = full8; i < n; ++i) {
      double v = (static_cast<double>(row[i]) - mean[r]) * inv[r] * scale[i];
      if (bias != nullptr) v += bias[i];
      out[i] = static_cast<float>(v);
    }
  }
}

template <int kColumns>
__attribute__((target("avx2,fma"))) void DotProductsAvx2(const float* a, const float* b,
                                                         std::int64_t ldb, std::int64_t n,
                                                         float* y) {
  // two accumulators per column: the FMA's latency, not its throughput, bounds one chain
  __m256 lo[kColumns], hi[kColumns];
  for (int j = 0; j < kColumns; ++j) lo[j] = hi[j] = _mm256_setzero_ps();
  const std::int64_t full = n - n % 16;
  for (std::int64_t i = 0; i < full; i += 16) {
    const __m256 a_lo = _mm256_loadu_ps(a + i);
    const __m256 a_hi = _mm256_loadu_ps(a + i + 8);
    for (int j = 0; j < kColumns; ++j) {
      lo[j] = _mm256_fmadd_ps(a_lo, _mm256_loadu_ps(b + j * ldb + i), lo[j]);
      hi[j] = _mm256_fmadd_ps(a_hi, _mm256_loadu_ps(b + j * ldb + i + 8), hi[j]);
    }
  }
  for (int j = 0; j < kColumns; ++j) {
    float sum = HorizontalSum(_mm256_add_ps(lo[j], hi[j]));
    for (std::int64_t i = full; i < n; ++i) sum += a[i] * b[j * ldb + i];
    y[j] = sum;
  }
}

}  // namespace
#endif

void DotProducts(const float* a, const float* b, std::int64_t ldb, std::int64_t n, int columns,
                 float* y) {
#ifdef RSIM_VECTOR_MATH_AVX2
  switch (columns) {
    case 1:
      return DotProductsAvx2<1>(a, b, ldb, n, y);
    case 2:
      return DotProductsAvx2<2>(a, b, ldb, n, y);
    case 3:
      return DotProductsAvx2<3>(a, b, ldb, n, y);
    default:
      return DotProductsAvx2<4>(a, b, ldb, n, y);
  }
#else
  (void)a, (void)b, (void)ldb, (void)n, (void)columns, (void)y;
#endif
}

void LayerNormRows(const float* x, std::int64_t rows, std::int64_t n, const double* scale,
                   const double* bias, double epsilon, float* y, double* mean, double* inv) {
#ifdef RSIM_VECTOR_MATH_AVX2
  constexpr std::int64_t kGroup = 4;
  double group_mean[kGroup], group_inv[kGroup];
  std::int64_t r = 0;
  const bool avx512 = ActiveKernelPath() == KernelPath::kAvx512;
  for (; r + kGroup <= rows; r += kGroup) {
    if (avx512) {
      LayerNormFourRowsAvx512(x + r * n, n, scale, bias, epsilon, y + r * n, group_mean, group_inv);
    } else {
      LayerNormRowsAvx2<kGroup>(x + r * n, n, scale, bias, epsilon, y + r * n, group_mean,
                                group_inv);
    }
    for (std::int64_t g = 0; g < kGroup; ++g) {
      if (mean != nullptr) mean[r + g] = group_mean[g];
      if (inv != nullptr) inv[r + g] = group_inv[g];
    }
  }
  for (; r < rows; ++r) {
    LayerNormRowsAvx2<1>(x + r * n, n, scale, bias, epsilon, y + r * n, group_mean, group_inv);
    if (mean != nullptr) mean[r] = group_mean[0];
    if (inv != nullptr) inv[r] = group_inv[0];
  }
#else
  (void)x, (void)rows, (void)n, (void)scale, (void)bias, (void)epsilon, (void)y, (void)mean,
      (void)inv;
#endif
}

void CopyEveryOther(const float* x, float* y, std::int64_t n) {
#ifdef RSIM_VECTOR_MATH_AVX2
  CopyEveryOtherAvx2(x, y, n);
#else
  for (std::int64_t i = 0; i < n; ++i) y[i] = x[2 * i];
#endif
}

void SoftmaxRow(const float* x, float* y, std::int64_t n) {
#ifdef RSIM_VECTOR_MATH_AVX2
  if (ActiveKernelPath() == KernelPath::kAvx512) return SoftmaxRowAvx512(x, y, n);
  SoftmaxRowAvx2(x, y, n);
#else
  (void)x, (void)y, (void)n;
#endif
}

}  // namespace rsim::nn::ops
