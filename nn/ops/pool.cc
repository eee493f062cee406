// Pooling: MaxPool (with dilations, ceil_mode and the optional Indices output), AveragePool
// (count_include_pad), GlobalAveragePool and GlobalMaxPool, on 1 to 3 spatial dimensions.

#include <algorithm>
#include <limits>
#include <type_traits>

#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
#include <immintrin.h>
#endif

#include "nn/kernel_path.h"
#include "nn/ops/common.h"
#include "nn/ops/ops.h"
#include "nn/ops/pool.h"
#include "nn/ops/window.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

// The window attributes of a pooling node, with the kernel_shape it requires.
WindowAttributes ReadPoolAttributes(const NodeInfo& node) {
  WindowAttributes w = ReadWindowAttributes(node.attributes);
  if (w.kernel_shape.empty()) throw Error("attribute 'kernel_shape' is required");
  return w;
}

// The output shape [N, C, out...] of a pooling node over `x`; resolves `w`.
void PoolGeometry(const Tensor& x, const WindowAttributes& attrs, Window& w,
                  std::vector<std::int64_t>& out_shape) {
  if (x.rank() < 3) {
    throw Error("input X has shape " + ShapeString(x.shape()) +
                "; expected rank 3 to 5 ([N, C, D1, ...])");
  }
  ResolveWindow(attrs, std::span<const std::int64_t>(x.shape().data() + 2, x.rank() - 2),
                attrs.kernel_shape, w);
  out_shape.assign({x.dim(0), x.dim(1)});
  for (std::size_t i = 0; i < w.spatial; ++i)
    out_shape.push_back(w.out[kMaxSpatial - w.spatial + i]);
}

// Calls f(o, starts) for every output position o of one plane, with the window's first input
// position per spatial dimension (padding included); the caller walks the taps.
template <typename F>
void ForEachWindow(const Window& w, F&& f) {
  std::int64_t o = 0;
  for (std::int64_t od = 0; od < w.out[0]; ++od) {
    const std::int64_t d0 = od * w.stride[0] - w.pad_begin[0];
    for (std::int64_t oh = 0; oh < w.out[1]; ++oh) {
      const std::int64_t h0 = oh * w.stride[1] - w.pad_begin[1];
      for (std::int64_t ow = 0; ow < w.out[2]; ++ow) {
        const std::int64_t w0 = ow * w.stride[2] - w.pad_begin[2];
        f(o++, std::array<std::int64_t, kMaxSpatial>{d0, h0, w0});
      }
    }
  }
}

// The taps k in [0, kernel) of one dimension whose position start + k * dilation is inside
// [0, size): [k_lo, k_hi).
void TapRange(std::int64_t start, std::int64_t kernel, std::int64_t dilation, std::int64_t size,
              std::int64_t& k_lo, std::int64_t& k_hi) {
  k_lo = start >= 0 ? 0 : (-start + dilation - 1) / dilation;
  k_hi = size - start <= 0 ? 0 : std::min(kernel, (size - start + dilation - 1) / dilation);
  k_hi = std::max(k_hi, k_lo);
}

// MaxPool over one 2-D plane without dilation or indices, the shape CNN stems use (ResNet's 3x3,
// stride 2, pad 1 over 64x240x320 took 136 ms through the general loop). Per output row the
// valid kernel rows are found once; interior columns take every tap with no bounds logic, and
// only the first and last columns clip. The taps are visited in the general loop's order, with
// its rule (the first valid tap, then any larger one: NaN never wins), so the bits are the same.
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
// The interior columns [ow, ow + 16 * chunks) of one output row of a stride-2 float MaxPool on
// AVX-512: 16 outputs per vector, each tap's 16 inputs the even lanes of 31 consecutive floats
// (a masked load: the 32nd may lie past the input). vmaxps(x, best) is `x > best ? x : best`,
// the scalar loop's rule, and the taps come in its order: the same bits.
__attribute__((target("avx512f"))) void MaxPoolRowStride2Avx512(const float* first,
                                                                std::int64_t rows,
                                                                std::int64_t in_w, std::int64_t kw,
                                                                std::int64_t chunks, float* out) {
  const __m512i even = _mm512_setr_epi32(0, 2, 4, 6, 8, 10, 12, 14, 16, 18, 20, 22, 24, 26, 28, 30);
  for (std::int64_t chunk = 0; chunk < chunks; ++chunk, first += 32, out += 16) {
    __m512 best = _mm512_setzero_ps();
    for (std::int64_t r = 0; r < rows; ++r) {
      for (std::int64_t c = 0; c < kw; ++c) {
        const float* tap = first + r * in_w + c;
        const __m512 lo = _mm512_loadu_ps(tap);
        const __m512 hi = _mm512_maskz_loadu_ps(0x7FFF, tap + 16);
        const __m512 x = _mm512_permutex2var_ps(lo, even, hi);
        // (the maskz form with every lane set: GCC 12 warns on plain _mm512_max_ps)
        best = r == 0 && c == 0 ? x : _mm512_maskz_max_ps(0xFFFF, x, best);
      }
    }
    _mm512_storeu_ps(out, best);
  }
}
#endif

