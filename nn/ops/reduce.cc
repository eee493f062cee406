// Reductions (ReduceSum/Mean/Max/Min/Prod/SumSquare/L1/L2/LogSum/LogSumExp), ArgMax/ArgMin and
// CumSum. Floats accumulate in double and integers in int64, in a fixed order.

#include <cmath>
#include <cstring>
#include <limits>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

enum class Reduction { kSum, kMean, kMax, kMin, kProd, kSumSquare, kL1, kL2, kLogSum, kLogSumExp };

class ReduceKernel final : public Kernel {
 public:
  ReduceKernel(const NodeInfo& node, Reduction kind)
      : kind_(kind),
        keepdims_(node.attributes.Int("keepdims", 1) != 0),
        noop_with_empty_axes_(node.attributes.Int("noop_with_empty_axes", 0) != 0),
        // ReduceSum moved its axes from an attribute to an input at version 13
        axes_from_input_(node.op == "ReduceSum" && node.version >= 13),
        attribute_axes_(node.attributes.Ints("axes", {})) {
    if (axes_from_input_ && node.attributes.Has("axes")) {
      throw Error("ReduceSum-13 takes its axes as an input, not an attribute");
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    if (axes_from_input_) {
      if (in.size() > 1 && in[1] != nullptr) {
        IndexValues(*in[1], "axes", axes_);
      } else {
        axes_.clear();
      }
    } else {
      axes_.assign(attribute_axes_.begin(), attribute_axes_.end());
    }
    const std::size_t rank = x.rank();
    reduced_.assign(rank, false);
    if (axes_.empty()) {
      if (noop_with_empty_axes_) {
        Copy(x, *out[0]);
        return;
      }
      reduced_.assign(rank, true);
    }
    for (std::int64_t a : axes_) {
      const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(a, rank, "axis"));
      if (reduced_[axis]) throw Error("axis " + std::to_string(a) + " is listed twice");
      reduced_[axis] = true;
    }
    keep_shape_.assign(x.shape().begin(), x.shape().end());
    out_shape_.clear();
    std::int64_t count = 1;
    for (std::size_t d = 0; d < rank; ++d) {
      if (reduced_[d]) {
        count *= x.dim(d);
        keep_shape_[d] = 1;
        if (keepdims_) out_shape_.push_back(1);
      } else {
        out_shape_.push_back(x.dim(d));
      }
    }
    if (x.size() == 0 && (kind_ == Reduction::kMax || kind_ == Reduction::kMin)) {
      throw Error("cannot take the max or min of an empty set (input " + ShapeString(x.shape()) +
                  ")");
    }
    VisitDType<RSIM_NN_NUMERIC>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      using A = std::conditional_t<std::is_floating_point_v<T>, double, std::int64_t>;
      out[0]->Reset(x.dtype(), out_shape_);
      const std::int64_t n_out = out[0]->size();
      std::vector<A>& acc = Accumulator<A>();
      acc.assign(static_cast<std::size_t>(n_out), Init<A>());
      const T* px = x.data<T>();
      const BroadcastLoop<1> loop(x.shape(), {keep_shape_});
      if (kind_ == Reduction::kLogSumExp) {
        // max first, for a stable exp-sum
        std::vector<A>& max = Accumulator2<A>();
        max.assign(acc.size(), -std::numeric_limits<A>::infinity());
        loop.Run([&](std::int64_t i, const std::array<std::int64_t, 1>& off) {
          max[off[0]] = std::max(max[off[0]], static_cast<A>(px[i]));
        });
        loop.Run([&](std::int64_t i, const std::array<std::int64_t, 1>& off) {
          acc[off[0]] += std::exp(static_cast<A>(px[i]) - max[off[0]]);
        });
        T* py = out[0]->data<T>();
        for (std::int64_t o = 0; o < n_out; ++o) {
          py[o] = static_cast<T>(std::log(acc[o]) + max[o]);
        }
        return;
      }
      loop.Run([&](std::int64_t i, const std::array<std::int64_t, 1>& off) {
        A& a = acc[static_cast<std::size_t>(off[0])];
        const A v = static_cast<A>(px[i]);
        switch (kind_) {
          case Reduction::kSum:
          case Reduction::kMean:
          case Reduction::kLogSum:
            a = WrapAdd(a, v);
            break;
          case Reduction::kMax:
            a = (v > a || IsNanValue(v)) ? v : a;
            break;
          case Reduction::kMin:
            a = (v < a || IsNanValue(v)) ? v : a;
            break;
          case Reduction::kProd:
            a = WrapMul(a, v);
            break;
          case Reduction::kSumSquare:
          case Reduction::kL2:
            a = WrapAdd(a, WrapMul(v, v));
            break;
          case Reduction::kL1:
            a = WrapAdd(a, v < 0 ? WrapNeg(v) : v);
            break;
          case Reduction::kLogSumExp:
            break;
        }
      });
      T* py = out[0]->data<T>();
      for (std::int64_t o = 0; o < n_out; ++o) {
        A a = acc[static_cast<std::size_t>(o)];
        if (kind_ == Reduction::kMean) a = count > 0 ? a / static_cast<A>(count) : a;
        if constexpr (std::is_floating_point_v<A>) {
          if (kind_ == Reduction::kMean && count == 0) a = std::numeric_limits<A>::quiet_NaN();
          if (kind_ == Reduction::kL2) a = std::sqrt(a);
          if (kind_ == Reduction::kLogSum) a = std::log(a);
        } else {
          if (kind_ == Reduction::kL2) a = static_cast<A>(std::sqrt(static_cast<double>(a)));
          if (kind_ == Reduction::kLogSum) a = static_cast<A>(std::log(static_cast<double>(a)));
        }
        py[o] = SafeCast<T>(a);
      }
    });
  }

 private:
  template <typename A>
  A Init() const {
    switch (kind_) {
      case Reduction::kMax:
        return std::numeric_limits<A>::lowest();
      case Reduction::kMin:
        return std::numeric_limits<A>::max();
      case Reduction::kProd:
        return A{1};
      default:
        return A{0};
    }
  }
  template <typename A>
  static bool IsNanValue(A v) {
    if constexpr (std::is_floating_point_v<A>) {
      return std::isnan(v);
    } else {
      return false;
    }
  }
  template <typename A>
  std::vector<A>& Accumulator() {
    if constexpr (std::is_same_v<A, double>) {
      return acc_f_;
    } else {
      return acc_i_;
    }
  }
  template <typename A>
  std::vector<A>& Accumulator2() {
    if constexpr (std::is_same_v<A, double>) {
      return acc_f2_;
    } else {
      return acc_i2_;
    }
  }
  static void Copy(const Tensor& x, Tensor& y) {
    y.Reset(x.dtype(), x.shape());
    if (x.bytes() > 0) std::memcpy(y.raw(), x.raw(), x.bytes());
  }

  Reduction kind_;
  bool keepdims_;
  bool noop_with_empty_axes_;
  bool axes_from_input_;
  std::vector<std::int64_t> attribute_axes_;
  std::vector<std::int64_t> axes_, keep_shape_, out_shape_;
  std::vector<bool> reduced_;
  std::vector<double> acc_f_, acc_f2_;
  std::vector<std::int64_t> acc_i_, acc_i2_;
};

