// Frames of version 1.0 files: per axis a range-coded stream of symbols and a
// stream of raw bits. The symbols, models and contexts are those of the
// frame coder today (residual_coder.h); only where the raw bits go differs.
// Decoding only: the encoder writes format 2.
#ifndef DYNAPACK_RESIDUAL_CODER_V1_H_
#define DYNAPACK_RESIDUAL_CODER_V1_H_

#include <cstdint>

#include "range_coder.h"
#include "residual_coder.h"

namespace dynapack {

// One axis of a 1.0 frame: its range decoder and its raw bits.
struct RangeCodedAxis {
  RangeDecoder symbols;
  BitReader bits;
};

// The same residual as the rANS DecodeResidual, from 1.0's streams: the
// +-3..4 bit, a class's low bits (or the escape's Elias-gamma code) and the
// sign are in the raw-bit stream.
inline int64_t DecodeResidual(RangeCodedAxis& c, ResidualLowModel& low, ResidualHighModel& high,
                              uint8_t* class_and_sign, bool* corrupt) {
  const int s = c.symbols.Decode(low);
  if (__builtin_expect(s != kLowLarger, 1)) {
    // The rANS coder's table: the same symbols, the +-3..4 bit read here.
    const LowSymbol& l = kLowSymbols[s];
    *class_and_sign = l.class_and_sign;
    return kLowResiduals[s][c.bits.Get(l.raw_bit)];
  }
  int cls = kFirstHighClass + c.symbols.Decode(high);
  uint64_t m;
  if (cls >= kEscapeClass) {
    if (cls > kEscapeClass) *corrupt = true;
    cls = kEscapeClass;
    m = DecodeEscape(c.bits, corrupt);
  } else {
    m = kClasses[cls].base + c.bits.Get(kClasses[cls].extra_bits);
  }
  const bool negative = c.bits.Get(1) != 0;
  if (m > kMaxResidual) {  // no valid frame holds it; keeps the sums in range
    *corrupt = true;
    m = 0;
  }
  *class_and_sign = ClassAndSign(cls, negative);
  return negative ? -int64_t(m) : int64_t(m);
}

}  // namespace dynapack

#endif  // DYNAPACK_RESIDUAL_CODER_V1_H_
