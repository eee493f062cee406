// Resize (opset 13): nearest, linear and cubic interpolation with every coordinate transformation
// mode of opset 13, as PyTorch's Upsample / interpolate export it. Each mode is separable, so the
// kernel resizes one axis at a time: per axis it builds, for every output index, the input
// indices and weights it reads (1 tap for nearest, 2 for linear, 4 for cubic), then applies them
// as a pass over the tensor. Axes whose taps are the identity are skipped.

#include <algorithm>
#include <cmath>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

enum class Mode { kNearest, kLinear, kCubic };
enum class Transform {
  kHalfPixel,
  kPytorchHalfPixel,
  kAlignCorners,
  kAsymmetric,
  kTfHalfPixelForNn,
  kTfCropAndResize
};
enum class Rounding { kRoundPreferFloor, kRoundPreferCeil, kFloor, kCeil };

template <typename E>
E Choose(const Attributes& attributes, const char* name, const char* fallback,
         std::initializer_list<std::pair<const char*, E>> choices) {
  const std::string value = attributes.String(name, fallback);
  std::string names;
  for (const auto& [text, e] : choices) {
    if (value == text) return e;
    names += (names.empty() ? "" : ", ") + std::string(text);
  }
  throw Error("attribute '" + std::string(name) + "' is '" + value + "'; expected one of " + names);
}

// The taps of one axis: for output index o, taps [o * per, (o + 1) * per) of index/weight, and
// whether the output is outside the crop box (tf_crop_and_resize's extrapolation).
struct AxisTaps {
  std::int64_t per = 1;
  std::vector<std::int64_t> index;
  std::vector<float> weight;
  std::vector<std::uint8_t> outside;
  bool identity = false;
};