template <bool kMax>
std::unique_ptr<Kernel> ArgKernel(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", 0);
  const bool keepdims = node.attributes.Int("keepdims", 1) != 0;
  const bool last = node.attributes.Int("select_last_index", 0) != 0;
  return MakeKernel([=, shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_attr, x.rank(), "axis"));
    const std::int64_t outer = Product(x.shape(), 0, axis);
    const std::int64_t n = x.dim(axis);
    const std::int64_t inner = Product(x.shape(), axis + 1, x.rank());
    if (n == 0) throw Error("cannot take the arg max/min along an empty axis");
    shape.clear();
    for (std::size_t d = 0; d < x.rank(); ++d) {
      if (d != axis) {
        shape.push_back(x.dim(d));
      } else if (keepdims) {
        shape.push_back(1);
      }
    }
    out[0]->Reset(DType::kInt64, shape);
    std::int64_t* py = out[0]->data<std::int64_t>();
    VisitDType<RSIM_NN_NUMERIC>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      const T* px = x.data<T>();
      for (std::int64_t o = 0; o < outer; ++o) {
        for (std::int64_t i = 0; i < inner; ++i) {
          const T* base = px + o * n * inner + i;
          std::int64_t best = 0;
          for (std::int64_t j = 1; j < n; ++j) {
            const T v = base[j * inner];
            const T b = base[best * inner];
            const bool better = kMax ? (last ? v >= b : v > b) : (last ? v <= b : v < b);
            if (better) best = j;
          }
          py[o * inner + i] = best;
        }
      }
    });
  });
}

}  // namespace

