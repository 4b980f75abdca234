#include "shading/strata_pairing.h"

#include <algorithm>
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

StrataShuffle::StrataShuffle(int n, uint64_t seed) : n_(static_cast<uint64_t>(std::max(n, 1))) {
  // Two halves of the index, the high one a bit wider for an odd count of bits; each round
  // changes one half by a hash of the other, which the next round can undo: a bijection.
  const int bits = std::bit_width(static_cast<uint32_t>(n_ - 1));
  low_bits_ = bits / 2;
  low_mask_ = (uint64_t{1} << low_bits_) - 1;
  high_mask_ = (uint64_t{1} << (bits - low_bits_)) - 1;
  for (uint64_t round = 0; round < 4; ++round) keys_[round] = mix64(seed + round * 0x9E3779B97F4A7C15ull);
}

int StrataShuffle::operator()(int k) const {
  // The round function: a multiplication carries every bit of the half and key upward, the
  // shift brings the well-mixed high bits down to the few bits a half holds.
  auto hash = [](uint64_t half, uint64_t key) {
    const uint64_t h = (half ^ key) * 0xD6E8FEB86659FD93ull;
    return h ^ (h >> 32);
  };
  uint64_t x = static_cast<uint64_t>(k);
  do {
    uint64_t low = x & low_mask_, high = x >> low_bits_;
    high ^= hash(low, keys_[0]) & high_mask_;
    low ^= hash(high, keys_[1]) & low_mask_;
    high ^= hash(low, keys_[2]) & high_mask_;
    low ^= hash(high, keys_[3]) & low_mask_;
    x = high << low_bits_ | low;
  } while (x >= n_);
  return static_cast<int>(x);
}

uint64_t strata_seed(uint64_t pixel_hash, int batch, uint64_t which) {
  return mix64(pixel_hash ^ mix64(static_cast<uint64_t>(batch) * 0x9E3779B97F4A7C15ull + which));
}

}  // namespace ct
