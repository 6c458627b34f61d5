// DTIRandom.h: the counter-based random numbers of the plugin (phantom noise, jittered seeds,
// curl phases). Each value is a pure function of a key and a counter, so results do not depend
// on evaluation order or thread count. Integer operations only: identical on every platform.
#pragma once

#include <cstdint>

namespace dti
{
/// splitmix64's finalizer (Steele, Lea and Flood, 2014): a bijective 64-bit mixer.
inline std::uint64_t SplitMix64(std::uint64_t z)
{
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// A double uniform in [0, 1) from the top 53 bits of SplitMix64(key) (exact scaling).
inline double Uniform01(std::uint64_t key)
{
  return static_cast<double>(SplitMix64(key) >> 11) * (1.0 / 9007199254740992.0);
}
} // namespace dti
