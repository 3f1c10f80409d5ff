#include "velocity_rule.h"

#include <cmath>
#include <cstring>

namespace dynapack {

void NumbersOf(const ValueMapping& mapping, bool lossless_floats, const int64_t* codes, size_t count,
               double* numbers) {
  if (mapping.step > 0) {
    for (size_t i = 0; i < count; ++i) numbers[i] = mapping.Dequantized(codes[i]);
    return;
  }
  if (lossless_floats && mapping.type == ValueType::kFloat32) {
    for (size_t i = 0; i < count; ++i) {
      const uint32_t bits = Float32BitsFromOrdered(codes[i]);
      float f;
      std::memcpy(&f, &bits, 4);
      numbers[i] = f;
    }
    return;
  }
  if (lossless_floats && mapping.type == ValueType::kFloat64) {
    for (size_t i = 0; i < count; ++i) {
      const uint64_t bits = Float64BitsFromOrdered(codes[i]);
      std::memcpy(&numbers[i], &bits, 8);
    }
    return;
  }
  const bool unsigned64 = mapping.type == ValueType::kUInt64;
  for (size_t i = 0; i < count; ++i) numbers[i] = unsigned64 ? double(uint64_t(codes[i])) : double(codes[i]);
}

double FitVelocityWeight(const int64_t* cur, const int64_t* prev, const double* source, size_t count) {
  double moved = 0, squares = 0;
  for (size_t i = 0; i < count; ++i) {
    const double u = source[i];
    if (!std::isfinite(u)) continue;
    moved += u * double(int64_t(uint64_t(cur[i]) - uint64_t(prev[i])));
    squares += u * u;
  }
  const double w = squares > 0 ? moved / squares : 0;
  return std::isfinite(w) ? w : 0;
}

void VelocityOffsets(const double* source, double weight, size_t count, int64_t* offsets) {
  constexpr double kLimit = 4611686018427387904.0;  // 2^62
  for (size_t i = 0; i < count; ++i) {
    const double d = weight * source[i];
    offsets[i] = std::fabs(d) < kLimit ? int64_t(std::floor(d + 0.5)) : 0;
  }
}

}  // namespace dynapack