// Output rows [oh_begin, oh_end) of one plane; x points at the plane's input row x_row0, and
// no row above it is read (PlaneRowsNeeded), y at the output plane's first row.
template <typename T>
void MaxPool2dRows(const Window& w, const T* x, std::int64_t x_row0, T* y, std::int64_t oh_begin,
                   std::int64_t oh_end) {
  x -= x_row0 * w.in[2];  // rows are addressed from the plane's first row below
  const std::int64_t in_h = w.in[1], in_w = w.in[2], out_w = w.out[2];
  const std::int64_t kh = w.kernel[1], kw = w.kernel[2], sh = w.stride[1], sw = w.stride[2];
  const std::int64_t pad_w = w.pad_begin[2];
  // Output columns whose window lies inside [0, in_w): [col_lo, col_hi).
  std::int64_t col_lo = 0;
  while (col_lo < out_w && col_lo * sw - pad_w < 0) ++col_lo;
  std::int64_t col_hi = col_lo;
  while (col_hi < out_w && col_hi * sw - pad_w + kw <= in_w) ++col_hi;
  for (std::int64_t oh = oh_begin; oh < oh_end; ++oh) {
    const std::int64_t h0 = oh * sh - w.pad_begin[1];
    const std::int64_t r_lo = std::max<std::int64_t>(0, -h0);
    const std::int64_t r_hi = std::min(kh, in_h - h0);
    T* out = y + oh * out_w;
    auto clipped = [&](std::int64_t ow) {
      const std::int64_t w0 = ow * sw - pad_w;
      const std::int64_t c_lo = std::max<std::int64_t>(0, -w0), c_hi = std::min(kw, in_w - w0);
      bool any = false;
      T best = std::numeric_limits<T>::lowest();
      for (std::int64_t r = r_lo; r < r_hi; ++r) {
        const T* row = x + (h0 + r) * in_w + w0;
        for (std::int64_t c = c_lo; c < c_hi; ++c) {
          if (!any || row[c] > best) best = row[c];
          any = true;
        }
      }
      out[ow] = best;
    };
    if (r_lo >= r_hi) {  // a row of windows entirely in padding (ceil_mode)
      for (std::int64_t ow = 0; ow < out_w; ++ow) out[ow] = std::numeric_limits<T>::lowest();
      continue;
    }
    for (std::int64_t ow = 0; ow < col_lo; ++ow) clipped(ow);
    std::int64_t ow_vector_end = col_lo;
#if defined(__x86_64__) && (defined(__GNUC__) || defined(__clang__))
    if constexpr (std::is_same_v<T, float>) {
      if (sw == 2 && ActiveKernelPath() == KernelPath::kAvx512 && col_hi - col_lo >= 16) {
        const std::int64_t chunks = (col_hi - col_lo) / 16;
        const float* first = x + (h0 + r_lo) * in_w - pad_w;
        MaxPoolRowStride2Avx512(first + col_lo * sw, r_hi - r_lo, in_w, kw, chunks, out + col_lo);
        // the last columns as one more chunk ending at col_hi (rewriting a few the same)
        MaxPoolRowStride2Avx512(first + (col_hi - 16) * sw, r_hi - r_lo, in_w, kw, 1,
                                out + col_hi - 16);
        ow_vector_end = col_hi;
      }
    }
#endif
    for (std::int64_t ow = ow_vector_end; ow < col_hi; ++ow) {
      const T* first = x + (h0 + r_lo) * in_w + ow * sw - pad_w;
      T best = first[0];
      for (std::int64_t c = 1; c < kw; ++c) best = first[c] > best ? first[c] : best;
      for (std::int64_t r = r_lo + 1; r < r_hi; ++r) {
        const T* row = first + (r - r_lo) * in_w;
        for (std::int64_t c = 0; c < kw; ++c) best = row[c] > best ? row[c] : best;
      }
      out[ow] = best;
    }
    for (std::int64_t ow = std::max(col_hi, col_lo); ow < out_w; ++ow) clipped(ow);
  }
}