std::unique_ptr<Kernel> CreateReduceSum(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kSum);
}
std::unique_ptr<Kernel> CreateReduceMean(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kMean);
}
std::unique_ptr<Kernel> CreateReduceMax(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kMax);
}
std::unique_ptr<Kernel> CreateReduceMin(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kMin);
}
std::unique_ptr<Kernel> CreateReduceProd(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kProd);
}
std::unique_ptr<Kernel> CreateReduceSumSquare(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kSumSquare);
}
std::unique_ptr<Kernel> CreateReduceL1(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kL1);
}
std::unique_ptr<Kernel> CreateReduceL2(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kL2);
}
std::unique_ptr<Kernel> CreateReduceLogSum(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kLogSum);
}
std::unique_ptr<Kernel> CreateReduceLogSumExp(const NodeInfo& node) {
  return std::make_unique<ReduceKernel>(node, Reduction::kLogSumExp);
}
std::unique_ptr<Kernel> CreateArgMax(const NodeInfo& node) { return ArgKernel<true>(node); }
std::unique_ptr<Kernel> CreateArgMin(const NodeInfo& node) { return ArgKernel<false>(node); }

std::unique_ptr<Kernel> CreateCumSum(const NodeInfo& node) {
  const bool exclusive = node.attributes.Int("exclusive", 0) != 0;
  const bool reverse = node.attributes.Int("reverse", 0) != 0;
  return MakeKernel([exclusive, reverse](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    const Tensor& axis_t = RequireInput(in, 1);
    if (axis_t.size() != 1) {
      throw Error("axis must be a scalar; got shape " + ShapeString(axis_t.shape()));
    }
    const std::int64_t axis_value = axis_t.dtype() == DType::kInt32
                                        ? axis_t.data<std::int32_t>()[0]
                                        : axis_t.data<std::int64_t>()[0];
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_value, x.rank(), "axis"));
    const std::int64_t outer = Product(x.shape(), 0, axis);
    const std::int64_t n = x.dim(axis);
    const std::int64_t inner = Product(x.shape(), axis + 1, x.rank());
    VisitDType<RSIM_NN_NUMERIC>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      using A = std::conditional_t<std::is_floating_point_v<T>, double, std::int64_t>;
      out[0]->Reset(x.dtype(), x.shape());
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      for (std::int64_t o = 0; o < outer; ++o) {
        for (std::int64_t i = 0; i < inner; ++i) {
          const std::int64_t base = o * n * inner + i;
          A sum = 0;
          for (std::int64_t step = 0; step < n; ++step) {
            const std::int64_t j = reverse ? n - 1 - step : step;
            const A v = static_cast<A>(px[base + j * inner]);
            if (exclusive) {
              py[base + j * inner] = SafeCast<T>(sum);
              sum = WrapAdd(sum, v);
            } else {
              sum = WrapAdd(sum, v);
              py[base + j * inner] = SafeCast<T>(sum);
            }
          }
        }
      }
    });
  });
}

}  // namespace rsim::nn::ops
