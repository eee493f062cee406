#pragma once

// Float32 matrix products on AVX2 and FMA, or AVX-512 (the kernel path, nn/kernel_path.h, chooses
// at run time; AVX-512 only when RSIM_ISA asks for it): rsim is built for
// baseline x86-64, where Eigen's products use SSE only, which left Conv 3.6x behind ONNX Runtime
// and the transformers' linear layers 2.5x. Under the scalar kernel path PackedSgemm::Available()
// is false and callers use Eigen.
//
// Every product here (two sgemms and a convolution's ChannelTiledConv) stores each C element as
// one dot product summed in k order plus the Epilogue, so results do not depend on the tile, on
// how many threads the program runs, and a fused bias or ReLU gives the bits the separate op
// would. Single-threaded.

#include <cstdint>
#include <vector>

namespace rsim::nn::ops {

// What a product applies to each element of C as it stores it, in this order, each step rounded
// to float as the separate op would: a bias per row (a conv's own bias), a bias per column (a
// linear layer's), a scale and then a shift per row (a per-channel Mul and Add after a conv, as
// a frozen batch norm exports), a tensor of C's layout (a residual Add), then ReLU.
struct Epilogue {
  const float* row_bias = nullptr;     // [m], or null
  const float* column_bias = nullptr;  // [n], or null
  bool relu = false;
  const float* row_scale = nullptr;  // [m], or null
  const float* row_shift = nullptr;  // [m], or null
  const float* addend = nullptr;     // [m, n] with leading dimension addend_ld, or null
  std::int64_t addend_ld = 0;
  bool addend_first = false;  // addend + v instead of v + addend (the Add's operand order)
};

// Produces B strip by strip for PackedSgemm: Fill writes rows [p0, p0 + rows) of columns
// [j0, j0 + cols) of B, `width` floats a row, into `strip`, zero in the columns past `cols`.
// Lets a caller build B as it is read (Conv's im2col) instead of materialising it. p0 and rows
// are multiples of RowGroup(), or run to B's last row (a deep product fills a block of rows at
// a time: PackedSgemm::Multiply).
class StripSource {
 public:
  virtual void Fill(std::int64_t j0, std::int64_t cols, std::int64_t width, std::int64_t p0,
                    std::int64_t rows, float* strip) const = 0;
  virtual std::int64_t RowGroup() const { return 1; }

 protected:
  ~StripSource() = default;
};

// A row-major B [k, n] with leading dimension ldb, read in place.
class RowMajorStrips final : public StripSource {
 public:
  RowMajorStrips(const float* b, std::int64_t k, std::int64_t ldb) : b_(b), k_(k), ldb_(ldb) {}
  void Fill(std::int64_t j0, std::int64_t cols, std::int64_t width, std::int64_t p0,
            std::int64_t rows, float* strip) const override;

 private:
  const float* b_;
  std::int64_t k_, ldb_;
};

// B of a convolution read in place from its zero-padded input, with no im2col: B's row p at
// column q is padded[offsets[p] + q], where q = oh * pitch + ow runs over the padded grid (pitch:
// the padded row's length; a strided convolution's input is split into phase planes first, so
// that each tap reads one at unit stride). Positions with ow >= out_w are computed and dropped;
// the rest are C's column oh * out_w + ow. Every read stays below
// padded + max over p of offsets[p] + out_h * pitch + 32: the caller's buffer must reach that far.
struct PaddedRowsB {
  const float* padded;
  const std::int32_t* offsets;  // [k]
  std::int64_t pitch;
  std::int64_t out_h, out_w;
  // Floats between a row's positions: 1, or 2 for ChannelTiledConv reading a stride-2 window's
  // unpadded input in place (position ow at padded + oh * pitch + 2 ow + offsets[p]).
  std::int64_t step = 1;
};

// C = A * B with A packed once ahead of time (a conv's weight) and B produced strip by strip.
class PackedSgemm {
 public:
  // True when the active kernel path runs the AVX2/FMA (or AVX-512) kernels.
  static bool Available();

  // Packs row-major A [m, k] (leading dimension lda) into this object's panel layout. Allocates
  // only when the size grows.
  void PackA(const float* a, std::int64_t m, std::int64_t k, std::int64_t lda);

  std::int64_t m() const { return m_; }
  std::int64_t k() const { return k_; }

