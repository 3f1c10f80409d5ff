// The integers the attribute codec predicts, from an array's values:
// integer types as they are (unsigned 64-bit through its bits), floats
// either as their order-preserving integer (lossless: the map is a
// bijection on the bit patterns, so NaN payloads, infinities, -0 and
// denormals come back exactly, and nearby values get nearby integers) or
// quantized by an absolute step (q = round(v / step), v' = q * step in the
// value's type, checked against the tolerance value by value).
#ifndef DYNAPACK_VALUE_MAPPING_H_
#define DYNAPACK_VALUE_MAPPING_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dynapack {

// Order-preserving maps of float bits to signed integers, and back (the
// same operation: each is its own inverse).
inline int64_t OrderedFromFloat32Bits(uint32_t bits) {
  const int32_t s = int32_t(bits);
  return s >= 0 ? s : int32_t(uint32_t(s) ^ 0x7fffffffu);
}
inline uint32_t Float32BitsFromOrdered(int64_t code) {
  const int32_t s = int32_t(uint32_t(uint64_t(code)));
  return s >= 0 ? uint32_t(s) : uint32_t(s) ^ 0x7fffffffu;
}
inline int64_t OrderedFromFloat64Bits(uint64_t bits) {
  const int64_t s = int64_t(bits);
  return s >= 0 ? s : int64_t(bits ^ 0x7fffffffffffffffull);
}
inline uint64_t Float64BitsFromOrdered(int64_t code) {
  const uint64_t u = uint64_t(code);
  return code >= 0 ? u : u ^ 0x7fffffffffffffffull;
}

struct ValueMapping {
  ValueType type = ValueType::kFloat32;
  double step = 0;       // > 0: quantized floats; 0: exact
  double tolerance = 0;  // with a step: the bound each value is checked against

  // Values of `components` per element, elements in input order, into
  // integers in coding order (coding index i takes input element
  // coding_to_input[i]). Names the element of a value that cannot be kept
  // within the tolerance.
  Status ToCodes(const void* values, const std::vector<uint32_t>& coding_to_input,
                 uint32_t components, int64_t* codes) const;
  void FromCodes(const int64_t* codes, const std::vector<uint32_t>& coding_to_input,
                 uint32_t components, void* values) const;
  // One value (quantized floats), as the decoder gives it back.
  double Dequantized(int64_t q) const;
};

}  // namespace dynapack

#endif  // DYNAPACK_VALUE_MAPPING_H_
