// Shape and data-movement ops. They copy elements as bytes, so they serve every element type:
// Shape, Size, Identity, Dropout (inference), Constant, ConstantOfShape, Reshape, Flatten,
// Squeeze, Unsqueeze, Transpose, Concat, Split, Slice, Gather, GatherElements, Expand, Tile,
// Range.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>

#include "nn/ops/common.h"
#include "nn/ops/ops.h"

namespace rsim::nn::ops {
namespace {

using Inputs = std::span<const Tensor* const>;
using Outputs = std::span<Tensor* const>;

// y = x. In place (the executor gave y x's buffer, Kernel::RunsInPlace) there is nothing to do.
void CopyTensor(const Tensor& x, Tensor& y) {
  if (&x == &y) return;
  y.Reset(x.dtype(), x.shape());
  if (x.bytes() > 0) std::memcpy(y.raw(), x.raw(), x.bytes());
}

// Reshapes x into y (same element count); `shape` is the new shape. In place (y is x) only the
// shape changes.
void CopyReshaped(const Tensor& x, std::span<const std::int64_t> shape, Tensor& y) {
  const std::int64_t count = ElementCount(shape);
  if (count != x.size()) {
    throw Error("cannot reshape " + ShapeString(x.shape()) + " (" + std::to_string(x.size()) +
                " elements) to " + ShapeString(shape) + " (" + std::to_string(count) + ")");
  }
  const bool in_place = &x == &y;
  y.Reset(x.dtype(), shape);  // in place: same bytes, so the storage and its contents stay
  if (!in_place && x.bytes() > 0) std::memcpy(y.raw(), x.raw(), x.bytes());
}

// dst [rows][cols] = from[r + c * stride]: a transpose whose input runs along dst's rows, in
// 16 x 16 blocks so that a block's 16 input lines and 16 output lines stay in L1. Element by
// element down each output row read a new line for every element: attention's K^T ([302, 8, 64]
// to [8, 64, 302] in lerobot's ACT at 480x640) took 0.26 ms, where the copy is 0.6 MB.
template <typename E>
void TransposeBlocked(const E* from, std::int64_t rows, std::int64_t cols, std::int64_t stride,
                      E* dst) {
  constexpr std::int64_t kBlock = 16;
  for (std::int64_t r0 = 0; r0 < rows; r0 += kBlock) {
    const std::int64_t r1 = std::min(rows, r0 + kBlock);
    for (std::int64_t c0 = 0; c0 < cols; c0 += kBlock) {
      const std::int64_t c1 = std::min(cols, c0 + kBlock);
      for (std::int64_t r = r0; r < r1; ++r) {
        for (std::int64_t c = c0; c < c1; ++c) dst[r * cols + c] = from[r + c * stride];
      }
    }
  }
}

// StridedCopy for elements of type E (an unsigned integer of the element's size): typed loops
// the compiler unrolls and vectorises, where a memcpy per element or per run of 16 floats (an
// attention head's transpose) was a library call each. Where the last dimension is strided and
// the one before it is contiguous in the input, the last two go as one blocked transpose.
template <typename E>
void StridedCopyOf(const E* src, std::int64_t base, std::span<const std::int64_t> shape,
                   std::span<const std::int64_t> strides, E* dst) {
  std::array<std::int64_t, kMaxRank> counter{};
  std::size_t last = shape.size() - 1;
  const std::int64_t inner = shape[last];
  const std::int64_t inner_stride = strides[last];
  const bool transpose = last > 0 && inner_stride != 1 && strides[last - 1] == 1;
  std::int64_t offset = base;
  if (transpose) --last;  // the loop below steps the dimensions before the transposed pair
  while (true) {
    const E* from = src + offset;
    if (transpose) {
      TransposeBlocked(from, shape[last], inner, inner_stride, dst);
      dst += shape[last] * inner;
    } else if (inner_stride == 1) {
      for (std::int64_t j = 0; j < inner; ++j) dst[j] = from[j];
      dst += inner;
    } else {
      for (std::int64_t j = 0; j < inner; ++j) dst[j] = from[j * inner_stride];
      dst += inner;
    }
    std::size_t d = last;
    while (true) {
      if (d == 0) return;
      --d;
      ++counter[d];
      offset += strides[d];
      if (counter[d] < shape[d]) break;
      offset -= strides[d] * shape[d];
      counter[d] = 0;
    }
  }
}

// dst[o] = src[base + sum_d c_d * strides[d]] for every coordinate c of `shape` (row-major o),
// with element size `elem` (1, 4 or 8). Strides may be zero or negative.
void StridedCopy(const std::byte* src, std::int64_t base, std::span<const std::int64_t> shape,
                 std::span<const std::int64_t> strides, std::byte* dst, std::size_t elem) {
  const std::size_t rank = shape.size();
  std::int64_t total = 1;
  for (std::int64_t d : shape) total *= d;
  if (total == 0) return;
  if (rank == 0) {
    std::memcpy(dst, src + base * static_cast<std::int64_t>(elem), elem);
    return;
  }
  if (rank > kMaxRank) {
    throw Error("rank " + std::to_string(rank) + " exceeds rsim's limit of " +
                std::to_string(kMaxRank));
  }
  // Tensor storage is aligned for every element type, so the typed views are valid.
  switch (elem) {
    case 1:
      return StridedCopyOf(reinterpret_cast<const std::uint8_t*>(src), base, shape, strides,
                           reinterpret_cast<std::uint8_t*>(dst));
    case 4:
      return StridedCopyOf(reinterpret_cast<const std::uint32_t*>(src), base, shape, strides,
                           reinterpret_cast<std::uint32_t*>(dst));
    case 8:
      return StridedCopyOf(reinterpret_cast<const std::uint64_t*>(src), base, shape, strides,
                           reinterpret_cast<std::uint64_t*>(dst));
    default:
      throw Error("element size " + std::to_string(elem) + " is not one rsim computes with");
  }
}

}  // namespace

std::unique_ptr<Kernel> CreateIdentity(const NodeInfo&) {
  return MakeInPlaceKernel(
      [](Inputs in, Outputs out) { CopyTensor(RequireInput(in, 0), *out[0]); });
}

std::unique_ptr<Kernel> CreateDropout(const NodeInfo& node) {
  // inference only: the output is the input, the mask all true
  if (node.HasInput(2) && node.constant_inputs[2] != nullptr) {
    const Tensor& training = *node.constant_inputs[2];
    if (training.dtype() == DType::kBool && training.size() == 1 && training.data<bool>()[0]) {
      throw UnsupportedError("training_mode=true is not supported (inference only)");
    }
  }
  return MakeKernel([](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    if (in.size() > 2 && in[2] != nullptr && in[2]->size() == 1 && in[2]->dtype() == DType::kBool &&
        in[2]->data<bool>()[0]) {
      throw Error("training_mode=true is not supported (inference only)");
    }
    CopyTensor(x, *out[0]);
    if (out.size() > 1) {
      out[1]->Reset(DType::kBool, x.shape());
      bool* mask = out[1]->data<bool>();
      for (std::int64_t i = 0; i < x.size(); ++i) mask[i] = true;
    }
  });
}

std::unique_ptr<Kernel> CreateShape(const NodeInfo& node) {
  const std::int64_t start_attr = node.attributes.Int("start", 0);
  const bool has_end = node.attributes.Has("end");
  const std::int64_t end_attr = node.attributes.Int("end", 0);
  return MakeKernel([=](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    const std::int64_t r = static_cast<std::int64_t>(x.rank());
    // start and end clamp to [0, rank] after adding rank to negatives
    auto clamp = [r](std::int64_t v) { return std::clamp(v < 0 ? v + r : v, std::int64_t{0}, r); };
    const std::int64_t start = clamp(start_attr);
    const std::int64_t end = has_end ? clamp(end_attr) : r;
    const std::int64_t n = std::max<std::int64_t>(end - start, 0);
    out[0]->Reset(DType::kInt64, {n});
    std::int64_t* y = out[0]->data<std::int64_t>();
    for (std::int64_t i = 0; i < n; ++i) y[i] = x.dim(static_cast<std::size_t>(start + i));
  });
}

std::unique_ptr<Kernel> CreateSize(const NodeInfo&) {
  return MakeKernel([](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    out[0]->Reset(DType::kInt64, {});
    out[0]->data<std::int64_t>()[0] = x.size();
  });
}

std::unique_ptr<Kernel> CreateConstant(const NodeInfo& node) {
  const Attributes& a = node.attributes;
  Tensor value;
  if (const Tensor* t = a.TensorValue("value")) {
    value = *t;
  } else if (a.Has("value_float")) {
    value = Tensor::From<float>({}, {a.Float("value_float", 0.0f)});
  } else if (a.Has("value_floats")) {
    const std::vector<float> v = a.Floats("value_floats", {});
    value = Tensor::From<float>({static_cast<std::int64_t>(v.size())}, std::span<const float>(v));
  } else if (a.Has("value_int")) {
    value = Tensor::From<std::int64_t>({}, {a.Int("value_int", 0)});
  } else if (a.Has("value_ints")) {
    const std::vector<std::int64_t> v = a.Ints("value_ints", {});
    value = Tensor::From<std::int64_t>({static_cast<std::int64_t>(v.size())},
                                       std::span<const std::int64_t>(v));
  } else {
    std::string names;
    for (const auto& [name, attr] : a.all()) names += (names.empty() ? "" : ", ") + name;
    throw UnsupportedError("Constant with attribute(s) " + (names.empty() ? "none" : names) +
                           " is not supported; expected value, value_float(s) or value_int(s)");
  }
  return MakeKernel(
      [value = std::move(value)](Inputs, Outputs out) { CopyTensor(value, *out[0]); });
}

std::unique_ptr<Kernel> CreateConstantOfShape(const NodeInfo& node) {
  Tensor value = Tensor::From<float>({1}, {0.0f});
  if (const Tensor* t = node.attributes.TensorValue("value")) {
    if (t->size() != 1) {
      throw Error("value must hold one element; got shape " + ShapeString(t->shape()));
    }
    value = *t;
  }
  return MakeKernel([value = std::move(value), dims = std::vector<std::int64_t>()](
                        Inputs in, Outputs out) mutable {
    IndexValues(RequireInput(in, 0), "shape", dims);
    out[0]->Reset(value.dtype(), dims);
    const std::size_t elem = DTypeSize(value.dtype());
    std::byte* y = out[0]->raw();
    for (std::int64_t i = 0; i < out[0]->size(); ++i) {
      std::memcpy(y + i * static_cast<std::int64_t>(elem), value.raw(), elem);
    }
  });
}

std::unique_ptr<Kernel> CreateReshape(const NodeInfo& node) {
  const bool allow_zero = node.attributes.Int("allowzero", 0) != 0;
  return MakeInPlaceKernel([allow_zero, dims = std::vector<std::int64_t>()](Inputs in,
                                                                            Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    IndexValues(RequireInput(in, 1), "shape", dims);
    std::int64_t known = 1;
    int inferred = -1;
    for (std::size_t i = 0; i < dims.size(); ++i) {
      if (dims[i] == 0 && !allow_zero) {
        if (i >= x.rank()) {
          throw Error("shape entry " + std::to_string(i) + " is 0 (copy the input's dimension) " +
                      "but the input " + ShapeString(x.shape()) + " has no dimension " +
                      std::to_string(i));
        }
        dims[i] = x.dim(i);
      }
      if (dims[i] == -1) {
        if (inferred >= 0) throw Error("shape " + ShapeString(dims) + " has more than one -1");
        inferred = static_cast<int>(i);
        continue;
      }
      if (dims[i] < 0) throw Error("shape entry " + std::to_string(dims[i]) + " is invalid");
      known *= dims[i];
      if (known > kMaxTensorElements) throw Error("shape " + ShapeString(dims) + " is too large");
    }
    if (inferred >= 0) {
      if (known == 0 || x.size() % known != 0) {
        throw Error("cannot infer the -1 in " + ShapeString(dims) + " for " +
                    std::to_string(x.size()) + " elements (input " + ShapeString(x.shape()) + ")");
      }
      dims[static_cast<std::size_t>(inferred)] = x.size() / known;
    }
    CopyReshaped(x, dims, *out[0]);
  });
}

std::unique_ptr<Kernel> CreateFlatten(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", 1);
  return MakeInPlaceKernel([axis_attr](Inputs in, Outputs out) {
    const Tensor& x = RequireInput(in, 0);
    const std::int64_t r = static_cast<std::int64_t>(x.rank());
    if (axis_attr < -r || axis_attr > r) {
      throw Error("axis " + std::to_string(axis_attr) + " is out of range for rank " +
                  std::to_string(r) + "; expected " + std::to_string(-r) + " to " +
                  std::to_string(r));
    }
    const std::size_t axis = static_cast<std::size_t>(axis_attr < 0 ? axis_attr + r : axis_attr);
    const std::array<std::int64_t, 2> shape = {Product(x.shape(), 0, axis),
                                               Product(x.shape(), axis, x.rank())};
    CopyReshaped(x, shape, *out[0]);
  });
}

std::unique_ptr<Kernel> CreateUnsqueeze(const NodeInfo&) {
  return MakeInPlaceKernel([axes = std::vector<std::int64_t>(), shape = std::vector<std::int64_t>(),
                            mark = std::vector<bool>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    IndexValues(RequireInput(in, 1), "axes", axes);
    const std::size_t rank = x.rank() + axes.size();
    mark.assign(rank, false);
    for (std::int64_t a : axes) {
      const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(a, rank, "axis"));
      if (mark[axis]) throw Error("axis " + std::to_string(a) + " is listed twice");
      mark[axis] = true;
    }
    shape.clear();
    std::size_t next = 0;
    for (std::size_t d = 0; d < rank; ++d) shape.push_back(mark[d] ? 1 : x.dim(next++));
    CopyReshaped(x, shape, *out[0]);
  });
}

