// Softmax, LogSoftmax (opset 13: one axis) and the fused LayerNormalization of opset 17.

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"
#include "nn/ops/vector_math.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

template <bool kLog>
std::unique_ptr<Kernel> SoftmaxKernel(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", -1);
  // In place: every path reads a row before it writes it, element by element.
  return MakeInPlaceKernel([axis_attr](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    if (x.rank() == 0) throw Error("input must have rank >= 1");
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_attr, x.rank(), "axis"));
    const std::int64_t outer = Product(x.shape(), 0, axis);
    const std::int64_t n = x.dim(axis);
    const std::int64_t inner = Product(x.shape(), axis + 1, x.rank());
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), x.shape());
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      if constexpr (std::is_same_v<T, float> && !kLog) {
        if (inner == 1 && VectorMathAvailable()) {
          // The last axis (attention weights, spatial softmax) in 8 lanes: 3x Eigen's SSE exp.
          for (std::int64_t o = 0; o < outer; ++o) SoftmaxRow(px + o * n, py + o * n, n);
          return;
        }
        if (inner == 1) {
          // Eigen's vectorised exp, about 8x cheaper than std::exp per element; Eigen sums in a
          // fixed order for a given size.
          for (std::int64_t o = 0; o < outer; ++o) {
            const Eigen::Map<const Eigen::ArrayXf> row(px + o * n, n);
            Eigen::Map<Eigen::ArrayXf> result(py + o * n, n);
            result = (row - row.maxCoeff()).exp();
            result *= 1.0f / result.sum();
          }
          return;
        }
      }
      for (std::int64_t o = 0; o < outer; ++o) {
        for (std::int64_t i = 0; i < inner; ++i) {
          const std::int64_t base = o * n * inner + i;
          T max = -std::numeric_limits<T>::infinity();
          for (std::int64_t j = 0; j < n; ++j) max = std::max(max, px[base + j * inner]);
          double sum = 0.0;
          for (std::int64_t j = 0; j < n; ++j) {
            const T e = std::exp(px[base + j * inner] - max);
            if constexpr (!kLog) py[base + j * inner] = e;
            sum += static_cast<double>(e);
          }
          if constexpr (kLog) {
            const T log_sum = static_cast<T>(std::log(sum));
            for (std::int64_t j = 0; j < n; ++j) {
              py[base + j * inner] = px[base + j * inner] - max - log_sum;
            }
          } else {
            const T inv = static_cast<T>(1.0 / sum);
            for (std::int64_t j = 0; j < n; ++j) py[base + j * inner] *= inv;
          }
        }
      }
    });
  });
}

