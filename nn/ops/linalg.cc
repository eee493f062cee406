// Matrix products: MatMul (numpy matmul: batched, broadcast, 1-D promotion) and Gemm, on Eigen,
// which is built without OpenMP here, so every product runs on the calling thread. Float32
// MatMuls at least kMinSgemmColumns wide run on the AVX2/AVX-512 sgemm instead (sgemm.h), and
// narrower ones by a constant weight on AVX2 dot products (vector_math.h).

#include <algorithm>

#include <Eigen/Core>

#include "nn/kernel_path.h"
#include "nn/ops/common.h"
#include "nn/ops/ops.h"
#include "nn/ops/sgemm.h"
#include "nn/ops/vector_math.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

// Narrower products stay on Eigen: the sgemm's tile is 16 (AVX2) or 32 (AVX-512) columns wide,
// and the padding would be most of the work.
constexpr std::int64_t kMinSgemmColumns = 16;

template <typename T>
using RowMatrix = Eigen::Matrix<T, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
template <typename T>
using ConstMap = Eigen::Map<const RowMatrix<T>>;
template <typename T>
using Map = Eigen::Map<RowMatrix<T>>;

class MatMulKernel final : public Kernel {
 public:
  void Run(Inputs in, Outputs out) override {
    const Tensor& a = RequireInput(in, 0);
    const Tensor& b = RequireInput(in, 1);
    if (a.dtype() != b.dtype()) {
      throw Error("input element types differ: " + std::string(DTypeName(a.dtype())) + " and " +
                  std::string(DTypeName(b.dtype())));
    }
    if (a.rank() == 0 || b.rank() == 0) throw Error("MatMul inputs must have rank >= 1");
    // 1-D operands are promoted to matrices: [K] -> [1, K] for a, [K] -> [K, 1] for b
    a_shape_.assign(a.shape().begin(), a.shape().end());
    b_shape_.assign(b.shape().begin(), b.shape().end());
    if (a.rank() == 1) a_shape_.insert(a_shape_.begin(), 1);
    if (b.rank() == 1) b_shape_.push_back(1);
    const std::int64_t m = a_shape_[a_shape_.size() - 2];
    const std::int64_t k = a_shape_.back();
    const std::int64_t kb = b_shape_[b_shape_.size() - 2];
    const std::int64_t n = b_shape_.back();
    if (k != kb) {
      throw Error("inner dimensions differ: " + ShapeString(a.shape()) + " x " +
                  ShapeString(b.shape()) + " (" + std::to_string(k) + " vs " + std::to_string(kb) +
                  ")");
    }
    const std::span<const std::int64_t> a_batch(a_shape_.data(), a_shape_.size() - 2);
    const std::span<const std::int64_t> b_batch(b_shape_.data(), b_shape_.size() - 2);
    BroadcastShapes(a_batch, b_batch, batch_);
    out_shape_.assign(batch_.begin(), batch_.end());
    if (a.rank() > 1) out_shape_.push_back(m);
    if (b.rank() > 1) out_shape_.push_back(n);
    VisitDType<RSIM_NN_FLOATS>(a.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(a.dtype(), out_shape_);
      const T* pa = a.data<T>();
      const T* pb = b.data<T>();
      T* py = out[0]->data<T>();
      const BroadcastLoop<2> loop(batch_, {a_batch, b_batch});
      if constexpr (std::is_same_v<T, float>) {
        // Attention's products (scores, weighted values): B is packed per product, a copy of
        // k x n floats against m x k x n multiply-adds.
        if (n >= kMinSgemmColumns && PackedSgemm::Available()) {
          loop.Run([&](std::int64_t o, const std::array<std::int64_t, 2>& off) {
            right_.PackB(pb + off[1] * k * n, k, n, n);
            right_.Multiply(pa + off[0] * m * k, m, k, Epilogue{}, py + o * m * n, n);
          });
          return;
        }
      }
      loop.Run([&](std::int64_t o, const std::array<std::int64_t, 2>& off) {
        const ConstMap<T> am(pa + off[0] * m * k, m, k);
        const ConstMap<T> bm(pb + off[1] * k * n, k, n);
        Map<T> ym(py + o * m * n, m, n);
        ym.noalias() = am * bm;
      });
    });
  }

 private:
  std::vector<std::int64_t> a_shape_, b_shape_, batch_, out_shape_;
  RightPackedSgemm right_;
};

