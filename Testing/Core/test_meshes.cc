#include "test_meshes.h"

#include <array>
#include <cmath>
#include <random>

namespace dynapack::testing {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Appends `other` to `into` with its vertices offset along x.
void Append(TestMesh* into, const TestMesh& other, double shift) {
  const uint32_t base = into->mesh.num_vertices;
  for (uint32_t v : other.mesh.triangles) into->mesh.triangles.push_back(v + base);
  for (size_t i = 0; i < other.positions.size(); ++i)
    into->positions.push_back(other.positions[i] + (i % 3 == 0 ? shift : 0.0));
  into->mesh.num_vertices += other.mesh.num_vertices;
}

void AddTriangle(TestMesh* m, uint32_t a, uint32_t b, uint32_t c) {
  m->mesh.triangles.insert(m->mesh.triangles.end(), {a, b, c});
}

}  // namespace

TestMesh Tetrahedron() {
  TestMesh m{"tetrahedron", {}, {0, 0, 0, 1, 0, 0, 0, 1, 0, 0, 0, 1}};
  m.mesh.num_vertices = 4;
  m.mesh.triangles = {0, 2, 1, 0, 1, 3, 0, 3, 2, 1, 2, 3};
  return m;
}

TestMesh Grid(int nx, int ny) {
  TestMesh m{"grid", {}, {}};
  for (int j = 0; j <= ny; ++j)
    for (int i = 0; i <= nx; ++i) {
      m.positions.insert(m.positions.end(), {double(i), double(j), 0.1 * std::sin(i + 0.5 * j)});
    }
  m.mesh.num_vertices = uint32_t((nx + 1) * (ny + 1));
  for (int j = 0; j < ny; ++j)
    for (int i = 0; i < nx; ++i) {
      const uint32_t a = uint32_t(j * (nx + 1) + i), b = a + 1, c = a + uint32_t(nx + 1), d = c + 1;
      AddTriangle(&m, a, b, d);
      AddTriangle(&m, a, d, c);
    }
  return m;
}

TestMesh Torus(int nu, int nv) {
  TestMesh m{"torus", {}, {}};
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      const double u = 2 * kPi * i / nu, v = 2 * kPi * j / nv;
      m.positions.insert(m.positions.end(), {(3 + std::cos(v)) * std::cos(u),
                                             (3 + std::cos(v)) * std::sin(u), std::sin(v)});
    }
  m.mesh.num_vertices = uint32_t(nu * nv);
  auto id = [&](int i, int j) { return uint32_t(((j + nv) % nv) * nu + (i + nu) % nu); };
  for (int j = 0; j < nv; ++j)
    for (int i = 0; i < nu; ++i) {
      AddTriangle(&m, id(i, j), id(i + 1, j), id(i + 1, j + 1));
      AddTriangle(&m, id(i, j), id(i + 1, j + 1), id(i, j + 1));
    }
  return m;
}

TestMesh SphereLike(int n) {
  // A cube's six faces as n x n grids, welded along the edges.
  TestMesh m{"sphere", {}, {}};
  std::vector<std::array<int, 3>> keys;
  auto vertex = [&](int x, int y, int z) {
    for (size_t k = 0; k < keys.size(); ++k)
      if (keys[k] == std::array<int, 3>{x, y, z}) return uint32_t(k);
    keys.push_back({x, y, z});
    const double len = std::sqrt(double(x * x + y * y + z * z)) + 1e-9;
    m.positions.insert(m.positions.end(), {x / len, y / len, z / len});
    return uint32_t(keys.size() - 1);
  };
  const int h = n;  // coordinates run -h..h in steps of 2
  for (int axis = 0; axis < 3; ++axis)
    for (int sign = -1; sign <= 1; sign += 2)
      for (int j = 0; j < n; ++j)
        for (int i = 0; i < n; ++i) {
          auto point = [&](int a, int b) {
            int p[3];
            p[axis] = sign * h;
            p[(axis + 1) % 3] = -h + 2 * a;
            p[(axis + 2) % 3] = -h + 2 * b;
            return vertex(p[0], p[1], p[2]);
          };
          const uint32_t a = point(i, j), b = point(i + 1, j), c = point(i + 1, j + 1),
                         d = point(i, j + 1);
          if (sign > 0) {
            AddTriangle(&m, a, b, c);
            AddTriangle(&m, a, c, d);
          } else {
            AddTriangle(&m, a, c, b);
            AddTriangle(&m, a, d, c);
          }
        }
  m.mesh.num_vertices = uint32_t(keys.size());
  return m;
}

TestMesh DoubleTorusLike(int n) {
  // Two tori, each with one quad removed, joined by a tube of 4 quads along
  // the removed quads' borders: a closed surface of genus 2.
  TestMesh a = Torus(n, n), b = Torus(n, n);
  auto remove_first_quad = [](TestMesh* t) {
    t->mesh.triangles.erase(t->mesh.triangles.begin(), t->mesh.triangles.begin() + 6);
  };
  remove_first_quad(&a);
  remove_first_quad(&b);
  TestMesh m{"double-torus", {}, {}};
  Append(&m, a, 0);
  const uint32_t base = m.mesh.num_vertices;
  Append(&m, b, 10);
  // The removed quad ran 0 -> 1 -> n+1 -> n; the border left behind runs the
  // other way, so tube faces take the quad's own edge directions on torus a
  // and the reversed border edges of torus b.
  const uint32_t la[4] = {0, 1, uint32_t(n + 1), uint32_t(n)};
  const uint32_t lb[4] = {base + 0, base + uint32_t(n), base + uint32_t(n + 1), base + 1};
  for (int k = 0; k < 4; ++k) {
    const uint32_t a0 = la[k], a1 = la[(k + 1) % 4], b0 = lb[k], b1 = lb[(k + 1) % 4];
    AddTriangle(&m, a0, a1, b1);
    AddTriangle(&m, a0, b1, b0);
  }
  return m;
}