class ResizeKernel final : public Kernel {
 public:
  explicit ResizeKernel(const NodeInfo& node)
      : mode_(Choose<Mode>(
            node.attributes, "mode", "nearest",
            {{"nearest", Mode::kNearest}, {"linear", Mode::kLinear}, {"cubic", Mode::kCubic}})),
        transform_(Choose<Transform>(node.attributes, "coordinate_transformation_mode",
                                     "half_pixel",
                                     {{"half_pixel", Transform::kHalfPixel},
                                      {"pytorch_half_pixel", Transform::kPytorchHalfPixel},
                                      {"align_corners", Transform::kAlignCorners},
                                      {"asymmetric", Transform::kAsymmetric},
                                      {"tf_half_pixel_for_nn", Transform::kTfHalfPixelForNn},
                                      {"tf_crop_and_resize", Transform::kTfCropAndResize}})),
        rounding_(Choose<Rounding>(node.attributes, "nearest_mode", "round_prefer_floor",
                                   {{"round_prefer_floor", Rounding::kRoundPreferFloor},
                                    {"round_prefer_ceil", Rounding::kRoundPreferCeil},
                                    {"floor", Rounding::kFloor},
                                    {"ceil", Rounding::kCeil}})),
        cubic_a_(node.attributes.Float("cubic_coeff_a", -0.75f)),
        exclude_outside_(node.attributes.Int("exclude_outside", 0) != 0),
        extrapolation_(node.attributes.Float("extrapolation_value", 0.0f)) {}

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t rank = x.rank();
    ReadTargets(in, x);
    taps_.resize(rank);
    for (std::size_t d = 0; d < rank; ++d) BuildTaps(d, x.dim(d));
    if (mode_ == Mode::kNearest) {
      VisitDType<RSIM_NN_ALL>(x.dtype(), "input X",
                              [&](auto tag) { Apply<decltype(tag)>(x, *out[0]); });
    } else {
      VisitDType<RSIM_NN_FLOATS>(x.dtype(), "input X (linear and cubic modes)",
                                 [&](auto tag) { Apply<decltype(tag)>(x, *out[0]); });
    }
  }

 private:
  // Sets out_dims_ and scales_ from the scales or sizes input (exactly one of them non-empty),
  // and roi_ for tf_crop_and_resize.
  void ReadTargets(Inputs in, const Tensor& x) {
    const std::size_t rank = x.rank();
    const Tensor* roi = in.size() > 1 ? in[1] : nullptr;
    const Tensor* scales = in.size() > 2 ? in[2] : nullptr;
    const Tensor* sizes = in.size() > 3 ? in[3] : nullptr;
    if (scales != nullptr && scales->size() == 0) scales = nullptr;
    if (sizes != nullptr && sizes->size() == 0) sizes = nullptr;
    if ((scales == nullptr) == (sizes == nullptr)) {
      throw Error(std::string("Resize got ") + (scales == nullptr ? "neither" : "both") +
                  " of 'scales' and 'sizes'; expected exactly one non-empty");
    }
    out_dims_.resize(rank);
    scales_.resize(rank);
    lengths_.resize(rank);
    if (scales != nullptr) {
      if (scales->dtype() != DType::kFloat32 || scales->size() != static_cast<std::int64_t>(rank)) {
        throw Error("input 'scales' is " + std::string(DTypeName(scales->dtype())) +
                    ShapeString(scales->shape()) + "; expected float32[" + std::to_string(rank) +
                    "] for input X " + ShapeString(x.shape()));
      }
      for (std::size_t d = 0; d < rank; ++d) {
        const float s = scales->data<float>()[d];
        if (!(s > 0.0f) || !std::isfinite(s)) {
          throw Error("input 'scales' holds " + std::to_string(s) + " at axis " +
                      std::to_string(d) + "; expected a finite value > 0");
        }
        scales_[d] = s;
        out_dims_[d] = static_cast<std::int64_t>(
            std::floor(static_cast<double>(x.dim(d)) * static_cast<double>(s)));
        // the coordinate transforms use the unrounded length (ONNX's reference does)
        lengths_[d] = static_cast<float>(x.dim(d)) * s;
      }
    } else {
      IndexValues(*sizes, "input 'sizes'", out_dims_);
      if (out_dims_.size() != rank) {
        throw Error("input 'sizes' " + ShapeString(out_dims_) + " has " +
                    std::to_string(out_dims_.size()) + " entries; expected " +
                    std::to_string(rank) + " for input X " + ShapeString(x.shape()));
      }
      for (std::size_t d = 0; d < rank; ++d) {
        if (out_dims_[d] < 0) {
          throw Error("input 'sizes' " + ShapeString(out_dims_) + " holds " +
                      std::to_string(out_dims_[d]) + "; expected sizes >= 0");
        }
        lengths_[d] = static_cast<float>(out_dims_[d]);
        scales_[d] =
            x.dim(d) == 0 ? 1.0f : static_cast<float>(out_dims_[d]) / static_cast<float>(x.dim(d));
      }
    }
    ElementCount(out_dims_);  // refuses an absurd target before any buffer is sized
    roi_.assign(2 * rank, 0.0f);
    for (std::size_t d = 0; d < rank; ++d) roi_[rank + d] = 1.0f;
    if (transform_ == Transform::kTfCropAndResize) {
      if (roi == nullptr || roi->size() != static_cast<std::int64_t>(2 * rank)) {
        throw Error("tf_crop_and_resize needs input 'roi' with " + std::to_string(2 * rank) +
                    " values (starts then ends); got " +
                    (roi == nullptr ? std::string("none") : ShapeString(roi->shape())));
      }
      VisitDType<RSIM_NN_FLOATS>(roi->dtype(), "input 'roi'", [&](auto tag) {
        using R = decltype(tag);
        for (std::size_t i = 0; i < 2 * rank; ++i) roi_[i] = static_cast<float>(roi->data<R>()[i]);
      });
    }
  }

  // The input coordinate output index o of axis d maps to.
  float SourceCoordinate(std::size_t d, std::int64_t o, std::int64_t in) const {
    const float scale = scales_[d];
    const float length = lengths_[d];
    const float x = static_cast<float>(o);
    switch (transform_) {
      case Transform::kHalfPixel:
        return (x + 0.5f) / scale - 0.5f;
      case Transform::kPytorchHalfPixel:
        return length > 1.0f ? (x + 0.5f) / scale - 0.5f : 0.0f;
      case Transform::kAlignCorners:
        return length == 1.0f ? 0.0f : x * static_cast<float>(in - 1) / (length - 1.0f);
      case Transform::kAsymmetric:
        return x / scale;
      case Transform::kTfHalfPixelForNn:
        return (x + 0.5f) / scale;
      case Transform::kTfCropAndResize: {
        const std::size_t rank = scales_.size();
        const float start = roi_[d];
        const float end = roi_[rank + d];
        const float extent = static_cast<float>(in - 1);
        return length == 1.0f ? 0.5f * (start + end) * extent
                              : start * extent + x * (end - start) * extent / (length - 1.0f);
      }
    }
    return x;
  }

  void BuildTaps(std::size_t d, std::int64_t in) {
    AxisTaps& t = taps_[d];
    const std::int64_t n_out = out_dims_[d];
    t.per = mode_ == Mode::kNearest ? 1 : mode_ == Mode::kLinear ? 2 : 4;
    const std::size_t total = static_cast<std::size_t>(n_out * t.per);
    t.index.assign(total, 0);
    t.weight.assign(total, 0.0f);
    t.outside.assign(static_cast<std::size_t>(n_out), 0);
    if (in == 0) {
      t.identity = n_out == 0;
      return;
    }
    const std::int64_t last = in - 1;
    for (std::int64_t o = 0; o < n_out; ++o) {
      const float x = SourceCoordinate(d, o, in);
      std::int64_t* idx = t.index.data() + o * t.per;
      float* w = t.weight.data() + o * t.per;
      if (transform_ == Transform::kTfCropAndResize && (x < 0.0f || x > static_cast<float>(last))) {
        t.outside[static_cast<std::size_t>(o)] = 1;
      }
      if (mode_ == Mode::kNearest) {
        idx[0] = std::clamp(Round(x), std::int64_t{0}, last);
        w[0] = 1.0f;
      } else if (mode_ == Mode::kLinear) {
        const float c = std::clamp(x, 0.0f, static_cast<float>(last));
        const std::int64_t i0 = std::min(static_cast<std::int64_t>(c), last);
        const std::int64_t i1 = std::min(i0 + 1, last);
        const float f = c - static_cast<float>(i0);
        idx[0] = i0;
        idx[1] = i1;
        w[0] = 1.0f - f;
        w[1] = f;
      } else {
        const float base = std::floor(x);
        const float s = x - base;
        const std::int64_t i0 = static_cast<std::int64_t>(base) - 1;
        const float a = cubic_a_;
        // Keys' cubic convolution weights for the taps at distances 1 + s, s, 1 - s, 2 - s
        const float s1 = s + 1.0f, s2 = 1.0f - s, s3 = 2.0f - s;
        const float coeffs[4] = {
            ((a * s1 - 5.0f * a) * s1 + 8.0f * a) * s1 - 4.0f * a,
            ((a + 2.0f) * s - (a + 3.0f)) * s * s + 1.0f,
            ((a + 2.0f) * s2 - (a + 3.0f)) * s2 * s2 + 1.0f,
            ((a * s3 - 5.0f * a) * s3 + 8.0f * a) * s3 - 4.0f * a,
        };
        float sum = 0.0f;
        for (int k = 0; k < 4; ++k) {
          const std::int64_t i = i0 + k;
          const bool inside = i >= 0 && i <= last;
          w[k] = exclude_outside_ && !inside ? 0.0f : coeffs[k];
          idx[k] = std::clamp(i, std::int64_t{0}, last);
          sum += w[k];
        }
        if (exclude_outside_ && sum != 0.0f) {
          for (int k = 0; k < 4; ++k) w[k] /= sum;
        }
      }
    }
    // identity: same length, and every output reads its own index with weight 1
    t.identity = n_out == in;
    for (std::int64_t o = 0; o < n_out && t.identity; ++o) {
      if (t.outside[static_cast<std::size_t>(o)] != 0) t.identity = false;
      for (std::int64_t k = 0; k < t.per; ++k) {
        const std::size_t j = static_cast<std::size_t>(o * t.per + k);
        const bool own = t.index[j] == o;
        if ((own && t.weight[j] != 1.0f) || (!own && t.weight[j] != 0.0f)) t.identity = false;
      }
    }
  }

  std::int64_t Round(float x) const {
    switch (rounding_) {
      case Rounding::kFloor:
        return static_cast<std::int64_t>(std::floor(x));
      case Rounding::kCeil:
        return static_cast<std::int64_t>(std::ceil(x));
      case Rounding::kRoundPreferFloor:
      case Rounding::kRoundPreferCeil: {
        const float f = std::floor(x);
        if (x - f == 0.5f) {
          return static_cast<std::int64_t>(rounding_ == Rounding::kRoundPreferFloor ? f : f + 1.0f);
        }
        return static_cast<std::int64_t>(std::round(x));
      }
    }
    return 0;
  }

  template <typename T>
  void Apply(const Tensor& x, Tensor& y) {
    const std::size_t rank = x.rank();
    std::size_t passes = 0;
    for (std::size_t d = 0; d < rank; ++d) passes += taps_[d].identity ? 0 : 1;
    y.Reset(x.dtype(), out_dims_);
    if (passes == 0) {
      std::copy(x.data<T>(), x.data<T>() + x.size(), y.data<T>());
      return;
    }
    shape_.assign(x.shape().begin(), x.shape().end());
    const Tensor* src = &x;
    std::size_t done = 0;
    for (std::size_t d = 0; d < rank; ++d) {
      if (taps_[d].identity) continue;
      shape_[d] = out_dims_[d];
      ++done;
      Tensor* dst = done == passes ? &y : (done % 2 == 1 ? &ping_ : &pong_);
      if (dst != &y) dst->Reset(x.dtype(), shape_);
      Pass<T>(*src, d, *dst);
      src = dst;
    }
  }

  // Resizes axis d of `src` into `dst` (whose shape already has the new length there).
  template <typename T>
  void Pass(const Tensor& src, std::size_t d, Tensor& dst) const {
    const AxisTaps& t = taps_[d];
    const std::int64_t outer = Product(src.shape(), 0, d);
    const std::int64_t n_in = src.dim(d);
    const std::int64_t n_out = dst.dim(d);
    const std::int64_t inner = Product(src.shape(), d + 1, src.rank());
    const T* ps = src.data<T>();
    T* pd = dst.data<T>();
    for (std::int64_t b = 0; b < outer; ++b) {
      const T* sb = ps + b * n_in * inner;
      for (std::int64_t o = 0; o < n_out; ++o) {
        T* row = pd + (b * n_out + o) * inner;
        if (t.outside[static_cast<std::size_t>(o)] != 0) {
          std::fill(row, row + inner, static_cast<T>(extrapolation_));
          continue;
        }
        const std::int64_t* idx = t.index.data() + o * t.per;
        const float* w = t.weight.data() + o * t.per;
        if constexpr (std::is_floating_point_v<T>) {
          if (t.per > 1) {
            const T* r0 = sb + idx[0] * inner;
            const T w0 = static_cast<T>(w[0]);
            for (std::int64_t i = 0; i < inner; ++i) row[i] = w0 * r0[i];
            for (std::int64_t k = 1; k < t.per; ++k) {
              const T* rk = sb + idx[k] * inner;
              const T wk = static_cast<T>(w[k]);
              for (std::int64_t i = 0; i < inner; ++i) row[i] += wk * rk[i];
            }
            continue;
          }
        }
        const T* r0 = sb + idx[0] * inner;
        std::copy(r0, r0 + inner, row);
      }
    }
  }

  Mode mode_;
  Transform transform_;
  Rounding rounding_;
  float cubic_a_;
  bool exclude_outside_;
  float extrapolation_;
  std::vector<std::int64_t> out_dims_;
  std::vector<float> scales_;
  std::vector<float> lengths_;  // the output length per axis, unrounded: input * scale
  std::vector<float> roi_;
  std::vector<AxisTaps> taps_;
  std::vector<std::int64_t> shape_;
  Tensor ping_, pong_;
};

}  // namespace

std::unique_ptr<Kernel> CreateResize(const NodeInfo& node) {
  return std::make_unique<ResizeKernel>(node);
}

}  // namespace rsim::nn::ops
