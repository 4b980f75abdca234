// Ray mode's pairing of a pixel's rays with the light's and the hemisphere's strata
// (shading/strata_pairing.h): a permutation for every count and seed, each ray equally
// likely to take each stratum over the pixels, and a pairing of its own per seed.
#include <gtest/gtest.h>

#include <cstdint>
#include <vector>

#include "shading/strata_pairing.h"

namespace ct {
namespace {

TEST(StrataPairing, APermutationOfTheStrataForEveryCount) {
  for (int n = 1; n <= 300; ++n)
    for (uint64_t seed : {0ull, 1ull, 0x9E3779B97F4A7C15ull, ~0ull}) {
      std::vector<int> taken(n, 0);
      const StrataShuffle shuffle(n, seed);
      for (int k = 0; k < n; ++k) {
        const int s = shuffle(k);
        ASSERT_GE(s, 0) << n;
        ASSERT_LT(s, n) << n;
        ++taken[s];
      }
      for (int s = 0; s < n; ++s) ASSERT_EQ(taken[s], 1) << "stratum " << s << " of " << n;
    }
}

TEST(StrataPairing, OverPixelsEachRayTakesEachStratumAlike) {
  // A fixed pairing (the former k m mod n) puts all of ray k's weight on one stratum; a
  // pairing drawn per pixel spreads it evenly. Chi-square over the n x n (ray, stratum)
  // counts of 4,096 pixels' seeds, (n - 1)^2 degrees of freedom: mean (n - 1)^2, standard
  // deviation sqrt(2) (n - 1); bounded at five of them above.
  for (int n : {16, 32, 64}) {
    const int pixels = 4096;
    std::vector<int> count(n * n, 0);
    for (int p = 0; p < pixels; ++p) {
      const StrataShuffle shuffle(n, strata_seed(static_cast<uint64_t>(p) * 0x632BE59BD9B4E019ull, 0, 1));
      for (int k = 0; k < n; ++k) ++count[k * n + shuffle(k)];
    }
    const double expected = static_cast<double>(pixels) / n;
    double chi2 = 0;
    for (int c : count) chi2 += (c - expected) * (c - expected) / expected;
    const double dof = (n - 1.0) * (n - 1.0);
    EXPECT_LT(chi2, dof + 5 * 1.4142 * (n - 1)) << n;
  }
}

TEST(StrataPairing, EachSeedItsOwnPairing) {
  // Batches and kinds of samples get seeds of their own: their permutations differ.
  const uint64_t pixel = 0x1234567887654321ull;
  const int n = 64;
  auto same = [&](uint64_t a, uint64_t b) {
    const StrataShuffle first(n, a), second(n, b);
    for (int k = 0; k < n; ++k)
      if (first(k) != second(k)) return false;
    return true;
  };
  EXPECT_FALSE(same(strata_seed(pixel, 0, 1), strata_seed(pixel, 0, 2)));
  EXPECT_FALSE(same(strata_seed(pixel, 0, 1), strata_seed(pixel, 1, 1)));
  EXPECT_FALSE(same(strata_seed(pixel, 0, 1), strata_seed(pixel + 1, 0, 1)));
  EXPECT_TRUE(same(strata_seed(pixel, 3, 1), strata_seed(pixel, 3, 1)));
}

}  // namespace
}  // namespace ct
