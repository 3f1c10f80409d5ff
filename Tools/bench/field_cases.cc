#include "field_cases.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <map>

#include "frame_files.h"

namespace dynapack::bench {
namespace {

using Vec = std::array<double, 3>;

Vec Sub(const Vec& a, const Vec& b) { return {a[0] - b[0], a[1] - b[1], a[2] - b[2]}; }
double Dot(const Vec& a, const Vec& b) { return a[0] * b[0] + a[1] * b[1] + a[2] * b[2]; }
double Norm(const Vec& a) { return std::sqrt(Dot(a, a)); }

template <typename T>
LooseArray MakeArray(const std::string& name, Association association, ValueType type, uint32_t app_type,
                     uint32_t components, const std::vector<T>& values, int role = -1) {
  LooseArray a;
  a.name = name;
  a.association = association;
  a.type = type;
  a.app_type = app_type;
  a.components = components;
  a.role = role;
  a.tuples = values.size() / components;
  a.values.resize(values.size() * sizeof(T));
  std::memcpy(a.values.data(), values.data(), a.values.size());
  return a;
}
// VTK's type codes, as the writer stores them.
constexpr uint32_t kVtkInt = 6, kVtkFloat = 10, kVtkDouble = 11;
constexpr int kScalars = 0, kVectors = 1;

LooseArray Points32(const std::vector<Vec>& p) {
  std::vector<float> xyz;
  xyz.reserve(3 * p.size());
  for (const Vec& v : p)
    for (double c : v) xyz.push_back(float(c));
  return MakeArray("points", Association::kPoint, ValueType::kFloat32, kVtkFloat, 3, xyz);
}

CellArray Triangles(const std::vector<std::array<uint32_t, 3>>& faces) {
  CellArray cells;
  cells.offsets.push_back(0);
  for (const auto& f : faces) {
    cells.connectivity.insert(cells.connectivity.end(), f.begin(), f.end());
    cells.offsets.push_back(cells.connectivity.size());
  }
  return cells;
}

}  // namespace

FieldAnimation HeatOnSphere(int subdivisions, int frames, int steps_per_frame) {
  // The icosahedron, each triangle split in four per level, on the unit sphere.
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<Vec> p = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0}, {0, -1, t}, {0, 1, t},
                        {0, -1, -t}, {0, 1, -t}, {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<std::array<uint32_t, 3>> faces = {
      {0, 11, 5}, {0, 5, 1}, {0, 1, 7}, {0, 7, 10}, {0, 10, 11}, {1, 5, 9}, {5, 11, 4},
      {11, 10, 2}, {10, 7, 6}, {7, 1, 8}, {3, 9, 4}, {3, 4, 2}, {3, 2, 6}, {3, 6, 8},
      {3, 8, 9}, {4, 9, 5}, {2, 4, 11}, {6, 2, 10}, {8, 6, 7}, {9, 8, 1}};
  auto unit = [](Vec v) {
    const double n = Norm(v);
    return Vec{v[0] / n, v[1] / n, v[2] / n};
  };
  for (Vec& v : p) v = unit(v);
  for (int level = 0; level < subdivisions; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> middle;
    auto mid = [&](uint32_t a, uint32_t b) {
      const auto key = std::minmax(a, b);
      auto it = middle.find(key);
      if (it != middle.end()) return it->second;
      p.push_back(unit({(p[a][0] + p[b][0]) / 2, (p[a][1] + p[b][1]) / 2, (p[a][2] + p[b][2]) / 2}));
      return middle[key] = uint32_t(p.size() - 1);
    };
    std::vector<std::array<uint32_t, 3>> next;
    next.reserve(faces.size() * 4);
    for (const auto& f : faces) {
      const uint32_t ab = mid(f[0], f[1]), bc = mid(f[1], f[2]), ca = mid(f[2], f[0]);
      next.push_back({f[0], ab, ca});
      next.push_back({f[1], bc, ab});
      next.push_back({f[2], ca, bc});
      next.push_back({ab, bc, ca});
    }
    faces.swap(next);
  }
  const size_t n = p.size();
  std::vector<std::vector<uint32_t>> neighbours(n);
  for (const auto& f : faces)
    for (int k = 0; k < 3; ++k) {
      neighbours[f[k]].push_back(f[(k + 1) % 3]);
      neighbours[f[k]].push_back(f[(k + 2) % 3]);
    }
  for (auto& list : neighbours) {
    std::sort(list.begin(), list.end());
    list.erase(std::unique(list.begin(), list.end()), list.end());
  }

  FieldAnimation out;
  out.name = "heat-sphere-" + std::to_string(n);
  out.num_points = uint32_t(n);
  out.cells.polys = Triangles(faces);
  std::vector<int32_t> region(faces.size());
  std::vector<Vec> centroid(faces.size());
  for (size_t c = 0; c < faces.size(); ++c) {
    for (int k = 0; k < 3; ++k)
      for (int d = 0; d < 3; ++d) centroid[c][d] += p[faces[c][k]][d] / 3;
    region[c] = centroid[c][2] > 0.3 ? 2 : centroid[c][2] < -0.3 ? 3 : 1;
  }
  const LooseArray points = Points32(p);
  std::vector<double> temperature(n, 293.15), next(n);
  const double diffusion = 0.2, cooling = 0.002, width = 0.12, dt = 1.0;
  double time = 0;
  auto source_at = [&](const Vec& x, double when) {
    const double angle = 0.05 * when / steps_per_frame;  // along the equator
    const Vec c = {std::cos(angle), std::sin(angle), 0.2 * std::sin(3 * angle)};
    const double d2 = Dot(Sub(x, c), Sub(x, c));
    return 4.0 * std::exp(-d2 / (width * width));
  };
  for (int frame = 0; frame < frames; ++frame) {
    for (int step = 0; step < steps_per_frame; ++step, time += dt) {
      for (size_t i = 0; i < n; ++i) {
        double sum = 0;
        for (uint32_t j : neighbours[i]) sum += temperature[j];
        const double laplacian = sum / double(neighbours[i].size()) - temperature[i];
        next[i] = temperature[i] +
                  dt * (diffusion * laplacian + source_at(p[i], time) - cooling * (temperature[i] - 293.15));
      }
      temperature.swap(next);
    }
    std::vector<float> t32(temperature.begin(), temperature.end());
    std::vector<double> flux(3 * n, 0.0);
    for (size_t i = 0; i < n; ++i)
      for (uint32_t j : neighbours[i]) {
        const Vec e = Sub(p[j], p[i]);
        for (int d = 0; d < 3; ++d)
          flux[3 * i + d] -= (temperature[j] - temperature[i]) * e[d] / double(neighbours[i].size());
      }
    std::vector<float> power(faces.size());
    for (size_t c = 0; c < faces.size(); ++c) power[c] = float(source_at(centroid[c], time));
    out.times.push_back(time);
    out.points.push_back(points);
    out.arrays.push_back({MakeArray("temperature", Association::kPoint, ValueType::kFloat32, kVtkFloat, 1, t32, kScalars),
                          MakeArray("heat_flux", Association::kPoint, ValueType::kFloat64, kVtkDouble, 3, flux, kVectors),
                          MakeArray("source_power", Association::kCell, ValueType::kFloat32, kVtkFloat, 1, power),
                          MakeArray("region", Association::kCell, ValueType::kInt32, kVtkInt, 1, region)});
  }
  return out;
}

FieldAnimation ClothOnSphere(int n, int frames, int steps_per_frame) {
  const double h = 2.0 / (n - 1), dt = 1.0 / 240, gravity = -9.81, radius = 0.6;
  const Vec centre = {0, 0, 0};
  const size_t count = size_t(n) * n;
  std::vector<Vec> x(count), previous(count);
  auto id = [n](int i, int j) { return uint32_t(j * n + i); };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) x[id(i, j)] = previous[id(i, j)] = {-1 + i * h, -1 + j * h, 0.8 + 0.02 * std::sin(3.0 * i * h)};
  struct Spring {
    uint32_t a, b;
    double rest;
  };
  std::vector<Spring> springs;
  auto spring = [&](int i, int j, int k, int l) {
    if (k < 0 || l < 0 || k >= n || l >= n) return;
    springs.push_back({id(i, j), id(k, l), Norm(Sub(x[id(i, j)], x[id(k, l)]))});
  };
  for (int j = 0; j < n; ++j)
    for (int i = 0; i < n; ++i) {
      spring(i, j, i + 1, j);      // structural
      spring(i, j, i, j + 1);
      spring(i, j, i + 1, j + 1);  // shear
      spring(i, j, i + 1, j - 1);
      spring(i, j, i + 2, j);      // bend
      spring(i, j, i, j + 2);
    }
  std::vector<std::array<uint32_t, 3>> faces;
  for (int j = 0; j + 1 < n; ++j)
    for (int i = 0; i + 1 < n; ++i) {
      faces.push_back({id(i, j), id(i + 1, j), id(i + 1, j + 1)});
      faces.push_back({id(i, j), id(i + 1, j + 1), id(i, j + 1)});
    }
  std::vector<double> rest(3 * faces.size());
  for (size_t c = 0; c < faces.size(); ++c)
    for (int k = 0; k < 3; ++k) rest[3 * c + k] = Norm(Sub(x[faces[c][k]], x[faces[c][(k + 1) % 3]]));
  std::vector<int32_t> material(faces.size());
  for (size_t c = 0; c < faces.size(); ++c) material[c] = (c / (2 * (n - 1))) % 16 < 8 ? 1 : 2;

