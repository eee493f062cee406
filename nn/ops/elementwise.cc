// Elementwise ops with numpy broadcasting: arithmetic, math functions, activations, comparisons,
// logic, Where, Clip, the variadic Min/Max/Sum/Mean, Cast.

#include <algorithm>
#include <bit>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

template <typename T>
bool IsNan(T x) {
  if constexpr (std::is_floating_point_v<T>) {
    return std::isnan(x);
  } else {
    return false;
  }
}

void CheckSameType(const Tensor& a, const Tensor& b) {
  if (a.dtype() != b.dtype()) {
    throw Error("input element types differ: " + std::string(DTypeName(a.dtype())) + " and " +
                std::string(DTypeName(b.dtype())) + "; expected the same type");
  }
}

// y = f(x) for the element types Ts; the output has x's type. Runs in place: each y[i] is
// written after x[i] is read.
template <typename... Ts, typename F>
std::unique_ptr<Kernel> Unary(F f) {
  return MakeInPlaceKernel([f](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    VisitDType<Ts...>(x.dtype(), "input 0", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), x.shape());
      const T* a = x.data<T>();
      T* y = out[0]->data<T>();
      for (std::int64_t i = 0; i < x.size(); ++i) y[i] = static_cast<T>(f(a[i]));
    });
  });
}

// y = f(a, b) with broadcasting; a and b share a type among Ts; the result type is R, or the
// inputs' type when R is void. With R void it runs in place on a (a residual Add, a scale): each
// y element is written after the a element at the same index is read; an a that broadcasts
// (smaller than y) is first copied aside.
template <typename R, typename... Ts, typename F>
std::unique_ptr<Kernel> Binary(F f) {
  auto run = [f, shape = std::vector<std::int64_t>(), aside = Tensor()](Inputs in,
                                                                        Outputs out) mutable {
    const Tensor* a_in = &RequireInput(in, 0);
    const Tensor& b = RequireInput(in, 1);
    CheckSameType(*a_in, b);
    BroadcastShapes(a_in->shape(), b.shape(), shape);
    if (a_in == out[0] &&
        !std::equal(shape.begin(), shape.end(), a_in->shape().begin(), a_in->shape().end())) {
      aside.Reset(a_in->dtype(), a_in->shape());
      if (a_in->bytes() > 0) std::memcpy(aside.raw(), a_in->raw(), a_in->bytes());
      a_in = &aside;
    }
    const Tensor& a = *a_in;
    VisitDType<Ts...>(a.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      using Out = std::conditional_t<std::is_void_v<R>, T, R>;
      out[0]->Reset(DTypeOf<Out>(), shape);
      const T* pa = a.data<T>();
      const T* pb = b.data<T>();
      Out* y = out[0]->data<Out>();
      const BroadcastLoop<2> loop(shape, {a.shape(), b.shape()});
      // Rows of equal shapes, and of a bias or a scale broadcast along them, in loops the
      // compiler vectorises; anything else element by element.
      loop.RunRows([&](std::int64_t o, const std::array<std::int64_t, 2>& off, std::int64_t n,
                       const std::array<std::int64_t, 2>& step) {
        const T* ra = pa + off[0];
        const T* rb = pb + off[1];
        Out* ry = y + o;
        if (step[0] == 1 && step[1] == 1) {
          for (std::int64_t j = 0; j < n; ++j) ry[j] = static_cast<Out>(f(ra[j], rb[j]));
        } else if (step[0] == 1 && step[1] == 0) {
          const T vb = *rb;
          for (std::int64_t j = 0; j < n; ++j) ry[j] = static_cast<Out>(f(ra[j], vb));
        } else if (step[0] == 0 && step[1] == 1) {
          const T va = *ra;
          for (std::int64_t j = 0; j < n; ++j) ry[j] = static_cast<Out>(f(va, rb[j]));
        } else {
          for (std::int64_t j = 0; j < n; ++j) {
            ry[j] = static_cast<Out>(f(ra[j * step[0]], rb[j * step[1]]));
          }
        }
      });
    });
  };
  if constexpr (std::is_void_v<R>) {
    return MakeInPlaceKernel(std::move(run));
  } else {
    return MakeKernel(std::move(run));
  }
}

