// Residuals of the attribute codec: the frame coder's binarization
// (residual_coder.h) with one change for large residuals. Above 8192 the
// frame coder gives the bit length of the excess in 6 raw bits, which costs
// nothing in positions (a valid frame almost never has one) but is most of
// the cost of a lossless float field, whose residuals are mostly that
// large. Here the length is an adaptive symbol instead, in the context of
// the length this element and component had last time (0: its residual was
// not that large), since a field's noise level per value persists, and from
// format 2.5 of the longer of its neighbours a and b this frame, since a
// noisy region is noisy around (AttributeCodec::LengthContext). From 2.5
// the sign of a large residual is an adaptive symbol too, in the context of
// its neighbours' signs and of the side of the prediction the space rule
// lies on (AttributeCodec::SignContext): a field that rises, rises around.
#ifndef DYNAPACK_ATTRIBUTE_RESIDUALS_H_
#define DYNAPACK_ATTRIBUTE_RESIDUALS_H_

#include <algorithm>
#include <cstdint>

#include "residual_coder.h"

namespace dynapack {

// The length n (1..64) of x = m - 8192 as two symbols: (n - 1) >> 4, then
// (n - 1) & 15 in the model of that quarter.
struct LengthModel {
  AdaptiveModel<4> quarter;
  AdaptiveModel<16> within[4];
};
// The bit below the leading one, by length: a value's residuals are more
// often small than large within their power of two.
struct TopBitModels {
  AdaptiveModel<2> by_length[65];
  AdaptiveModel<2> by_class[kEscapeClass];  // classes 4..14
};
constexpr int kLengthContexts = 65;  // the last length, 0..64
// An element's length of its last escape, as the length models' context
// reads it. It is valid only while the element's class memory is the escape
// class (LengthOfLast): only an escape writes it, so that a small residual,
// the common one, stores nothing here. A type of its own, not a byte: a
// byte's store may alias anything, and the attribute loops would then load
// again what they hold.
enum class LengthMemory : uint8_t {};
// The length of the element's last escape, 0 when its last residual (class
// and sign `last_class`) was not one.
inline uint32_t LengthOfLast(uint8_t last_class, LengthMemory length) {
  return ClassPart(last_class) == kEscapeClass ? uint32_t(length) : 0;
}

// The models of a residual past the low model come from the codec's
// contexts, through callables asked only when they are needed (the contexts
// cost a little, and most residuals at a tolerance are small):
// high_model() gives the high model (format 2.7: its own context),
// sign_model() the sign's model of a residual past the low model (format
// 2.5; null: the sign is a raw bit), length_model() the length's of an
// escape (from the element's last length, and from 2.5 also the
// neighbours'). An escape sets *last_length.
template <typename HighModelOf, typename SignModelOf, typename LengthModelOf>
inline uint8_t EncodeAttributeResidual(RansEncoder& rc, ResidualLowModel& low, const HighModelOf& high_model,
                                       const SignModelOf& sign_model, const LengthModelOf& length_model,
                                       TopBitModels* top, LengthMemory* last_length, int64_t r) {
  ResidualHighModel& high = high_model();
  const uint64_t m = r < 0 ? uint64_t(0) - uint64_t(r) : uint64_t(r);
  if (m <= 4) return EncodeResidual(rc, low, high, r);
  AdaptiveModel<2>* const sign = sign_model();
  const bool negative = r < 0;
  rc.Encode(low, kLowLarger);
  if (m <= kEscapeBase) {
    // Classes 4..14: the raw bits but the top one (and the sign, when it is
    // raw) in the class's step, then the top one as a symbol of the class.
    const int cls = ClassOf(m), bits = cls - 2;
    const uint32_t offset = uint32_t(m - 1 - (uint64_t(1) << bits));
    const uint32_t below = offset & ((1u << (bits - 1)) - 1);
    if (sign) {
      rc.Encode(high, cls - kFirstHighClass, below, bits - 1);
      rc.Encode(top->by_class[cls], int(offset >> (bits - 1)));
      rc.Encode(*sign, negative);
    } else {
      rc.Encode(high, cls - kFirstHighClass, below | uint32_t(negative) << (bits - 1), bits);
      rc.Encode(top->by_class[cls], int(offset >> (bits - 1)));
    }
    return ClassAndSign(cls, negative);
  }
  rc.Encode(high, kEscapeClass - kFirstHighClass);
  const uint64_t x = m - kEscapeBase;
  const int n = BitLength(x);
  LengthModel& length = *length_model();
  rc.Encode(length.quarter, (n - 1) >> 4);
  rc.Encode(length.within[(n - 1) >> 4], (n - 1) & 15);
  const uint64_t rest = x - (uint64_t(1) << (n - 1));
  int raw = n - 1;
  if (raw > 0) rc.Encode(top->by_length[n], int(rest >> --raw) & 1);
  for (int done = 0; done < raw; done += kRansMaxRawBits)
    rc.Put(uint32_t(rest >> done), std::min(raw - done, kRansMaxRawBits));
  if (sign)
    rc.Encode(*sign, negative);
  else
    rc.Put(negative, 1);
  *last_length = LengthMemory(n);
  return ClassAndSign(kEscapeClass, negative);
}

// A residual past the low model, after its low symbol: length_model() is
// asked only for an escape.
template <typename LengthModelOf>
__attribute__((always_inline)) inline int64_t DecodeLargeAttributeResidual(
    RansDecoder& rc, ResidualHighModel& high, AdaptiveModel<2>* sign, const LengthModelOf& length_model,
    TopBitModels* top, LengthMemory* last_length, uint8_t* class_and_sign, bool* corrupt) {
  const int cls = kFirstHighClass + rc.DecodeSymbol(high);
  if (cls < kEscapeClass) {
    const int bits = cls - 2;
    uint32_t raw, negative;
    if (sign) {
      raw = rc.EndStep(bits - 1);
      const uint32_t top_bit = uint32_t(rc.Decode(top->by_class[cls]));
      negative = uint32_t(rc.Decode(*sign));
      raw |= top_bit << (bits - 1);
    } else {
      const uint32_t step = rc.EndStep(bits);
      const uint32_t top_bit = uint32_t(rc.Decode(top->by_class[cls]));
      negative = step >> (bits - 1);
      raw = (step & ((1u << (bits - 1)) - 1)) | top_bit << (bits - 1);
    }
    const uint64_t m = kClasses[cls].base + raw;
    *class_and_sign = ClassAndSign(cls, negative);
    return negative ? -int64_t(m) : int64_t(m);
  }
  rc.EndStep(0);
  if (cls > kEscapeClass) *corrupt = true;  // an unused symbol
  LengthModel& model = *length_model();
  const int quarter = rc.Decode(model.quarter);
  const int n = 16 * quarter + rc.Decode(model.within[quarter]) + 1;  // 1..64
  uint64_t rest = 0;
  int raw = n - 1;
  if (raw > 0) rest = uint64_t(rc.Decode(top->by_length[n])) << --raw;
  for (int done = 0; done < raw; done += kRansMaxRawBits)
    rest |= uint64_t(rc.EndStep(std::min(raw - done, kRansMaxRawBits))) << done;
  const uint32_t negative = sign ? uint32_t(rc.Decode(*sign)) : rc.EndStep(1);
  // A magnitude past 2^63 is in no valid file (residuals are 64-bit).
  const uint64_t x = (uint64_t(1) << (n - 1)) + rest;
  if (n == 64 || x > kMaxAttributeResidual - kEscapeBase) {
    *corrupt = true;
    *last_length = LengthMemory{0};
    *class_and_sign = ClassAndSign(kEscapeClass, false);
    return 0;
  }
  *last_length = LengthMemory(n);
  *class_and_sign = ClassAndSign(kEscapeClass, negative);
  const uint64_t m = x + kEscapeBase;
  return int64_t(negative ? uint64_t(0) - m : m);
}

// Decodes a residual whose low model is `low`; large(slow) decodes the rest
// of one past it (on a copy of the decoder, whose address then does not
// escape: it stays in registers) and sets its class and sign, usually
// through DecodeLargeAttributeResidual. A caller keeps the path out of line
// so that the small residual's stays tight. small(s) is told the low
// symbol of a small residual, from which the caller can look up what the
// class decides one load sooner than from the class.
template <typename Large, typename Small>
__attribute__((always_inline)) inline int64_t DecodeAttributeResidual(RansDecoder& rc, ResidualLowModel& low,
                                                                      const Large& large, const Small& small,
                                                                      uint8_t* class_and_sign) {
  const int s = rc.DecodeSymbol(low);
  if (__builtin_expect(s == kLowLarger, 0)) {
    rc.EndStep(0);
    RansDecoder slow = rc;
    const int64_t r = large(slow);
    rc = slow;
    return r;
  }
  small(s);
  return FinishSmallResidual(rc, s, class_and_sign);
}

}  // namespace dynapack

#endif  // DYNAPACK_ATTRIBUTE_RESIDUALS_H_