TestMesh ManyComponents() {
  TestMesh m{"many-components", {}, {}};
  Append(&m, Grid(4, 3), 0);
  Append(&m, Torus(8, 5), 10);
  Append(&m, Tetrahedron(), 20);
  Append(&m, Grid(1, 1), 30);
  Append(&m, SphereLike(3), 40);
  return m;
}

TestMesh NonManifold() {
  TestMesh m = Grid(3, 3);
  m.name = "non-manifold";
  const uint32_t n = m.mesh.num_vertices;
  // A fin: a third triangle on an interior edge (5, 10).
  m.positions.insert(m.positions.end(), {1.5, 1.5, 2.0});
  AddTriangle(&m, 5, 10, n);
  // A bowtie: a triangle touching the grid at corner vertex 0 only.
  m.positions.insert(m.positions.end(), {-1, -0.5, 0, -1, 0.5, 0});
  AddTriangle(&m, 0, n + 1, n + 2);
  // A flipped neighbour: shares edge (3, 7) of the grid's border the same way.
  m.positions.insert(m.positions.end(), {3.5, 1.5, 0.3});
  AddTriangle(&m, 3, 7, n + 3);
  // A duplicate of the first triangle.
  AddTriangle(&m, m.mesh.triangles[0], m.mesh.triangles[1], m.mesh.triangles[2]);
  // Two triangles with the same vertices, opposite orientation (a pillow).
  m.positions.insert(m.positions.end(), {5, 5, 0, 6, 5, 0, 5, 6, 0});
  AddTriangle(&m, n + 4, n + 5, n + 6);
  AddTriangle(&m, n + 4, n + 6, n + 5);
  m.mesh.num_vertices = n + 7;
  return m;
}

TestMesh WithDegenerateAndUnused() {
  TestMesh m = Grid(2, 2);
  m.name = "degenerate-unused";
  const uint32_t n = m.mesh.num_vertices;
  m.positions.insert(m.positions.end(), {9, 9, 9, 8, 8, 8, 7, 7, 7});
  m.mesh.num_vertices = n + 3;  // n+1 and n+2 are used by no triangle
  // Degenerate triangles in the middle of the list.
  m.mesh.triangles.insert(m.mesh.triangles.begin() + 6, {0, 0, 1});
  m.mesh.triangles.insert(m.mesh.triangles.begin() + 12, {n, 4, n});
  return m;
}

TestMesh RandomSoup(uint32_t seed, uint32_t vertices, uint32_t triangles) {
  std::mt19937 rng(seed);
  TestMesh m{"soup-" + std::to_string(seed), {}, {}};
  m.mesh.num_vertices = vertices;
  std::uniform_int_distribution<uint32_t> pick(0, vertices - 1);
  for (uint32_t t = 0; t < triangles; ++t) AddTriangle(&m, pick(rng), pick(rng), pick(rng));
  std::uniform_real_distribution<double> coord(-1, 1);
  for (uint32_t i = 0; i < 3 * vertices; ++i) m.positions.push_back(coord(rng));
  return m;
}

std::vector<TestMesh> AllTestMeshes() {
  return {Tetrahedron(), Grid(5, 4),       Torus(9, 6),      DoubleTorusLike(5),
          SphereLike(4), ManyComponents(), NonManifold(),    WithDegenerateAndUnused()};
}

std::vector<std::vector<double>> Translate(const std::vector<double>& rest, int frames) {
  std::vector<std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    std::vector<double> p = rest;
    for (size_t i = 0; i < p.size(); ++i) p[i] += (i % 3 == 0 ? 0.37 : i % 3 == 1 ? -0.21 : 0.05) * f;
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<std::vector<double>> RigidScale(const std::vector<double>& rest, int frames) {
  std::vector<std::vector<double>> out;
  const double axis[3] = {0.48, 0.6, 0.64};  // unit length
  for (int f = 0; f < frames; ++f) {
    const double angle = 0.05 * f, scale = 1.0 + 0.01 * f;
    const double c = std::cos(angle), s = std::sin(angle);
    std::vector<double> p(rest.size());
    for (size_t i = 0; i < rest.size(); i += 3) {
      const double x = rest[i], y = rest[i + 1], z = rest[i + 2];
      const double d = axis[0] * x + axis[1] * y + axis[2] * z;
      const double cx = axis[1] * z - axis[2] * y, cy = axis[2] * x - axis[0] * z,
                   cz = axis[0] * y - axis[1] * x;
      // Rodrigues' rotation, then scale and shift.
      p[i] = scale * (x * c + cx * s + axis[0] * d * (1 - c)) + 0.1 * f;
      p[i + 1] = scale * (y * c + cy * s + axis[1] * d * (1 - c)) - 0.05 * f;
      p[i + 2] = scale * (z * c + cz * s + axis[2] * d * (1 - c));
    }
    out.push_back(std::move(p));
  }
  return out;
}

std::vector<std::vector<double>> Wobble(const std::vector<double>& rest, int frames,
                                        uint32_t seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0, 0.002);
  std::vector<std::vector<double>> out;
  for (int f = 0; f < frames; ++f) {
    std::vector<double> p = rest;
    for (size_t i = 0; i < p.size(); i += 3) {
      p[i + 2] += 0.3 * std::sin(0.2 * f + p[i]) + noise(rng);
      p[i] += 0.1 * std::cos(0.1 * f + p[i + 1]) + noise(rng);
      p[i + 1] += noise(rng);
    }
    out.push_back(std::move(p));
  }
  return out;
}

}  // namespace dynapack::testing
