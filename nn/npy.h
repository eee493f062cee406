#pragma once

// NumPy .npy files (format versions 1.0, 2.0 and 3.0), the exchange format of `rsim policy run`
// and of the PyTorch comparison data. Only C-order, little-endian arrays of the element types
// rsim computes with: <f4 <f8 <i4 <i8 |u1 |b1.

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "nn/tensor.h"

namespace rsim::nn {

// The largest array data a .npy file may hold (bytes).
inline constexpr std::int64_t kMaxNpyBytes = std::int64_t{1} << 30;

// Parses the bytes of a .npy file. `origin` names them in messages. Throws InputError naming what
// is wrong: a bad magic string or version, a header that is not the dict NumPy writes (each
// problem named: a missing or unknown key, a malformed value), fortran_order True, an element type
// other than the six above (big-endian ones included), a shape with more than 32 dimensions, data
// larger than `max_bytes`, or data whose size differs from what the header declares. Checks sizes
// before allocating; never reads outside `bytes`.
Tensor ParseNpy(std::string_view bytes, const std::string& origin,
                std::int64_t max_bytes = kMaxNpyBytes);

// Reads a .npy file. Throws InputError naming the file if it is missing or unreadable, larger
// than the limit, or for the reasons above.
Tensor ReadNpy(const std::filesystem::path& file, std::int64_t max_bytes = kMaxNpyBytes);

// The .npy (version 1.0, or 2.0 when the header needs it) bytes of `tensor`.
std::string SerializeNpy(const Tensor& tensor);

// Writes `tensor` to `file`. Throws rsim::Error naming the file if it cannot be written.
void WriteNpy(const std::filesystem::path& file, const Tensor& tensor);

}  // namespace rsim::nn
