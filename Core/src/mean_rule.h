// The mean rule of the attribute codec (predictor 3): the value in the
// reference frame v'(i) moved by the mean change of the neighbours a and b,
// v'(i) + floor((a - a' + b - b') / 2), modulo 2^64 (docs/FORMAT.md); with
// one neighbour b is a, and without any the rule is v'(i).
#ifndef DYNAPACK_MEAN_RULE_H_
#define DYNAPACK_MEAN_RULE_H_

#include <cstddef>
#include <cstdint>

#include "traversal.h"

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dynapack {

// floor((x + y) / 2) without overflow, for any int64 pair: x + y is
// 2 (x & y) + (x ^ y), and >> floors.
inline int64_t Mean(int64_t x, int64_t y) { return (x & y) + ((x ^ y) >> 1); }

// The rule on component k of C: element i, neighbours a and b.
inline int64_t MeanRule(Neighbourhood level, const int64_t* cur, const int64_t* prev, size_t ia, size_t ib,
                        size_t at) {
  if (level == Neighbourhood::kNone) return prev[at];
  const int64_t change_a = int64_t(uint64_t(cur[ia]) - uint64_t(prev[ia]));
  const int64_t change_b = int64_t(uint64_t(cur[ib]) - uint64_t(prev[ib]));
  return int64_t(uint64_t(prev[at]) + uint64_t(Mean(change_a, change_b)));
}

// The rule's three predictions of element i of three components at once,
// the values MeanRule gives each: x and y in one SSE2 register (a 64-bit
// lane's arithmetic shift by one is its logical shift with the sign bit
// put back), which takes a tenth off decoding such an attribute.
__attribute__((always_inline)) inline void MeanRule3(Neighbourhood level, uint32_t a, uint32_t b,
                                                     const int64_t* cur, const int64_t* prev, size_t i,
                                                     int64_t out[3]) {
  const size_t ia = size_t(a) * 3, ib = size_t(b) * 3, at = i * 3;
  if (level == Neighbourhood::kNone) {
    for (int k = 0; k < 3; ++k) out[k] = prev[at + k];
    return;
  }
#if defined(__SSE2__)
  auto load = [](const int64_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  const __m128i change_a = _mm_sub_epi64(load(cur + ia), load(prev + ia));
  const __m128i change_b = _mm_sub_epi64(load(cur + ib), load(prev + ib));
  const __m128i odd = _mm_xor_si128(change_a, change_b);
  const __m128i sign = _mm_set1_epi64x(int64_t(uint64_t(1) << 63));
  const __m128i half = _mm_or_si128(_mm_srli_epi64(odd, 1), _mm_and_si128(odd, sign));
  const __m128i mean = _mm_add_epi64(_mm_and_si128(change_a, change_b), half);
  _mm_storeu_si128(reinterpret_cast<__m128i*>(out), _mm_add_epi64(load(prev + at), mean));
#else
  for (int k = 0; k < 2; ++k) out[k] = MeanRule(level, cur, prev, ia + k, ib + k, at + k);
#endif
  out[2] = MeanRule(level, cur, prev, ia + 2, ib + 2, at + 2);
}

}  // namespace dynapack

#endif  // DYNAPACK_MEAN_RULE_H_
