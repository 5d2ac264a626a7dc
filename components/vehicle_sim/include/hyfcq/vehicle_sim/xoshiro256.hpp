#pragma once
/// @file xoshiro256++ (Blackman and Vigna, "Scrambled linear pseudorandom number generators",
/// ACM TOMS 2021): a small, fast 64-bit engine (256-bit state, period 2^256 - 1) whose output is
/// the same on every platform and standard library. Several times cheaper per draw than
/// std::mt19937_64; for the streams that need many draws (the depth camera's noise).
#include <array>
#include <cstdint>
#include <limits>

#include "hyfcq/common/splitmix64.hpp"

namespace hyfcq::vehicle_sim {

/// xoshiro256++ engine; a UniformRandomBitGenerator (usable with <random> distributions).
class Xoshiro256PlusPlus {
 public:
  using result_type = uint64_t;
  using State = std::array<uint64_t, 4>;

  /// State = the first four outputs of splitmix64 started at `seed` (the authors' advice; never
  /// all zero, since the splitmix64 output mix is a bijection of distinct inputs).
  explicit Xoshiro256PlusPlus(uint64_t seed) {
    uint64_t splitmix_state = seed;
    for (uint64_t& word : state_) word = splitmix64_next(splitmix_state);
  }
  /// Starts from an explicit state (must not be all zero), e.g. for known-answer tests.
  explicit Xoshiro256PlusPlus(const State& state) : state_(state) {}

  static constexpr result_type min() { return 0; }
  static constexpr result_type max() { return std::numeric_limits<result_type>::max(); }

  /// Next 64 random bits.
  result_type operator()() {
    const uint64_t result = rotate_left(state_[0] + state_[3], 23) + state_[0];
    const uint64_t shifted = state_[1] << 17;
    state_[2] ^= state_[0];
    state_[3] ^= state_[1];
    state_[1] ^= state_[2];
    state_[0] ^= state_[3];
    state_[2] ^= shifted;
    state_[3] = rotate_left(state_[3], 45);
    return result;
  }

  const State& state() const { return state_; }

 private:
  static constexpr uint64_t rotate_left(uint64_t x, int bits) {
    return (x << bits) | (x >> (64 - bits));
  }

  State state_{};
};

}  // namespace hyfcq::vehicle_sim
