#pragma once
// Portable draws from a seeded 64-bit Mersenne Twister: the same numbers on
// every standard library. std::shuffle and std::uniform_*_distribution are
// implementation-defined (the standard fixes the engines, not how
// distributions or shuffle consume them), so a seed would give another plan
// with another library; search decisions use these instead.
#include <cstdint>
#include <random>
#include <utility>
#include <vector>

namespace rsc {

// Uniform in [0, 1) from the top 53 bits.
inline double uniform01(std::mt19937_64& rng) {
  return static_cast<double>(rng() >> 11) * 0x1.0p-53;
}

// Uniform in [0, n) (n > 0), without modulo bias: draws below the largest
// multiple of n are kept (Lemire's rejection threshold).
inline std::uint64_t uniformIndex(std::mt19937_64& rng, std::uint64_t n) {
  const std::uint64_t threshold = (0 - n) % n;  // 2^64 mod n
  for (;;) {
    const std::uint64_t r = rng();
    if (r >= threshold) return r % n;
  }
}

// Fisher-Yates (Durstenfeld): element i swapped with one of [0, i], from the
// back; every permutation equally likely, the same for a seed everywhere.
template <typename T>
void shuffleSeeded(std::vector<T>& v, std::mt19937_64& rng) {
  for (std::size_t i = v.size(); i > 1; --i) {
    const std::size_t j = static_cast<std::size_t>(uniformIndex(rng, i));
    using std::swap;
    swap(v[i - 1], v[j]);
  }
}

}  // namespace rsc
