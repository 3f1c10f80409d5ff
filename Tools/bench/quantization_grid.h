// The quantization grid of the paper, shared by the peers that take integers
// (Draco, meshoptimizer, the delta baselines) so that they quantize exactly
// as Dynapack does at the same bit depth: one box for the whole sequence,
// step = largest extent / (2^bits - 1), error at most step / 2.
#ifndef DYNAPACK_TOOLS_BENCH_QUANTIZATION_GRID_H_
#define DYNAPACK_TOOLS_BENCH_QUANTIZATION_GRID_H_

#include <dynapack/dynapack.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>

namespace dynapack::bench {

struct QuantizationGrid {
  std::array<double, 3> origin{0, 0, 0};
  double step = 1;

  static QuantizationGrid ForBits(const Bounds& bounds, int bits) {
    QuantizationGrid grid;
    grid.origin = bounds.min;
    double extent = 0;
    for (int k = 0; k < 3; ++k) extent = std::max(extent, bounds.max[k] - bounds.min[k]);
    const double levels = std::ldexp(1.0, bits) - 1;
    grid.step = extent > 0 ? extent / levels : 1;
    return grid;
  }
  double max_error() const { return step / 2; }
  int32_t Quantize(double value, int axis) const {
    return int32_t(std::lround((value - origin[axis]) / step));
  }
  float Dequantize(int32_t q, int axis) const {
    return float(origin[axis] + double(q) * step);
  }
};

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_QUANTIZATION_GRID_H_
