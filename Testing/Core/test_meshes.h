// Meshes and animations for the tests: closed, open, multi-component and
// non-manifold connectivity, and motions with known exact predictions.
#ifndef DYNAPACK_TESTING_TEST_MESHES_H_
#define DYNAPACK_TESTING_TEST_MESHES_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <string>
#include <vector>

namespace dynapack::testing {

struct TestMesh {
  std::string name;
  Mesh mesh;
  std::vector<double> positions;  // 3 per vertex, a sensible rest shape
};

TestMesh Tetrahedron();
TestMesh Grid(int nx, int ny);              // open: one border loop
TestMesh Torus(int nu, int nv);             // closed, genus 1
TestMesh DoubleTorusLike(int n);            // closed, genus 2 (two tori joined)
TestMesh SphereLike(int n);                 // closed, genus 0 (a subdivided cube)
TestMesh ManyComponents();                  // grids, tori and a tetrahedron
TestMesh NonManifold();                     // bowties, fins, flips, duplicates
TestMesh WithDegenerateAndUnused();         // repeated indices, loose vertices
TestMesh RandomSoup(uint32_t seed, uint32_t vertices, uint32_t triangles);

// All of the above but the random soups.
std::vector<TestMesh> AllTestMeshes();

// Frames of a motion applied to the rest shape.
std::vector<std::vector<double>> Translate(const std::vector<double>& rest, int frames);
// Rotation about a tilted axis, uniform scaling and translation.
std::vector<std::vector<double>> RigidScale(const std::vector<double>& rest, int frames);
// Smooth non-rigid deformation plus a little noise.
std::vector<std::vector<double>> Wobble(const std::vector<double>& rest, int frames,
                                        uint32_t seed);

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_TEST_MESHES_H_
