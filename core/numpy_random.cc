#include "core/numpy_random.h"

// Built with -ffp-contract=off (core/CMakeLists.txt): Uniform's product and sum must round
// separately, whatever -march the build uses.

namespace rsim {

double NumpyRandomState::RandomSample() {
  const std::uint32_t a = NextUint32() >> 5;
  const std::uint32_t b = NextUint32() >> 6;
  return (a * 67108864.0 + b) / 9007199254740992.0;
}

double NumpyRandomState::Uniform(double low, double high) {
  const double range = high - low;
  const double scaled = range * RandomSample();
  return low + scaled;
}

}  // namespace rsim
