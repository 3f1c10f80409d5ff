#include "synthetic_surface.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace dynapack::tools {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kRingRadius = 1.0, kTubeRadius = 0.3;
// Tube swell: along the ring (3 bulges), and a spiral (5 turns along the
// ring, 2 around the tube), as fractions of the tube radius; ring sway in
// z (2 waves); the heat wave's amplitudes in kelvin. Periods of 1.1 to 4 s.
constexpr double kSwell = 0.15, kSwellWaves = 3, kSwellRate = 2 * kPi / 2.0;
constexpr double kSpiral = 0.08, kSpiralRing = 5, kSpiralTube = 2, kSpiralRate = 2 * kPi / 1.25;
constexpr double kSway = 0.1, kSwayWaves = 2, kSwayRate = 2 * kPi / 4.0;
constexpr double kHeatBase = 300, kHeatWave = 40, kHeatOfSwell = 25, kHeatWaves = 3,
                 kHeatRate = 2 * kPi / 3.3;

}  // namespace

SyntheticSurface::SyntheticSurface(uint32_t around_ring, uint32_t around_tube)
    : around_ring_(around_ring), around_tube_(around_tube), ring_(around_ring), tube_(around_tube) {
  for (uint32_t j = 0; j < around_tube_; ++j) {
    const double v = 2 * kPi * j / around_tube_;
    tube_[j] = {std::cos(v), std::sin(v), std::sin(kSpiralTube * v), std::cos(kSpiralTube * v)};
  }
}

Result<SyntheticSurface> SyntheticSurface::Create(uint64_t target_vertices) {
  if (target_vertices < kMinVertices || target_vertices > kMaxVertices)
    return Status(StatusCode::kInvalidArgument, "a synthetic surface has " + std::to_string(kMinVertices) +
                                                    " to " + std::to_string(kMaxVertices) + " vertices");
  // Square cells: the grid's sides in the ratio of the two radii.
  const uint64_t tube = std::max<uint64_t>(3, std::llround(std::sqrt(double(target_vertices) * kTubeRadius / kRingRadius)));
  uint64_t ring = std::max<uint64_t>(3, std::llround(double(target_vertices) / double(tube)));
  while (ring * tube > kMaxVertices) --ring;
  return SyntheticSurface(uint32_t(ring), uint32_t(tube));
}

std::vector<uint32_t> SyntheticSurface::Triangles() const {
  std::vector<uint32_t> triangles;
  triangles.reserve(3ull * num_triangles());
  auto at = [&](uint32_t i, uint32_t j) { return (i % around_ring_) * around_tube_ + j % around_tube_; };
  for (uint32_t i = 0; i < around_ring_; ++i)
    for (uint32_t j = 0; j < around_tube_; ++j) {
      const uint32_t a = at(i, j), b = at(i + 1, j), c = at(i + 1, j + 1), d = at(i, j + 1);
      triangles.insert(triangles.end(), {a, b, c, a, c, d});
    }
  return triangles;
}

void SyntheticSurface::Frame(uint32_t f, float* xyz, float* temperature, float* velocity) {
  const double t = Time(f);
  for (uint32_t i = 0; i < around_ring_; ++i) {
    const double u = 2 * kPi * i / around_ring_;
    const double swell_phase = kSwellWaves * u - kSwellRate * t;
    const double spiral_phase = kSpiralRing * u - kSpiralRate * t;
    const double sway_phase = kSwayWaves * u - kSwayRate * t;
    ring_[i] = {std::cos(u),
                std::sin(u),
                std::sin(swell_phase),
                std::cos(swell_phase),
                std::sin(spiral_phase),
                std::cos(spiral_phase),
                std::sin(sway_phase),
                std::cos(sway_phase),
                std::sin(kHeatWaves * u - kHeatRate * t)};
  }
  size_t k = 0;
  for (const RingTerms& r : ring_)
    for (const TubeTerms& s : tube_) {
      // The spiral's phase is the sum of a ring and a tube phase.
      const double spiral = r.spiral_sin * s.twist_cos + r.spiral_cos * s.twist_sin;
      const double spiral_rate = r.spiral_cos * s.twist_cos - r.spiral_sin * s.twist_sin;
      const double radius = kTubeRadius * (1 + kSwell * r.swell + kSpiral * spiral);
      const double from_axis = kRingRadius + radius * s.cos_v;
      xyz[3 * k] = float(from_axis * r.cos_u);
      xyz[3 * k + 1] = float(from_axis * r.sin_u);
      xyz[3 * k + 2] = float(radius * s.sin_v + kSway * r.sway);
      if (velocity) {  // d/dt of the position above
        const double radius_rate =
            -kTubeRadius * (kSwell * kSwellRate * r.swell_rate + kSpiral * kSpiralRate * spiral_rate);
        velocity[3 * k] = float(radius_rate * s.cos_v * r.cos_u);
        velocity[3 * k + 1] = float(radius_rate * s.cos_v * r.sin_u);
        velocity[3 * k + 2] = float(radius_rate * s.sin_v - kSway * kSwayRate * r.sway_rate);
      }
      if (temperature)  // a wave of its own, warmer where the tube swells
        temperature[k] = float(kHeatBase + kHeatWave * s.cos_v * r.heat + kHeatOfSwell * r.swell);
      ++k;
    }
}

}  // namespace dynapack::tools
