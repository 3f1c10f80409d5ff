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

// 1.0's low symbols: magnitude, sign and class; kLowLarger goes on.
struct LowSymbolV1 {
  uint8_t magnitude, negative, cls;
};
constexpr LowSymbolV1 kLowSymbolsV1[8] = {{0, 0, 0}, {1, 0, 1}, {1, 1, 1}, {2, 0, 2},
                                          {2, 1, 2}, {3, 0, 3}, {3, 1, 3}, {0, 0, 0}};

// The same residual as the rANS DecodeResidual, from 1.0's streams: the
// +-3..4 bit, a class's low bits (or the escape's Elias-gamma code) and the
// sign are in the raw-bit stream.
inline int64_t DecodeResidual(RangeCodedAxis& c, ResidualLowModel& low, ResidualHighModel& high,
                              uint8_t* class_and_sign, bool* corrupt) {
  const int s = c.symbols.Decode(low);
  uint64_t m;
  bool negative;
  int cls;
  if (__builtin_expect(s != kLowLarger, 1)) {
    const LowSymbolV1& l = kLowSymbolsV1[s];
    cls = l.cls;
    m = l.magnitude + c.bits.Get(l.cls == 3);  // 3..4 carries one bit
    negative = l.negative;
  } else {
    cls = kFirstHighClass + c.symbols.Decode(high);
    if (cls >= kEscapeClass) {
      if (cls > kEscapeClass) *corrupt = true;
      cls = kEscapeClass;
      m = DecodeEscape(c.bits, corrupt);
    } else {
      m = kClasses[cls].base + c.bits.Get(kClasses[cls].extra_bits);
    }
    negative = c.bits.Get(1) != 0;
    if (m > kMaxResidual) {  // no valid frame holds it; keeps the sums in range
      *corrupt = true;
      m = 0;
    }
  }
  *class_and_sign = ClassAndSign(cls, negative);
  return negative ? -int64_t(m) : int64_t(m);
}

}  // namespace dynapack

#endif  // DYNAPACK_RESIDUAL_CODER_V1_H_
