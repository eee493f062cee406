// Conv and ConvTranspose on 1 to 3 spatial dimensions, with groups (depthwise included),
// strides, dilations, pads and auto_pad. Float32 Conv on an AVX2 CPU is one packed sgemm per
// image and group, its im2col matrix built strip by strip as the product reads it, bias and an
// absorbed Relu applied as it stores; otherwise Conv is im2col followed by one Eigen GEMM.
// ConvTranspose is a GEMM followed by col2im. Buffers live in the kernel, so a call with
// unchanged shapes allocates nothing.

#include <Eigen/Core>
#include <algorithm>
#include <cstring>
#include <utility>

#include "nn/kernel_path.h"
#include "nn/ops/common.h"
#include "nn/ops/ops.h"
#include "nn/ops/pool.h"
#include "nn/ops/sgemm.h"
#include "nn/ops/vector_math.h"
#include "nn/ops/window.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstMatrixMap = Eigen::Map<const RowMatrix<T>>;
template <typename T>
using MatrixMap = Eigen::Map<RowMatrix<T>>;
template <typename T>
using ConstVectorMap = Eigen::Map<const Eigen::Matrix<T, Eigen::Dynamic, 1>>;

// The first output index o in [0, n) with o * s + offset >= 0, and the end of those with
// o * s + offset < size: the outputs whose tap lands inside the input.
void ValidRange(std::int64_t offset, std::int64_t s, std::int64_t size, std::int64_t n,
                std::int64_t& lo, std::int64_t& hi) {
  lo = offset >= 0 ? 0 : (-offset + s - 1) / s;
  hi = size - offset <= 0 ? 0 : (size - offset + s - 1) / s;
  lo = std::min(lo, n);
  hi = std::clamp(hi, lo, n);
}

// Writes the im2col matrix of one group's `channels` input planes `x` into `col`:
// row (c, kd, kh, kw), column (od, oh, ow) holds the input value that tap reads, 0 in padding.
template <typename T>
void Im2Col(const T* x, std::int64_t channels, const Window& w, T* col) {
  const std::int64_t plane = w.in_size();
  const std::int64_t ow_n = w.out[2];
  for (std::int64_t c = 0; c < channels; ++c) {
    const T* xc = x + c * plane;
    for (std::int64_t kd = 0; kd < w.kernel[0]; ++kd) {
      for (std::int64_t kh = 0; kh < w.kernel[1]; ++kh) {
        for (std::int64_t kw = 0; kw < w.kernel[2]; ++kw) {
          const std::int64_t iw0 = kw * w.dilation[2] - w.pad_begin[2];
          std::int64_t lo = 0, hi = 0;
          ValidRange(iw0, w.stride[2], w.in[2], ow_n, lo, hi);
          for (std::int64_t od = 0; od < w.out[0]; ++od) {
            const std::int64_t id = od * w.stride[0] - w.pad_begin[0] + kd * w.dilation[0];
            for (std::int64_t oh = 0; oh < w.out[1]; ++oh, col += ow_n) {
              const std::int64_t ih = oh * w.stride[1] - w.pad_begin[1] + kh * w.dilation[1];
              if (id < 0 || id >= w.in[0] || ih < 0 || ih >= w.in[1]) {
                std::fill(col, col + ow_n, T{0});
                continue;
              }
              const T* row = xc + (id * w.in[1] + ih) * w.in[2] + iw0;
              std::fill(col, col + lo, T{0});
              if (w.stride[2] == 1) {
                std::copy(row + lo, row + hi, col + lo);
              } else {
                for (std::int64_t ow = lo; ow < hi; ++ow) col[ow] = row[ow * w.stride[2]];
              }
              std::fill(col + hi, col + ow_n, T{0});
            }
          }
        }
      }
    }
  }
}

// Where one kernel column kw reads along the input row: input column ow * stride + offset, inside
// the row for the outputs ow in [lo, hi).
struct TapRange {
  std::int64_t offset, lo, hi;
};

// The tap ranges of every kernel column of `w` (the divisions once per call, not per strip).
void ResolveTaps(const Window& w, std::vector<TapRange>& taps) {
  taps.resize(static_cast<std::size_t>(w.kernel[2]));
  for (std::int64_t kw = 0; kw < w.kernel[2]; ++kw) {
    TapRange& t = taps[static_cast<std::size_t>(kw)];
    t.offset = kw * w.dilation[2] - w.pad_begin[2];
    ValidRange(t.offset, w.stride[2], w.in[2], w.out[2], t.lo, t.hi);
  }
}

// Im2Col's matrix for the sgemm, built strip by strip as the product reads it, so the whole
// matrix (75 x 3072 floats for act-aloha's stem) is never written out and read back; stride-2
// rows are gathered eight at a time (CopyEveryOther). Together that took the stem's im2col from
// longer than its product to a fraction of it.
class Im2ColStrips final : public StripSource {
 public:
  Im2ColStrips(const float* x, const Window& w, const std::vector<TapRange>& taps)
      : x_(x), w_(w), taps_(taps) {}

  // One row per (channel, tap): a block of rows is whole channels.
  std::int64_t RowGroup() const override { return w_.kernel_size(); }

  void Fill(std::int64_t j0, std::int64_t cols, std::int64_t width, std::int64_t p0,
            std::int64_t rows, float* strip) const override {
    const Window& w = w_;
    const std::int64_t ow_n = w.out[2];
    const std::int64_t out_hw = w.out[1] * ow_n;
    const std::int64_t plane = w.in_size();
    const std::int64_t stride = w.stride[2];
    // the strip's columns, one output row segment (od, oh, ow0 .. ow0 + len) at a time
    for (std::int64_t j = j0; j < j0 + cols;) {
      const std::int64_t od = j / out_hw;
      const std::int64_t oh = j % out_hw / ow_n;
      const std::int64_t ow0 = j % ow_n;
      const std::int64_t len = std::min(ow_n - ow0, j0 + cols - j);
      float* dst = strip + (j - j0);
      const std::int64_t c0 = p0 / w.kernel_size(), c1 = (p0 + rows) / w.kernel_size();
      for (std::int64_t c = c0; c < c1; ++c) {
        const float* xc = x_ + c * plane;
        for (std::int64_t kd = 0; kd < w.kernel[0]; ++kd) {
          const std::int64_t id = od * w.stride[0] - w.pad_begin[0] + kd * w.dilation[0];
          for (std::int64_t kh = 0; kh < w.kernel[1]; ++kh) {
            const std::int64_t ih = oh * w.stride[1] - w.pad_begin[1] + kh * w.dilation[1];
            if (id < 0 || id >= w.in[0] || ih < 0 || ih >= w.in[1]) {
              for (std::int64_t kw = 0; kw < w.kernel[2]; ++kw, dst += width) {
                std::fill(dst, dst + len, 0.0f);
              }
              continue;
            }
            const float* row = xc + (id * w.in[1] + ih) * w.in[2];
            for (const TapRange& tap : taps_) {
              const std::int64_t lo = std::clamp(tap.lo, ow0, ow0 + len);
              const std::int64_t hi = std::clamp(tap.hi, lo, ow0 + len);
              const float* src = row + tap.offset + lo * stride;
              std::fill(dst, dst + (lo - ow0), 0.0f);
              if (stride == 1) {
                std::copy(src, src + (hi - lo), dst + (lo - ow0));
              } else if (stride == 2) {
                CopyEveryOther(src, dst + (lo - ow0), hi - lo);
              } else {
                for (std::int64_t o = 0; o < hi - lo; ++o) dst[lo - ow0 + o] = src[o * stride];
              }
              std::fill(dst + (hi - ow0), dst + len, 0.0f);
              dst += width;
            }
          }
        }
      }
      j += len;
    }
    if (cols < width) {
      for (std::int64_t p = 0; p < rows; ++p) {
        std::fill(strip + p * width + cols, strip + (p + 1) * width, 0.0f);
      }
    }
  }