std::unique_ptr<Kernel> CreateSqueeze(const NodeInfo&) {
  return MakeInPlaceKernel([axes = std::vector<std::int64_t>(), shape = std::vector<std::int64_t>(),
                            mark = std::vector<bool>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    mark.assign(x.rank(), false);
    if (in.size() > 1 && in[1] != nullptr) {
      IndexValues(*in[1], "axes", axes);
      for (std::int64_t a : axes) {
        const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(a, x.rank(), "axis"));
        if (x.dim(axis) != 1) {
          throw Error("cannot squeeze axis " + std::to_string(a) + " of " + ShapeString(x.shape()) +
                      ": its size is " + std::to_string(x.dim(axis)) + ", not 1");
        }
        mark[axis] = true;
      }
    } else {
      for (std::size_t d = 0; d < x.rank(); ++d) mark[d] = x.dim(d) == 1;
    }
    shape.clear();
    for (std::size_t d = 0; d < x.rank(); ++d) {
      if (!mark[d]) shape.push_back(x.dim(d));
    }
    CopyReshaped(x, shape, *out[0]);
  });
}

std::unique_ptr<Kernel> CreateTranspose(const NodeInfo& node) {
  const std::vector<std::int64_t> perm_attr = node.attributes.Ints("perm", {});
  return MakeKernel([perm_attr, perm = std::vector<std::int64_t>(),
                     shape = std::vector<std::int64_t>(), strides = std::vector<std::int64_t>(),
                     seen = std::vector<bool>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t rank = x.rank();
    perm.clear();
    if (perm_attr.empty()) {
      for (std::size_t d = rank; d-- > 0;) perm.push_back(static_cast<std::int64_t>(d));
    } else {
      if (perm_attr.size() != rank) {
        throw Error("perm " + ShapeString(perm_attr) + " has " + std::to_string(perm_attr.size()) +
                    " entries for an input of rank " + std::to_string(rank));
      }
      seen.assign(rank, false);
      for (std::int64_t p : perm_attr) {
        const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(p, rank, "perm entry"));
        if (seen[axis]) throw Error("perm " + ShapeString(perm_attr) + " is not a permutation");
        seen[axis] = true;
        perm.push_back(static_cast<std::int64_t>(axis));
      }
    }
    const std::array<std::int64_t, kMaxRank> in_strides = Strides(x.shape());
    if (rank > kMaxRank) throw Error("rank exceeds rsim's limit of " + std::to_string(kMaxRank));
    shape.clear();
    strides.clear();
    for (std::int64_t p : perm) {
      shape.push_back(x.dim(static_cast<std::size_t>(p)));
      strides.push_back(in_strides[static_cast<std::size_t>(p)]);
    }
    out[0]->Reset(x.dtype(), shape);
    StridedCopy(x.raw(), 0, shape, strides, out[0]->raw(), DTypeSize(x.dtype()));
  });
}

