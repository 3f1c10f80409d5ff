#include "velocity_rule.h"

#include <cmath>
#include <cstring>

#include "rounding.h"

namespace dynapack {
namespace {

// Zero or normal: what every floating-point mode reads as it is.
bool Plain(double v) { return v == 0 || std::isnormal(v); }
// The same of a float of the target's type (a float32 denormal is a
// normal double).
bool PlainIn(FloatBits type, double v) {
  return type == FloatBits::k32 ? (v == 0 || std::isnormal(float(v))) : Plain(v);
}

// The ordered bits of x in the target's type; false where the float is
// neither zero nor normal.
bool CodeOf(FloatBits type, double x, int64_t* code) {
  if (type == FloatBits::k32) {
    const float f = float(x);
    if (!(f == 0 || std::isnormal(f))) return false;
    uint32_t bits;
    std::memcpy(&bits, &f, 4);
    *code = OrderedFromFloat32Bits(bits);
    return true;
  }
  uint64_t bits;
  std::memcpy(&bits, &x, 8);
  *code = OrderedFromFloat64Bits(bits);
  return true;
}

// Zero or normal, from the bits: a float32 denormal is a normal double,
// which a denormals-are-zero mode would still read as 0.
bool PlainCode(FloatBits type, int64_t code) {
  if (type == FloatBits::k32) {
    const uint32_t bits = Float32BitsFromOrdered(code), exponent = (bits >> 23) & 0xff;
    return exponent == 0 ? (bits & 0x7fffff) == 0 : exponent != 0xff;
  }
  const uint64_t bits = Float64BitsFromOrdered(code), exponent = (bits >> 52) & 0x7ff;
  return exponent == 0 ? (bits & ((uint64_t(1) << 52) - 1)) == 0 : exponent != 0x7ff;
}

// What a value moved from the reference frame, as the fits read it: the
// integers' difference, or the floats'.
double ChangeOf(FloatBits target, int64_t cur, int64_t prev) {
  return target == FloatBits::kNone ? double(int64_t(uint64_t(cur) - uint64_t(prev)))
                                    : FloatValueOf(target, cur) - FloatValueOf(target, prev);
}

}  // namespace

void NumbersOf(const ValueMapping& mapping, bool lossless_floats, const int64_t* codes, size_t count,
               double* numbers) {
  if (mapping.step > 0) {
    for (size_t i = 0; i < count; ++i) numbers[i] = mapping.Dequantized(codes[i]);
    return;
  }
  if (lossless_floats && (mapping.type == ValueType::kFloat32 || mapping.type == ValueType::kFloat64)) {
    const FloatBits type = mapping.type == ValueType::kFloat32 ? FloatBits::k32 : FloatBits::k64;
    for (size_t i = 0; i < count; ++i) numbers[i] = FloatValueOf(type, codes[i]);
    return;
  }
  const bool unsigned64 = mapping.type == ValueType::kUInt64;
  for (size_t i = 0; i < count; ++i) numbers[i] = unsigned64 ? double(uint64_t(codes[i])) : double(codes[i]);
}

void TrendNumbers(FloatBits floats, const int64_t* before, const int64_t* earlier, size_t count, double* numbers) {
  if (floats == FloatBits::kNone) {
    for (size_t i = 0; i < count; ++i) numbers[i] = double(int64_t(uint64_t(before[i]) - uint64_t(earlier[i])));
    return;
  }
  // Zero where an input or the difference is neither zero nor normal, so
  // that no flush-to-zero mode can change it.
  for (size_t i = 0; i < count; ++i) {
    numbers[i] = 0;
    if (!PlainCode(floats, before[i]) || !PlainCode(floats, earlier[i])) continue;
    const double d = FloatValueOf(floats, before[i]) - FloatValueOf(floats, earlier[i]);
    if (Plain(d)) numbers[i] = d;
  }
}

double FitVelocityWeight(FloatBits target, const int64_t* cur, const int64_t* prev, const double* source,
                         size_t count) {
  double moved = 0, squares = 0;
  for (size_t i = 0; i < count; ++i) {
    const double u = source[i];
    const double d = ChangeOf(target, cur[i], prev[i]);
    if (!std::isfinite(u) || !std::isfinite(d)) continue;
    moved += u * d;
    squares += u * u;
  }
  const double w = squares > 0 ? moved / squares : 0;
  return std::isfinite(w) ? w : 0;
}

void KinematicNumbers(const double* before, const double* now, double weight, double now_weight, size_t count,
                      double* numbers) {
  auto product = [](double w, double u) {
    if (!Plain(u)) return 0.0;
    const double p = w * u;
    return Plain(p) ? p : 0.0;
  };
  for (size_t i = 0; i < count; ++i) numbers[i] = product(weight, before[i]) + product(now_weight, now[i]);
}

bool FitKinematicWeights(FloatBits target, const int64_t* cur, const int64_t* prev, const double* before,
                         const double* now, size_t count, double* weight, double* now_weight) {
  double bb = 0, nn = 0, bn = 0, bd = 0, nd = 0;
  for (size_t i = 0; i < count; ++i) {
    const double b = before[i], n = now[i];
    const double d = ChangeOf(target, cur[i], prev[i]);
    if (!std::isfinite(b) || !std::isfinite(n) || !std::isfinite(d)) continue;
    bb += b * b;
    nn += n * n;
    bn += b * n;
    bd += b * d;
    nd += n * d;
  }
  const double det = bb * nn - bn * bn;
  // Nearly proportional sources leave the system ill-conditioned.
  if (!(det > 1e-9 * bb * nn) || !std::isfinite(det)) return false;
  *weight = (bd * nn - nd * bn) / det;
  *now_weight = (nd * bb - bd * bn) / det;
  return std::isfinite(*weight) && std::isfinite(*now_weight);
}

void VelocityOffsets(FloatBits target, const int64_t* prev, const double* source, double weight, size_t count,
                     int64_t* offsets) {
  if (target == FloatBits::kNone) {
    constexpr double kLimit = 4611686018427387904.0;  // 2^62
    for (size_t i = 0; i < count; ++i) {
      const double d = weight * source[i];
      offsets[i] = std::fabs(d) < kLimit ? FloorToInt64(d + 0.5) : 0;
    }
    return;
  }
  for (size_t i = 0; i < count; ++i) {
    offsets[i] = 0;
    const double before = FloatValueOf(target, prev[i]), d = weight * source[i];
    if (!PlainIn(target, before) || !Plain(d)) continue;
    const double x = before + d;
    int64_t code;
    if (Plain(x) && CodeOf(target, x, &code)) offsets[i] = int64_t(uint64_t(code) - uint64_t(prev[i]));
  }
}

}  // namespace dynapack