 private:
  const float* x_;
  const Window& w_;
  const std::vector<TapRange>& taps_;
};

// The inverse scatter of Im2Col: adds each column entry to the output position its tap
// reaches, for ConvTranspose (rows (m, kd, kh, kw), columns the input positions (id, ih, iw)).
template <typename T>
void Col2Im(const T* col, std::int64_t channels, const Window& w, T* y) {
  // here `w.in` is ConvTranspose's input and `w.out` its output
  const std::int64_t plane = w.out_size();
  const std::int64_t iw_n = w.in[2];
  for (std::int64_t c = 0; c < channels; ++c) {
    T* yc = y + c * plane;
    for (std::int64_t kd = 0; kd < w.kernel[0]; ++kd) {
      for (std::int64_t kh = 0; kh < w.kernel[1]; ++kh) {
        for (std::int64_t kw = 0; kw < w.kernel[2]; ++kw) {
          const std::int64_t ow0 = kw * w.dilation[2] - w.pad_begin[2];
          std::int64_t lo = 0, hi = 0;
          ValidRange(ow0, w.stride[2], w.out[2], iw_n, lo, hi);
          for (std::int64_t id = 0; id < w.in[0]; ++id) {
            const std::int64_t od = id * w.stride[0] - w.pad_begin[0] + kd * w.dilation[0];
            for (std::int64_t ih = 0; ih < w.in[1]; ++ih, col += iw_n) {
              const std::int64_t oh = ih * w.stride[1] - w.pad_begin[1] + kh * w.dilation[1];
              if (od < 0 || od >= w.out[0] || oh < 0 || oh >= w.out[1]) continue;
              T* row = yc + (od * w.out[1] + oh) * w.out[2] + ow0;
              for (std::int64_t iw = lo; iw < hi; ++iw) row[iw * w.stride[2]] += col[iw];
            }
          }
        }
      }
    }
  }
}

// Checks the weight and bias of a Conv or ConvTranspose node: rank >= 3, kernel_shape (when
// given) equal to the weight's spatial dims, the weight's group dimension divisible by group,
// and a bias of length `out_channels`. `group_axis` is the weight axis split into groups (0 for
// Conv's M, 0 for ConvTranspose's C).
void CheckWeight(const Tensor& weight, const Tensor* bias, const WindowAttributes& window,
                 std::int64_t group, bool transpose) {
  if (weight.rank() < 3) {
    throw Error("weight W has shape " + ShapeString(weight.shape()) + "; expected rank 3 to 5 ([" +
                (transpose ? "C, M/group" : "M, C/group") + ", k1, ...])");
  }
  const std::span<const std::int64_t> kernel(weight.shape().data() + 2, weight.rank() - 2);
  if (!window.kernel_shape.empty() &&
      !std::equal(kernel.begin(), kernel.end(), window.kernel_shape.begin(),
                  window.kernel_shape.end())) {
    throw Error("attribute 'kernel_shape' " + ShapeString(window.kernel_shape) +
                " does not match the spatial dimensions " + ShapeString(kernel) + " of weight W " +
                ShapeString(weight.shape()));
  }
  if (weight.dim(0) % group != 0) {
    throw Error(std::string("weight W ") + ShapeString(weight.shape()) + " has " +
                std::to_string(weight.dim(0)) + (transpose ? " input" : " output") +
                " channels, not divisible by group " + std::to_string(group));
  }
  const std::int64_t out_channels = transpose ? weight.dim(1) * group : weight.dim(0);
  if (bias != nullptr && (bias->rank() != 1 || bias->dim(0) != out_channels)) {
    throw Error("bias B has shape " + ShapeString(bias->shape()) + "; expected [" +
                std::to_string(out_channels) + "] (one per output channel)");
  }
}

std::int64_t ReadGroup(const NodeInfo& node) {
  const std::int64_t group = node.attributes.Int("group", 1);
  if (group < 1) {
    throw Error("attribute 'group' is " + std::to_string(group) + "; expected >= 1");
  }
  return group;
}

// The per-channel values of `t` for an output of rank `rank` with `channels` channels on axis 1,
// or empty when `t` is not a float32 per-channel constant ([C, 1, 1], [1, C, 1, 1], a scalar...)
// that leaves the output's shape as it is.
std::vector<float> PerChannel(const Tensor* t, std::size_t rank, std::int64_t channels) {
  if (t == nullptr || t->dtype() != DType::kFloat32 || t->rank() > rank) return {};
  std::int64_t per_channel = 1;
  for (std::size_t d = 0; d < t->rank(); ++d) {
    const std::size_t axis = rank - t->rank() + d;
    if (axis == 1 && t->dim(d) == channels) {
      per_channel = channels;
    } else if (t->dim(d) != 1) {
      return {};
    }
  }
  std::vector<float> values(static_cast<std::size_t>(channels));
  for (std::int64_t i = 0; i < channels; ++i) {
    values[static_cast<std::size_t>(i)] = t->data<float>()[per_channel == 1 ? 0 : i];
  }
  return values;
}

// Outputs with fewer positions than the AVX-512 tile's 32 columns take ComputeNarrow there.
constexpr std::int64_t kNarrowColumns = 32;

// Columns [offset, offset + n) of another strip source, as columns [0, n): a band of a
// convolution's output rows (ConvKernel::ComputePooled).
class ColumnsFrom final : public StripSource {
 public:
  ColumnsFrom(const StripSource& b, std::int64_t offset) : b_(b), offset_(offset) {}
  void Fill(std::int64_t j0, std::int64_t cols, std::int64_t width, std::int64_t p0,
            std::int64_t rows, float* strip) const override {
    b_.Fill(j0 + offset_, cols, width, p0, rows, strip);
  }
  std::int64_t RowGroup() const override { return b_.RowGroup(); }

 private:
  const StripSource& b_;
  std::int64_t offset_;
};