// Min, Max, Sum, Mean: any number of inputs of one type, broadcast together.
template <typename... Ts, typename F>
std::unique_ptr<Kernel> Variadic(F f, bool mean) {
  return MakeKernel([f, mean, shape = std::vector<std::int64_t>(),
                     shapes = std::vector<std::span<const std::int64_t>>()](Inputs in,
                                                                            Outputs out) mutable {
    if (in.empty()) throw Error("needs at least one input");
    shapes.clear();
    for (std::size_t k = 0; k < in.size(); ++k) {
      const Tensor& t = RequireInput(in, k);
      CheckSameType(*in[0], t);
      shapes.push_back(t.shape());
    }
    BroadcastShapes(shapes, shape);
    VisitDType<Ts...>(in[0]->dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      Tensor& result = *out[0];
      result.Reset(in[0]->dtype(), shape);
      T* y = result.data<T>();
      const T* p0 = in[0]->data<T>();
      BroadcastLoop<1>(shape, {in[0]->shape()})
          .Run([&](std::int64_t o, const std::array<std::int64_t, 1>& off) { y[o] = p0[off[0]]; });
      for (std::size_t k = 1; k < in.size(); ++k) {
        const T* pk = in[k]->data<T>();
        BroadcastLoop<1>(shape, {in[k]->shape()})
            .Run([&](std::int64_t o, const std::array<std::int64_t, 1>& off) {
              y[o] = static_cast<T>(f(y[o], pk[off[0]]));
            });
      }
      if (mean) {
        if constexpr (std::is_floating_point_v<T>) {
          const T n = static_cast<T>(in.size());
          for (std::int64_t i = 0; i < result.size(); ++i) y[i] /= n;
        }
      }
    });
  });
}

template <typename T>
T CheckedDiv(T a, T b) {
  if constexpr (std::is_integral_v<T>) {
    if (b == 0) throw Error("integer division by zero");
    if constexpr (std::is_signed_v<T>) {
      if (b == -1) return WrapNeg(a);  // INT_MIN / -1 overflows in C++
    }
  }
  return a / b;
}

template <typename T>
T Sigmoid(T x) {
  if (x >= 0) return T(1) / (T(1) + std::exp(-x));
  const T e = std::exp(x);
  return e / (T(1) + e);
}

}  // namespace

// arithmetic
std::unique_ptr<Kernel> CreateAdd(const NodeInfo&) {
  return Binary<void, RSIM_NN_NUMERIC>([](auto a, auto b) { return WrapAdd(a, b); });
}
std::unique_ptr<Kernel> CreateSub(const NodeInfo&) {
  return Binary<void, RSIM_NN_NUMERIC>([](auto a, auto b) { return WrapSub(a, b); });
}
std::unique_ptr<Kernel> CreateMul(const NodeInfo&) {
  return Binary<void, RSIM_NN_NUMERIC>([](auto a, auto b) { return WrapMul(a, b); });
}
std::unique_ptr<Kernel> CreateDiv(const NodeInfo&) {
  return Binary<void, RSIM_NN_NUMERIC>([](auto a, auto b) { return CheckedDiv(a, b); });
}

std::unique_ptr<Kernel> CreateMod(const NodeInfo& node) {
  const bool fmod = node.attributes.Int("fmod", 0) != 0;
  return MakeKernel([fmod, shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& a = RequireInput(in, 0);
    const Tensor& b = RequireInput(in, 1);
    CheckSameType(a, b);
    BroadcastShapes(a.shape(), b.shape(), shape);
    VisitDType<RSIM_NN_NUMERIC>(a.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      if constexpr (std::is_floating_point_v<T>) {
        if (!fmod) throw Error("floating-point inputs need fmod=1 (the ONNX rule); got fmod=0");
      }
      out[0]->Reset(a.dtype(), shape);
      const T* pa = a.data<T>();
      const T* pb = b.data<T>();
      T* y = out[0]->data<T>();
      BroadcastLoop<2>(shape, {a.shape(), b.shape()})
          .Run([&](std::int64_t o, const std::array<std::int64_t, 2>& off) {
            const T x = pa[off[0]];
            const T d = pb[off[1]];
            if constexpr (std::is_floating_point_v<T>) {
              y[o] = std::fmod(x, d);
            } else {
              if (d == 0) throw Error("integer modulo by zero");
              T r = 0;
              if constexpr (std::is_signed_v<T>) {
                r = d == -1 ? T{0} : static_cast<T>(x % d);  // INT_MIN % -1 overflows in C++
                // fmod=0: the result takes the divisor's sign (Python's %)
                if (!fmod && r != 0 && ((r < 0) != (d < 0))) r = WrapAdd(r, d);
              } else {
                r = static_cast<T>(x % d);
              }
              y[o] = r;
            }
          });
    });
  });
}

