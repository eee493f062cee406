#include "core/digest.h"

#include <cstdio>

namespace rsim {

std::string Hex64(std::uint64_t value) {
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(value));
  return hex;
}

}  // namespace rsim
