#include "shading/strata_pairing.h"

#include <bit>

namespace ct {

namespace {

// MurmurHash3's 64-bit finaliser: every input bit reaches every output bit.
uint64_t mix64(uint64_t h) {
  h ^= h >> 33;
  h *= 0xFF51AFD7ED558CCDull;
  h ^= h >> 33;
  h *= 0xC4CEB9FE1A85EC53ull;
  h ^= h >> 33;
  return h;
}

}  // namespace

int shuffled_stratum(int k, int n, uint64_t seed) {
  if (n <= 1) return 0;
  // Two halves of the index, the high one a bit wider for an odd count of bits; each round
  // changes one half by a hash of the other, which the next round can undo: a bijection.
  const int bits = std::bit_width(static_cast<uint32_t>(n - 1));
  const int low_bits = bits / 2;
  const uint64_t low_mask = (uint64_t{1} << low_bits) - 1;
  const uint64_t high_mask = (uint64_t{1} << (bits - low_bits)) - 1;
  uint64_t x = static_cast<uint64_t>(k);
  do {
    uint64_t low = x & low_mask, high = x >> low_bits;
    for (uint64_t round = 0; round < 4; ++round) {
      const uint64_t key = seed + round * 0x9E3779B97F4A7C15ull;
      if (round % 2 == 0) high ^= mix64(low ^ key) & high_mask;
      else
        low ^= mix64(high ^ key) & low_mask;
    }
    x = high << low_bits | low;
  } while (x >= static_cast<uint64_t>(n));
  return static_cast<int>(x);
}

uint64_t strata_seed(uint64_t pixel_hash, int batch, uint64_t which) {
  return mix64(pixel_hash ^ mix64(static_cast<uint64_t>(batch) * 0x9E3779B97F4A7C15ull + which));
}

}  // namespace ct