class ConvKernel final : public Kernel {
 public:
  explicit ConvKernel(const NodeInfo& node)
      : window_(ReadWindowAttributes(node.attributes)),
        group_(ReadGroup(node)),
        own_inputs_(node.inputs.size()) {
    if (!node.HasInput(1)) throw Error("required input 1 (weight W) is missing");
    const Tensor* weight = node.constant_inputs[1];
    if (weight != nullptr) {
      CheckWeight(*weight, node.HasInput(2) ? node.constant_inputs[2] : nullptr, window_, group_,
                  false);
      if (weight->dtype() == DType::kFloat32 && PackedSgemm::Available()) {
        PackWeight(weight->data<float>(), weight->dim(0), weight->size() / weight->dim(0));
        packed_at_load_ = true;
        out_rank_ = weight->rank();
        out_channels_ = weight->dim(0);
      }
    }
  }

  // What follows the convolution and the product can apply as it stores its output (float32 on
  // the sgemm only), in the epilogue's order: a per-channel constant Mul, then a per-channel
  // constant Add (a frozen batch norm that was not folded into the weights), then an Add of a
  // value computed earlier (a residual), then a Relu; and last, without a residual, a 2-D
  // MaxPool (RunPooled).
  bool Absorb(const NodeInfo& next, std::size_t input) override {
    if (!packed_at_load_ || pool_) return false;
    if (next.op == "MaxPool") {  // the last step: RunPooled
      if (out_rank_ != 4 || residual_) return false;
      pool_attrs_ = ReadMaxPoolWindow(next);
      return pool_ = true;
    }
    if (relu_) return false;
    if (next.op == "Relu") return relu_ = true;
    if ((next.op != "Mul" && next.op != "Add") || next.inputs.size() != 2 || residual_) {
      return false;
    }
    const Tensor* other = next.constant_inputs[1 - input];
    if (next.op == "Add" && other == nullptr) {  // an earlier step's value: read at Run
      residual_ = true;
      residual_first_ = input == 1;
      return true;
    }
    std::vector<float> values = PerChannel(other, out_rank_, out_channels_);
    if (values.empty()) return false;
    if (next.op == "Mul" && scale_.empty() && shift_.empty()) {
      scale_ = std::move(values);
      return true;
    }
    if (next.op == "Add" && shift_.empty()) {
      shift_ = std::move(values);
      return true;
    }
    return false;
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    const Tensor& weight = RequireInput(in, 1);
    const Tensor* bias = own_inputs_ > 2 ? in[2] : nullptr;
    CheckWeight(weight, bias, window_, group_, false);
    if (x.rank() != weight.rank()) {
      throw Error("input X " + ShapeString(x.shape()) + " and weight W " +
                  ShapeString(weight.shape()) + " differ in rank; expected the same rank");
    }
    const std::int64_t n = x.dim(0);
    const std::int64_t c = x.dim(1);
    const std::int64_t m = weight.dim(0);
    const std::int64_t cg = weight.dim(1);  // input channels per group
    if (c != cg * group_) {
      throw Error("input X " + ShapeString(x.shape()) + " has " + std::to_string(c) +
                  " channels; weight W " + ShapeString(weight.shape()) + " with group " +
                  std::to_string(group_) + " expects " + std::to_string(cg * group_));
    }
    const std::span<const std::int64_t> spatial(x.shape().data() + 2, x.rank() - 2);
    const std::span<const std::int64_t> kernel(weight.shape().data() + 2, weight.rank() - 2);
    ResolveWindow(window_, spatial, kernel, w_);
    out_shape_.assign({n, m});
    for (std::size_t i = 0; i < w_.spatial; ++i)
      out_shape_.push_back(w_.out[kMaxSpatial - w_.spatial + i]);
    if (pool_) {
      RunPooled(x, weight, bias, n, cg, m, *out[0]);
      return;
    }
    if (residual_) {
      RunWithResidual(x, weight, bias, RequireInput(in, own_inputs_), n, cg, m, *out[0]);
      return;
    }
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      if (weight.dtype() != x.dtype() || (bias != nullptr && bias->dtype() != x.dtype())) {
        throw Error("input X is " + std::string(DTypeName(x.dtype())) + " but W or B is not");
      }
      out[0]->Reset(x.dtype(), out_shape_);
      Compute<T>(x.data<T>(), weight.data<T>(), bias == nullptr ? nullptr : bias->data<T>(), n, cg,
                 m, out[0]->data<T>());
    });
  }

 private:
  // With an absorbed residual Add: an addend of the output's shape is added as the product
  // stores; any other (one the Add broadcasts) after it, as the Add op would, Relu last.
  void RunWithResidual(const Tensor& x, const Tensor& weight, const Tensor* bias,
                       const Tensor& addend, std::int64_t n, std::int64_t cg, std::int64_t m,
                       Tensor& y) {
    if (x.dtype() != DType::kFloat32 || weight.dtype() != DType::kFloat32 ||
        addend.dtype() != DType::kFloat32 || (bias != nullptr && bias->dtype() != x.dtype())) {
      throw Error("input X is " + std::string(DTypeName(x.dtype())) + ", the residual " +
                  std::string(DTypeName(addend.dtype())) + "; expected float32 throughout");
    }
    const float* b = bias == nullptr ? nullptr : bias->data<float>();
    if (std::equal(out_shape_.begin(), out_shape_.end(), addend.shape().begin(),
                   addend.shape().end())) {
      y.Reset(DType::kFloat32, out_shape_);
      Compute<float>(x.data<float>(), weight.data<float>(), b, n, cg, m, y.data<float>(),
                     addend.data<float>());
      return;
    }
    BroadcastShapes(out_shape_, addend.shape(), sum_shape_);
    const bool relu = std::exchange(relu_, false);  // Relu comes after the Add
    conv_out_.Reset(DType::kFloat32, out_shape_);
    Compute<float>(x.data<float>(), weight.data<float>(), b, n, cg, m, conv_out_.data<float>());
    relu_ = relu;
    y.Reset(DType::kFloat32, sum_shape_);
    const float* v = conv_out_.data<float>();
    const float* a = addend.data<float>();
    float* out = y.data<float>();
    BroadcastLoop<2>(sum_shape_, {std::span<const std::int64_t>(out_shape_), addend.shape()})
        .Run([&](std::int64_t o, const std::array<std::int64_t, 2>& off) {
          const float sum = residual_first_ ? a[off[1]] + v[off[0]] : v[off[0]] + a[off[1]];
          out[o] = relu && sum < 0.0f ? 0.0f : sum;
        });
  }

  // With an absorbed MaxPool: y = the pool of the convolution and the steps absorbed before it.
  void RunPooled(const Tensor& x, const Tensor& weight, const Tensor* bias, std::int64_t n,
                 std::int64_t cg, std::int64_t m, Tensor& y) {
    if (x.dtype() != DType::kFloat32 || weight.dtype() != DType::kFloat32 ||
        (bias != nullptr && bias->dtype() != x.dtype())) {
      throw Error("input X is " + std::string(DTypeName(x.dtype())) +
                  " and a MaxPool is absorbed; expected float32 throughout");
    }
    ResolveMaxPoolWindow(pool_attrs_, out_shape_, pool_w_, pool_shape_);
    y.Reset(DType::kFloat32, pool_shape_);
    ComputePooled(x.data<float>(), weight.data<float>(),
                  bias == nullptr ? nullptr : bias->data<float>(), n, cg, m, y.data<float>());
  }

  // ComputePooled's band: the rows one pooled row reads plus a stride, and at least this many
  // bytes of a group's channels (with the channel tiles' scratch, it stays in L2).
  static constexpr std::int64_t kPoolBandBytes = 256 * 1024;

  // y = the absorbed MaxPool of the convolution. On the packed path the convolution's rows are
  // computed a band at a time into band_ (a few rows of each of a group's channels, the rows the
  // next pooled row reads moved to its front) and pooled while they are in cache: lerobot's stem
  // wrote 20 MB that the MaxPool then read back from memory (4 ms of its ResNet's 135 on a busy
  // host, against under 1 in cache). Otherwise the whole convolution, then the pool. The same
  // values either way, so the bits of the two ops apart.
  void ComputePooled(const float* x, const float* weight, const float* bias, std::int64_t n,
                     std::int64_t cg, std::int64_t m, float* y) {
    const std::int64_t mg = m / group_;
    const std::int64_t rows = cg * w_.kernel_size();
    const std::int64_t cols = w_.out_size();
    const std::int64_t out_h = w_.out[1], out_w = w_.out[2];
    const std::int64_t pooled_h = pool_w_.out[1], pooled_plane = pool_w_.out_size();
    const bool pointwise = Pointwise();
    if (!PackedSgemm::Available() || out_w == 0 ||
        (cols < kNarrowColumns && ActiveKernelPath() == KernelPath::kAvx512)) {
      pool_input_.Reset(DType::kFloat32, out_shape_);
      Compute<float>(x, weight, bias, n, cg, m, pool_input_.data<float>());
      for (std::int64_t p = 0; p < n * m; ++p) {
        MaxPoolPlaneRows(pool_w_, pool_input_.data<float>() + p * cols, 0, y + p * pooled_plane, 0,
                         pooled_h);
      }
      return;
    }
    const Product product = PreparePacked(weight, m, rows, cg, pointwise);
    const std::int64_t band_rows =
        std::max(pool_w_.kernel[1] + pool_w_.stride[1],
                 kPoolBandBytes / std::max<std::int64_t>(1, mg * out_w * 4));
    const std::int64_t ldc = band_rows * out_w;  // a channel's rows in band_
    band_.resize(static_cast<std::size_t>(mg * ldc));
    for (std::int64_t b = 0; b < n; ++b) {
      for (std::int64_t g = 0; g < group_; ++g) {
        const float* xg = x + (b * group_ + g) * cg * w_.in_size();
        Epilogue epilogue = GroupEpilogue(bias, g, mg);
        if (ReadsPadded(product)) FillPadded(xg, cg);
        float* yg = y + (b * m + g * mg) * pooled_plane;
        // band_ holds the convolution's rows [base, done); rows [0, pooled) are pooled
        std::int64_t base = 0, done = 0, pooled = 0;
        while (pooled < pooled_h) {
          const std::int64_t until = std::min(out_h, base + band_rows);
          if (until > done) {
            MultiplyColumns(product, g, xg, done * out_w, (until - done) * out_w, epilogue,
                            band_.data() + (done - base) * out_w, ldc, pointwise, rows, cols);
            done = until;
          }
          std::int64_t end = pooled;
          while (end < pooled_h && MaxPoolRowsNeeded(pool_w_, end)[1] <= done) ++end;
          if (end == pooled && done == out_h) {  // cannot happen: each row is within out_h
            throw Error("internal: a pooled row reads past the convolution's rows");
          }
          for (std::int64_t i = 0; i < mg; ++i) {
            MaxPoolPlaneRows(pool_w_, band_.data() + i * ldc, base, yg + i * pooled_plane, pooled,
                             end);
          }
          pooled = end;
          if (pooled == pooled_h) break;
          // the next pooled row reads fewer rows than the band holds, so each turn computes more
          const std::int64_t keep = std::clamp(MaxPoolRowsNeeded(pool_w_, pooled)[0], base, done);
          for (std::int64_t i = 0; i < mg; ++i) {
            float* channel = band_.data() + i * ldc;
            std::copy(channel + (keep - base) * out_w, channel + (done - base) * out_w, channel);
          }
          base = keep;
        }
      }
    }
  }

  // Packs each group's [m / group, rows] block of the weight for ChannelTiledConv.
  void PackChannels(const float* weight, std::int64_t m, std::int64_t rows) {
    const std::int64_t mg = m / group_;
    channel_packs_.resize(static_cast<std::size_t>(group_));
    for (std::int64_t g = 0; g < group_; ++g) {
      channel_packs_[static_cast<std::size_t>(g)].Pack(weight + g * mg * rows, mg, rows);
    }
  }

  // Packs each group's [m / group, rows] block of the weight for PackedSgemm.
  void PackWeight(const float* weight, std::int64_t m, std::int64_t rows) {
    const std::int64_t mg = m / group_;
    packs_.resize(static_cast<std::size_t>(group_));
    for (std::int64_t g = 0; g < group_; ++g) {
      packs_[static_cast<std::size_t>(g)].PackA(weight + g * mg * rows, mg, rows, rows);
    }
  }

  // The product of a float32 call on the packed path, for this call's window:
  // - kPaddedRows and kChannelTiles read B from zero-padded copies of the input (PaddedRowsB), a
  //   window over at most two dimensions on the AVX-512 path, instead of building im2col strips:
  //   at 480x640, lerobot's ResNet-18 spent a sixth of layer 1's time there. A strided window
  //   reads its input's phase planes (PreparePadded): a stride-2 convolution over a small
  //   output, as act-aloha's stem and head have, spent more time gathering strips than
  //   multiplying. A strided 1x1 window does not (its B rows, one per input channel, are as many
  //   streams through memory: 10 % slower on lerobot's downsampling convolutions than strips).
  // - kPaddedRows, for fewer than 32 channels, computes the padded grid's extra columns and
  //   drops them: taken while that is at most 5 % more tiles.
  // - kChannelTiles (ChannelTiledConv: the output channels across the vector, no extra columns)
  //   for 32 channels or more, and wherever the padded grid is wider than that. Against padded
  //   rows, paired in one process on this project's EPYC VM: ResNet's layers 3 and 4 (rows of 40
  //   and 20, where the padded grid is 5 to 10 % wider) 9 to 24 % faster, lerobot's 7x7 stem 6 %;
  //   layers 1 and 2 within 2 % on a quiet host and faster on a busy one (its memory shared with
  //   neighbours), where the whole ResNet-18 ran 1 to 6 % faster and lerobot's ACT at 240x320
  //   12 %. Act-aloha's 16-channel stem, one vector of channels a tile, ran 25 % slower than on
  //   padded rows: it keeps them.
  // - kInPlaceTiles: the channel tiles reading an unpadded window's input where it is, at a
  //   column step of 1 or 2, with no copy at all; for 32 channels or more but not for a 1x1
  //   unit-stride window (one 512-channel input projection ran 2 % faster on its strips, a
  //   64-channel one 7 % slower). ResNet's strided 1x1 downsampling convolutions ran 1.18, 1.09
  //   and 1.17 times as long on their strips, paired in one process (layers 2, 3 and 4); those
  //   strips are why a strided 1x1 window takes no phase planes.
  enum class Product { kStrips, kPaddedRows, kChannelTiles, kInPlaceTiles };
  static bool ReadsPadded(Product product) {
    return product == Product::kPaddedRows || product == Product::kChannelTiles;
  }
  Product ChooseProduct(bool pointwise, std::int64_t rows, std::int64_t mg) const {
    if (pointwise || !ChannelTiledConv::Available()) return Product::kStrips;
    if (w_.in[0] != 1 || w_.kernel[0] != 1 || w_.pad_begin[0] != 0 || w_.pad_end[0] != 0) {
      return Product::kStrips;
    }
    const PhaseGeometry phases = PhasesOf(w_);
    // B's row offsets are 32-bit: a group's planes must stay below 2^31 floats
    if (rows / w_.kernel_size() * phases.count * phases.plane() >= (std::int64_t{1} << 31) - 64) {
      return Product::kStrips;
    }
    const bool unpadded =
        w_.pad_begin[1] == 0 && w_.pad_begin[2] == 0 && w_.pad_end[1] == 0 && w_.pad_end[2] == 0;
    if (unpadded && w_.stride[2] <= 2 && mg >= 32) return Product::kInPlaceTiles;
    const bool strided = w_.stride[1] != 1 || w_.stride[2] != 1;
    if (w_.kernel_size() == 1 && strided) return Product::kStrips;
    const std::int64_t strips = (w_.out[1] * w_.out[2] + 31) / 32;
    const std::int64_t padded_strips = (w_.out[1] * phases.pitch + 31) / 32;
    if (padded_strips * 20 > strips * 21 || mg >= 32) return Product::kChannelTiles;
    // PaddedRowsB needs the AVX-512 panels: a pack made at load on another path has AVX2's
    const bool wide_pack = packs_.empty() || packs_[0].PaddedAvailable();
    return wide_pack ? Product::kPaddedRows : Product::kStrips;
  }

  // The zero-padded input split into stride[1] x stride[2] phase planes: phase (a, b) holds the
  // padded input's rows a, a + s1, ... and columns b, b + s2, ..., so that a strided tap reads a
  // phase plane at unit stride (a stride-1 window has the one phase, the padded input itself).
  struct PhaseGeometry {
    std::int64_t count, height, pitch;  // phases, and each plane's rows and row length
    std::int64_t plane() const { return height * pitch; }
  };
  static PhaseGeometry PhasesOf(const Window& w) {
    const std::int64_t height = w.in[1] + w.pad_begin[1] + w.pad_end[1];
    const std::int64_t width = w.in[2] + w.pad_begin[2] + w.pad_end[2];
    return {w.stride[1] * w.stride[2], (height + w.stride[1] - 1) / w.stride[1],
            (width + w.stride[2] - 1) / w.stride[2]};
  }

  // Sizes the phase planes of one group's cg input planes and B's row offsets for this call's
  // window: tap (kh, kw) of channel c reads phase (kh d1 % s1, kw d2 % s2) of c from row
  // kh d1 / s1 and column kw d2 / s2 on. Zeros where the pads are (written once: later calls
  // overwrite the interior only). Notes which phases a tap reads, for FillPadded.
  void PreparePadded(std::int64_t cg) {
    const PhaseGeometry phases = PhasesOf(w_);
    pitch_ = phases.pitch;
    plane_ = phases.plane();
    const std::int64_t s1 = w_.stride[1], s2 = w_.stride[2];
    const std::int64_t channel = phases.count * plane_;
    // reads run to the last plane's end + (kw - 1) * dilation / s2 + 32 (PaddedRowsB's bound)
    const std::size_t size =
        static_cast<std::size_t>(cg * channel + (w_.kernel[2] - 1) * w_.dilation[2] / s2 + 32);
    // the interior's place too: two inputs with the same padded size can pad differently
    const std::array<std::int64_t, 8> geometry{
        pitch_,   phases.height, phases.count,    cg,
        w_.in[1], w_.in[2],      w_.pad_begin[1], w_.pad_begin[2]};
    if (padded_.size() != size || padded_geometry_ != geometry) {
      padded_.assign(size, 0.0f);
      padded_geometry_ = geometry;
    }
    phase_read_.assign(static_cast<std::size_t>(phases.count), false);
    offsets_.clear();
    for (std::int64_t c = 0; c < cg; ++c) {
      for (std::int64_t i = 0; i < w_.kernel[1]; ++i) {
        for (std::int64_t j = 0; j < w_.kernel[2]; ++j) {
          const std::int64_t r = i * w_.dilation[1], t = j * w_.dilation[2];
          const std::int64_t phase = r % s1 * s2 + t % s2;
          phase_read_[static_cast<std::size_t>(phase)] = true;
          offsets_.push_back(
              static_cast<std::int32_t>(c * channel + phase * plane_ + r / s1 * pitch_ + t / s2));
        }
      }
    }
  }

  // B's row offsets into one group's cg unpadded input planes for kInPlaceTiles: tap (kh, kw)
  // of channel c at c's plane, row kh d1 and column kw d2; an output row is stride[1] input
  // rows further on.
  void PrepareInPlace(std::int64_t cg) {
    const std::int64_t in_w = w_.in[2];
    pitch_ = w_.stride[1] * in_w;
    offsets_.clear();
    for (std::int64_t c = 0; c < cg; ++c) {
      for (std::int64_t i = 0; i < w_.kernel[1]; ++i) {
        for (std::int64_t j = 0; j < w_.kernel[2]; ++j) {
          offsets_.push_back(static_cast<std::int32_t>(
              c * w_.in_size() + i * w_.dilation[1] * in_w + j * w_.dilation[2]));
        }
      }
    }
  }

  // Copies one group's cg input planes into the interiors of the phase planes a tap reads.
  void FillPadded(const float* x, std::int64_t cg) {
    const std::int64_t in_h = w_.in[1], in_w = w_.in[2];
    const std::int64_t s1 = w_.stride[1], s2 = w_.stride[2];
    const std::int64_t channel = s1 * s2 * plane_;
    for (std::int64_t c = 0; c < cg; ++c) {
      const float* src = x + c * in_h * in_w;
      for (std::int64_t h = 0; h < in_h; ++h) {
        const std::int64_t row = h + w_.pad_begin[1];  // in the padded input
        for (std::int64_t b = 0; b < s2; ++b) {
          const std::int64_t phase = row % s1 * s2 + b;
          if (!phase_read_[static_cast<std::size_t>(phase)]) continue;
          // the input columns w whose padded column w + pad lands in phase column b
          const std::int64_t w0 = ((b - w_.pad_begin[2]) % s2 + s2) % s2;
          if (w0 >= in_w) continue;
          const std::int64_t count = (in_w - w0 + s2 - 1) / s2;
          const float* from = src + h * in_w + w0;
          float* to = padded_.data() + c * channel + phase * plane_ + row / s1 * pitch_ +
                      (w0 + w_.pad_begin[2]) / s2;
          if (s2 == 1) {
            std::copy(from, from + count, to);
          } else if (s2 == 2) {
            CopyEveryOther(from, to, count);
          } else {
            for (std::int64_t o = 0; o < count; ++o) to[o] = from[o * s2];
          }
        }
      }
    }
  }

  // Whether this call's window is a 1x1 kernel with unit stride and no pads: the product then
  // reads the input as it is.
  bool Pointwise() const {
    return w_.kernel_size() == 1 && w_.in == w_.out &&
           w_.pad_begin == std::array<std::int64_t, kMaxSpatial>{};
  }

  // The epilogue of group g's product (mg channels from channel g * mg): its bias, the absorbed
  // per-channel scale and shift, and Relu; the caller adds a residual.
  Epilogue GroupEpilogue(const float* bias, std::int64_t g, std::int64_t mg) const {
    Epilogue e{bias == nullptr ? nullptr : bias + g * mg, nullptr, relu_};
    if (!scale_.empty()) e.row_scale = scale_.data() + g * mg;
    if (!shift_.empty()) e.row_shift = shift_.data() + g * mg;
    return e;
  }

  // The packed path's product for this call (ChooseProduct), with the weight packed for it (one
  // layout at a time), the taps resolved and the padded planes sized.
  Product PreparePacked(const float* weight, std::int64_t m, std::int64_t rows, std::int64_t cg,
                        bool pointwise) {
    const Product product = ChooseProduct(pointwise, rows, m / group_);
    if (product == Product::kChannelTiles || product == Product::kInPlaceTiles) {
      if (!packed_at_load_ || channel_packs_.empty()) PackChannels(weight, m, rows);
      packs_.clear();
    } else {
      if (!packed_at_load_ || packs_.empty()) PackWeight(weight, m, rows);
      channel_packs_.clear();
    }
    transposed_packs_.clear();
    ResolveTaps(w_, taps_);
    if (ReadsPadded(product)) PreparePadded(cg);
    if (product == Product::kInPlaceTiles) PrepareInPlace(cg);
    return product;
  }

  // Output columns [j0, j0 + count) of group g's product, whole output rows unless the product
  // is kStrips, into c (column j0 first, channels ldc apart) with `e` (an addend in the
  // output's layout). B comes from xg, a group of `rows` / taps input channels, or from the
  // planes FillPadded filled from it.
  void MultiplyColumns(Product product, std::int64_t g, const float* xg, std::int64_t j0,
                       std::int64_t count, const Epilogue& e, float* c, std::int64_t ldc,
                       bool pointwise, std::int64_t rows, std::int64_t cols) {
    const std::size_t gi = static_cast<std::size_t>(g);
    Epilogue at = e;
    if (at.addend != nullptr) at.addend += j0;
    if (product == Product::kInPlaceTiles) {
      const std::int64_t out_w = w_.out[2];
      const PaddedRowsB b{
          xg + j0 / out_w * pitch_, offsets_.data(), pitch_, count / out_w, out_w, w_.stride[2]};
      channel_packs_[gi].Multiply(b, at, c, ldc, strip_);
    } else if (product != Product::kStrips) {
      const std::int64_t out_w = w_.out[2];
      const PaddedRowsB b{padded_.data() + j0 / out_w * pitch_, offsets_.data(), pitch_,
                          count / out_w, out_w};
      if (product == Product::kChannelTiles) {
        channel_packs_[gi].Multiply(b, at, c, ldc, strip_);
      } else {
        packs_[gi].MultiplyPadded(b, at, c, ldc);
      }
    } else if (pointwise) {  // a 1x1 kernel with unit stride reads the input as it is
      packs_[gi].Multiply(ColumnsFrom(RowMajorStrips(xg, rows, cols), j0), count, at, c, ldc,
                          strip_);
    } else {
      packs_[gi].Multiply(ColumnsFrom(Im2ColStrips(xg, w_, taps_), j0), count, at, c, ldc, strip_);
    }
  }

  // Compute for an output narrower than a tile (kNarrowColumns) on the AVX-512 path: C^T =
  // im2row(x) * W^T on the right-packed sgemm, one tile row per output position and the output
  // channels across the tile, then transposed into y with the epilogue's later steps. lerobot's
  // Diffusion U-Net convolves 512 to 2048 channels over 4 to 16 positions: in the usual layout
  // most of every 32-wide tile was padding. Each element is the same k-ordered sum of the same
  // products, so the bits are Compute's but for the sign of an exact zero sum with a -0 bias.
  void ComputeNarrow(const float* x, const float* weight, const float* bias, std::int64_t n,
                     std::int64_t cg, std::int64_t m, float* y, const float* addend,
                     bool pointwise) {
    const std::int64_t mg = m / group_;
    const std::int64_t rows = cg * w_.kernel_size();
    const std::int64_t cols = w_.out_size();
    const std::int64_t in_plane = w_.in_size();
    if (!packed_at_load_ || transposed_packs_.empty()) {
      std::vector<float> transposed(static_cast<std::size_t>(rows * mg));
      transposed_packs_.resize(static_cast<std::size_t>(group_));
      for (std::int64_t g = 0; g < group_; ++g) {
        const float* wg = weight + g * mg * rows;
        for (std::int64_t i = 0; i < mg; ++i) {
          for (std::int64_t p = 0; p < rows; ++p) transposed[p * mg + i] = wg[i * rows + p];
        }
        transposed_packs_[static_cast<std::size_t>(g)].PackB(transposed.data(), rows, mg, mg);
      }
      packs_.clear();  // one layout of the weight at a time
      channel_packs_.clear();
    }
    const std::array<std::int64_t, 2> col_shape = {rows, cols};
    col_.Reset(DType::kFloat32, col_shape);
    im2row_.resize(static_cast<std::size_t>(cols * rows));
    product_.resize(static_cast<std::size_t>(cols * mg));
    for (std::int64_t b = 0; b < n; ++b) {
      for (std::int64_t g = 0; g < group_; ++g) {
        const float* xg = x + (b * group_ + g) * cg * in_plane;
        const float* col = xg;  // a 1x1 kernel with unit stride reads the input as it is
        if (!pointwise) {
          Im2Col(xg, cg, w_, col_.data<float>());
          col = col_.data<float>();
        }
        for (std::int64_t p = 0; p < rows; ++p) {
          for (std::int64_t j = 0; j < cols; ++j) im2row_[j * rows + p] = col[p * cols + j];
        }
        const Epilogue epilogue{nullptr, bias == nullptr ? nullptr : bias + g * mg, false};
        transposed_packs_[static_cast<std::size_t>(g)].Multiply(im2row_.data(), cols, rows,
                                                                epilogue, product_.data(), mg);
        const std::int64_t first = b * m + g * mg;  // the group's first output channel
        for (std::int64_t i = 0; i < mg; ++i) {
          float* out = y + (first + i) * cols;
          const float* residual = addend == nullptr ? nullptr : addend + (first + i) * cols;
          for (std::int64_t j = 0; j < cols; ++j) {
            float v = product_[static_cast<std::size_t>(j * mg + i)];
            if (!scale_.empty()) v *= scale_[static_cast<std::size_t>(g * mg + i)];
            if (!shift_.empty()) v += shift_[static_cast<std::size_t>(g * mg + i)];
            if (residual != nullptr) v = residual_first_ ? residual[j] + v : v + residual[j];
            out[j] = relu_ && v < 0.0f ? 0.0f : v;
          }
        }
      }
    }
  }

  // y = the convolution of x, with the absorbed steps; `addend` (of y's shape) is the residual,
  // or null to leave it out.
  template <typename T>
  void Compute(const T* x, const T* weight, const T* bias, std::int64_t n, std::int64_t cg,
               std::int64_t m, T* y, const T* addend = nullptr) {
    const std::int64_t mg = m / group_;
    const std::int64_t rows = cg * w_.kernel_size();  // GEMM depth
    const std::int64_t cols = w_.out_size();
    const bool pointwise = Pointwise();
    const std::int64_t in_plane = w_.in_size();
    if constexpr (std::is_same_v<T, float>) {
      if (PackedSgemm::Available() && cols < kNarrowColumns &&
          ActiveKernelPath() == KernelPath::kAvx512) {
        ComputeNarrow(x, weight, bias, n, cg, m, y, addend, pointwise);
        return;
      }
      if (PackedSgemm::Available()) {
        const Product product = PreparePacked(weight, m, rows, cg, pointwise);
        for (std::int64_t b = 0; b < n; ++b) {
          for (std::int64_t g = 0; g < group_; ++g) {
            const float* xg = x + (b * group_ + g) * cg * in_plane;
            const std::int64_t first = b * m + g * mg;  // the group's first output channel
            Epilogue epilogue = GroupEpilogue(bias, g, mg);
            if (addend != nullptr) {
              epilogue.addend = addend + first * cols;
              epilogue.addend_ld = cols;
              epilogue.addend_first = residual_first_;
            }
            if (ReadsPadded(product)) FillPadded(xg, cg);
            MultiplyColumns(product, g, xg, 0, cols, epilogue, y + first * cols, cols, pointwise,
                            rows, cols);
          }
        }
        return;
      }
    }
    if (!pointwise) {
      const std::array<std::int64_t, 2> col_shape = {rows, cols};
      col_.Reset(DTypeOf<T>(), col_shape);
    }
    for (std::int64_t b = 0; b < n; ++b) {
      for (std::int64_t g = 0; g < group_; ++g) {
        const T* xg = x + (b * group_ + g) * cg * in_plane;
        const T* col = xg;  // a 1x1 kernel with unit stride reads the input as it is
        if (!pointwise) {
          Im2Col(xg, cg, w_, col_.data<T>());
          col = col_.data<T>();
        }
        T* yg = y + (b * m + g * mg) * cols;
        const ConstMatrixMap<T> wm(weight + g * mg * rows, mg, rows);
        const ConstMatrixMap<T> cm(col, rows, cols);
        MatrixMap<T> ym(yg, mg, cols);
        ym.noalias() = wm * cm;
        if (bias != nullptr) ym.colwise() += ConstVectorMap<T>(bias + g * mg, mg);
      }
    }
  }

  WindowAttributes window_;
  std::int64_t group_;
  Window w_;
  Tensor col_;
  std::vector<std::int64_t> out_shape_;
  // float32 on AVX2: the weight packed per group (at load when it is a constant), B's strips
  std::vector<PackedSgemm> packs_;
  // or for ChannelTiledConv (the AVX-512 path, ChooseProduct), packed from the weight by the
  // first call that takes it, packs_ then freed
  std::vector<ChannelTiledConv> channel_packs_;
  bool packed_at_load_ = false;
  // the AVX-512 path's narrow outputs: W^T packed per group, im2row of one group, C^T
  std::vector<RightPackedSgemm> transposed_packs_;
  std::vector<float> im2row_, product_;
  // what the product applies as it stores, absorbed from the nodes after it (packed_at_load_)
  std::size_t own_inputs_;    // the node's own inputs; an absorbed residual is the next one
  std::size_t out_rank_ = 0;  // the output's rank and channels (from the constant weight)
  std::int64_t out_channels_ = 0;
  std::vector<float> scale_, shift_;  // a per-channel Mul, then Add, or empty
  // an absorbed MaxPool: its attributes, this call's window and output shape, ComputePooled's
  // band of the convolution's rows, or its whole output off the packed path
  bool pool_ = false;
  WindowAttributes pool_attrs_;
  Window pool_w_;
  std::vector<std::int64_t> pool_shape_;
  std::vector<float> band_;
  Tensor pool_input_;
  bool residual_ = false;        // an Add of an earlier step's value
  bool residual_first_ = false;  // the residual is the Add's first operand
  bool relu_ = false;
  std::vector<std::int64_t> sum_shape_;  // a broadcasting residual Add's output shape
  Tensor conv_out_;                      // the convolution before such an Add
  std::vector<TapRange> taps_;
  std::vector<float> strip_;
  // one group's input as phase planes (PreparePadded), their row pitch, plane size and geometry,
  // which phases a tap reads, and B's row offsets
  std::vector<float> padded_;
  std::int64_t pitch_ = 0, plane_ = 0;
  std::array<std::int64_t, 8> padded_geometry_{};
  std::vector<bool> phase_read_;
  std::vector<std::int32_t> offsets_;
};