std::unique_ptr<Kernel> CreatePow(const NodeInfo&) {
  return MakeKernel([shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& a = RequireInput(in, 0);
    const Tensor& b = RequireInput(in, 1);
    BroadcastShapes(a.shape(), b.shape(), shape);
    VisitDType<RSIM_NN_SIGNED>(a.dtype(), "base", [&](auto base_tag) {
      using T = decltype(base_tag);
      VisitDType<RSIM_NN_SIGNED>(b.dtype(), "exponent", [&](auto exp_tag) {
        using E = decltype(exp_tag);
        out[0]->Reset(a.dtype(), shape);
        const T* pa = a.data<T>();
        const E* pb = b.data<E>();
        T* y = out[0]->data<T>();
        BroadcastLoop<2>(shape, {a.shape(), b.shape()})
            .Run([&](std::int64_t o, const std::array<std::int64_t, 2>& off) {
              const double v =
                  std::pow(static_cast<double>(pa[off[0]]), static_cast<double>(pb[off[1]]));
              y[o] = SafeCast<T>(v);
            });
      });
    });
  });
}

// math functions (float types)
std::unique_ptr<Kernel> CreateSqrt(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::sqrt(x); });
}
std::unique_ptr<Kernel> CreateExp(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::exp(x); });
}
std::unique_ptr<Kernel> CreateLog(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::log(x); });
}
std::unique_ptr<Kernel> CreateErf(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::erf(x); });
}
std::unique_ptr<Kernel> CreateTanh(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::tanh(x); });
}
std::unique_ptr<Kernel> CreateSin(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::sin(x); });
}
std::unique_ptr<Kernel> CreateCos(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::cos(x); });
}
std::unique_ptr<Kernel> CreateReciprocal(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return decltype(x)(1) / x; });
}
std::unique_ptr<Kernel> CreateFloor(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::floor(x); });
}
std::unique_ptr<Kernel> CreateCeil(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return std::ceil(x); });
}
std::unique_ptr<Kernel> CreateNeg(const NodeInfo&) {
  return Unary<RSIM_NN_SIGNED>([](auto x) { return WrapNeg(x); });
}
std::unique_ptr<Kernel> CreateAbs(const NodeInfo&) {
  return Unary<RSIM_NN_NUMERIC>([](auto x) {
    using T = decltype(x);
    if constexpr (std::is_unsigned_v<T>) {
      return x;
    } else {
      return x < 0 ? WrapNeg(x) : x;
    }
  });
}
std::unique_ptr<Kernel> CreateSign(const NodeInfo&) {
  return Unary<RSIM_NN_NUMERIC>([](auto x) {
    using T = decltype(x);
    if (IsNan(x)) return x;
    return static_cast<T>((x > T(0)) - (x < T(0)));
  });
}

// activations
// max(x, 0) on the bits, because GCC compiles the float comparison to a branch, and on
// activations whose sign is a coin toss that branch mispredicts half the time (10 ns an element,
// as long as the convolution before it). NaN stays NaN, as in ONNX's reference (numpy's clip).
template <typename T>
T ReluOf(T x) {
  if constexpr (std::is_floating_point_v<T>) {
    using Bits = std::conditional_t<sizeof(T) == 4, std::uint32_t, std::uint64_t>;
    const Bits keep = static_cast<Bits>(x < T(0)) - 1;  // all ones unless x < 0 (false for NaN)
    return std::bit_cast<T>(std::bit_cast<Bits>(x) & keep);
  } else {
    return x < T(0) ? T(0) : x;
  }
}

