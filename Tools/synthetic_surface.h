// A generated animation of any size for `dynapack synth`: a torus (a
// closed grid surface, no poles) whose tube swells under two travelling
// waves while the ring sways, with a temperature-like scalar and the exact
// velocity on its points. Every frame is computed on demand from the
// formula, so an animation of any length takes one frame of memory, and
// the same arguments give the same frames.
#ifndef DYNAPACK_TOOLS_SYNTHETIC_SURFACE_H_
#define DYNAPACK_TOOLS_SYNTHETIC_SURFACE_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <vector>

namespace dynapack::tools {

class SyntheticSurface {
 public:
  // The fewest vertices a surface has: a 3 x 3 grid on the torus.
  static constexpr uint32_t kMinVertices = 9;
  // The most: two triangles a vertex, each indexable as a uint32.
  static constexpr uint32_t kMaxVertices = (uint32_t(1) << 31) - 1;
  // About `target_vertices` vertices (the nearest grid),
  // kMinVertices..kMaxVertices.
  static Result<SyntheticSurface> Create(uint64_t target_vertices);

  uint32_t num_vertices() const { return around_ring_ * around_tube_; }
  uint32_t num_triangles() const { return 2 * num_vertices(); }
  // The grid's triangles, two a quad, consistently oriented.
  std::vector<uint32_t> Triangles() const;
  // Frame f's time: 30 frames a second.
  static double Time(uint32_t f) { return f / 30.0; }

  // Frame f: 3 x num_vertices() coordinates, and, where not null,
  // num_vertices() temperatures and 3 x num_vertices() velocities.
  void Frame(uint32_t f, float* xyz, float* temperature, float* velocity);

 private:
  SyntheticSurface(uint32_t around_ring, uint32_t around_tube);
  uint32_t around_ring_, around_tube_;  // grid points along u and along v
  // Per frame, the terms that depend on u alone, then on v alone: a vertex
  // is then a few products of them.
  struct RingTerms {
    double cos_u, sin_u, swell, swell_rate, spiral_sin, spiral_cos, sway, sway_rate, heat;
  };
  struct TubeTerms {
    double cos_v, sin_v, twist_sin, twist_cos;
  };
  std::vector<RingTerms> ring_;
  std::vector<TubeTerms> tube_;
};

}  // namespace dynapack::tools

#endif  // DYNAPACK_TOOLS_SYNTHETIC_SURFACE_H_
