#pragma once

// Float loops that baseline x86-64 leaves to SSE, written with AVX2/FMA intrinsics and chosen at
// run time, as the sgemm is (rsim is built for baseline x86-64, where Eigen's exp is 4 lanes
// wide). Under the scalar kernel path (nn/kernel_path.h: a CPU without AVX2 and FMA, a non-x86
// build, or RSIM_ISA=scalar) Available() is false and callers use Eigen. Each result depends only
// on the input and its length: the same on every call.

#include <cstdint>

namespace rsim::nn::ops {

// True when the active kernel path runs the AVX2/FMA loops below (and the sgemm's, which asks
// here).
bool VectorMathAvailable();

// y = softmax(x) over n contiguous floats: exp(x - max) by a Cephes-style polynomial (relative
// error below 2e-7 for arguments in [-87.3, 0]; smaller ones give exp(-87.3), about 1e-38), summed
// in 8 lanes in a fixed order, times 1 / sum. x and y may alias. A NaN in x makes the row NaN.
// The AVX-512 kernel path computes 16 lanes at a time and gives the same bits. Requires
// VectorMathAvailable().
void SoftmaxRow(const float* x, float* y, std::int64_t n);

// LayerNormalization of `rows` rows of n floats each (row r at x + r n, its result at y + r n),
// in double as the scalar kernel computes it: mean and variance summed in 4 lanes in a fixed
// order (for floats of one row's range the mean's sum is exact either way), y = (x - mean) * inv
// * scale + bias rounded to float, inv = 1 / sqrt(var + epsilon). The same bits on the avx2 and
// avx512 kernel paths. `bias`, `mean` and `inv` may be null; otherwise mean and inv get `rows`
// values. Requires VectorMathAvailable().
void LayerNormRows(const float* x, std::int64_t rows, std::int64_t n, const double* scale,
                   const double* bias, double epsilon, float* y, double* mean, double* inv);

// y[j] = sum over i < n of a[i] * b[j * ldb + i], for j < columns (1 to 4): four dot products
// in one pass over a. Each is summed in 16 lanes (two 8-lane halves added at the end), then the
// last n % 16 terms in order: a fixed order, so the same inputs give the same bits. Requires
// VectorMathAvailable().
void DotProducts(const float* a, const float* b, std::int64_t ldb, std::int64_t n, int columns,
                 float* y);

// y[i] = x[2 i] for i in [0, n): a stride-2 convolution's im2col rows. Reads nothing past
// x[2 (n - 1)]. Runs without AVX2 too (a scalar loop).
void CopyEveryOther(const float* x, float* y, std::int64_t n);

}  // namespace rsim::nn::ops
