#pragma once
/// @file splitmix64 (Steele, Lea, Flood: "Fast splittable pseudorandom number generators",
/// OOPSLA 2014): a portable 64-bit generator and its output mix, for seeds and seeded draws that
/// are the same on every platform and standard library.
#include <cstdint>

namespace hyfcq {

/// The generator's state increment (the golden-ratio "gamma").
inline constexpr uint64_t kSplitmix64Gamma = 0x9e3779b97f4a7c15ULL;

/// The output function: mixes `z` into a well-distributed 64-bit value.
constexpr uint64_t splitmix64_mix(uint64_t z) {
  z = (z ^ (z >> 30)) * 0xbf58476d1ce4e5b9ULL;
  z = (z ^ (z >> 27)) * 0x94d049bb133111ebULL;
  return z ^ (z >> 31);
}

/// The next output of the generator whose state is `state` (advanced by the gamma).
constexpr uint64_t splitmix64_next(uint64_t& state) {
  return splitmix64_mix(state += kSplitmix64Gamma);
}

}  // namespace hyfcq