class LayerNormKernel final : public Kernel {
 public:
  explicit LayerNormKernel(const NodeInfo& node)
      : axis_(node.attributes.Int("axis", -1)), epsilon_(node.attributes.Float("epsilon", 1e-5f)) {
    const std::int64_t stash = node.attributes.Int("stash_type", 1);
    if (stash != 1) {
      throw UnsupportedError("stash_type " + std::to_string(stash) +
                             " is not supported; expected 1 (float)");
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    const Tensor& scale = RequireInput(in, 1);
    const Tensor* bias = in.size() > 2 ? in[2] : nullptr;
    if (x.rank() == 0) throw Error("input must have rank >= 1");
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_, x.rank(), "axis"));
    const std::int64_t outer = Product(x.shape(), 0, axis);
    const std::int64_t inner = Product(x.shape(), axis, x.rank());
    const std::span<const std::int64_t> normalized(x.shape().data() + axis, x.rank() - axis);
    stat_shape_.assign(x.shape().begin(), x.shape().end());
    for (std::size_t d = axis; d < stat_shape_.size(); ++d) stat_shape_[d] = 1;
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      // Scale and B broadcast one way onto the normalized dimensions
      Expand<T>(scale, normalized, scale_);
      if (bias != nullptr) Expand<T>(*bias, normalized, bias_);
      out[0]->Reset(x.dtype(), x.shape());
      T* mean_out = nullptr;
      T* inv_out = nullptr;
      if (out.size() > 1) {
        out[1]->Reset(x.dtype(), stat_shape_);
        mean_out = out[1]->data<T>();
      }
      if (out.size() > 2) {
        out[2]->Reset(x.dtype(), stat_shape_);
        inv_out = out[2]->data<T>();
      }
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      if constexpr (std::is_same_v<T, float>) {
        // a [65, 128] LayerNorm: 17-19 us in scalar doubles (one add chain), 7.5 one AVX2 row at
        // a time, 6.6 four rows at a time, 3.3-3.5 on AVX-512 (two rows to a vector)
        if (VectorMathAvailable()) {
          const bool stats = mean_out != nullptr || inv_out != nullptr;
          if (stats) {
            row_mean_.resize(static_cast<std::size_t>(outer));
            row_inv_.resize(static_cast<std::size_t>(outer));
          }
          LayerNormRows(px, outer, inner, scale_.data(), bias != nullptr ? bias_.data() : nullptr,
                        static_cast<double>(epsilon_), py, stats ? row_mean_.data() : nullptr,
                        stats ? row_inv_.data() : nullptr);
          for (std::int64_t o = 0; stats && o < outer; ++o) {
            const std::size_t i = static_cast<std::size_t>(o);
            if (mean_out != nullptr) mean_out[o] = static_cast<T>(row_mean_[i]);
            if (inv_out != nullptr) inv_out[o] = static_cast<T>(row_inv_[i]);
          }
          return;
        }
      }
      for (std::int64_t o = 0; o < outer; ++o) {
        const T* row = px + o * inner;
        double sum = 0.0;
        for (std::int64_t j = 0; j < inner; ++j) sum += static_cast<double>(row[j]);
        const double mean = inner > 0 ? sum / static_cast<double>(inner) : 0.0;
        double var = 0.0;
        for (std::int64_t j = 0; j < inner; ++j) {
          const double d = static_cast<double>(row[j]) - mean;
          var += d * d;
        }
        var = inner > 0 ? var / static_cast<double>(inner) : 0.0;
        const double inv = 1.0 / std::sqrt(var + static_cast<double>(epsilon_));
        T* dst = py + o * inner;
        for (std::int64_t j = 0; j < inner; ++j) {
          double v = (static_cast<double>(row[j]) - mean) * inv * scale_[j];
          if (bias != nullptr) v += bias_[j];
          dst[j] = static_cast<T>(v);
        }
        if (mean_out != nullptr) mean_out[o] = static_cast<T>(mean);
        if (inv_out != nullptr) inv_out[o] = static_cast<T>(inv);
      }
    });
  }

 private:
  template <typename T>
  void Expand(const Tensor& t, std::span<const std::int64_t> shape, std::vector<double>& dst) {
    BroadcastShapes(t.shape(), shape, check_);
    if (!std::equal(check_.begin(), check_.end(), shape.begin(), shape.end())) {
      throw Error("Scale/B of shape " + ShapeString(t.shape()) +
                  " do not broadcast to the normalized shape " + ShapeString(shape));
    }
    dst.resize(static_cast<std::size_t>(Product(shape, 0, shape.size())));
    const T* src = t.data<T>();
    BroadcastLoop<1>(shape, {t.shape()})
        .Run([&](std::int64_t o, const std::array<std::int64_t, 1>& off) {
          dst[static_cast<std::size_t>(o)] = static_cast<double>(src[off[0]]);
        });
  }

  std::int64_t axis_;
  float epsilon_;
  std::vector<std::int64_t> stat_shape_, check_;
  std::vector<double> scale_, bias_;
  std::vector<double> row_mean_, row_inv_;  // the vector rows' statistics, before rounding to T
};

}  // namespace

std::unique_ptr<Kernel> CreateSoftmax(const NodeInfo& node) { return SoftmaxKernel<false>(node); }
std::unique_ptr<Kernel> CreateLogSoftmax(const NodeInfo& node) { return SoftmaxKernel<true>(node); }
std::unique_ptr<Kernel> CreateLayerNormalization(const NodeInfo& node) {
  return std::make_unique<LayerNormKernel>(node);
}

}  // namespace rsim::nn::ops
