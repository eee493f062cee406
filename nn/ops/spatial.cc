// Spatial rearrangements: Pad (constant, reflect and edge, pads as an input; negative pads crop),
// DepthToSpace (DCR and CRD) and SpaceToDepth.

#include <algorithm>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

enum class PadMode { kConstant, kReflect, kEdge };

class PadKernel final : public Kernel {
 public:
  explicit PadKernel(const NodeInfo& node) {
    const std::string mode = node.attributes.String("mode", "constant");
    if (mode == "constant") {
      mode_ = PadMode::kConstant;
    } else if (mode == "reflect") {
      mode_ = PadMode::kReflect;
    } else if (mode == "edge") {
      mode_ = PadMode::kEdge;
    } else {
      throw Error("attribute 'mode' is '" + mode + "'; expected constant, reflect or edge");
    }
  }

  void Run(Inputs in, Outputs out) override {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t rank = x.rank();
    IndexValues(RequireInput(in, 1), "input 'pads'", pads_);
    if (pads_.size() != 2 * rank) {
      throw Error("input 'pads' " + ShapeString(pads_) + " has " + std::to_string(pads_.size()) +
                  " values; expected " + std::to_string(2 * rank) + " (begin and end for each of " +
                  std::to_string(rank) + " axes of " + ShapeString(x.shape()) + ")");
    }
    shape_.resize(rank);
    for (std::size_t d = 0; d < rank; ++d) {
      shape_[d] = x.dim(d) + pads_[d] + pads_[rank + d];
      if (shape_[d] < 0) {
        throw Error("pads " + ShapeString(pads_) + " crop axis " + std::to_string(d) + " of " +
                    ShapeString(x.shape()) + " below zero; expected a result >= 0");
      }
      const bool grows = pads_[d] > 0 || pads_[rank + d] > 0;
      if (mode_ != PadMode::kConstant && grows && x.dim(d) == 0) {
        throw Error("cannot pad the empty axis " + std::to_string(d) + " of " +
                    ShapeString(x.shape()) + " in reflect or edge mode");
      }
    }
    VisitDType<RSIM_NN_ALL>(x.dtype(), "input 'data'", [&](auto tag) {
      using T = decltype(tag);
      const T value =
          in.size() > 2 && in[2] != nullptr && in[2]->size() > 0 ? ScalarInput<T>(in, 2, T{}) : T{};
      out[0]->Reset(x.dtype(), shape_);
      Fill<T>(x, value, *out[0]);
    });
  }

 private:
  // The source index of output index o on an axis of length n padded by `begin`, or -1 for the
  // constant.
  std::int64_t Source(std::int64_t o, std::int64_t begin, std::int64_t n) const {
    std::int64_t j = o - begin;
    if (j >= 0 && j < n) return j;
    switch (mode_) {
      case PadMode::kConstant:
        return -1;
      case PadMode::kEdge:
        return std::clamp<std::int64_t>(j, 0, n - 1);
      case PadMode::kReflect: {
        if (n == 1) return 0;
        // reflection without repeating the edge is periodic in 2 (n - 1)
        const std::int64_t period = 2 * (n - 1);
        j %= period;
        if (j < 0) j += period;
        return j >= n ? period - j : j;
      }
    }
    return -1;
  }

  template <typename T>
  void Fill(const Tensor& x, T value, Tensor& y) {
    const std::size_t rank = x.rank();
    T* py = y.data<T>();
    if (y.size() == 0) return;
    const T* px = x.data<T>();
    if (rank == 0) {
      py[0] = px[0];
      return;
    }
    const std::array<std::int64_t, kMaxRank> in_strides = Strides(x.shape());
    const std::int64_t n_last = x.dim(rank - 1);
    const std::int64_t out_last = y.dim(rank - 1);
    const std::int64_t begin_last = pads_[rank - 1];
    const std::int64_t rows = y.size() / out_last;
    std::vector<std::int64_t>& counter = counter_;
    counter.assign(rank, 0);
    for (std::int64_t r = 0; r < rows; ++r) {
      T* row = py + r * out_last;
      // the source row of output row r, or none if some outer axis lands in constant padding
      std::int64_t offset = 0;
      bool constant = false;
      for (std::size_t d = 0; d + 1 < rank; ++d) {
        const std::int64_t j = Source(counter[d], pads_[d], x.dim(d));
        if (j < 0) {
          constant = true;
          break;
        }
        offset += j * in_strides[d];
      }
      if (constant) {
        std::fill(row, row + out_last, value);
      } else {
        const T* src = px + offset;
        for (std::int64_t o = 0; o < out_last; ++o) {
          const std::int64_t j = Source(o, begin_last, n_last);
          row[o] = j < 0 ? value : src[j];
        }
      }
      for (std::size_t d = rank - 1; d-- > 0;) {
        if (++counter[d] < y.dim(d)) break;
        counter[d] = 0;
      }
    }
  }