  FieldAnimation out;
  out.name = "cloth-" + std::to_string(count);
  out.num_points = uint32_t(count);
  out.cells.polys = Triangles(faces);
  double time = 0;
  for (int frame = 0; frame < frames; ++frame) {
    for (int step = 0; step < steps_per_frame; ++step, time += dt) {
      for (size_t i = 0; i < count; ++i) {  // Verlet, a little damping
        const Vec v = Sub(x[i], previous[i]);
        previous[i] = x[i];
        for (int d = 0; d < 3; ++d) x[i][d] += 0.995 * v[d] + (d == 2 ? gravity * dt * dt : 0);
      }
      for (int iteration = 0; iteration < 6; ++iteration) {
        for (const Spring& s : springs) {
          const Vec e = Sub(x[s.b], x[s.a]);
          const double length = Norm(e);
          if (length <= 0) continue;
          const double push = 0.5 * (length - s.rest) / length;
          for (int d = 0; d < 3; ++d) {
            x[s.a][d] += push * e[d];
            x[s.b][d] -= push * e[d];
          }
        }
        for (Vec& v : x) {  // the sphere pushes the cloth out
          const Vec r = Sub(v, centre);
          const double d = Norm(r);
          if (d < radius * 1.01)
            for (int k = 0; k < 3; ++k) v[k] = centre[k] + r[k] * radius * 1.01 / d;
        }
      }
    }
    std::vector<float> velocity(3 * count);
    for (size_t i = 0; i < count; ++i)
      for (int d = 0; d < 3; ++d) velocity[3 * i + d] = float((x[i][d] - previous[i][d]) / dt);
    std::vector<float> strain(faces.size());
    for (size_t c = 0; c < faces.size(); ++c) {
      double sum = 0;
      for (int k = 0; k < 3; ++k)
        sum += (Norm(Sub(x[faces[c][k]], x[faces[c][(k + 1) % 3]])) - rest[3 * c + k]) / rest[3 * c + k];
      strain[c] = float(sum / 3);
    }
    out.times.push_back(time);
    out.points.push_back(Points32(x));
    out.arrays.push_back({MakeArray("velocity", Association::kPoint, ValueType::kFloat32, kVtkFloat, 3, velocity, kVectors),
                          MakeArray("strain", Association::kCell, ValueType::kFloat32, kVtkFloat, 1, strain, kScalars),
                          MakeArray("material", Association::kCell, ValueType::kInt32, kVtkInt, 1, material)});
  }
  return out;
}