// For a product of x [..., k] by a constant float32 weight [k, n] (k > 0): checks x, gives y its
// shape [..., n] (a 1-D x gives [n]: numpy's promotion and its removal) and returns the number
// of rows of x. `shape` is the caller's reusable storage.
std::int64_t StartConstantWeightProduct(const Tensor& x, std::int64_t k, std::int64_t n,
                                        std::vector<std::int64_t>& shape, Tensor& y) {
  if (x.dtype() != DType::kFloat32) {
    throw Error("input element types differ: " + std::string(DTypeName(x.dtype())) +
                " and float32");
  }
  if (x.rank() == 0) throw Error("MatMul inputs must have rank >= 1");
  if (x.shape().back() != k) {
    throw Error("inner dimensions differ: " + ShapeString(x.shape()) + " x [" + std::to_string(k) +
                ", " + std::to_string(n) + "] (" + std::to_string(x.shape().back()) + " vs " +
                std::to_string(k) + ")");
  }
  shape.assign(x.shape().begin(), x.shape().end());
  shape.back() = n;
  y.Reset(DType::kFloat32, shape);
  return x.size() / k;
}

// x [..., k] times a constant weight W [k, n] (every linear layer torch exports): W is packed
// once, at load, and x is read in place. Eigen's SSE product left the transformer policies'
// linear layers about 2.5x behind ONNX Runtime. The linear layer's bias Add and a Relu after it
// are fused into the product's store (Absorb), saving a pass over the output each.
class ConstantWeightMatMulKernel final : public Kernel {
 public:
  explicit ConstantWeightMatMulKernel(const Tensor& weight)
      : k_(weight.shape()[0]), n_(weight.shape()[1]) {
    packed_.PackB(weight.data<float>(), k_, n_, n_);
  }
  // A Gemm's: W [k, n], or W^T when `transposed` (W given as [n, k]), and a bias [n] or none.
  ConstantWeightMatMulKernel(const float* weight, std::int64_t k, std::int64_t n, bool transposed,
                             const float* bias)
      : k_(k), n_(n) {
    if (transposed) {
      std::vector<float> w(static_cast<std::size_t>(k * n));
      for (std::int64_t j = 0; j < n; ++j) {
        for (std::int64_t p = 0; p < k; ++p) w[p * n + j] = weight[j * k + p];
      }
      packed_.PackB(w.data(), k_, n_, n_);
    } else {
      packed_.PackB(weight, k_, n_, n_);
    }
    if (bias != nullptr) bias_.assign(bias, bias + n);
  }

  bool Absorb(const NodeInfo& next, std::size_t input) override {
    if (next.op == "Relu" && !relu_) {
      relu_ = true;
      return true;
    }
    // + bias [n]: the output keeps its shape. The bias goes before any ReLU, as in the graph.
    if (next.op != "Add" || relu_ || !bias_.empty() || next.constant_inputs.size() != 2) {
      return false;
    }
    const Tensor* bias = next.constant_inputs[1 - input];
    if (bias == nullptr || bias->dtype() != DType::kFloat32 || bias->rank() != 1 ||
        bias->dim(0) != n_) {
      return false;
    }
    bias_.assign(bias->data<float>(), bias->data<float>() + n_);
    return true;
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& a = RequireInput(in, 0);
    const std::int64_t rows = StartConstantWeightProduct(a, k_, n_, out_shape_, *out[0]);
    if (rows == 0) return;
    const Epilogue epilogue{nullptr, bias_.empty() ? nullptr : bias_.data(), relu_};
    packed_.Multiply(a.data<float>(), rows, k_, epilogue, out[0]->data<float>(), n_);
  }

 private:
  std::int64_t k_, n_;
  RightPackedSgemm packed_;
  std::vector<float> bias_;  // an absorbed Add's [n] bias, or empty
  bool relu_ = false;        // an absorbed Relu
  std::vector<std::int64_t> out_shape_;
};