std::unique_ptr<Kernel> CreateConcat(const NodeInfo& node) {
  if (!node.attributes.Has("axis")) throw Error("Concat needs the axis attribute");
  const std::int64_t axis_attr = node.attributes.Int("axis", 0);
  return MakeKernel(
      [axis_attr, shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
        const Tensor& first = RequireInput(in, 0);
        const std::size_t rank = first.rank();
        if (rank == 0) throw Error("cannot concatenate scalars");
        const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_attr, rank, "axis"));
        shape.assign(first.shape().begin(), first.shape().end());
        shape[axis] = 0;
        for (std::size_t k = 0; k < in.size(); ++k) {
          const Tensor& t = RequireInput(in, k);
          bool same = t.dtype() == first.dtype() && t.rank() == rank;
          for (std::size_t d = 0; same && d < rank; ++d)
            same = d == axis || t.dim(d) == first.dim(d);
          if (!same) {
            throw Error("input " + std::to_string(k) + " " + std::string(DTypeName(t.dtype())) +
                        ShapeString(t.shape()) + " does not match input 0 " +
                        std::string(DTypeName(first.dtype())) + ShapeString(first.shape()) +
                        " outside axis " + std::to_string(axis));
          }
          shape[axis] += t.dim(axis);
        }
        out[0]->Reset(first.dtype(), shape);
        const std::int64_t outer = Product(shape, 0, axis);
        const std::int64_t inner = Product(shape, axis + 1, rank);
        const std::int64_t elem = static_cast<std::int64_t>(DTypeSize(first.dtype()));
        const std::int64_t row = shape[axis] * inner * elem;
        std::int64_t at = 0;
        for (std::size_t k = 0; k < in.size(); ++k) {
          const std::int64_t block = in[k]->dim(axis) * inner * elem;
          for (std::int64_t o = 0; o < outer && block > 0; ++o) {
            std::memcpy(out[0]->raw() + o * row + at, in[k]->raw() + o * block,
                        static_cast<std::size_t>(block));
          }
          at += block;
        }
      });
}

