#pragma once

// Sliding-window geometry shared by Conv, ConvTranspose and the pooling ops: the kernel_shape,
// strides, dilations, pads and auto_pad attributes, and the output size they give. Every kernel
// here works on 1 to 3 spatial dimensions; fewer than 3 are padded with size-1 dimensions, so
// one loop nest serves 1-D, 2-D and 3-D.

#include <array>
#include <cstdint>
#include <span>
#include <string>
#include <vector>

#include "nn/kernel.h"

namespace rsim::nn::ops {

inline constexpr std::size_t kMaxSpatial = 3;

enum class AutoPad { kNotSet, kSameUpper, kSameLower, kValid };

// The window attributes as written; empty vectors where the model leaves them out.
struct WindowAttributes {
  AutoPad auto_pad = AutoPad::kNotSet;
  std::vector<std::int64_t> kernel_shape;
  std::vector<std::int64_t> strides;
  std::vector<std::int64_t> dilations;
  std::vector<std::int64_t> pads;  // [x1_begin, x2_begin, ..., x1_end, x2_end, ...]
  bool ceil_mode = false;
};

// Reads auto_pad, kernel_shape, strides, dilations, pads and ceil_mode. Throws rsim::Error for
// an unknown auto_pad string (naming it), a stride, dilation or kernel size below 1, a negative
// pad, or lists of inconsistent lengths.
WindowAttributes ReadWindowAttributes(const Attributes& attributes);

// The geometry of one call, spatial dimensions padded to kMaxSpatial (leading size-1 entries).
struct Window {
  std::size_t spatial = 0;  // the real number of spatial dimensions, 1 to 3
  std::array<std::int64_t, kMaxSpatial> in{}, out{}, kernel{}, stride{}, dilation{}, pad_begin{},
      pad_end{};
  std::int64_t in_size() const { return in[0] * in[1] * in[2]; }
  std::int64_t out_size() const { return out[0] * out[1] * out[2]; }
  std::int64_t kernel_size() const { return kernel[0] * kernel[1] * kernel[2]; }
};

// Fills `w` for a sliding window (Conv, pooling) over `in_spatial` with `kernel` (the kernel
// extent per spatial dimension, from kernel_shape or the weight). Throws rsim::Error when the
// rank is outside 1..3, an attribute's length does not match it, or the padded input is smaller
// than the dilated kernel; each message gives the values.
void ResolveWindow(const WindowAttributes& attrs, std::span<const std::int64_t> in_spatial,
                   std::span<const std::int64_t> kernel, Window& w);

// "[1, 2, 3]" for the first `n` entries of a padded array (its real dimensions).
std::string SpatialString(const std::array<std::int64_t, kMaxSpatial>& values, std::size_t n);

}  // namespace rsim::nn::ops
