#include "field_case.h"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>

#include "codec_helpers.h"

namespace dynapack::testing {

Field MakeField(int nx, int ny, int frames) {
  Field f;
  f.mesh.num_points = uint32_t(nx * ny);
  auto id = [&](int i, int j) { return uint32_t(j * nx + i); };
  CellArray& quads = f.mesh.cells.polys;
  quads.offsets.push_back(0);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      quads.connectivity.insert(quads.connectivity.end(), {id(i, j), id(i + 1, j), id(i + 1, j + 1), id(i, j + 1)});
      quads.offsets.push_back(quads.connectivity.size());
    }
  f.mesh.cells.lines.connectivity = {0, 1, 2, 3};
  f.mesh.cells.lines.offsets = {0, 4};
  f.mesh.cells.verts.connectivity = {5, 7};
  f.mesh.cells.verts.offsets = {0, 1, 2};
  const size_t n = f.mesh.num_points, cells = f.mesh.cells.num_cells();
  std::vector<double> t(n, 0), next(n);
  for (int frame = 0; frame < frames; ++frame) {
    for (int step = 0; step < 4; ++step) {
      const int si = 2 + (frame * (nx - 4)) / std::max(1, frames), sj = ny / 2;
      for (int j = 0; j < ny; ++j)
        for (int i = 0; i < nx; ++i) {
          auto at = [&](int a, int b) { return t[id(std::clamp(a, 0, nx - 1), std::clamp(b, 0, ny - 1))]; };
          const double lap = at(i - 1, j) + at(i + 1, j) + at(i, j - 1) + at(i, j + 1) - 4 * at(i, j);
          next[id(i, j)] = at(i, j) + 0.2 * lap + (i == si && j == sj ? 5.0 : 0.0);
        }
      t.swap(next);
    }
    std::vector<double> p(3 * n), v(3 * n);
    std::vector<float> temp(n);
    for (int j = 0; j < ny; ++j)
      for (int i = 0; i < nx; ++i) {
        const size_t k = id(i, j);
        p[3 * k] = i * 0.1;
        p[3 * k + 1] = j * 0.1;
        p[3 * k + 2] = 0.01 * t[k];
        v[3 * k] = 0.1 * std::sin(0.3 * i + 0.2 * frame);
        v[3 * k + 1] = 0.1 * std::cos(0.2 * j - 0.1 * frame);
        v[3 * k + 2] = 0.001 * t[k];
        temp[k] = float(300 + t[k]);
      }
    std::vector<int32_t> mat(cells);
    std::vector<double> stress(cells);
    for (size_t c = 0; c < cells; ++c) {
      mat[c] = int32_t(c % 7 == 0 ? 2 : 1);
      stress[c] = 1e5 * std::sin(0.01 * double(c) + 0.05 * frame);
    }
    f.points.push_back(p);
    f.temperature.push_back(temp);
    f.velocity.push_back(v);
    f.material.push_back(mat);
    f.stress.push_back(stress);
  }
  return f;
}

std::vector<AttributeSpec> FieldSpecs() {
  AttributeSpec temperature = SpecOf("temperature", Association::kPoint, ValueType::kFloat32, 1);
  temperature.role = 0;
  AttributeSpec velocity = SpecOf("velocity", Association::kPoint, ValueType::kFloat64, 3);
  velocity.role = 1;
  AttributeSpec material = SpecOf("material", Association::kCell, ValueType::kInt32, 1);
  AttributeSpec stress = SpecOf("stress", Association::kCell, ValueType::kFloat64, 1);
  return {temperature, velocity, material, stress};
}

FrameAttributes AttributesOf(const Field& f, int frame) {
  FrameAttributes a;
  const uint64_t n = f.mesh.num_points, cells = f.mesh.cells.num_cells();
  a.values = {{f.temperature[frame].data(), n}, {f.velocity[frame].data(), n},
              {f.material[frame].data(), cells}, {f.stress[frame].data(), cells}};
  LooseArray title;
  title.name = "Title";
  title.type = ValueType::kString;
  title.tuples = 1;
  title.strings = {"heat run"};
  LooseArray time;
  time.name = "TimeValue";
  time.type = ValueType::kFloat64;
  time.tuples = 1;
  const double t = 0.25 * frame;
  time.values.resize(8);
  std::memcpy(time.values.data(), &t, 8);
  a.loose = {title, time};
  return a;
}

std::vector<uint8_t> EncodeField(const Field& f, const std::vector<AttributeSpec>& specs,
                                 const EncoderOptions& options, int skip_loose) {
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, f.mesh, specs, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (size_t frame = 0; frame < f.points.size(); ++frame) {
    FrameAttributes a = AttributesOf(f, int(frame));
    if (skip_loose) a.loose.clear();
    Status s = encoder.value()->PushFrame(f.points[frame].data(), 0.25 * double(frame), a);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

bool SameCells(const CellArray& a, const CellArray& b) {
  return a.connectivity == b.connectivity && a.num_cells() == b.num_cells() &&
         (a.num_cells() == 0 || a.offsets == b.offsets);
}

}  // namespace dynapack::testing
