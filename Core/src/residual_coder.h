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
// The escape's Elias-gamma length field has 6 bits: any 64-bit magnitude.
constexpr int kMaxGammaBits = 64;

inline int BitLength(uint64_t x) { return x ? 64 - __builtin_clzll(x) : 0; }

// Encodes magnitude m; returns its class (callers use it as context).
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
  const uint64_t t = m - 1;
  const int length = BitLength(t);
  if (length + 1 < kEscapeClass) {
    EncodeClass(rc, model, length + 1);
    bits.Put(t - (uint64_t(1) << (length - 1)), length - 1);
    return length + 1;
  }
  EncodeClass(rc, model, kEscapeClass);
  const uint64_t x = t - kEscapeBase + 1;  // >= 1
  const int n = BitLength(x);
  bits.Put(uint64_t(n - 1), 6);
  const uint64_t low = x - (uint64_t(1) << (n - 1));
  if (n - 1 > 32) {
    bits.Put(low & 0xffffffffu, 32);
    bits.Put(low >> 32, n - 1 - 32);
  } else {
    bits.Put(low, n - 1);
  }
  return kEscapeClass;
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
  const int64_t negative = -int64_t(bits.Get(m != 0));  // 0 or all ones
  return (int64_t(m) ^ negative) - negative;
}

}  // namespace dynapack

#endif  // DYNAPACK_RESIDUAL_CODER_H_
