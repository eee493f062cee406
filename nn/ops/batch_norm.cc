// Per-channel normalisations of [N, C, ...] tensors: BatchNormalization (inference mode, versions
// 9, 14 and 15), InstanceNormalization (which PyTorch's GroupNorm exports to at opset <= 17,
// between two Reshapes) and LpNormalization.

#include <cmath>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

// Checks that input `i` (named `name`) is a vector of `c` elements of x's type.
void RequireChannelVector(Inputs in, std::size_t i, const char* name, const Tensor& x) {
  const Tensor& t = RequireInput(in, i);
  if (t.rank() != 1 || t.dim(0) != x.dim(1)) {
    throw Error(std::string("input ") + name + " has shape " + ShapeString(t.shape()) +
                "; expected [" + std::to_string(x.dim(1)) + "] (one per channel of X " +
                ShapeString(x.shape()) + ")");
  }
  if (t.dtype() != x.dtype()) {
    throw Error(std::string("input ") + name + " is " + std::string(DTypeName(t.dtype())) +
                "; expected " + std::string(DTypeName(x.dtype())) + " like X");
  }
}

void RequireChannels(const Tensor& x) {
  if (x.rank() < 2) {
    throw Error("input X has shape " + ShapeString(x.shape()) +
                "; expected rank >= 2 ([N, C, ...])");
  }
}

class BatchNormKernel final : public Kernel {
 public:
  explicit BatchNormKernel(const NodeInfo& node)
      : epsilon_(node.attributes.Float("epsilon", 1e-5f)) {
    if (node.attributes.Int("training_mode", 0) != 0) {
      throw UnsupportedError(
          "training_mode 1 (batch statistics) is not implemented; rsim runs "
          "inference only");
    }
    // BatchNormalization-9 (opset 13) marks training by these outputs instead of an attribute
    if (node.HasOutput(1) || node.HasOutput(2) || node.HasOutput(3) || node.HasOutput(4)) {
      throw UnsupportedError("the running / saved statistics outputs exist only in training mode");
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    RequireChannels(x);
    RequireChannelVector(in, 1, "scale", x);
    RequireChannelVector(in, 2, "B", x);
    RequireChannelVector(in, 3, "input_mean", x);
    RequireChannelVector(in, 4, "input_var", x);
    const std::int64_t c = x.dim(1);
    const std::int64_t inner = Product(x.shape(), 2, x.rank());
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      // y = x * a + b per channel, with a = scale / sqrt(var + eps), b = B - mean * a
      a_.resize(static_cast<std::size_t>(c));
      b_.resize(static_cast<std::size_t>(c));
      const T* scale = in[1]->data<T>();
      const T* bias = in[2]->data<T>();
      const T* mean = in[3]->data<T>();
      const T* var = in[4]->data<T>();
      for (std::int64_t j = 0; j < c; ++j) {
        const double a = static_cast<double>(scale[j]) /
                         std::sqrt(static_cast<double>(var[j]) + static_cast<double>(epsilon_));
        a_[static_cast<std::size_t>(j)] = a;
        b_[static_cast<std::size_t>(j)] =
            static_cast<double>(bias[j]) - static_cast<double>(mean[j]) * a;
      }
      out[0]->Reset(x.dtype(), x.shape());
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      for (std::int64_t p = 0; p < x.dim(0) * c; ++p) {
        const T a = static_cast<T>(a_[static_cast<std::size_t>(p % c)]);
        const T b = static_cast<T>(b_[static_cast<std::size_t>(p % c)]);
        const T* xp = px + p * inner;
        T* yp = py + p * inner;
        for (std::int64_t i = 0; i < inner; ++i) yp[i] = xp[i] * a + b;
      }
    });
  }

 private:
  float epsilon_;
  std::vector<double> a_, b_;
};

std::unique_ptr<Kernel> InstanceNorm(const NodeInfo& node) {
  const float epsilon = node.attributes.Float("epsilon", 1e-5f);
  return MakeKernel([epsilon](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    RequireChannels(x);
    RequireChannelVector(in, 1, "scale", x);
    RequireChannelVector(in, 2, "B", x);
    const std::int64_t c = x.dim(1);
    const std::int64_t inner = Product(x.shape(), 2, x.rank());
    VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), x.shape());
      const T* px = x.data<T>();
      const T* scale = in[1]->data<T>();
      const T* bias = in[2]->data<T>();
      T* py = out[0]->data<T>();
      for (std::int64_t p = 0; p < x.dim(0) * c; ++p) {
        const T* xp = px + p * inner;
        T* yp = py + p * inner;
        // two passes in double: the mean first, then the variance around it (no cancellation)
        double sum = 0;
        for (std::int64_t i = 0; i < inner; ++i) sum += static_cast<double>(xp[i]);
        const double mean = inner > 0 ? sum / static_cast<double>(inner) : 0.0;
        double sq = 0;
        for (std::int64_t i = 0; i < inner; ++i) {
          const double d = static_cast<double>(xp[i]) - mean;
          sq += d * d;
        }
        const double var = inner > 0 ? sq / static_cast<double>(inner) : 0.0;
        const double a =
            static_cast<double>(scale[p % c]) / std::sqrt(var + static_cast<double>(epsilon));
        const double b = static_cast<double>(bias[p % c]) - mean * a;
        for (std::int64_t i = 0; i < inner; ++i) {
          yp[i] = static_cast<T>(static_cast<double>(xp[i]) * a + b);
        }
      }
    });
  });
}

std::unique_ptr<Kernel> LpNorm(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", -1);
  const std::int64_t p = node.attributes.Int("p", 2);
  if (p != 1 && p != 2) {
    throw Error("attribute 'p' is " + std::to_string(p) + "; expected 1 or 2");
  }
  return MakeKernel([axis_attr, p](Inputs in, Outputs out) {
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
      for (std::int64_t o = 0; o < outer; ++o) {
        for (std::int64_t i = 0; i < inner; ++i) {
          const T* xv = px + o * n * inner + i;
          T* yv = py + o * n * inner + i;
          double norm = 0;
          for (std::int64_t k = 0; k < n; ++k) {
            const double v = static_cast<double>(xv[k * inner]);
            norm += p == 1 ? std::abs(v) : v * v;
          }
          if (p == 2) norm = std::sqrt(norm);
          // a zero vector stays zero rather than becoming NaN
          const double scale = norm > 0 ? 1.0 / norm : 0.0;
          for (std::int64_t k = 0; k < n; ++k) {
            yv[k * inner] = static_cast<T>(static_cast<double>(xv[k * inner]) * scale);
          }
        }
      }
    });
  });
}

}  // namespace

std::unique_ptr<Kernel> CreateBatchNormalization(const NodeInfo& node) {
  return std::make_unique<BatchNormKernel>(node);
}
std::unique_ptr<Kernel> CreateInstanceNormalization(const NodeInfo& node) {
  return InstanceNorm(node);
}
std::unique_ptr<Kernel> CreateLpNormalization(const NodeInfo& node) { return LpNorm(node); }

}  // namespace rsim::nn::ops