std::unique_ptr<Kernel> CreateSplit(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", 0);
  return MakeKernel([axis_attr, split = std::vector<std::int64_t>(),
                     shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_attr, x.rank(), "axis"));
    const std::int64_t n = x.dim(axis);
    const std::int64_t parts = static_cast<std::int64_t>(out.size());
    if (in.size() > 1 && in[1] != nullptr) {
      IndexValues(*in[1], "split", split);
      if (static_cast<std::int64_t>(split.size()) != parts) {
        throw Error("split lists " + std::to_string(split.size()) + " sizes for " +
                    std::to_string(parts) + " outputs");
      }
      std::int64_t total = 0;
      for (std::int64_t s : split) {
        if (s < 0) throw Error("split size " + std::to_string(s) + " is negative");
        total += s;
      }
      if (total != n) {
        throw Error("split sizes " + ShapeString(split) + " sum to " + std::to_string(total) +
                    "; expected the axis size " + std::to_string(n));
      }
    } else {
      if (parts == 0 || n % parts != 0) {
        throw Error("axis size " + std::to_string(n) + " does not split into " +
                    std::to_string(parts) + " equal parts");
      }
      split.assign(static_cast<std::size_t>(parts), n / parts);
    }
    const std::int64_t outer = Product(x.shape(), 0, axis);
    const std::int64_t inner = Product(x.shape(), axis + 1, x.rank());
    const std::int64_t elem = static_cast<std::int64_t>(DTypeSize(x.dtype()));
    std::int64_t at = 0;
    for (std::size_t k = 0; k < out.size(); ++k) {
      shape.assign(x.shape().begin(), x.shape().end());
      shape[axis] = split[k];
      out[k]->Reset(x.dtype(), shape);
      const std::int64_t block = split[k] * inner * elem;
      for (std::int64_t o = 0; o < outer && block > 0; ++o) {
        std::memcpy(out[k]->raw() + o * block, x.raw() + o * n * inner * elem + at,
                    static_cast<std::size_t>(block));
      }
      at += block;
    }
  });
}

