// The ratio rule of the attribute codec (format 2.5): a lossless float
// field predicted in its logarithm, a * b / o instead of a + b - o. A field
// that varies geometrically (an exponential falloff, a decay, a density
// over orders of magnitude) is nearly linear in its logarithm, which the
// order-preserving integers follow only up to a warp within each power of
// two (they are linear in the mantissa, not in its logarithm); the
// parallelogram on them then leaves the warp's curvature as residual.
//
// Decoding must give the same bits on any build and any floating-point
// mode, so the rule works only where IEEE arithmetic is exact to define:
// one correctly rounded product and one quotient of normal doubles with
// normal results (flush-to-zero or denormals-are-zero modes cannot change
// them), rounded once to the value's type. Anywhere else (a zero, a sign
// change, an infinity, a NaN, a result out of the normal range) it falls
// back to the integers' parallelogram.
#ifndef DYNAPACK_RATIO_RULE_H_
#define DYNAPACK_RATIO_RULE_H_

#include <cmath>
#include <cstdint>
#include <cstring>

#include "value_mapping.h"

namespace dynapack {

// The float type an attribute's integers are the ordered bits of.
enum class FloatBits : uint8_t { kNone, k32, k64 };

// The float (of `type`, k32 or k64) whose ordered bits `code` is, as a
// double.
inline double FloatValueOf(FloatBits type, int64_t code) {
  if (type == FloatBits::k32) {
    const uint32_t bits = Float32BitsFromOrdered(code);
    float f;
    std::memcpy(&f, &bits, 4);
    return f;
  }
  const uint64_t bits = Float64BitsFromOrdered(code);
  double d;
  std::memcpy(&d, &bits, 8);
  return d;
}

inline bool NormalDoubleOf(FloatBits type, int64_t code, double* out) {
  *out = FloatValueOf(type, code);
  // Classified as a float: a denormal float is a normal double, which a
  // denormals-are-zero mode would have read as 0 (the float32 value is exact
  // in its double).
  return type == FloatBits::k32 ? std::isnormal(float(*out)) : std::isnormal(*out);
}

// a * b / o on the floats the codes stand for, as a code; `fallback` where
// the rule is not defined.
inline int64_t RatioRule(FloatBits type, int64_t a, int64_t b, int64_t o, int64_t fallback) {
  double x, y, z;
  if (!NormalDoubleOf(type, a, &x) || !NormalDoubleOf(type, b, &y) || !NormalDoubleOf(type, o, &z))
    return fallback;
  if ((x < 0) != (z < 0) || (y < 0) != (z < 0)) return fallback;
  const double product = x * y;
  if (!std::isnormal(product)) return fallback;
  const double ratio = product / z;
  if (!std::isnormal(ratio)) return fallback;
  if (type == FloatBits::k32) {
    const float f = float(ratio);
    if (!std::isnormal(f)) return fallback;
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    return OrderedFromFloat32Bits(bits);
  }
  uint64_t bits;
  std::memcpy(&bits, &ratio, 8);
  return OrderedFromFloat64Bits(bits);
}

}  // namespace dynapack

#endif  // DYNAPACK_RATIO_RULE_H_
