// Uniform quantization by an absolute step, over one origin for the file:
// q = round((x - origin) / step), x' = origin + q * step, |x - x'| <= step/2.
// With B bits (the paper's definition) step = largest extent / (2^B - 1).
#ifndef DYNAPACK_QUANTIZER_H_
#define DYNAPACK_QUANTIZER_H_

#include <dynapack/dynapack.h>

#include <array>
#include <vector>

namespace dynapack {

// The box of a frame's finite coordinates.
template <typename T>
Bounds FiniteBounds(const T* xyz, uint32_t num_vertices);

struct Quantizer {
  double step = 0;
  std::array<double, 3> origin{0, 0, 0};

  // From the options, with the first frame standing in for missing bounds.
  template <typename T>
  static Result<Quantizer> Choose(const EncoderOptions& options, const T* first_frame,
                                  uint32_t num_vertices);

  // Input-order coordinates -> coding-order integers. Names the frame and
  // vertex of a non-finite or out-of-range coordinate.
  template <typename T>
  Status Quantize(const T* xyz, const std::vector<uint32_t>& coding_to_input, uint32_t frame,
                  int32_t* out) const;

  template <typename T>
  void Dequantize(const int32_t* q, const std::vector<uint32_t>& coding_to_input, T* xyz) const;
};

}  // namespace dynapack

#endif  // DYNAPACK_QUANTIZER_H_
