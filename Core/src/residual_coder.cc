#include "residual_coder.h"

namespace dynapack {

int64_t DecodeLargeResidual(RansDecoder& rc, ResidualHighModel& high, uint8_t* class_and_sign,
                            bool* corrupt) {
  int cls = kFirstHighClass + rc.DecodeSymbol(high);
  uint64_t m;
  uint32_t negative;
  if (cls < kEscapeClass) {
    const int bits = cls - 2;
    const uint32_t raw = rc.EndStep(bits + 1);
    m = kClasses[cls].base + (raw & ((1u << bits) - 1));
    negative = raw >> bits;
  } else {
    rc.EndStep(0);
    if (cls > kEscapeClass) {  // an unused symbol
      *corrupt = true;
      cls = kEscapeClass;
    }
    const int n = int(rc.EndStep(6)) + 1;
    uint64_t low = 0;
    for (int done = 0; done < n - 1; done += kRansMaxRawBits)
      low |= uint64_t(rc.EndStep(std::min(n - 1 - done, kRansMaxRawBits))) << done;
    m = (uint64_t(1) << (n - 1)) + low + kEscapeBase;
    negative = rc.EndStep(1);
    // Refusing what no valid frame holds (n = 64 would even wrap m) keeps
    // the decoder's sums in range.
    if (n == 64 || m > kMaxResidual) {
      *corrupt = true;
      m = 0;
    }
  }
  *class_and_sign = ClassAndSign(cls, negative);
  return int64_t(negative ? uint64_t(0) - m : m);  // m = 2^63 too
}

}  // namespace dynapack