  PadMode mode_ = PadMode::kConstant;
  std::vector<std::int64_t> pads_;
  std::vector<std::int64_t> shape_;
  std::vector<std::int64_t> counter_;  // the output row's index per axis
};

std::int64_t ReadBlockSize(const NodeInfo& node) {
  if (!node.attributes.Has("blocksize")) throw Error("attribute 'blocksize' is required");
  const std::int64_t b = node.attributes.Int("blocksize", 0);
  if (b < 1) throw Error("attribute 'blocksize' is " + std::to_string(b) + "; expected >= 1");
  return b;
}

void RequireRank4(const Tensor& x) {
  if (x.rank() != 4) {
    throw Error("input has shape " + ShapeString(x.shape()) + "; expected rank 4 [N, C, H, W]");
  }
}

// DepthToSpace (to_space true) and SpaceToDepth; `crd` picks DepthToSpace's CRD channel order.
std::unique_ptr<Kernel> BlockRearrange(std::int64_t b, bool to_space, bool crd) {
  return MakeKernel([b, to_space, crd](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    RequireRank4(x);
    const std::int64_t n = x.dim(0), c = x.dim(1), h = x.dim(2), w = x.dim(3);
    std::array<std::int64_t, 4> shape{};
    if (to_space) {
      if (c % (b * b) != 0) {
        throw Error("input has " + std::to_string(c) + " channels, not divisible by blocksize^2 " +
                    std::to_string(b * b));
      }
      shape = {n, c / (b * b), h * b, w * b};
    } else {
      if (h % b != 0 || w % b != 0) {
        throw Error("input " + ShapeString(x.shape()) + " has H or W not divisible by blocksize " +
                    std::to_string(b));
      }
      shape = {n, c * b * b, h / b, w / b};
    }
    VisitDType<RSIM_NN_ALL>(x.dtype(), "input", [&](auto tag) {
      using T = decltype(tag);
      out[0]->Reset(x.dtype(), shape);
      const T* px = x.data<T>();
      T* py = out[0]->data<T>();
      // (depth channel, small h, small w) <-> (space channel, big h, big w)
      const std::int64_t cs = to_space ? shape[1] : c;  // channels on the space side
      const std::int64_t hs = to_space ? h : shape[2];  // the depth side's H and W
      const std::int64_t ws = to_space ? w : shape[3];
      for (std::int64_t bn = 0; bn < n; ++bn) {
        for (std::int64_t k = 0; k < cs; ++k) {
          for (std::int64_t i = 0; i < b; ++i) {
            for (std::int64_t j = 0; j < b; ++j) {
              const std::int64_t depth_c = crd ? (k * b + i) * b + j : (i * b + j) * cs + k;
              for (std::int64_t y0 = 0; y0 < hs; ++y0) {
                for (std::int64_t x0 = 0; x0 < ws; ++x0) {
                  const std::int64_t depth_at = ((bn * cs * b * b + depth_c) * hs + y0) * ws + x0;
                  const std::int64_t space_at =
                      ((bn * cs + k) * hs * b + y0 * b + i) * ws * b + x0 * b + j;
                  if (to_space) {
                    py[space_at] = px[depth_at];
                  } else {
                    py[depth_at] = px[space_at];
                  }
                }
              }
            }
          }
        }
      }
    });
  });
}

}  // namespace

std::unique_ptr<Kernel> CreatePad(const NodeInfo& node) {
  return std::make_unique<PadKernel>(node);
}

std::unique_ptr<Kernel> CreateDepthToSpace(const NodeInfo& node) {
  const std::int64_t b = ReadBlockSize(node);
  const std::string mode = node.attributes.String("mode", "DCR");
  if (mode != "DCR" && mode != "CRD") {
    throw Error("attribute 'mode' is '" + mode + "'; expected DCR or CRD");
  }
  return BlockRearrange(b, true, mode == "CRD");
}

std::unique_ptr<Kernel> CreateSpaceToDepth(const NodeInfo& node) {
  return BlockRearrange(ReadBlockSize(node), false, false);
}

}  // namespace rsim::nn::ops