std::unique_ptr<Kernel> CreateRelu(const NodeInfo&) {
  return Unary<RSIM_NN_SIGNED>([](auto x) { return ReluOf(x); });
}
std::unique_ptr<Kernel> CreateSigmoid(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return Sigmoid(x); });
}
std::unique_ptr<Kernel> CreateSoftplus(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) {
    // log(1 + e^x) without overflow for large x
    return x > 0 ? x + std::log1p(std::exp(-x)) : std::log1p(std::exp(x));
  });
}
std::unique_ptr<Kernel> CreateSoftsign(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) { return x / (decltype(x)(1) + std::abs(x)); });
}
std::unique_ptr<Kernel> CreateLeakyRelu(const NodeInfo& node) {
  const double alpha = node.attributes.Float("alpha", 0.01f);
  return Unary<RSIM_NN_FLOATS>([alpha](auto x) {
    using T = decltype(x);
    return x >= T(0) ? x : static_cast<T>(alpha) * x;
  });
}
std::unique_ptr<Kernel> CreateElu(const NodeInfo& node) {
  const double alpha = node.attributes.Float("alpha", 1.0f);
  return Unary<RSIM_NN_FLOATS>([alpha](auto x) {
    using T = decltype(x);
    return x >= T(0) ? x : static_cast<T>(alpha) * (std::exp(x) - T(1));
  });
}
std::unique_ptr<Kernel> CreateSelu(const NodeInfo& node) {
  const double alpha = node.attributes.Float("alpha", 1.67326319217681884765625f);
  const double gamma = node.attributes.Float("gamma", 1.05070102214813232421875f);
  return Unary<RSIM_NN_FLOATS>([alpha, gamma](auto x) {
    using T = decltype(x);
    return static_cast<T>(gamma) * (x > T(0) ? x : static_cast<T>(alpha) * (std::exp(x) - T(1)));
  });
}
std::unique_ptr<Kernel> CreateHardSigmoid(const NodeInfo& node) {
  const double alpha = node.attributes.Float("alpha", 0.2f);
  const double beta = node.attributes.Float("beta", 0.5f);
  return Unary<RSIM_NN_FLOATS>([alpha, beta](auto x) {
    using T = decltype(x);
    return std::clamp(static_cast<T>(alpha) * x + static_cast<T>(beta), T(0), T(1));
  });
}
std::unique_ptr<Kernel> CreateHardSwish(const NodeInfo&) {
  return Unary<RSIM_NN_FLOATS>([](auto x) {
    using T = decltype(x);
    return x * std::clamp(x / T(6) + T(0.5), T(0), T(1));
  });
}
std::unique_ptr<Kernel> CreatePRelu(const NodeInfo&) {
  return Binary<void, RSIM_NN_FLOATS>([](auto x, auto slope) { return x < 0 ? slope * x : x; });
}

// comparisons and logic
std::unique_ptr<Kernel> CreateEqual(const NodeInfo&) {
  return Binary<bool, RSIM_NN_ALL>([](auto a, auto b) { return a == b; });
}
std::unique_ptr<Kernel> CreateLess(const NodeInfo&) {
  return Binary<bool, RSIM_NN_NUMERIC>([](auto a, auto b) { return a < b; });
}
std::unique_ptr<Kernel> CreateLessOrEqual(const NodeInfo&) {
  return Binary<bool, RSIM_NN_NUMERIC>([](auto a, auto b) { return a <= b; });
}
std::unique_ptr<Kernel> CreateGreater(const NodeInfo&) {
  return Binary<bool, RSIM_NN_NUMERIC>([](auto a, auto b) { return a > b; });
}
std::unique_ptr<Kernel> CreateGreaterOrEqual(const NodeInfo&) {
  return Binary<bool, RSIM_NN_NUMERIC>([](auto a, auto b) { return a >= b; });
}
std::unique_ptr<Kernel> CreateAnd(const NodeInfo&) {
  return Binary<bool, bool>([](bool a, bool b) { return a && b; });
}
std::unique_ptr<Kernel> CreateOr(const NodeInfo&) {
  return Binary<bool, bool>([](bool a, bool b) { return a || b; });
}
std::unique_ptr<Kernel> CreateXor(const NodeInfo&) {
  return Binary<bool, bool>([](bool a, bool b) { return a != b; });
}
std::unique_ptr<Kernel> CreateNot(const NodeInfo&) {
  return Unary<bool>([](bool x) { return !x; });
}

