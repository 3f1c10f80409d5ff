// Animations with fields for dynapack-fields-bench, made by real solver
// steps (not closed-form patterns), or read from a .pvd series (VTK
// builds), such as the one Tools/bench/make_paraview_case.py makes with
// ParaView's own sources and filters.
#ifndef DYNAPACK_TOOLS_BENCH_FIELD_CASES_H_
#define DYNAPACK_TOOLS_BENCH_FIELD_CASES_H_

#include <dynapack/dynapack.h>

#include <string>
#include <vector>

namespace dynapack::bench {

struct FieldAnimation {
  std::string name;
  uint32_t num_points = 0;
  Cells cells;
  std::vector<double> times;
  // Per frame: the points (a float32 or float64 array "points", 3
  // components), then every point, cell and field array, the same names in
  // every frame.
  std::vector<LooseArray> points;
  std::vector<std::vector<LooseArray>> arrays;
  size_t num_frames() const { return points.size(); }
};

// Explicit heat diffusion on a subdivided icosahedron (level 7: 163,842
// points) with a hot spot moving along the equator: temperature (float32),
// heat flux (float64 vectors), the source power per triangle (float32) and
// a region id (int32, constant).
FieldAnimation HeatOnSphere(int subdivisions, int frames, int steps_per_frame);

// A mass-spring cloth (n x n points) falling onto a sphere, Verlet steps with
// structural, shear and bend springs: positions, velocity (float32 vectors),
// a stress-like strain per triangle (float32), a material id (int32).
FieldAnimation ClothOnSphere(int n, int frames, int steps_per_frame);

#ifdef DYNAPACK_HAVE_VTK_IO
// Every frame of a .pvd (or a directory of VTK frame files).
Result<FieldAnimation> ReadFieldAnimation(const std::string& input);
#endif

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_FIELD_CASES_H_