class MaxPoolKernel final : public Kernel {
 public:
  explicit MaxPoolKernel(const NodeInfo& node) : attrs_(ReadPoolAttributes(node)) {
    const std::int64_t order = node.attributes.Int("storage_order", 0);
    if (order != 0 && order != 1) {
      throw Error("attribute 'storage_order' is " + std::to_string(order) + "; expected 0 or 1");
    }
    column_major_ = order == 1;
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    PoolGeometry(x, attrs_, w_, out_shape_);
    const bool want_indices = out.size() > 1;
    VisitDType<float, double, std::uint8_t>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), out_shape_);
      if (want_indices) out[1]->Reset(DType::kInt64, out_shape_);
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      std::int64_t* pi = want_indices ? out[1]->data<std::int64_t>() : nullptr;
      const std::int64_t planes = x.dim(0) * x.dim(1);
      const std::int64_t in_plane = w_.in_size();
      const std::int64_t out_plane = w_.out_size();
      const bool plain_2d =
          w_.spatial == 2 && pi == nullptr && w_.dilation[1] == 1 && w_.dilation[2] == 1;
      for (std::int64_t p = 0; p < planes; ++p) {
        const T* xp = px + p * in_plane;
        if (plain_2d) {
          MaxPool2dRows(w_, xp, 0, py + p * out_plane, 0, w_.out[1]);
          continue;
        }
        ForEachWindow(w_, [&](std::int64_t o, const std::array<std::int64_t, kMaxSpatial>& s) {
          std::array<std::int64_t, kMaxSpatial> lo{}, hi{};
          for (std::size_t d = 0; d < kMaxSpatial; ++d) {
            TapRange(s[d], w_.kernel[d], w_.dilation[d], w_.in[d], lo[d], hi[d]);
          }
          T best = std::numeric_limits<T>::lowest();
          std::int64_t best_at = -1;  // row-major offset in the plane
          for (std::int64_t kd = lo[0]; kd < hi[0]; ++kd) {
            const std::int64_t id = s[0] + kd * w_.dilation[0];
            for (std::int64_t kh = lo[1]; kh < hi[1]; ++kh) {
              const std::int64_t ih = s[1] + kh * w_.dilation[1];
              for (std::int64_t kw = lo[2]; kw < hi[2]; ++kw) {
                const std::int64_t at =
                    (id * w_.in[1] + ih) * w_.in[2] + s[2] + kw * w_.dilation[2];
                // NaN never wins a comparison, as in ONNX Runtime
                if (best_at < 0 || xp[at] > best) {
                  best = xp[at];
                  best_at = at;
                }
              }
            }
          }
          py[p * out_plane + o] = best;
          if (pi != nullptr) pi[p * out_plane + o] = p * in_plane + IndexOf(best_at);
        });
      }
    });
  }

 private:
  // The Indices value of a plane offset: row-major, or with storage_order 1 column-major over
  // the spatial axes (the first one varying fastest).
  std::int64_t IndexOf(std::int64_t at) const {
    if (at < 0) return 0;  // a window entirely in padding (only with ceil_mode)
    if (!column_major_) return at;
    const std::int64_t iw = at % w_.in[2];
    const std::int64_t ih = (at / w_.in[2]) % w_.in[1];
    const std::int64_t id = at / (w_.in[2] * w_.in[1]);
    return id + w_.in[0] * (ih + w_.in[1] * iw);
  }

  WindowAttributes attrs_;
  bool column_major_ = false;
  Window w_;
  std::vector<std::int64_t> out_shape_;
};

class AveragePoolKernel final : public Kernel {
 public:
  explicit AveragePoolKernel(const NodeInfo& node)
      : attrs_(ReadPoolAttributes(node)),
        count_include_pad_(node.attributes.Int("count_include_pad", 0) != 0) {
    if (!attrs_.dilations.empty()) {
      for (std::int64_t d : attrs_.dilations) {
        if (d != 1)
          throw Error("AveragePool before opset 19 has no dilations; got " +
                      ShapeString(attrs_.dilations));
      }
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    PoolGeometry(x, attrs_, w_, out_shape_);
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), out_shape_);
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      const std::int64_t planes = x.dim(0) * x.dim(1);
      const std::int64_t in_plane = w_.in_size();
      const std::int64_t out_plane = w_.out_size();
      for (std::int64_t p = 0; p < planes; ++p) {
        const T* xp = px + p * in_plane;
        ForEachWindow(w_, [&](std::int64_t o, const std::array<std::int64_t, kMaxSpatial>& s) {
          std::array<std::int64_t, kMaxSpatial> lo{}, hi{};
          std::int64_t count = 1;
          for (std::size_t d = 0; d < kMaxSpatial; ++d) {
            TapRange(s[d], w_.kernel[d], 1, w_.in[d], lo[d], hi[d]);
            if (count_include_pad_) {
              // the padded extent counts, but not what a ceil_mode window adds beyond it
              const std::int64_t end = std::min(s[d] + w_.kernel[d], w_.in[d] + w_.pad_end[d]);
              count *= end - s[d];
            } else {
              count *= hi[d] - lo[d];
            }
          }
          T sum = 0;
          for (std::int64_t kd = lo[0]; kd < hi[0]; ++kd) {
            for (std::int64_t kh = lo[1]; kh < hi[1]; ++kh) {
              const T* row = xp + ((s[0] + kd) * w_.in[1] + s[1] + kh) * w_.in[2] + s[2];
              for (std::int64_t kw = lo[2]; kw < hi[2]; ++kw) sum += row[kw];
            }
          }
          py[p * out_plane + o] = count > 0 ? sum / static_cast<T>(count) : T{0};
        });
      }
    });
  }

 private:
  WindowAttributes attrs_;
  bool count_include_pad_;
  Window w_;
  std::vector<std::int64_t> out_shape_;
};

