// Rounding shared by the quantizer, the Replica predictor and the velocity
// rule.
#ifndef DYNAPACK_ROUNDING_H_
#define DYNAPACK_ROUNDING_H_

#include <cstdint>

namespace dynapack {

// floor() for |x| < 2^62, exact, with no libm call on baseline x86-64 (where
// std::floor is not an instruction).
inline int64_t FloorToInt64(double x) {
  const int64_t t = int64_t(x);  // truncates toward zero
  return t - (double(t) > x);
}

}  // namespace dynapack

#endif  // DYNAPACK_ROUNDING_H_
