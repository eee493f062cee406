#pragma once

// FNV-1a, 64 bits, over raw bytes: the checksum of episode trajectories and of the behavioural
// fingerprint's probe outputs. Not a cryptographic hash (the files rsim hashes for provenance use
// SHA-256): it only has to tell two sequences of numbers apart, which a 64-bit mix does at any
// realistic count of records, and it must run every control step without allocating.

#include <cstddef>
#include <cstdint>
#include <string>

namespace rsim {

class Fnv1a64 {
 public:
  void AddBytes(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * 0x100000001b3ULL;
  }
  // The bytes of `count` values as they lie in memory (bit patterns, so -0.0 differs from 0.0).
  template <typename T>
  void Add(const T* values, std::size_t count) {
    AddBytes(values, sizeof(T) * count);
  }
  std::uint64_t value() const { return hash_; }

 private:
  std::uint64_t hash_ = 0xcbf29ce484222325ULL;
};

// 16 lowercase hex digits.
std::string Hex64(std::uint64_t value);

}  // namespace rsim
