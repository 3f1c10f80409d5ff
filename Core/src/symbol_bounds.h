// The most symbols a coded stream of n bytes can hold, derived from the
// fewest bits one symbol can cost. Every check of a count that a header or
// chunk claims against the bytes present comes from here, so that a tiny
// file cannot make the decoder size anything by a bare claim.
//
// The cheapest symbol is the most probable one of a binary model (more
// symbols mean larger floors for the others). AdaptiveModel moves a
// cumulative value by (target - value) >> rate, which stops short of the
// target by up to 2^rate - 1; running the model's own update on one symbol
// until it settles gives the largest frequency it can reach. A symbol of
// probability p costs log2(1/p) >= (1 - p) / ln 2 bits.
#ifndef DYNAPACK_SYMBOL_BOUNDS_H_
#define DYNAPACK_SYMBOL_BOUNDS_H_

#include <cstdint>

#include "format.h"
#include "range_coder.h"

namespace dynapack {

constexpr uint32_t MostProbableFrequency() {
  AdaptiveModel<2> model;
  for (int i = 0; i < 4096; ++i) model.Update(0);
  return model.Low(1) - model.Low(0);
}
inline constexpr uint32_t kMostProbableFrequency = MostProbableFrequency();

// ceil(8 bits * ln 2 / (1 - p)), with ln 2 rounded up to 0.6932.
inline constexpr uint64_t kMaxSymbolsPerByte =
    (uint64_t(8) * 6932 * kProbabilityOne + 10000 * uint64_t(kProbabilityOne - kMostProbableFrequency) - 1) /
    (10000 * uint64_t(kProbabilityOne - kMostProbableFrequency));
static_assert(kMostProbableFrequency < kProbabilityOne && kMaxSymbolsPerByte > 1000 &&
                  kMaxSymbolsPerByte < 10000,
              "the model's floors no longer bound what a byte holds");

// A decoder's state and the reads it may make past its end count as bytes:
// the range decoder's 5 + 4 (RangeDecoder::overran), rANS's 8-byte state.
constexpr uint64_t kStreamSlackBytes = 9;

constexpr uint64_t MaxSymbolsIn(uint64_t bytes) { return (bytes + kStreamSlackBytes) * kMaxSymbolsPerByte; }
// The most values an attribute stream of n bytes can hold: a symbol each,
// or from 2.9 (still blocks) a symbol for a block of kStillBlockElements.
constexpr uint64_t MaxValuesIn(uint64_t bytes, bool still_blocks) {
  return MaxSymbolsIn(bytes) * (still_blocks ? format::kStillBlockElements : 1);
}

}  // namespace dynapack

#endif  // DYNAPACK_SYMBOL_BOUNDS_H_
