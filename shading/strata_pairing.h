// Which stratum of a pixel's other samples (the light's shadow rays, the hemisphere's
// ambient rays) each of its rays takes in ray mode. Each set is stratified on its own, a
// sunflower spiral whose sample k lies at radius sqrt(k / n) and k golden angles round; the
// pairing decides how the n rays fill the joint space of pixel and light. A fixed pairing
// lays them on one pattern for every pixel, and some n align it with a penumbra: the former
// stratum k m mod n (m coprime to n near n / phi, then shuffled again by cap_sample's
// multiplier) took, at n = 64, the light's stratum 25 k mod 64, and 25 / 64 is within 0.01
// of the pixel spiral's golden angle (0.382 of a turn), so the light's radius followed the
// ray's angle and ray mode's error at 64 spp exceeded its error at 32. A permutation drawn
// per pixel from a hash keeps both sets stratified and leaves their joint error a Monte
// Carlo one, unbiased over pixels, that falls with every n.
#pragma once

#include <cstdint>

namespace ct {

// The permutation of [0, n) that `seed` picks: ray k (0 <= k < n) takes stratum (*this)(k).
// A Feistel network on the fewest bits that hold n - 1 (a permutation of [0, 2^bits) for any
// round function), walked round its cycle until it lands below n. Deterministic; set up
// once per pixel, then four multiplications per pass through the network and fewer than
// two passes a ray on average (one for a power of two).
class StrataShuffle {
 public:
  StrataShuffle(int n, uint64_t seed);
  int operator()(int k) const;

 private:
  uint64_t n_, low_mask_, high_mask_;
  int low_bits_;
  uint64_t keys_[4];  // one per round, from the seed
};

// A seed for StrataShuffle from a pixel's hash, the batch (hybrid mode's successive sets of
// a pixel's rays) and which samples the strata are of, so that each gets its own.
uint64_t strata_seed(uint64_t pixel_hash, int batch, uint64_t which);

}  // namespace ct