std::unique_ptr<Kernel> CreateSlice(const NodeInfo&) {
  return MakeKernel([starts = std::vector<std::int64_t>(), ends = std::vector<std::int64_t>(),
                     axes = std::vector<std::int64_t>(), steps = std::vector<std::int64_t>(),
                     shape = std::vector<std::int64_t>(), strides = std::vector<std::int64_t>(),
                     seen = std::vector<bool>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    const std::size_t rank = x.rank();
    IndexValues(RequireInput(in, 1), "starts", starts);
    IndexValues(RequireInput(in, 2), "ends", ends);
    if (starts.size() != ends.size()) {
      throw Error("starts has " + std::to_string(starts.size()) + " entries, ends " +
                  std::to_string(ends.size()));
    }
    if (in.size() > 3 && in[3] != nullptr) {
      IndexValues(*in[3], "axes", axes);
    } else {
      axes.clear();
      for (std::size_t i = 0; i < starts.size(); ++i) axes.push_back(static_cast<std::int64_t>(i));
    }
    if (in.size() > 4 && in[4] != nullptr) {
      IndexValues(*in[4], "steps", steps);
    } else {
      steps.assign(starts.size(), 1);
    }
    if (axes.size() != starts.size() || steps.size() != starts.size()) {
      throw Error("starts, ends, axes and steps must have the same length");
    }
    if (rank > kMaxRank) throw Error("rank exceeds rsim's limit of " + std::to_string(kMaxRank));
    const std::array<std::int64_t, kMaxRank> in_strides = Strides(x.shape());
    shape.assign(x.shape().begin(), x.shape().end());
    strides.assign(in_strides.begin(), in_strides.begin() + static_cast<std::ptrdiff_t>(rank));
    seen.assign(rank, false);
    std::int64_t base = 0;
    for (std::size_t i = 0; i < axes.size(); ++i) {
      const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axes[i], rank, "axis"));
      if (seen[axis]) throw Error("axis " + std::to_string(axes[i]) + " is listed twice");
      seen[axis] = true;
      const std::int64_t dim = x.dim(axis);
      const std::int64_t step = steps[i];
      if (step == 0) throw Error("step 0 on axis " + std::to_string(axes[i]));
      if (dim == 0) {
        shape[axis] = 0;
        continue;
      }
      std::int64_t start = starts[i];
      std::int64_t end = ends[i];
      // negative indices count from the end; then clamp (ONNX Slice rules)
      if (start < 0) start = start < -dim ? 0 : start + dim;
      if (end < 0) end = end < -dim ? -1 : end + dim;
      if (step > 0) {
        start = std::clamp<std::int64_t>(start, 0, dim);
        end = std::clamp<std::int64_t>(end, 0, dim);
      } else {
        start = std::clamp<std::int64_t>(start, 0, dim - 1);
        end = std::clamp<std::int64_t>(end, -1, dim - 1);
      }
      std::int64_t count = 0;
      if (step > 0 && end > start) count = (end - start + step - 1) / step;
      if (step < 0 && start > end) count = (start - end + (-step) - 1) / (-step);
      shape[axis] = count;
      if (count > 0) base += start * in_strides[axis];
      strides[axis] = in_strides[axis] * step;
    }
    out[0]->Reset(x.dtype(), shape);
    StridedCopy(x.raw(), base, shape, strides, out[0]->raw(), DTypeSize(x.dtype()));
  });
}

