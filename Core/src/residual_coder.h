// Binarization of prediction residuals (and other integers): an adaptive
// "magnitude class" symbol, then raw low bits and a raw sign. The class is
// coded in two levels: an 8-ary model holds classes 0..6 and "larger", a
// second model the classes 7..15 when larger. Temporal predictors leave
// mostly small residuals, so the common path is one 8-lane model.
//
//   magnitude m   class   raw bits
//   0, 1, 2       m       -
//   3..4          3       1
//   5..8          4       2
//   2^(k-2)+1..   k       k-2        (k <= 14, m <= 8193)
//   larger        15      Elias-gamma of the excess: no bound on magnitude
#ifndef DYNAPACK_RESIDUAL_CODER_H_
#define DYNAPACK_RESIDUAL_CODER_H_

#include <algorithm>
#include <cstdint>

#include "range_coder.h"
#include "rans_coder.h"

namespace dynapack {

using LowClassModel = AdaptiveModel<8>;
using HighClassModel = AdaptiveModel<9>;
constexpr int kLargerClass = 7;  // in the low model: class 7 or more
constexpr int kEscapeClass = 15;

// The two levels of one context.
struct ClassModel {
  LowClassModel low;
  HighClassModel high;
};


constexpr uint64_t kEscapeBase = uint64_t(1) << 13;  // t = m - 1 at the escape

inline int BitLength(uint64_t x) { return x ? 64 - __builtin_clzll(x) : 0; }
// The bit length of a residual's magnitude (modulo 2^64): what the
// encoders' choosers take for its cost.
inline int MagnitudeBits(int64_t r) { return BitLength(r < 0 ? uint64_t(0) - uint64_t(r) : uint64_t(r)); }

// Encodes magnitude m; returns its class (callers use it as context).
// The class of magnitude m >= 3 (see the table above).
inline int ClassOf(uint64_t m) {
  const int length = BitLength(m - 1);
  return length + 1 < kEscapeClass ? length + 1 : kEscapeClass;
}

// The raw bits after class cls >= 3 of magnitude m: its low bits, or for the
// escape an Elias-gamma code of the excess.
inline void PutClassBits(BitWriter& bits, uint64_t m, int cls) {
  const uint64_t t = m - 1;
  if (cls < kEscapeClass) {
    bits.Put(t - (uint64_t(1) << (cls - 2)), cls - 2);
    return;
  }
  const uint64_t x = t - kEscapeBase + 1;  // >= 1
  const int n = BitLength(x);
  bits.Put(uint64_t(n - 1), 6);
  const uint64_t low = x - (uint64_t(1) << (n - 1));
  bits.Put(low & 0x7fffffffu, std::min(n - 1, 31));
  if (n - 1 > 31) bits.Put(low >> 31, n - 1 - 31);
}

inline void EncodeClass(RangeEncoder& rc, ClassModel& model, int cls) {
  if (cls < kLargerClass) {
    rc.Encode(model.low, cls);
  } else {
    rc.Encode(model.low, kLargerClass);
    rc.Encode(model.high, cls - kLargerClass);
  }
}

inline int EncodeMagnitude(RangeEncoder& rc, BitWriter& bits, ClassModel& model, uint64_t m) {
  if (m <= 2) {
    EncodeClass(rc, model, int(m));
    return int(m);
  }
  const int cls = ClassOf(m);
  EncodeClass(rc, model, cls);
  PutClassBits(bits, m, cls);
  return cls;
}

// Per class below the escape: the smallest magnitude and the raw bits after it.
struct MagnitudeClass {
  uint32_t base;
  int extra_bits;
};
constexpr MagnitudeClass kClasses[kEscapeClass] = {
    {0, 0},    {1, 0},     {2, 0},     {3, 1},     {5, 2},     {9, 3},      {17, 4},    {33, 5},
    {65, 6},   {129, 7},   {257, 8},   {513, 9},   {1025, 10}, {2049, 11},  {4097, 12}};

// The rare path: a magnitude above 8193.
inline uint64_t DecodeEscape(BitReader& bits, bool* corrupt) {
  const int n = int(bits.Get(6)) + 1;  // 1..64
  uint64_t low = bits.Get(std::min(n - 1, 31));
  if (n - 1 > 31) low |= bits.Get(n - 1 - 31) << 31;
  const uint64_t x = (uint64_t(1) << (n - 1)) + low;
  if (x > ~uint64_t(0) - kEscapeBase) *corrupt = true;  // past 64 bits
  return x + kEscapeBase;
}

// Decodes a magnitude; sets *corrupt on an impossible escape. Table-driven
// so that the class does not feed a hard-to-predict branch.
inline uint64_t DecodeMagnitude(RangeDecoder& rc, BitReader& bits, ClassModel& model,
                                int* cls, bool* corrupt) {
  int s = rc.Decode(model.low);
  if (__builtin_expect(s == kLargerClass, 0)) s += rc.Decode(model.high);
  *cls = s;
  if (__builtin_expect(s == kEscapeClass, 0)) return DecodeEscape(bits, corrupt);
  return kClasses[s].base + bits.Get(kClasses[s].extra_bits);
}

inline int EncodeSigned(RangeEncoder& rc, BitWriter& bits, ClassModel& model, int64_t r) {
  const uint64_t m = r < 0 ? uint64_t(0) - uint64_t(r) : uint64_t(r);
  const int cls = EncodeMagnitude(rc, bits, model, m);
  if (m) bits.Put(r < 0 ? 1 : 0, 1);
  return cls;
}

inline int64_t DecodeSigned(RangeDecoder& rc, BitReader& bits, ClassModel& model, int* cls,
                            bool* corrupt) {
  const uint64_t m = DecodeMagnitude(rc, bits, model, cls, corrupt);
  const uint64_t negative = uint64_t(0) - bits.Get(m != 0);  // 0 or all ones
  // In unsigned arithmetic: a corrupt 2^63 must not overflow.
  return int64_t((m ^ negative) - negative);
}

// Residuals of the frame coder, on its rANS streams. Small residuals carry
// their sign in the symbol, so a context that knows which way the
// neighbours moved predicts it at no extra symbol:
//   low model (8-ary): 0, +1, -1, +2, -2, +3..4, -3..4 (one raw bit in the
//   same step: |r| - 3), larger
//   high model (16-ary, 12 used): magnitude class 4..15 of |r| >= 5; below
//   the escape, its c - 2 raw bits and then a raw sign bit in the same step
//   (an adaptive sign there gains little and costs a serial symbol on the
//   decoder's critical path); the escape's Elias-gamma bits and sign follow
//   in steps of raw bits alone.
using ResidualLowModel = AdaptiveModel<8>;
using ResidualHighModel = AdaptiveModel<16>;
constexpr int kLowLarger = 7;
constexpr int kFirstHighClass = 4;
// Above any residual of a valid frame (|q| < 2^30, predictions within 2^40).
constexpr uint64_t kMaxResidual = uint64_t(1) << 42;
// Attributes' residuals are any signed 64-bit value (modulo 2^64).
constexpr uint64_t kMaxAttributeResidual = uint64_t(1) << 63;

// What the frame coder's contexts remember of a residual: its class and
// whether it was negative, in one byte.
constexpr uint8_t ClassAndSign(int cls, bool negative) { return uint8_t(cls | negative << 4); }
// Such a byte's class, and its sign (1: negative).
constexpr uint32_t ClassPart(uint32_t class_and_sign) { return class_and_sign & 15; }
constexpr uint32_t SignPart(uint32_t class_and_sign) { return class_and_sign >> 4; }

// The escape's raw bits after class 15 (m > 8192): a 6-bit length n - 1 of
// x = m - 8192, the n - 1 bits of x below its leading one, in steps of at
// most 16, then the sign.
inline void PutEscape(RansEncoder& rc, uint64_t m, bool negative) {
  const uint64_t x = m - kEscapeBase;  // >= 1
  const int n = BitLength(x);
  rc.Put(uint32_t(n - 1), 6);
  const uint64_t low = x - (uint64_t(1) << (n - 1));
  for (int done = 0; done < n - 1; done += kRansMaxRawBits)
    rc.Put(uint32_t(low >> done), std::min(n - 1 - done, kRansMaxRawBits));
  rc.Put(negative, 1);
}

// Returns ClassAndSign of r for the context memory.
inline uint8_t EncodeResidual(RansEncoder& rc, ResidualLowModel& low, ResidualHighModel& high,
                              int64_t r) {
  const uint64_t m = r < 0 ? uint64_t(0) - uint64_t(r) : uint64_t(r);
  const bool negative = r < 0;
  if (m <= 4) {
    // Table-driven: the common case without data-dependent branches.
    static constexpr uint8_t kSymbol[5][2] = {{0, 0}, {1, 2}, {3, 4}, {5, 6}, {5, 6}};
    static constexpr uint8_t kClass[5] = {0, 1, 2, 3, 3};
    rc.Encode(low, kSymbol[m][negative], uint32_t(m - 3), m >= 3);  // 3..4: which one
    return ClassAndSign(kClass[m], negative);
  }
  rc.Encode(low, kLowLarger);
  const int cls = ClassOf(m);
  if (cls < kEscapeClass) {
    const int bits = cls - 2;
    const uint32_t offset = uint32_t(m - 1 - (uint64_t(1) << bits));
    rc.Encode(high, cls - kFirstHighClass, offset | uint32_t(negative) << bits, bits + 1);
  } else {
    rc.Encode(high, cls - kFirstHighClass);
    PutEscape(rc, m, negative);
  }
  return ClassAndSign(cls, negative);
}

// Per low symbol: its raw bit (for +-3..4), the residual for each value of
// that bit, and what the context memory keeps.
struct LowSymbol {
  uint8_t raw_bit, class_and_sign;
};
constexpr LowSymbol kLowSymbols[8] = {
    {0, ClassAndSign(0, false)}, {0, ClassAndSign(1, false)}, {0, ClassAndSign(1, true)},
    {0, ClassAndSign(2, false)}, {0, ClassAndSign(2, true)},  {1, ClassAndSign(3, false)},
    {1, ClassAndSign(3, true)},  {0, 0}};
constexpr int8_t kLowResiduals[8][2] = {{0, 0},  {1, 1},   {-1, -1}, {2, 2},
                                        {-2, -2}, {3, 4}, {-3, -4}, {0, 0}};

// The rare path: |r| >= 5, after the low symbol's step.
int64_t DecodeLargeResidual(RansDecoder& rc, ResidualHighModel& high, uint8_t* class_and_sign,
                            bool* corrupt);

// The end of a small residual's step (low symbol s, not kLowLarger).
inline int64_t FinishSmallResidual(RansDecoder& rc, int s, uint8_t* class_and_sign) {
  const LowSymbol& l = kLowSymbols[s];
  const uint32_t raw = rc.EndStepWithBit(l.raw_bit);
  *class_and_sign = l.class_and_sign;
  return kLowResiduals[s][raw];
}

// Decodes a residual and sets *class_and_sign; sets *corrupt on an
// impossible class or escape.
inline int64_t DecodeResidual(RansDecoder& rc, ResidualLowModel& low, ResidualHighModel& high,
                              uint8_t* class_and_sign, bool* corrupt) {
  const int s = rc.DecodeSymbol(low);
  if (__builtin_expect(s == kLowLarger, 0)) {
    rc.EndStep(0);
    // On a copy: a decoder whose address escapes to a call could not live
    // in registers.
    RansDecoder slow = rc;
    const int64_t r = DecodeLargeResidual(slow, high, class_and_sign, corrupt);
    rc = slow;
    return r;
  }
  return FinishSmallResidual(rc, s, class_and_sign);
}

}  // namespace dynapack

#endif  // DYNAPACK_RESIDUAL_CODER_H_
