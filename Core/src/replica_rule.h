// The Replica rule of the attribute codec (format 2.6): the paper's Replica
// predictor on a three-component attribute's own values, so that lossless
// positions (their floats) and "auto" positions (the quantizer's integers)
// have it as the frame codec's positions do. The element's offset from o in
// the local frame of the triangle (a, b, o) of the reference frame is
// replayed in that triangle's frame now; exact for rigid motion with uniform
// scaling, which near-rigid parts (limbs, draped cloth) nearly follow.
//
// Decoding must give the same bits on any build and in any floating-point
// mode (a host may run with flush-to-zero or denormals-are-zero set), so no
// step may see or make a denormal double: inputs whose float is denormal
// read as zero, differences below 2^-100 are zero and above 2^100 fall back,
// and the element's local coordinates (alpha, beta, gamma) above 2^60 fall
// back and below 2^-60 are zero. Then every operation's operands and result
// are zero or normal doubles (docs/FORMAT.md gives the argument), so IEEE
// arithmetic in the order below, without FMA contraction, fixes the result.
#ifndef DYNAPACK_REPLICA_RULE_H_
#define DYNAPACK_REPLICA_RULE_H_

#include <cmath>
#include <cstdint>
#include <cstring>

#include "ratio_rule.h"
#include "replica_frame.h"
#include "rounding.h"
#include "value_mapping.h"

namespace dynapack {

// A code as the rule reads it: a float by its bits (denormals and zeros as
// +0, so that a denormals-are-zero mode reads the same), an integer code as
// its value. false: an infinity or a NaN.
inline bool ReplicaInput(FloatBits type, int64_t code, double* out) {
  if (type == FloatBits::k32) {
    const uint32_t bits = Float32BitsFromOrdered(code);
    const uint32_t exponent = (bits >> 23) & 0xff;
    if (exponent == 0xff) return false;
    if (exponent == 0) return *out = 0.0, true;
    float f;
    std::memcpy(&f, &bits, 4);
    *out = f;
    return true;
  }
  if (type == FloatBits::k64) {
    const uint64_t bits = Float64BitsFromOrdered(code);
    const uint64_t exponent = (bits >> 52) & 0x7ff;
    if (exponent == 0x7ff) return false;
    if (exponent == 0) return *out = 0.0, true;
    std::memcpy(out, &bits, 8);
    return true;
  }
  *out = double(code);
  return true;
}

namespace replica_detail {
constexpr double kTiny = 0x1p-100;     // differences below: zero
constexpr double kHuge = 0x1p100;      // differences above: no rule
constexpr double kSmallCoordinate = 0x1p-60;  // alpha, beta, gamma below: zero
constexpr double kLargeCoordinate = 0x1p60;   // above: no rule
// x - y, or false when it is too large for the rule.
inline bool Difference(double x, double y, double* out) {
  const double d = x - y;
  if (!(std::fabs(d) <= kHuge)) return false;
  *out = std::fabs(d) < kTiny ? 0.0 : d;
  return true;
}
inline bool Coordinate(double* x) {
  if (!(std::fabs(*x) <= kLargeCoordinate)) return false;  // NaN too
  if (std::fabs(*x) < kSmallCoordinate) *x = 0.0;
  return true;
}
}  // namespace replica_detail

// The rule's prediction of element i (three components, coding indices
// i, a, b, o; cur this frame, prev the reference) into out[0..2] as codes;
// false where it does not apply (the caller then uses ELP): an input
// infinite or NaN, a difference out of range, a degenerate triangle in
// either frame, a local coordinate out of range, or a result the type
// cannot hold.
inline bool ReplicaRule(FloatBits type, const int64_t* cur, const int64_t* prev, uint32_t a, uint32_t b,
                        uint32_t o, uint32_t i, int64_t out[3]) {
  using namespace replica_detail;
  double A[3], B[3], D[3], A2[3], B2[3], O2[3];
  for (int k = 0; k < 3; ++k) {
    double pa, pb, po, pi, ca, cb;
    if (!ReplicaInput(type, prev[3 * size_t(a) + k], &pa) || !ReplicaInput(type, prev[3 * size_t(b) + k], &pb) ||
        !ReplicaInput(type, prev[3 * size_t(o) + k], &po) || !ReplicaInput(type, prev[3 * size_t(i) + k], &pi) ||
        !ReplicaInput(type, cur[3 * size_t(a) + k], &ca) || !ReplicaInput(type, cur[3 * size_t(b) + k], &cb) ||
        !ReplicaInput(type, cur[3 * size_t(o) + k], &O2[k]))
      return false;
    if (!Difference(pa, po, &A[k]) || !Difference(pb, po, &B[k]) || !Difference(pi, po, &D[k]) ||
        !Difference(ca, O2[k], &A2[k]) || !Difference(cb, O2[k], &B2[k]))
      return false;
  }
  ReplicaFrame f;
  if (!LocalFrame(A, B, D, A2, B2, &f) || !Coordinate(&f.alpha) || !Coordinate(&f.beta) || !Coordinate(&f.gamma))
    return false;
  for (int k = 0; k < 3; ++k) {
    const double p = O2[k] + (f.alpha * A2[k] + f.beta * B2[k] + f.gamma * (f.normal[k] * f.scale));
    if (type == FloatBits::kNone) {
      constexpr double kLimit = 0x1p62;
      if (!(std::fabs(p) < kLimit)) return false;
      out[k] = FloorToInt64(p + 0.5);
    } else if (type == FloatBits::k32) {
      constexpr double kFloatMax = 3.4028234663852886e38, kFloatMin = 0x1p-126;
      if (!(std::fabs(p) <= kFloatMax)) return false;
      const float rounded = std::fabs(p) < kFloatMin ? 0.0f : float(p);
      uint32_t bits;
      std::memcpy(&bits, &rounded, 4);
      out[k] = OrderedFromFloat32Bits(bits);
    } else {
      if (!std::isfinite(p)) return false;
      const double d = std::fabs(p) < 0x1p-1022 ? 0.0 : p;
      uint64_t bits;
      std::memcpy(&bits, &d, 8);
      out[k] = OrderedFromFloat64Bits(bits);
    }
  }
  return true;
}

}  // namespace dynapack

#endif  // DYNAPACK_REPLICA_RULE_H_