  // C [m, n] (leading dimension ldc) = A * B with `epilogue`, B given by `b` (k rows).
  // `scratch` holds one strip between calls (allocated once). On the AVX-512 path a product
  // deeper than 1024 runs in blocks of k, its partial sums kept in C: the same bits. Requires
  // Available() and a packed A.
  void Multiply(const StripSource& b, std::int64_t n, const Epilogue& epilogue, float* c,
                std::int64_t ldc, std::vector<float>& scratch) const;

  // Whether MultiplyPadded runs on this pack: on the AVX-512 path (the tile's 32 lanes are
  // moved to their output row and stored under masks).
  bool PaddedAvailable() const;
  // C [m, out_h * out_w] (leading dimension ldc) = A * B with `epilogue` (no column bias; the
  // addend in C's layout), B as `b` says. The same sums, in the same order, as Multiply with
  // the im2col strips of the same convolution: the same bits. Requires PaddedAvailable().
  void MultiplyPadded(const PaddedRowsB& b, const Epilogue& epilogue, float* c,
                      std::int64_t ldc) const;

 private:
  void MultiplyBlocked(const StripSource& b, std::int64_t n, const Epilogue& epilogue, float* c,
                       std::int64_t ldc, std::vector<float>& scratch) const;

  std::int64_t m_ = 0;
  std::int64_t k_ = 0;
  bool wide_ = false;          // the AVX-512 tile (8 x 32) instead of the AVX2 one (6 x 16)
  std::vector<float> packed_;  // [ceil(m / rows)][k][rows], rows past m zero
};

// A convolution's product on the AVX-512 path with the output channels across the vector lanes
// (a direct convolution). A register tile is 6 output positions of one row by 64 channels (24
// accumulators; a last group of 48, 32 or 16 channels takes 8, 12 or 12 positions): per tap it
// loads the weight's channels as vectors and broadcasts each position's input, read in place
// from the padded (phase) planes as PaddedRowsB says, so no position past a row's end is
// computed. The raw sums of a band of output rows wait in a scratch buffer, position-major (k in
// blocks of 1024, the sums resumed from there), and are then moved into C's layout with the
// epilogue. Each element is the same k-ordered chain of FMAs as PackedSgemm's (a product is the
// same float whichever operand is broadcast), with the same epilogue steps: the same bits.
class ChannelTiledConv {
 public:
  // Whether this product runs: on the AVX-512 path.
  static bool Available();
  // Packs row-major W [m, k] (leading dimension k): per group of 64 output channels, k rows of
  // that group's channels (16, 32, 48 or 64 lanes for the last group; lanes past m zero).
  void Pack(const float* w, std::int64_t m, std::int64_t k);
  // C [m, out_h * out_w] (leading dimension ldc) = W * B with `epilogue` (no column bias; the
  // addend in C's layout). Reads B only at the output's own positions (none past out_w).
  // `scratch` holds one band's raw sums between calls (allocated once). Requires Available(),
  // a packed W and b.step 1 or 2.
  void Multiply(const PaddedRowsB& b, const Epilogue& epilogue, float* c, std::int64_t ldc,
                std::vector<float>& scratch) const;

 private:
  std::int64_t m_ = 0;
  std::int64_t k_ = 0;
  std::vector<float> packed_;  // per group of 64 channels: [k][its lanes]
};

// C = A * B with B packed once ahead of time (a MatMul's constant weight) and A read in place,
// row-major: no transpose and no packing per call.
class RightPackedSgemm {
 public:
  // Packs row-major B [k, n] (leading dimension ldb) into column strips.
  void PackB(const float* b, std::int64_t k, std::int64_t n, std::int64_t ldb);

  std::int64_t k() const { return k_; }
  std::int64_t n() const { return n_; }

  // C [m, n] (leading dimension ldc) = A [m, k] (row-major, leading dimension lda) * B with
  // `epilogue`. Requires PackedSgemm::Available() and a packed B. Allocates nothing.
  void Multiply(const float* a, std::int64_t m, std::int64_t lda, const Epilogue& epilogue,
                float* c, std::int64_t ldc) const;

 private:
  std::int64_t k_ = 0;
  std::int64_t n_ = 0;
  bool wide_ = false;
  std::vector<float> packed_;  // [ceil(n / width)][k][width], columns past n zero
};

}  // namespace rsim::nn::ops