std::unique_ptr<Kernel> CreateGather(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", 0);
  return MakeKernel([axis_attr, idx = std::vector<std::int64_t>(),
                     shape = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& data = RequireInput(in, 0);
    const Tensor& indices = RequireInput(in, 1);
    if (data.rank() == 0) throw Error("data must have rank >= 1");
    const std::size_t axis =
        static_cast<std::size_t>(NormalizeAxis(axis_attr, data.rank(), "axis"));
    IndexValues(indices, "indices", idx);
    const std::int64_t n = data.dim(axis);
    for (std::int64_t& i : idx) {
      if (i < -n || i >= n) {
        throw Error("index " + std::to_string(i) + " is out of range for axis " +
                    std::to_string(axis) + " of size " + std::to_string(n));
      }
      if (i < 0) i += n;
    }
    shape.assign(data.shape().begin(), data.shape().begin() + static_cast<std::ptrdiff_t>(axis));
    shape.insert(shape.end(), indices.shape().begin(), indices.shape().end());
    shape.insert(shape.end(), data.shape().begin() + static_cast<std::ptrdiff_t>(axis) + 1,
                 data.shape().end());
    out[0]->Reset(data.dtype(), shape);
    const std::int64_t outer = Product(data.shape(), 0, axis);
    const std::int64_t inner = Product(data.shape(), axis + 1, data.rank());
    const std::int64_t block = inner * static_cast<std::int64_t>(DTypeSize(data.dtype()));
    const std::int64_t count = static_cast<std::int64_t>(idx.size());
    std::byte* y = out[0]->raw();
    for (std::int64_t o = 0; o < outer && block > 0; ++o) {
      for (std::int64_t j = 0; j < count; ++j) {
        std::memcpy(y + (o * count + j) * block, data.raw() + (o * n + idx[j]) * block,
                    static_cast<std::size_t>(block));
      }
    }
  });
}