std::unique_ptr<Kernel> CreateWhere(const NodeInfo&) {
  return MakeKernel([shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& cond = RequireInput(in, 0);
    const Tensor& x = RequireInput(in, 1);
    const Tensor& y = RequireInput(in, 2);
    if (cond.dtype() != DType::kBool) {
      throw Error("condition must be bool; got " + std::string(DTypeName(cond.dtype())));
    }
    CheckSameType(x, y);
    const std::array<std::span<const std::int64_t>, 3> shapes = {cond.shape(), x.shape(),
                                                                 y.shape()};
    BroadcastShapes(shapes, shape);
    VisitDType<RSIM_NN_ALL>(x.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), shape);
      const bool* c = cond.data<bool>();
      const T* px = x.data<T>();
      const T* py = y.data<T>();
      T* r = out[0]->data<T>();
      BroadcastLoop<3>(shape, shapes)
          .Run([&](std::int64_t o, const std::array<std::int64_t, 3>& off) {
            r[o] = c[off[0]] ? px[off[1]] : py[off[2]];
          });
    });
  });
}

std::unique_ptr<Kernel> CreateClip(const NodeInfo&) {
  return MakeKernel([](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    VisitDType<RSIM_NN_NUMERIC>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      const T lo = ScalarInput<T>(in, 1, std::numeric_limits<T>::lowest());
      const T hi = ScalarInput<T>(in, 2, std::numeric_limits<T>::max());
      out[0]->Reset(x.dtype(), x.shape());
      const T* a = x.data<T>();
      T* y = out[0]->data<T>();
      for (std::int64_t i = 0; i < x.size(); ++i) {
        const T v = a[i] < lo ? lo : a[i];
        y[i] = v > hi ? hi : v;
      }
    });
  });
}

std::unique_ptr<Kernel> CreateMax(const NodeInfo&) {
  return Variadic<RSIM_NN_NUMERIC>([](auto a, auto b) { return (a >= b || IsNan(a)) ? a : b; },
                                   false);
}
std::unique_ptr<Kernel> CreateMin(const NodeInfo&) {
  return Variadic<RSIM_NN_NUMERIC>([](auto a, auto b) { return (a <= b || IsNan(a)) ? a : b; },
                                   false);
}
std::unique_ptr<Kernel> CreateSum(const NodeInfo&) {
  return Variadic<RSIM_NN_NUMERIC>([](auto a, auto b) { return WrapAdd(a, b); }, false);
}
std::unique_ptr<Kernel> CreateMean(const NodeInfo&) {
  return Variadic<RSIM_NN_FLOATS>([](auto a, auto b) { return a + b; }, true);
}

std::unique_ptr<Kernel> CreateCast(const NodeInfo& node) {
  const int to = static_cast<int>(node.attributes.Int("to", 0));
  const std::optional<DType> target = DTypeFromOnnx(to);
  if (!target) {
    throw UnsupportedError(
        "cast to " + OnnxTypeName(to) +
        " is not supported; expected FLOAT, DOUBLE, INT32, INT64, UINT8 or BOOL");
  }
  return MakeKernel([target = *target](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    out[0]->Reset(target, x.shape());
    VisitDType<RSIM_NN_ALL>(x.dtype(), "input", [&](auto from_tag) {
      using S = decltype(from_tag);
      VisitDType<RSIM_NN_ALL>(target, "target", [&](auto to_tag) {
        using T = decltype(to_tag);
        const S* a = x.data<S>();
        T* y = out[0]->data<T>();
        for (std::int64_t i = 0; i < x.size(); ++i) y[i] = SafeCast<T>(a[i]);
      });
    });
  });
}

}  // namespace rsim::nn::ops
