#include "nn/ops/vector_math.h"

#include <algorithm>
#include <cmath>
#include <limits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#define RSIM_VECTOR_MATH_AVX2 1
#endif

namespace rsim::nn::ops {

bool VectorMathAvailable() {
#ifdef RSIM_VECTOR_MATH_AVX2
  static const bool available = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return available;
#else
  return false;
#endif
}

#ifdef RSIM_VECTOR_MATH_AVX2
namespace {

// exp(x) for x <= 0: x = m ln2 + r with |r| <= ln2 / 2, exp(r) by Cephes' degree-6 polynomial
// (coefficients from the Cephes library's expf), times 2^m built in the exponent bits. Below
// -87.3 the result would be denormal; the clamp at -87.3 and m >= -126 keep it a normal float
// that the caller's sum makes negligible, never a NaN.
__attribute__((target("avx2,fma"))) inline __m256 ExpNonPositive(__m256 x) {
  x = _mm256_max_ps(x, _mm256_set1_ps(-87.3f));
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
  float sum = HorizontalSum(sum8);
  if (full < n) {
    // The last n % 8 through the same polynomial; the padding lanes are computed and dropped.
    alignas(32) float tail[8];
    for (std::int64_t i = 0; i < 8; ++i) tail[i] = full + i < n ? x[full + i] - max : -100.0f;
    _mm256_store_ps(tail, ExpNonPositive(_mm256_load_ps(tail)));
    for (std::int64_t i = full; i < n; ++i) {
      y[i] = tail[i - full];
      sum += y[i];
    }
  }
  const __m256 scale = _mm256_set1_ps(1.0f / sum);
  for (std::int64_t i = 0; i < full; i += 8) {
    _mm256_storeu_ps(y + i, _mm256_mul_ps(_mm256_loadu_ps(y + i), scale));
  }
  const float inv = 1.0f / sum;
  for (std::int64_t i = full; i < n; ++i) y[i] *= inv;
}

}  // namespace
#endif

void SoftmaxRow(const float* x, float* y, std::int64_t n) {
#ifdef RSIM_VECTOR_MATH_AVX2
  SoftmaxRowAvx2(x, y, n);
#else
  (void)x, (void)y, (void)n;
#endif
}

}  // namespace rsim::nn::ops
