#pragma once

// Helpers shared by the kernels in nn/ops/: type lists, numpy broadcasting, strided loops.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/kernel.h"
#include "nn/tensor.h"

// Element types for VisitDType<...>.
#define RSIM_NN_FLOATS float, double
#define RSIM_NN_NUMERIC float, double, std::int32_t, std::int64_t, std::uint8_t
#define RSIM_NN_SIGNED float, double, std::int32_t, std::int64_t
#define RSIM_NN_ALL RSIM_NN_NUMERIC, bool
#define RSIM_NN_INDEX std::int32_t, std::int64_t

namespace rsim::nn::ops {

// The highest rank the broadcasting loops handle.
inline constexpr std::size_t kMaxRank = 8;

// Numpy (multidirectional) broadcasting of `shapes` into `out`. Throws rsim::Error naming the
// shapes if they are incompatible or the result's rank exceeds kMaxRank.
void BroadcastShapes(std::span<const std::span<const std::int64_t>> shapes,
                     std::vector<std::int64_t>& out);
void BroadcastShapes(std::span<const std::int64_t> a, std::span<const std::int64_t> b,
                     std::vector<std::int64_t>& out);

// Contiguous row-major strides of `shape` (elements).
std::array<std::int64_t, kMaxRank> Strides(std::span<const std::int64_t> shape);

// Iterates over an output of shape `out` while N inputs, each broadcast to it, are read: calls
// f(out_index, offsets) with each input's element offset. Adjacent dimensions are merged where
// possible, so a [B, T, D] + [D] add runs as a [B*T, D] loop.
template <std::size_t N>
class BroadcastLoop {
 public:
  // `inputs[k]` must broadcast to `out` (checked by BroadcastShapes first); rank <= kMaxRank.
  BroadcastLoop(std::span<const std::int64_t> out,
                const std::array<std::span<const std::int64_t>, N>& inputs);

  // Like Run, a whole innermost row at a time: f(out_index, offsets, length, steps), where input
  // k's elements of the row are at offsets[k] + j * steps[k] for j < length. A kernel can then
  // write the loops of steps 1 and 0 (the usual ones) so that the compiler vectorises them.
  template <typename F>
  void RunRows(F&& f) const {
    if (total_ == 0) return;
    if (rank_ == 0) {
      f(std::int64_t{0}, std::array<std::int64_t, N>{}, std::int64_t{1},
        std::array<std::int64_t, N>{});
      return;
    }
    std::array<std::int64_t, kMaxRank> counter{};
    std::array<std::int64_t, N> base{};
    const std::size_t last = rank_ - 1;
    std::array<std::int64_t, N> steps{};
    for (std::size_t k = 0; k < N; ++k) steps[k] = strides_[k][last];
    for (std::int64_t o = 0;; o += dims_[last]) {
      f(o, base, dims_[last], steps);
      std::size_t d = last;
      while (true) {
        if (d == 0) return;
        --d;
        ++counter[d];
        for (std::size_t k = 0; k < N; ++k) base[k] += strides_[k][d];
        if (counter[d] < dims_[d]) break;
        for (std::size_t k = 0; k < N; ++k) base[k] -= strides_[k][d] * dims_[d];
        counter[d] = 0;
      }
    }
  }

  // f(out_index, offsets) for every element, in row-major order.
  template <typename F>
  void Run(F&& f) const {
    RunRows([&](std::int64_t o, const std::array<std::int64_t, N>& base, std::int64_t length,
                const std::array<std::int64_t, N>& steps) {
      std::array<std::int64_t, N> off = base;
      for (std::int64_t j = 0; j < length; ++j) {
        f(o + j, off);
        for (std::size_t k = 0; k < N; ++k) off[k] += steps[k];
      }
    });
  }

 private:
  std::size_t rank_ = 0;
  std::int64_t total_ = 1;
  std::array<std::int64_t, kMaxRank> dims_{};
  std::array<std::array<std::int64_t, kMaxRank>, N> strides_{};
};

template <std::size_t N>
BroadcastLoop<N>::BroadcastLoop(std::span<const std::int64_t> out,
                                const std::array<std::span<const std::int64_t>, N>& inputs) {
  const std::size_t rank = out.size();
  for (std::int64_t d : out) total_ *= d;
  // per-input strides aligned to the output's trailing dimensions; 0 where broadcast
  std::array<std::array<std::int64_t, kMaxRank>, N> strides{};
  for (std::size_t k = 0; k < N; ++k) {
    const std::span<const std::int64_t> in = inputs[k];
    std::int64_t stride = 1;
    for (std::size_t i = 0; i < in.size(); ++i) {
      const std::size_t d_in = in.size() - 1 - i;
      const std::size_t d_out = rank - 1 - i;
      strides[k][d_out] = in[d_in] == 1 ? 0 : stride;
      stride *= in[d_in];
    }
  }
  // merge dimension d into d+1 when every input's strides allow it
  for (std::size_t d = 0; d < rank; ++d) {
    if (out[d] == 1) continue;  // a size-1 dimension contributes nothing
    if (rank_ > 0) {
      const std::size_t p = rank_ - 1;
      bool mergeable = true;
      for (std::size_t k = 0; k < N; ++k) {
        if (strides_[k][p] != strides[k][d] * out[d]) mergeable = false;
      }
      if (mergeable) {
        dims_[p] *= out[d];
        for (std::size_t k = 0; k < N; ++k) strides_[k][p] = strides[k][d];
        continue;
      }
    }
    dims_[rank_] = out[d];
    for (std::size_t k = 0; k < N; ++k) strides_[k][rank_] = strides[k][d];
    ++rank_;
  }
}

// The product of shape[begin, end).
std::int64_t Product(std::span<const std::int64_t> shape, std::size_t begin, std::size_t end);

// Reads an optional scalar or 1-element input as T (e.g. Clip's min); `fallback` when absent.
// Throws rsim::Error if it holds more than one element or has another dtype.
template <typename T>
T ScalarInput(std::span<const Tensor* const> inputs, std::size_t i, T fallback) {
  if (i >= inputs.size() || inputs[i] == nullptr) return fallback;
  const Tensor& t = *inputs[i];
  if (t.size() != 1) {
    throw Error("input " + std::to_string(i) + " must hold one value; got shape " +
                ShapeString(t.shape()));
  }
  return t.data<T>()[0];
}

// The int64 values of an int32/int64 input (axes, shapes, repeats). Throws rsim::Error for
// another dtype.
void IndexValues(const Tensor& t, std::string_view what, std::vector<std::int64_t>& out);

// Converts x to T. Float to integer conversions saturate at T's range and send NaN to 0 (ONNX
// leaves them undefined; C++ would too).
template <typename T, typename S>
T SafeCast(S x);

}  // namespace rsim::nn::ops

#include "nn/ops/common_inl.h"