// x [..., k] times a constant weight W [k, n] narrower than an sgemm tile (a spatial softmax's
// [h*w, 2] coordinate grid): n dot products per row of x, W stored transposed so that each is
// two contiguous reads, up to four of them per pass over the row. Eigen's product took 0.2 ms
// for the in-tree ACT's [16, 12288] x [12288, 2], ten times what reading the operands costs.
class NarrowConstantWeightMatMulKernel final : public Kernel {
 public:
  explicit NarrowConstantWeightMatMulKernel(const Tensor& weight)
      : k_(weight.shape()[0]), n_(weight.shape()[1]) {
    transposed_.resize(static_cast<std::size_t>(k_ * n_));
    const float* w = weight.data<float>();
    for (std::int64_t i = 0; i < k_; ++i) {
      for (std::int64_t j = 0; j < n_; ++j) transposed_[j * k_ + i] = w[i * n_ + j];
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& a = RequireInput(in, 0);
    const std::int64_t rows = StartConstantWeightProduct(a, k_, n_, out_shape_, *out[0]);
    const float* x = a.data<float>();
    float* y = out[0]->data<float>();
    for (std::int64_t r = 0; r < rows; ++r) {
      for (std::int64_t j = 0; j < n_; j += 4) {
        DotProducts(x + r * k_, transposed_.data() + j * k_, k_, k_,
                    static_cast<int>(std::min<std::int64_t>(4, n_ - j)), y + r * n_ + j);
      }
    }
  }

 private:
  std::int64_t k_, n_;
  std::vector<float> transposed_;  // [n][k]
  std::vector<std::int64_t> out_shape_;
};

class GemmKernel final : public Kernel {
 public:
  explicit GemmKernel(const NodeInfo& node)
      : alpha_(node.attributes.Float("alpha", 1.0f)),
        beta_(node.attributes.Float("beta", 1.0f)),
        trans_a_(node.attributes.Int("transA", 0) != 0),
        trans_b_(node.attributes.Int("transB", 0) != 0) {}

  void Run(Inputs in, Outputs out) override {
    const Tensor& a = RequireInput(in, 0);
    const Tensor& b = RequireInput(in, 1);
    const Tensor* c = in.size() > 2 ? in[2] : nullptr;
    if (a.rank() != 2 || b.rank() != 2) {
      throw Error("Gemm needs 2-D A and B; got " + ShapeString(a.shape()) + " and " +
                  ShapeString(b.shape()));
    }
    if (a.dtype() != b.dtype() || (c != nullptr && c->dtype() != a.dtype())) {
      throw Error("input element types differ");
    }
    const std::int64_t m = trans_a_ ? a.dim(1) : a.dim(0);
    const std::int64_t k = trans_a_ ? a.dim(0) : a.dim(1);
    const std::int64_t kb = trans_b_ ? b.dim(1) : b.dim(0);
    const std::int64_t n = trans_b_ ? b.dim(0) : b.dim(1);
    if (k != kb) {
      throw Error("inner dimensions differ: A " + ShapeString(a.shape()) +
                  (trans_a_ ? " (transposed)" : "") + ", B " + ShapeString(b.shape()) +
                  (trans_b_ ? " (transposed)" : ""));
    }
    const std::array<std::int64_t, 2> y_shape = {m, n};
    if (c != nullptr) {
      // C broadcasts one way, to [M, N]
      BroadcastShapes(c->shape(), y_shape, check_);
      if (check_.size() != 2 || check_[0] != m || check_[1] != n) {
        throw Error("C of shape " + ShapeString(c->shape()) + " does not broadcast to [" +
                    std::to_string(m) + ", " + std::to_string(n) + "]");
      }
    }
    VisitDType<RSIM_NN_FLOATS>(a.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(a.dtype(), y_shape);
      const ConstMap<T> am(a.data<T>(), a.dim(0), a.dim(1));
      const ConstMap<T> bm(b.data<T>(), b.dim(0), b.dim(1));
      Map<T> ym(out[0]->data<T>(), m, n);
      const T alpha = static_cast<T>(alpha_);
      if (trans_a_ && trans_b_) {
        ym.noalias() = alpha * (am.transpose() * bm.transpose());
      } else if (trans_a_) {
        ym.noalias() = alpha * (am.transpose() * bm);
      } else if (trans_b_) {
        ym.noalias() = alpha * (am * bm.transpose());
      } else {
        ym.noalias() = alpha * (am * bm);
      }
      if (c != nullptr && beta_ != 0.0f) {
        const T beta = static_cast<T>(beta_);
        const T* pc = c->data<T>();
        T* py = out[0]->data<T>();
        BroadcastLoop<1>(y_shape, {c->shape()})
            .Run([&](std::int64_t o, const std::array<std::int64_t, 1>& off) {
              py[o] += beta * pc[off[0]];
            });
      }
    });
  }

