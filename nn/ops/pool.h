#pragma once

// The 2-D float MaxPool of nn/ops/pool.cc for a caller that computes its input a few rows at a
// time: Conv absorbs a MaxPool that only it feeds (ResNet's stem) and pools each band of rows
// while they are in cache, instead of writing the whole convolution out and reading it back.

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "nn/kernel.h"
#include "nn/ops/window.h"

namespace rsim::nn::ops {

// A MaxPool node's window attributes when PlaneRows below computes it: a 2-D kernel_shape, no
// dilation, storage_order 0 or 1 (it orders the Indices output only). Throws rsim::Error
// otherwise, or for what ReadWindowAttributes refuses.
WindowAttributes ReadMaxPoolWindow(const NodeInfo& node);

// Resolves `w` for input `shape` ([N, C, H, W]) and writes the output shape. Throws as
// ResolveWindow does.
void ResolveMaxPoolWindow(const WindowAttributes& attrs, std::span<const std::int64_t> shape,
                          Window& w, std::vector<std::int64_t>& out_shape);

// The input rows [first, last) that output row oh reads (empty for a row entirely in padding).
std::array<std::int64_t, 2> MaxPoolRowsNeeded(const Window& w, std::int64_t oh);

// Output rows [oh_begin, oh_end) of one plane, the same bits as the MaxPool op: x points at the
// plane's input row x_row0 (the rows those outputs need, and only rows from x_row0 on, must be
// there), y at the output plane's first row.
void MaxPoolPlaneRows(const Window& w, const float* x, std::int64_t x_row0, float* y,
                      std::int64_t oh_begin, std::int64_t oh_end);

}  // namespace rsim::nn::ops