#ifdef DYNAPACK_HAVE_VTK_IO
Result<FieldAnimation> ReadFieldAnimation(const std::string& input) {
  Result<std::vector<io::FrameSource>> frames = io::ListFrames({input});
  if (!frames.ok()) return frames.status();
  FieldAnimation out;
  const size_t slash = input.find_last_of('/');
  out.name = slash == std::string::npos ? input : input.substr(slash + 1);
  for (size_t f = 0; f < frames.value().size(); ++f) {
    Result<io::MeshFrame> frame = io::ReadFrame(frames.value()[f].path, f == 0);
    if (!frame.ok()) return frame.status();
    io::MeshFrame& m = frame.value();
    if (f == 0) {
      out.num_points = m.num_vertices();
      out.cells = *m.cells;
    } else if (m.num_vertices() != out.num_points) {
      return Status(StatusCode::kInvalidArgument, frames.value()[f].path + ": the point count changed");
    }
    LooseArray points;
    points.name = "points";
    points.association = Association::kPoint;
    points.components = 3;
    points.tuples = m.num_vertices();
    if (m.is_double) {
      points.type = ValueType::kFloat64;
      points.app_type = 11;
      points.values.resize(8 * m.xyz.size());
      std::memcpy(points.values.data(), m.xyz.data(), points.values.size());
    } else {
      points.type = ValueType::kFloat32;
      points.app_type = 10;
      std::vector<float> xyz(m.xyz.begin(), m.xyz.end());
      points.values.resize(4 * xyz.size());
      std::memcpy(points.values.data(), xyz.data(), points.values.size());
    }
    out.times.push_back(frames.value()[f].time);
    out.points.push_back(std::move(points));
    out.arrays.push_back(std::move(m.arrays));
  }
  return out;
}
#endif

}  // namespace dynapack::bench