// GlobalAveragePool (kMax false) and GlobalMaxPool: one value per [N, C] plane.
template <bool kMax>
std::unique_ptr<Kernel> GlobalPool() {
  return MakeKernel([shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    if (x.rank() < 2) {
      throw Error("input X has shape " + ShapeString(x.shape()) +
                  "; expected rank >= 2 ([N, C, ...])");
    }
    shape.assign(x.rank(), 1);
    shape[0] = x.dim(0);
    shape[1] = x.dim(1);
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), shape);
      const std::int64_t planes = x.dim(0) * x.dim(1);
      const std::int64_t n = Product(x.shape(), 2, x.rank());
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      for (std::int64_t p = 0; p < planes; ++p) {
        const T* xp = px + p * n;
        if constexpr (kMax) {
          T best = n > 0 ? xp[0] : std::numeric_limits<T>::lowest();
          for (std::int64_t i = 1; i < n; ++i) best = xp[i] > best ? xp[i] : best;
          py[p] = best;
        } else {
          T sum = 0;
          for (std::int64_t i = 0; i < n; ++i) sum += xp[i];
          py[p] = n > 0 ? sum / static_cast<T>(n) : T{0};
        }
      }
    });
  });
}

}  // namespace

WindowAttributes ReadMaxPoolWindow(const NodeInfo& node) {
  const std::int64_t order = node.attributes.Int("storage_order", 0);  // only orders Indices
  if (order != 0 && order != 1) throw Error("attribute 'storage_order' is not 0 or 1");
  WindowAttributes w = ReadPoolAttributes(node);
  if (w.kernel_shape.size() != 2) throw Error("kernel_shape is not 2-D");
  for (std::int64_t d : w.dilations) {
    if (d != 1) throw Error("a dilation is not 1");
  }
  return w;
}

void ResolveMaxPoolWindow(const WindowAttributes& attrs, std::span<const std::int64_t> shape,
                          Window& w, std::vector<std::int64_t>& out_shape) {
  ResolveWindow(attrs, shape.subspan(2), attrs.kernel_shape, w);
  out_shape.assign({shape[0], shape[1]});
  for (std::size_t i = 0; i < w.spatial; ++i)
    out_shape.push_back(w.out[kMaxSpatial - w.spatial + i]);
}

std::array<std::int64_t, 2> MaxPoolRowsNeeded(const Window& w, std::int64_t oh) {
  const std::int64_t h0 = oh * w.stride[1] - w.pad_begin[1];
  const std::int64_t first = std::clamp<std::int64_t>(h0, 0, w.in[1]);
  return {first, std::clamp<std::int64_t>(h0 + w.kernel[1], first, w.in[1])};
}

void MaxPoolPlaneRows(const Window& w, const float* x, std::int64_t x_row0, float* y,
                      std::int64_t oh_begin, std::int64_t oh_end) {
  MaxPool2dRows(w, x, x_row0, y, oh_begin, oh_end);
}

std::unique_ptr<Kernel> CreateMaxPool(const NodeInfo& node) {
  return std::make_unique<MaxPoolKernel>(node);
}
std::unique_ptr<Kernel> CreateAveragePool(const NodeInfo& node) {
  return std::make_unique<AveragePoolKernel>(node);
}
std::unique_ptr<Kernel> CreateGlobalAveragePool(const NodeInfo&) { return GlobalPool<false>(); }
std::unique_ptr<Kernel> CreateGlobalMaxPool(const NodeInfo&) { return GlobalPool<true>(); }

}  // namespace rsim::nn::ops
