#pragma once

// NumPy's legacy generator, numpy.random.RandomState, bit for bit: the generator reference
// benchmarks seed their initial states with (gym-aloha's sample_box_pose draws
// np.random.RandomState(seed).uniform(low, high)). Reproducing it exactly is what makes seed S
// give the reference's episode S.
//
// RandomState(int) is MT19937 seeded by init_genrand, which is std::mt19937 seeded with one
// value (the standard fixes both the recurrence and the seeding); what the standard library
// lacks is NumPy's double, written here: random_sample() joins two 32-bit draws into 53 bits.

#include <cstdint>
#include <random>

namespace rsim {

class NumpyRandomState {
 public:
  // RandomState(seed) for an integer seed; NumPy accepts 0 ... 2^32 - 1, which is this type.
  explicit NumpyRandomState(std::uint32_t seed) : engine_(seed) {}

  // The next 32-bit output (genrand_int32).
  std::uint32_t NextUint32() { return static_cast<std::uint32_t>(engine_()); }
  // random_sample(): ((a >> 5) * 2^26 + (b >> 6)) / 2^53 from two draws a, b; in [0, 1).
  double RandomSample();
  // One element of uniform(low, high): low + (high - low) * random_sample(), the difference
  // taken first and the product rounded before the sum (no fused multiply-add), as NumPy's
  // compiled loop computes it.
  double Uniform(double low, double high);

 private:
  std::mt19937 engine_;
};

}  // namespace rsim
