#include "nn/ops/window.h"

#include <algorithm>

namespace rsim::nn::ops {
namespace {

std::string ListString(std::span<const std::int64_t> values) { return ShapeString(values); }

void RequireAtLeast(const std::vector<std::int64_t>& values, std::int64_t min,
                    std::string_view name) {
  for (std::int64_t v : values) {
    if (v < min) {
      throw Error("attribute '" + std::string(name) + "' " + ListString(values) + " holds " +
                  std::to_string(v) + "; expected every value >= " + std::to_string(min));
    }
  }
}

// Checks that an attribute list has one entry per spatial dimension (or is absent).
void RequireLength(const std::vector<std::int64_t>& values, std::size_t n, std::string_view name) {
  if (!values.empty() && values.size() != n) {
    throw Error("attribute '" + std::string(name) + "' " + ListString(values) + " has " +
                std::to_string(values.size()) + " entries; expected " + std::to_string(n) +
                " for an input with " + std::to_string(n) + " spatial dimension(s)");
  }
}

std::int64_t CeilDiv(std::int64_t a, std::int64_t b) {
  return a >= 0 ? (a + b - 1) / b : -(-a / b);
}

}  // namespace

WindowAttributes ReadWindowAttributes(const Attributes& attributes) {
  WindowAttributes w;
  const std::string auto_pad = attributes.String("auto_pad", "NOTSET");
  if (auto_pad == "NOTSET") {
    w.auto_pad = AutoPad::kNotSet;
  } else if (auto_pad == "SAME_UPPER") {
    w.auto_pad = AutoPad::kSameUpper;
  } else if (auto_pad == "SAME_LOWER") {
    w.auto_pad = AutoPad::kSameLower;
  } else if (auto_pad == "VALID") {
    w.auto_pad = AutoPad::kValid;
  } else {
    throw Error("attribute 'auto_pad' is '" + auto_pad +
                "'; expected NOTSET, SAME_UPPER, SAME_LOWER or VALID");
  }
  w.kernel_shape = attributes.Ints("kernel_shape", {});
  w.strides = attributes.Ints("strides", {});
  w.dilations = attributes.Ints("dilations", {});
  w.pads = attributes.Ints("pads", {});
  w.ceil_mode = attributes.Int("ceil_mode", 0) != 0;
  RequireAtLeast(w.kernel_shape, 1, "kernel_shape");
  RequireAtLeast(w.strides, 1, "strides");
  RequireAtLeast(w.dilations, 1, "dilations");
  RequireAtLeast(w.pads, 0, "pads");
  if (w.pads.size() % 2 != 0) {
    throw Error("attribute 'pads' " + ListString(w.pads) + " has an odd number of entries (" +
                std::to_string(w.pads.size()) + "); expected a begin and an end per dimension");
  }
  if (w.auto_pad != AutoPad::kNotSet && !w.pads.empty()) {
    // ONNX forbids both; a model that sets them would be ambiguous
    bool any = false;
    for (std::int64_t p : w.pads) any = any || p != 0;
    if (any) {
      throw Error("attributes 'pads' " + ListString(w.pads) + " and 'auto_pad' '" + auto_pad +
                  "' are both set; expected only one of them");
    }
  }
  return w;
}

void ResolveWindow(const WindowAttributes& attrs, std::span<const std::int64_t> in_spatial,
                   std::span<const std::int64_t> kernel, Window& w) {
  const std::size_t n = in_spatial.size();
  if (n < 1 || n > kMaxSpatial) {
    throw Error("input has " + std::to_string(n) +
                " spatial dimension(s); expected 1 to 3 (rank 3 to 5)");
  }
  if (kernel.size() != n) {
    throw Error("kernel has " + std::to_string(kernel.size()) + " spatial dimension(s) " +
                ListString(kernel) + " but the input has " + std::to_string(n) + " " +
                ListString(in_spatial));
  }
  RequireLength(attrs.strides, n, "strides");
  RequireLength(attrs.dilations, n, "dilations");
  if (!attrs.pads.empty() && attrs.pads.size() != 2 * n) {
    throw Error("attribute 'pads' " + ListString(attrs.pads) + " has " +
                std::to_string(attrs.pads.size()) + " entries; expected " + std::to_string(2 * n) +
                " (begin and end for " + std::to_string(n) + " spatial dimension(s))");
  }
  w.spatial = n;
  const std::size_t lead = kMaxSpatial - n;
  for (std::size_t i = 0; i < kMaxSpatial; ++i) {
    w.in[i] = w.out[i] = w.kernel[i] = w.stride[i] = w.dilation[i] = 1;
    w.pad_begin[i] = w.pad_end[i] = 0;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const std::size_t d = lead + i;
    const std::int64_t in = in_spatial[i];
    const std::int64_t k = kernel[i];
    const std::int64_t s = attrs.strides.empty() ? 1 : attrs.strides[i];
    const std::int64_t dil = attrs.dilations.empty() ? 1 : attrs.dilations[i];
    const std::int64_t extent = (k - 1) * dil + 1;
    std::int64_t pb = attrs.pads.empty() ? 0 : attrs.pads[i];
    std::int64_t pe = attrs.pads.empty() ? 0 : attrs.pads[n + i];
    std::int64_t out = 0;
    switch (attrs.auto_pad) {
      case AutoPad::kSameUpper:
      case AutoPad::kSameLower: {
        out = CeilDiv(in, s);
        const std::int64_t total = std::max<std::int64_t>(0, (out - 1) * s + extent - in);
        const std::int64_t small = total / 2;
        pb = attrs.auto_pad == AutoPad::kSameUpper ? small : total - small;
        pe = total - pb;
        break;
      }
      case AutoPad::kValid:
        pb = pe = 0;
        [[fallthrough]];
      case AutoPad::kNotSet: {
        const std::int64_t span = in + pb + pe - extent;
        if (span < 0) {
          throw Error("spatial dimension " + std::to_string(i) + " of the input is " +
                      std::to_string(in) + " (padded: " + std::to_string(in + pb + pe) +
                      "), smaller than the dilated kernel extent " + std::to_string(extent) +
                      "; expected at least " + std::to_string(extent));
        }
        if (attrs.ceil_mode) {
          out = CeilDiv(span, s) + 1;
          // a last window that would start in the end padding is dropped (as PyTorch does)
          if ((out - 1) * s >= in + pb) --out;
        } else {
          out = span / s + 1;
        }
        break;
      }
    }
    w.in[d] = in;
    w.out[d] = out;
    w.kernel[d] = k;
    w.stride[d] = s;
    w.dilation[d] = dil;
    w.pad_begin[d] = pb;
    w.pad_end[d] = pe;
  }
}

std::string SpatialString(const std::array<std::int64_t, kMaxSpatial>& values, std::size_t n) {
  return ShapeString(std::span<const std::int64_t>(values.data() + kMaxSpatial - n, n));
}

}  // namespace rsim::nn::ops