 private:
  float alpha_, beta_;
  bool trans_a_, trans_b_;
  std::vector<std::int64_t> check_;
};

}  // namespace

std::unique_ptr<Kernel> CreateMatMul(const NodeInfo& node) {
  const Tensor* weight = node.constant_inputs.size() > 1 ? node.constant_inputs[1] : nullptr;
  // (an empty weight, K or N zero, stays on Eigen, which gives the zeros or the empty result)
  if (weight != nullptr && weight->dtype() == DType::kFloat32 && weight->rank() == 2 &&
      weight->dim(0) > 0 && weight->dim(1) > 0) {
    // Below 16 output columns (a spatial softmax's [h*w, 2] grid) an sgemm tile would be mostly
    // padding: dot products instead.
    if (weight->dim(1) >= kMinSgemmColumns && PackedSgemm::Available()) {
      return std::make_unique<ConstantWeightMatMulKernel>(*weight);
    }
    if (weight->dim(1) < kMinSgemmColumns && VectorMathAvailable()) {
      return std::make_unique<NarrowConstantWeightMatMulKernel>(*weight);
    }
  }
  return std::make_unique<MatMulKernel>();
}
// A Gemm by a constant float32 weight (alpha = beta = 1, A not transposed, a constant bias of [n]
// or [1, n]: a linear layer torch exports on a 2-D input, nn.MultiheadAttention's output
// projection) over at least kMinSgemmGemmRows rows of A runs on the sgemm; fewer rows stay on
// Eigen's product. One row is a matrix-vector product bound by reading W, which Eigen does as
// fast; over lerobot's ACT's 302 tokens Eigen's SSE product took 17.5 ms for six such Gemms, the
// sgemm 3.7. The rule is the same on every vector path, so avx2 and avx512 keep one set of bits.
class ConstantWeightGemmKernel final : public Kernel {
 public:
  static constexpr std::int64_t kMinSgemmGemmRows = 8;

  ConstantWeightGemmKernel(const NodeInfo& node, const Tensor& weight, const Tensor* bias,
                           std::int64_t k, std::int64_t n, bool trans_b)
      : eigen_(node),
        product_(weight.data<float>(), k, n, trans_b,
                 bias == nullptr ? nullptr : bias->data<float>()) {}

  void Run(Inputs in, Outputs out) override {
    const Tensor& a = RequireInput(in, 0);
    if (a.rank() == 2 && a.dtype() == DType::kFloat32 && a.dim(0) >= kMinSgemmGemmRows) {
      product_.Run(in.first(1), out);
    } else {
      eigen_.Run(in, out);  // checks the shapes and types, as for any Gemm
    }
  }

 private:
  GemmKernel eigen_;
  ConstantWeightMatMulKernel product_;
};

std::unique_ptr<Kernel> CreateGemm(const NodeInfo& node) {
  const Tensor* weight = node.constant_inputs.size() > 1 ? node.constant_inputs[1] : nullptr;
  const Tensor* bias = node.HasInput(2) ? node.constant_inputs[2] : nullptr;
  const bool trans_b = node.attributes.Int("transB", 0) != 0;
  const bool plain = node.attributes.Float("alpha", 1.0f) == 1.0f &&
                     node.attributes.Float("beta", 1.0f) == 1.0f &&
                     node.attributes.Int("transA", 0) == 0;
  if (plain && PackedSgemm::Available() && weight != nullptr &&
      weight->dtype() == DType::kFloat32 && weight->rank() == 2 && weight->size() > 0) {
    const std::int64_t k = trans_b ? weight->dim(1) : weight->dim(0);
    const std::int64_t n = trans_b ? weight->dim(0) : weight->dim(1);
    const bool bias_ok =
        !node.HasInput(2) || (bias != nullptr && bias->dtype() == DType::kFloat32 &&
                              bias->size() == n && bias->shape().back() == n && bias->rank() <= 2);
    if (bias_ok) {
      return std::make_unique<ConstantWeightGemmKernel>(node, *weight, bias, k, n, trans_b);
    }
  }
  return std::make_unique<GemmKernel>(node);
}

}  // namespace rsim::nn::ops
