// The blend rule of the attribute codec (predictor 4): the reference value
// v' moved by weighted changes, v' + (A (s - s') + B (s - v')) / 16, with s
// and s' the space rule this frame and in the reference frame and A, B in
// 0..32 the frame's weights (time, ELP and space are its corners). The sum
// is exact and floored, then taken modulo 2^64 (docs/FORMAT.md).
#ifndef DYNAPACK_BLEND_RULE_H_
#define DYNAPACK_BLEND_RULE_H_

#include <cstdint>

namespace dynapack {

inline int64_t BlendRule(int64_t before, int64_t space, int64_t space_before, int change_weight,
                         int space_weight) {
  // With all three in [-2^56, 2^56) and A, B <= 32 the sum stays within
  // 64 bits: the same result at half the instructions of 128-bit arithmetic
  // (steps of a tolerance are far smaller; lossless floats' ordered bits
  // need not be).
  constexpr uint64_t kBias = uint64_t(1) << 56;
  const uint64_t biased = (uint64_t(space) + kBias) | (uint64_t(space_before) + kBias) | (uint64_t(before) + kBias);
  if (biased < 2 * kBias) {
    const int64_t sum = change_weight * (space - space_before) + space_weight * (space - before);
    return int64_t(uint64_t(before) + uint64_t(sum >> 4));
  }
  const __int128 sum = __int128(change_weight) * (__int128(space) - space_before) +
                       __int128(space_weight) * (__int128(space) - before);
  return int64_t(uint64_t(before) + uint64_t(int64_t(sum >> 4)));
}

}  // namespace dynapack

#endif  // DYNAPACK_BLEND_RULE_H_
