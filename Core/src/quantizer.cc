#include "quantizer.h"

#include <cmath>
#include <string>

#include "format.h"
#include "rounding.h"

namespace dynapack {
namespace {

// Rounded up to 3 significant digits: advice that still holds as printed.
double RoundedUp(double v) {
  if (!(v > 0) || !std::isfinite(v)) return v;
  const double unit = std::pow(10.0, std::floor(std::log10(v)) - 2);
  return std::ceil(v / unit) * unit;
}

// The smallest step that keeps every finite coordinate of the frame within
// the quantization range (|q| < kMaxQuantized) of the origin.
template <typename T>
double SmallestStep(const T* xyz, size_t num_vertices, const std::array<double, 3>& origin) {
  double farthest = 0;
  for (size_t i = 0; i < 3 * num_vertices; ++i) {
    const double distance = std::fabs(double(xyz[i]) - origin[i % 3]);
    if (std::isfinite(distance) && distance > farthest) farthest = distance;
  }
  return farthest / double(format::kMaxQuantized - 1);
}

}  // namespace

template <typename T>
Bounds FiniteBounds(const T* xyz, uint32_t num_vertices) {
  // The box of the finite coordinates: Quantize names a non-finite one.
  Bounds box;
  std::array<bool, 3> started{};
  for (uint32_t i = 0; i < num_vertices; ++i)
    for (int k = 0; k < 3; ++k) {
      const double x = double(xyz[3 * i + k]);
      if (!std::isfinite(x)) continue;
      if (!started[k] || x < box.min[k]) box.min[k] = x;
      if (!started[k] || x > box.max[k]) box.max[k] = x;
      started[k] = true;
    }
  return box;
}

template <typename T>
Result<Quantizer> Quantizer::Choose(const EncoderOptions& options, const T* first,
                                    uint32_t num_vertices) {
  const Bounds box = options.bounds ? *options.bounds : FiniteBounds(first, num_vertices);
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
        const std::string at = "frame " + std::to_string(frame) + ", vertex " +
                               std::to_string(coding_to_input[i]) + ": coordinate " + NumberText(double(p[k]));
        if (!std::isfinite(double(p[k]))) return Status(StatusCode::kInvalidArgument, at + " is not finite");
        const double smallest = SmallestStep(xyz, n, origin);
        return Status(StatusCode::kInvalidArgument,
                      at + " is " + NumberText(std::fabs(v - 0.5)) + " steps of " + NumberText(step) +
                          " from the origin " + NumberText(origin[k]) +
                          ", beyond the quantization range of 2^30 steps: a step of at least " +
                          NumberText(RoundedUp(smallest)) + " (max error " + NumberText(RoundedUp(smallest / 2)) +
                          ") would hold this frame");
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

template Bounds FiniteBounds(const float*, uint32_t);
template Bounds FiniteBounds(const double*, uint32_t);
template Result<Quantizer> Quantizer::Choose(const EncoderOptions&, const float*, uint32_t);
template Result<Quantizer> Quantizer::Choose(const EncoderOptions&, const double*, uint32_t);
template Status Quantizer::Quantize(const float*, const std::vector<uint32_t>&, uint32_t,
                                    int32_t*) const;
template Status Quantizer::Quantize(const double*, const std::vector<uint32_t>&, uint32_t,
                                    int32_t*) const;
template void Quantizer::Dequantize(const int32_t*, const std::vector<uint32_t>&, float*) const;
template void Quantizer::Dequantize(const int32_t*, const std::vector<uint32_t>&, double*) const;

}  // namespace dynapack
