#include "residual_coder.h"
#include "attribute_residuals.h"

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

namespace dynapack {

int64_t DecodeLargeAttributeResidual(RansDecoder& rc, ResidualHighModel& high, const LargeResidualModels& models,
                                     TopBitModels* top, uint8_t* last_length, uint8_t* class_and_sign,
                                     bool* corrupt) {
  const int cls = kFirstHighClass + rc.DecodeSymbol(high);
  if (cls < kEscapeClass) {
    *last_length = 0;
    const int bits = cls - 2;
    uint32_t raw, negative;
    if (models.sign) {
      raw = rc.EndStep(bits - 1);
      const uint32_t top_bit = uint32_t(rc.Decode(top->by_class[cls]));
      negative = uint32_t(rc.Decode(*models.sign));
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
  LengthModel& model = *models.length;
  const int quarter = rc.Decode(model.quarter);
  const int n = 16 * quarter + rc.Decode(model.within[quarter]) + 1;  // 1..64
  uint64_t rest = 0;
  int raw = n - 1;
  if (raw > 0) rest = uint64_t(rc.Decode(top->by_length[n])) << --raw;
  for (int done = 0; done < raw; done += kRansMaxRawBits)
    rest |= uint64_t(rc.EndStep(std::min(raw - done, kRansMaxRawBits))) << done;
  const uint32_t negative = models.sign ? uint32_t(rc.Decode(*models.sign)) : rc.EndStep(1);
  // A magnitude past 2^63 is in no valid file (residuals are 64-bit).
  const uint64_t x = (uint64_t(1) << (n - 1)) + rest;
  if (n == 64 || x > kMaxAttributeResidual - kEscapeBase) {
    *corrupt = true;
    *last_length = 0;
    *class_and_sign = ClassAndSign(kEscapeClass, false);
    return 0;
  }
  *last_length = uint8_t(n);
  *class_and_sign = ClassAndSign(kEscapeClass, negative);
  const uint64_t m = x + kEscapeBase;
  return int64_t(negative ? uint64_t(0) - m : m);
}

}  // namespace dynapack
