#pragma once

// A float32 matrix product for the convolutions, C = A * B (+ a bias per row of C), with A packed
// once ahead of time (a conv's weight) and B packed strip by strip as it is read. Its inner
// kernel uses AVX-512, or else AVX2 and FMA, chosen at run time: rsim is built for baseline x86-64,
// where Eigen's products use SSE only, which left Conv 3.6x behind ONNX Runtime. On a CPU without
// AVX2 and FMA (or a non-x86 build) Available() is false and callers use Eigen.
//
// Single-threaded; each C element is one dot product summed in k order, so results do not depend
// on how many threads the program runs.

#include <cstdint>
#include <vector>

namespace rsim::nn::ops {

class PackedSgemm {
 public:
  // True when this CPU runs the AVX2/FMA kernel.
  static bool Available();

  // Packs row-major A [m, k] (leading dimension lda) into this object's panel layout. Allocates
  // only when the size grows.
  void PackA(const float* a, std::int64_t m, std::int64_t k, std::int64_t lda);

  std::int64_t m() const { return m_; }
  std::int64_t k() const { return k_; }

  // C [m, n] (leading dimension ldc) = A * B, B row-major [k, n] (leading dimension ldb), plus
  // bias[i] on row i when bias is not null. `scratch` holds B's packed strips between calls.
  // Requires Available() and a packed A.
  void Multiply(const float* b, std::int64_t n, std::int64_t ldb, const float* bias, float* c,
                std::int64_t ldc, std::vector<float>& scratch) const;

 private:
  std::int64_t m_ = 0;
  std::int64_t k_ = 0;
  bool wide_ = false;          // the AVX-512 tile (8 x 32) instead of the AVX2 one (6 x 16)
  std::vector<float> packed_;  // [ceil(m / rows)][k][rows], rows past m zero
};

// C = A * B with B packed once ahead of time (a MatMul's constant weight) and A read in place,
// row-major: no transpose and no packing per call. Same kernels, availability and summation
// order as PackedSgemm.
class RightPackedSgemm {
 public:
  // Packs row-major B [k, n] (leading dimension ldb) into column strips.
  void PackB(const float* b, std::int64_t k, std::int64_t n, std::int64_t ldb);

  std::int64_t k() const { return k_; }
  std::int64_t n() const { return n_; }

  // C [m, n] (leading dimension ldc) = A [m, k] (row-major, leading dimension lda) * B. Requires
  // PackedSgemm::Available() and a packed B. Allocates nothing.
  void Multiply(const float* a, std::int64_t m, std::int64_t lda, float* c, std::int64_t ldc) const;

 private:
  std::int64_t k_ = 0;
  std::int64_t n_ = 0;
  bool wide_ = false;
  std::vector<float> packed_;  // [ceil(n / width)][k][width], columns past n zero
};

}  // namespace rsim::nn::ops
