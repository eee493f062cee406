#include "nn/ops/common.h"

namespace rsim::nn::ops {

void BroadcastShapes(std::span<const std::span<const std::int64_t>> shapes,
                     std::vector<std::int64_t>& out) {
  std::size_t rank = 0;
  for (const auto& s : shapes) rank = std::max(rank, s.size());
  if (rank > kMaxRank) {
    throw Error("rank " + std::to_string(rank) + " exceeds rsim's limit of " +
                std::to_string(kMaxRank) + " for broadcasting ops");
  }
  out.assign(rank, 1);
  for (std::size_t i = 0; i < rank; ++i) {
    std::int64_t& o = out[rank - 1 - i];
    for (const auto& s : shapes) {
      if (i >= s.size()) continue;
      const std::int64_t d = s[s.size() - 1 - i];
      if (d == o || d == 1) continue;
      if (o == 1) {
        o = d;
        continue;
      }
      std::string list;
      for (const auto& t : shapes) list += (list.empty() ? "" : " and ") + ShapeString(t);
      throw Error("shapes " + list + " do not broadcast (numpy rules): dimension " +
                  std::to_string(d) + " against " + std::to_string(o));
    }
  }
}

void BroadcastShapes(std::span<const std::int64_t> a, std::span<const std::int64_t> b,
                     std::vector<std::int64_t>& out) {
  const std::array<std::span<const std::int64_t>, 2> shapes = {a, b};
  BroadcastShapes(shapes, out);
}

std::array<std::int64_t, kMaxRank> Strides(std::span<const std::int64_t> shape) {
  std::array<std::int64_t, kMaxRank> strides{};
  std::int64_t stride = 1;
  for (std::size_t i = shape.size(); i-- > 0;) {
    if (i < kMaxRank) strides[i] = stride;
    stride *= shape[i];
  }
  return strides;
}

std::int64_t Product(std::span<const std::int64_t> shape, std::size_t begin, std::size_t end) {
  std::int64_t p = 1;
  for (std::size_t i = begin; i < end; ++i) p *= shape[i];
  return p;
}

void IndexValues(const Tensor& t, std::string_view what, std::vector<std::int64_t>& out) {
  out.resize(static_cast<std::size_t>(t.size()));
  VisitDType<RSIM_NN_INDEX>(t.dtype(), what, [&](auto tag) {
    using T = decltype(tag);
    const T* v = t.data<T>();
    for (std::int64_t i = 0; i < t.size(); ++i) out[static_cast<std::size_t>(i)] = v[i];
  });
}

}  // namespace rsim::nn::ops