std::unique_ptr<Kernel> CreateGatherElements(const NodeInfo& node) {
  const std::int64_t axis_attr = node.attributes.Int("axis", 0);
  return MakeKernel([axis_attr, idx = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& data = RequireInput(in, 0);
    const Tensor& indices = RequireInput(in, 1);
    const std::size_t rank = data.rank();
    if (rank == 0 || indices.rank() != rank) {
      throw Error("data " + ShapeString(data.shape()) + " and indices " +
                  ShapeString(indices.shape()) + " must have the same rank >= 1");
    }
    if (rank > kMaxRank) throw Error("rank exceeds rsim's limit of " + std::to_string(kMaxRank));
    const std::size_t axis = static_cast<std::size_t>(NormalizeAxis(axis_attr, rank, "axis"));
    for (std::size_t d = 0; d < rank; ++d) {
      if (d != axis && indices.dim(d) > data.dim(d)) {
        throw Error("indices " + ShapeString(indices.shape()) + " exceed data " +
                    ShapeString(data.shape()) + " on axis " + std::to_string(d));
      }
    }
    IndexValues(indices, "indices", idx);
    out[0]->Reset(data.dtype(), indices.shape());
    const std::array<std::int64_t, kMaxRank> strides = Strides(data.shape());
    const std::int64_t n = data.dim(axis);
    const std::size_t elem = DTypeSize(data.dtype());
    std::array<std::int64_t, kMaxRank> coord{};
    for (std::int64_t j = 0; j < indices.size(); ++j) {
      std::int64_t i = idx[static_cast<std::size_t>(j)];
      if (i < -n || i >= n) {
        throw Error("index " + std::to_string(i) + " is out of range for axis " +
                    std::to_string(axis) + " of size " + std::to_string(n));
      }
      if (i < 0) i += n;
      std::int64_t off = 0;
      for (std::size_t d = 0; d < rank; ++d) off += (d == axis ? i : coord[d]) * strides[d];
      std::memcpy(out[0]->raw() + j * static_cast<std::int64_t>(elem),
                  data.raw() + off * static_cast<std::int64_t>(elem), elem);
      for (std::size_t d = rank; d-- > 0;) {
        if (++coord[d] < indices.dim(d)) break;
        coord[d] = 0;
      }
    }
  });
}

std::unique_ptr<Kernel> CreateExpand(const NodeInfo&) {
  return MakeKernel([dims = std::vector<std::int64_t>(), shape = std::vector<std::int64_t>(),
                     strides = std::vector<std::int64_t>()](Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    IndexValues(RequireInput(in, 1), "shape", dims);
    BroadcastShapes(x.shape(), dims, shape);
    out[0]->Reset(x.dtype(), shape);
    // the input's strides on the output's dimensions: 0 where it is broadcast
    const std::array<std::int64_t, kMaxRank> in_strides = Strides(x.shape());
    strides.assign(shape.size(), 0);
    const std::size_t lead = shape.size() - x.rank();
    for (std::size_t d = 0; d < x.rank(); ++d) {
      strides[lead + d] = x.dim(d) == 1 ? 0 : in_strides[d];
    }
    StridedCopy(x.raw(), 0, shape, strides, out[0]->raw(), DTypeSize(x.dtype()));
  });
}

