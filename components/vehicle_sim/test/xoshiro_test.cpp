#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <vector>

#include "hyfcq/vehicle_sim/xoshiro256.hpp"

namespace hyfcq::vehicle_sim {
namespace {

TEST(Xoshiro256PlusPlus, KnownAnswersOfThePublishedAlgorithm) {
  // Outputs of the authors' reference code from two explicit states.
  Xoshiro256PlusPlus from_one_to_four(Xoshiro256PlusPlus::State{1, 2, 3, 4});
  const std::array<uint64_t, 10> expected_one_to_four{41943041ULL,
                                                      58720359ULL,
                                                      3588806011781223ULL,
                                                      3591011842654386ULL,
                                                      9228616714210784205ULL,
                                                      9973669472204895162ULL,
                                                      14011001112246962877ULL,
                                                      12406186145184390807ULL,
                                                      15849039046786891736ULL,
                                                      10450023813501588000ULL};
  for (const uint64_t expected : expected_one_to_four) EXPECT_EQ(from_one_to_four(), expected);
  Xoshiro256PlusPlus from_unit(Xoshiro256PlusPlus::State{0, 0, 0, 1});
  const std::array<uint64_t, 10> expected_unit{
      0x0000000000800000ULL, 0x0000000000800011ULL, 0x0002200000800011ULL, 0x0002200044000020ULL,
      0x00022000448008A1ULL, 0x01102100802208A0ULL, 0x0114002284200880ULL, 0x0402896644A64095ULL,
      0x8A14A0A244ACC891ULL, 0x8C88BA4680B20495ULL};
  for (const uint64_t expected : expected_unit) EXPECT_EQ(from_unit(), expected);
}

TEST(Xoshiro256PlusPlus, SeededAndReproducible) {
  Xoshiro256PlusPlus a(7);
  Xoshiro256PlusPlus b(7);
  Xoshiro256PlusPlus c(8);
  int same_as_other_seed = 0;
  for (int i = 0; i < 10000; ++i) {
    const uint64_t x = a();
    EXPECT_EQ(x, b());
    same_as_other_seed += x == c() ? 1 : 0;
  }
  EXPECT_EQ(same_as_other_seed, 0);
  // Seed 0 still gives a usable (non-zero) state; the seed only enters through splitmix64.
  const Xoshiro256PlusPlus zero(0);
  EXPECT_NE(zero.state(), (Xoshiro256PlusPlus::State{0, 0, 0, 0}));
  EXPECT_EQ(zero.state()[0], splitmix64_mix(kSplitmix64Gamma));
}

TEST(Xoshiro256PlusPlus, UniformBitsAndBytes) {
  constexpr int kDraws = 1000000;
  constexpr int kBins = 256;
  Xoshiro256PlusPlus engine(2024);
  std::vector<double> top_byte(kBins, 0.0);
  std::vector<double> low_byte(kBins, 0.0);
  std::array<double, 64> ones{};
  double uniform_sum = 0.0;
  for (int i = 0; i < kDraws; ++i) {
    const uint64_t x = engine();
    top_byte[x >> 56] += 1.0;
    low_byte[x & 0xFF] += 1.0;
    for (int bit = 0; bit < 64; ++bit) ones[bit] += static_cast<double>((x >> bit) & 1);
    uniform_sum += static_cast<double>(x >> 11) * 0x1.0p-53;
  }
  // Chi-square with 255 degrees of freedom below mean + 5 standard deviations.
  const auto chi_square = [](const std::vector<double>& counts) {
    const double expected = static_cast<double>(kDraws) / kBins;
    double sum = 0.0;
    for (const double count : counts) sum += (count - expected) * (count - expected) / expected;
    return sum;
  };
  const double chi_square_bound = (kBins - 1) + 5.0 * std::sqrt(2.0 * (kBins - 1));
  EXPECT_LT(chi_square(top_byte), chi_square_bound);
  EXPECT_LT(chi_square(low_byte), chi_square_bound);
  // Every bit set half of the time, the uniform mean 1/2, within 5 standard errors.
  for (int bit = 0; bit < 64; ++bit) {
    EXPECT_NEAR(ones[bit] / kDraws, 0.5, 5.0 * 0.5 / std::sqrt(kDraws)) << "bit " << bit;
  }
  EXPECT_NEAR(uniform_sum / kDraws, 0.5, 5.0 * std::sqrt(1.0 / 12.0 / kDraws));
}

}  // namespace
}  // namespace hyfcq::vehicle_sim
