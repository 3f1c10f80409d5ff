#include "quantizer.h"

#include <cmath>
#include <string>

#include "format.h"
#include "rounding.h"

namespace dynapack {

template <typename T>
Result<Quantizer> Quantizer::Choose(const EncoderOptions& options, const T* first,
                                    uint32_t num_vertices) {
  Bounds box;
  if (options.bounds) {
    box = *options.bounds;
  } else if (num_vertices > 0) {
    for (int k = 0; k < 3; ++k) box.min[k] = box.max[k] = double(first[k]);
    for (uint32_t i = 1; i < num_vertices; ++i)
      for (int k = 0; k < 3; ++k) {
        const double x = double(first[3 * i + k]);
        if (x < box.min[k]) box.min[k] = x;
        if (x > box.max[k]) box.max[k] = x;
      }
  }
  Quantizer q;
  q.origin = box.min;
  for (double o : q.origin)
    if (!std::isfinite(o)) return Status(StatusCode::kInvalidArgument, "bounds are not finite");
  if (options.step > 0) {
    q.step = options.step;
  } else {
    if (options.bits < 1 || options.bits > format::kMaxBits)
      return Status(StatusCode::kInvalidArgument,
                    "bits must be 1.." + std::to_string(format::kMaxBits));
    const double extent = box.LargestExtent();
    // A point cloud with no extent still needs some step; any works.
    q.step = extent > 0 ? extent / double((uint64_t(1) << options.bits) - 1) : 1.0;
  }
  if (!std::isfinite(q.step) || !(q.step > 0))
    return Status(StatusCode::kInvalidArgument, "quantization step must be finite and positive");
  return q;
}

template <typename T>
Status Quantizer::Quantize(const T* xyz, const std::vector<uint32_t>& coding_to_input,
                           uint32_t frame, int32_t* out) const {
  const double inverse = 1.0 / step;
  const double limit = double(format::kMaxQuantized);
  const size_t n = coding_to_input.size();
  for (size_t i = 0; i < n; ++i) {
    const T* p = xyz + 3 * size_t(coding_to_input[i]);
    for (int k = 0; k < 3; ++k) {
      const double v = (double(p[k]) - origin[k]) * inverse + 0.5;
      if (!(v > -limit && v < limit)) {  // also catches NaN
        return Status(StatusCode::kInvalidArgument,
                      "frame " + std::to_string(frame) + ", vertex " +
                          std::to_string(coding_to_input[i]) + ": coordinate " +
                          std::to_string(double(p[k])) +
                          (std::isfinite(double(p[k])) ? " is too far from the first frame for the step"
                                                       : " is not finite"));
      }
      out[3 * i + k] = int32_t(FloorToInt64(v));
    }
  }
  return Status::Ok();
}

template <typename T>
void Quantizer::Dequantize(const int32_t* q, const std::vector<uint32_t>& coding_to_input,
                           T* xyz) const {
  const size_t n = coding_to_input.size();
  for (size_t i = 0; i < n; ++i) {
    T* p = xyz + 3 * size_t(coding_to_input[i]);
    for (int k = 0; k < 3; ++k) p[k] = T(origin[k] + double(q[3 * i + k]) * step);
  }
}

template Result<Quantizer> Quantizer::Choose(const EncoderOptions&, const float*, uint32_t);
template Result<Quantizer> Quantizer::Choose(const EncoderOptions&, const double*, uint32_t);
template Status Quantizer::Quantize(const float*, const std::vector<uint32_t>&, uint32_t,
                                    int32_t*) const;
template Status Quantizer::Quantize(const double*, const std::vector<uint32_t>&, uint32_t,
                                    int32_t*) const;
template void Quantizer::Dequantize(const int32_t*, const std::vector<uint32_t>&, float*) const;
template void Quantizer::Dequantize(const int32_t*, const std::vector<uint32_t>&, double*) const;

}  // namespace dynapack