std::unique_ptr<Kernel> CreateTile(const NodeInfo&) {
  return MakeKernel([repeats = std::vector<std::int64_t>(), shape = std::vector<std::int64_t>()](
                        Inputs in, Outputs out) mutable {
    const Tensor& x = RequireInput(in, 0);
    IndexValues(RequireInput(in, 1), "repeats", repeats);
    const std::size_t rank = x.rank();
    if (repeats.size() != rank) {
      throw Error("repeats has " + std::to_string(repeats.size()) + " entries for rank " +
                  std::to_string(rank));
    }
    if (rank > kMaxRank) throw Error("rank exceeds rsim's limit of " + std::to_string(kMaxRank));
    shape.clear();
    for (std::size_t d = 0; d < rank; ++d) {
      if (repeats[d] < 0) throw Error("repeat " + std::to_string(repeats[d]) + " is negative");
      if (x.dim(d) != 0 && repeats[d] > kMaxTensorElements / x.dim(d)) {
        throw Error("repeats " + ShapeString(repeats) + " make the output too large");
      }
      shape.push_back(x.dim(d) * repeats[d]);
    }
    out[0]->Reset(x.dtype(), shape);
    if (out[0]->size() == 0) return;
    const std::array<std::int64_t, kMaxRank> strides = Strides(x.shape());
    const std::size_t elem = DTypeSize(x.dtype());
    std::array<std::int64_t, kMaxRank> coord{};
    for (std::int64_t o = 0; o < out[0]->size(); ++o) {
      std::int64_t off = 0;
      for (std::size_t d = 0; d < rank; ++d) off += (coord[d] % x.dim(d)) * strides[d];
      std::memcpy(out[0]->raw() + o * static_cast<std::int64_t>(elem),
                  x.raw() + off * static_cast<std::int64_t>(elem), elem);
      for (std::size_t d = rank; d-- > 0;) {
        if (++coord[d] < shape[d]) break;
        coord[d] = 0;
      }
    }
  });
}

std::unique_ptr<Kernel> CreateRange(const NodeInfo&) {
  return MakeKernel([](Inputs in, Outputs out) {
    const Tensor& start_t = RequireInput(in, 0);
    const Tensor& limit_t = RequireInput(in, 1);
    const Tensor& delta_t = RequireInput(in, 2);
    if (start_t.dtype() != limit_t.dtype() || start_t.dtype() != delta_t.dtype()) {
      throw Error("start, limit and delta must have the same element type");
    }
    VisitDType<RSIM_NN_SIGNED>(start_t.dtype(), "inputs", [&](auto tag) {
      using T = decltype(tag);
      const T start = ScalarInput<T>(in, 0, T{});
      const T limit = ScalarInput<T>(in, 1, T{});
      const T delta = ScalarInput<T>(in, 2, T{});
      if (delta == T{0}) throw Error("delta is 0");
      const double count_d = std::ceil((static_cast<double>(limit) - static_cast<double>(start)) /
                                       static_cast<double>(delta));
      if (!(count_d <= static_cast<double>(kMaxTensorElements))) {
        throw Error("Range of start " + std::to_string(start) + ", limit " + std::to_string(limit) +
                    ", delta " + std::to_string(delta) + " has too many elements");
      }
      const std::int64_t count = count_d > 0 ? static_cast<std::int64_t>(count_d) : 0;
      out[0]->Reset(start_t.dtype(), {count});
      T* y = out[0]->data<T>();
      for (std::int64_t i = 0; i < count; ++i) {
        // start + i * delta, as the ONNX definition computes it (no accumulated rounding)
        y[i] = WrapAdd(start, WrapMul(static_cast<T>(i), delta));
      }
    });
  });
}

}  // namespace rsim::nn::ops
