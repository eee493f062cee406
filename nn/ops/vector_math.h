#pragma once

// Float loops that baseline x86-64 leaves to SSE, written with AVX2/FMA intrinsics and chosen at
// run time, as the sgemm is (rsim is built for baseline x86-64, where Eigen's exp is 4 lanes
// wide). On a CPU without AVX2 and FMA, or a non-x86 build, Available() is false and callers use
// Eigen. Each result depends only on the input and its length: the same on every call.

#include <cstdint>

namespace rsim::nn::ops {

// True when this CPU runs the AVX2/FMA loops below.
bool VectorMathAvailable();

// y = softmax(x) over n contiguous floats: exp(x - max) by a Cephes-style polynomial (relative
// error below 2e-7 for arguments in [-87.3, 0]; smaller ones give exp(-87.3), about 1e-38), summed
// in 8 lanes in a fixed order, times 1 / sum. x and y may alias. Requires VectorMathAvailable().
void SoftmaxRow(const float* x, float* y, std::int64_t n);

}  // namespace rsim::nn::ops