class ConvTransposeKernel final : public Kernel {
 public:
  explicit ConvTransposeKernel(const NodeInfo& node)
      : window_(ReadWindowAttributes(node.attributes)),
        group_(ReadGroup(node)),
        output_padding_(node.attributes.Ints("output_padding", {})),
        output_shape_(node.attributes.Ints("output_shape", {})) {
    if (!node.HasInput(1)) throw Error("required input 1 (weight W) is missing");
    if (node.constant_inputs[1] != nullptr) {
      CheckWeight(*node.constant_inputs[1], node.HasInput(2) ? node.constant_inputs[2] : nullptr,
                  window_, group_, true);
    }
    for (std::int64_t p : output_padding_) {
      if (p < 0) {
        throw Error("attribute 'output_padding' " + ShapeString(output_padding_) + " holds " +
                    std::to_string(p) + "; expected values >= 0");
      }
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    const Tensor& weight = RequireInput(in, 1);
    const Tensor* bias = in.size() > 2 ? in[2] : nullptr;
    CheckWeight(weight, bias, window_, group_, true);
    if (x.rank() != weight.rank()) {
      throw Error("input X " + ShapeString(x.shape()) + " and weight W " +
                  ShapeString(weight.shape()) + " differ in rank; expected the same rank");
    }
    const std::int64_t n = x.dim(0);
    const std::int64_t c = x.dim(1);
    if (c != weight.dim(0)) {
      throw Error("input X " + ShapeString(x.shape()) + " has " + std::to_string(c) +
                  " channels; weight W " + ShapeString(weight.shape()) + " expects " +
                  std::to_string(weight.dim(0)));
    }
    const std::int64_t m = weight.dim(1) * group_;
    Resolve(std::span<const std::int64_t>(x.shape().data() + 2, x.rank() - 2),
            std::span<const std::int64_t>(weight.shape().data() + 2, weight.rank() - 2));
    out_shape_.assign({n, m});
    for (std::size_t i = 0; i < w_.spatial; ++i)
      out_shape_.push_back(w_.out[kMaxSpatial - w_.spatial + i]);
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      if (weight.dtype() != x.dtype() || (bias != nullptr && bias->dtype() != x.dtype())) {
        throw Error("input X is " + std::string(DTypeName(x.dtype())) + " but W or B is not");
      }
      out[0]->Reset(x.dtype(), out_shape_);
      Compute<T>(x.data<T>(), weight.data<T>(), bias == nullptr ? nullptr : bias->data<T>(), n, c,
                 m, out[0]->data<T>());
    });
  }

 private:
  // The output geometry: from pads and output_padding, or from output_shape / auto_pad, which
  // set the pads (ONNX's total_padding rule; an odd total puts the extra pad at the end for
  // SAME_UPPER and NOTSET, at the start for SAME_LOWER).
  void Resolve(std::span<const std::int64_t> in_spatial, std::span<const std::int64_t> kernel) {
    const std::size_t s = in_spatial.size();
    if (s < 1 || s > kMaxSpatial) {
      throw Error("input has " + std::to_string(s) +
                  " spatial dimension(s); expected 1 to 3 (rank 3 to 5)");
    }
    auto check_len = [&](const std::vector<std::int64_t>& v, std::size_t want, const char* name) {
      if (!v.empty() && v.size() != want) {
        throw Error("attribute '" + std::string(name) + "' " + ShapeString(v) + " has " +
                    std::to_string(v.size()) + " entries; expected " + std::to_string(want));
      }
    };
    check_len(window_.strides, s, "strides");
    check_len(window_.dilations, s, "dilations");
    check_len(window_.pads, 2 * s, "pads");
    check_len(output_padding_, s, "output_padding");
    // output_shape may list the spatial dims only or the whole output shape
    const std::size_t skip = output_shape_.size() == s + 2 ? 2 : 0;
    if (!output_shape_.empty()) check_len(output_shape_, s + skip, "output_shape");
    w_.spatial = s;
    const std::size_t lead = kMaxSpatial - s;
    for (std::size_t i = 0; i < kMaxSpatial; ++i) {
      w_.in[i] = w_.out[i] = w_.kernel[i] = w_.stride[i] = w_.dilation[i] = 1;
      w_.pad_begin[i] = w_.pad_end[i] = 0;
    }
    for (std::size_t i = 0; i < s; ++i) {
      const std::size_t d = lead + i;
      const std::int64_t stride = window_.strides.empty() ? 1 : window_.strides[i];
      const std::int64_t dil = window_.dilations.empty() ? 1 : window_.dilations[i];
      const std::int64_t adj = output_padding_.empty() ? 0 : output_padding_[i];
      if (adj >= stride && adj >= dil) {
        throw Error("attribute 'output_padding' " + ShapeString(output_padding_) + " holds " +
                    std::to_string(adj) + "; expected less than the stride " +
                    std::to_string(stride) + " or the dilation " + std::to_string(dil));
      }
      const std::int64_t full = stride * (in_spatial[i] - 1) + adj + (kernel[i] - 1) * dil + 1;
      std::int64_t pb = window_.pads.empty() ? 0 : window_.pads[i];
      std::int64_t pe = window_.pads.empty() ? 0 : window_.pads[s + i];
      std::int64_t target = -1;
      if (!output_shape_.empty()) {
        target = output_shape_[skip + i];
      } else if (window_.auto_pad == AutoPad::kSameUpper ||
                 window_.auto_pad == AutoPad::kSameLower) {
        target = in_spatial[i] * stride;
      }
      if (window_.auto_pad == AutoPad::kValid) pb = pe = 0;
      std::int64_t out = full - pb - pe;
      if (target >= 0) {
        // a target beyond the full output is reached with zeros at the end (pads of 0)
        const std::int64_t total = std::max<std::int64_t>(0, full - target);
        const std::int64_t small = total / 2;
        pb = window_.auto_pad == AutoPad::kSameLower ? total - small : small;
        pe = total - pb;
        out = target;
      }
      if (out < 1) {
        throw Error("the output's spatial dimension " + std::to_string(i) + " would be " +
                    std::to_string(out) + " (input " + ShapeString(in_spatial) + ", pads " +
                    ShapeString(window_.pads) + "); expected >= 1");
      }
      w_.in[d] = in_spatial[i];
      w_.out[d] = out;
      w_.kernel[d] = kernel[i];
      w_.stride[d] = stride;
      w_.dilation[d] = dil;
      w_.pad_begin[d] = pb;
      w_.pad_end[d] = pe;
    }
  }

  template <typename T>
  void Compute(const T* x, const T* weight, const T* bias, std::int64_t n, std::int64_t c,
               std::int64_t m, T* y) {
    const std::int64_t cg = c / group_;
    const std::int64_t mg = m / group_;
    const std::int64_t rows = mg * w_.kernel_size();
    const std::int64_t in_plane = w_.in_size();
    const std::int64_t out_plane = w_.out_size();
    const std::array<std::int64_t, 2> col_shape = {rows, in_plane};
    col_.Reset(DTypeOf<T>(), col_shape);
    std::fill(y, y + n * m * out_plane, T{0});
    for (std::int64_t b = 0; b < n; ++b) {
      for (std::int64_t g = 0; g < group_; ++g) {
        const ConstMatrixMap<T> wm(weight + g * cg * rows, cg, rows);
        const ConstMatrixMap<T> xm(x + (b * c + g * cg) * in_plane, cg, in_plane);
        MatrixMap<T> cm(col_.data<T>(), rows, in_plane);
        cm.noalias() = wm.transpose() * xm;
        T* yg = y + (b * m + g * mg) * out_plane;
        Col2Im(col_.data<T>(), mg, w_, yg);
        if (bias != nullptr) {
          for (std::int64_t j = 0; j < mg; ++j) {
            const T v = bias[g * mg + j];
            T* plane = yg + j * out_plane;
            for (std::int64_t k = 0; k < out_plane; ++k) plane[k] += v;
          }
        }
      }
    }
  }

  WindowAttributes window_;
  std::int64_t group_;
  std::vector<std::int64_t> output_padding_;
  std::vector<std::int64_t> output_shape_;
  Window w_;
  Tensor col_;
  std::vector<std::int64_t> out_shape_;
};

}  // namespace

std::unique_ptr<Kernel> CreateConv(const NodeInfo& node) {
  return std::make_unique<ConvKernel>(node);
}
std::unique_ptr<Kernel> CreateConvTranspose(const NodeInfo& node) {
  return std::make_unique<ConvTransposeKernel>(node);
}

}  // namespace rsim::nn::ops
