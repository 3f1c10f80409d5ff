// Format 2.12's value tables (kFeatureValueTables, value_table.h): a frame
// coded without a reference stored as ranks in the table of its distinct
// values. The table's pieces and guards, and whole files: a sphere whose
// coordinates repeat (a subdivided icosahedron pushed out onto the sphere,
// whose faces mirror each other) against the same sphere with its
// coordinates made distinct, and a field of a few levels among which are a NaN with a
// payload, infinities, -0 and a denormal, bit for bit.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>

#include "array_chunks.h"
#include "codec_helpers.h"
#include "format.h"
#include "test_meshes.h"
#include "value_table.h"

namespace dynapack {
namespace {

constexpr AttributeCoding kAllFeatures{true, true, true, true, true, true, true, true, true};

TEST(ValueTable, RanksAndTablesRoundTrip) {
  constexpr int64_t kMin = std::numeric_limits<int64_t>::min(), kMax = std::numeric_limits<int64_t>::max();
  // Few values, far apart (the extremes of int64 too), each many times.
  std::vector<int64_t> values;
  for (int i = 0; i < 400; ++i) values.push_back(std::vector<int64_t>{kMax, -7, 1 << 30, kMin, 0}[i * 7 % 5]);
  std::vector<int64_t> table;
  ASSERT_TRUE(SparseValues(values.data(), values.size(), &table));
  EXPECT_EQ(table, (std::vector<int64_t>{kMin, -7, 0, 1 << 30, kMax}));
  std::vector<int64_t> ranks(values.size());
  RanksOf(table, values.data(), values.size(), ranks.data());
  for (int64_t r : ranks) ASSERT_TRUE(r >= 0 && r < 5);
  std::vector<int64_t> back = ranks;
  ASSERT_TRUE(ValuesOfRanks(table, back.data(), back.size()).ok());
  EXPECT_EQ(back, values);
  back[17] = 5;  // past the table
  EXPECT_EQ(ValuesOfRanks(table, back.data(), back.size()).code(), StatusCode::kCorruptData);
  back[17] = -1;
  EXPECT_EQ(ValuesOfRanks(table, back.data(), back.size()).code(), StatusCode::kCorruptData);

  // Tables on one stream (below 4096 values) and on two.
  for (size_t count : {size_t(5), size_t(300), size_t(5000)}) {
    SCOPED_TRACE(count);
    std::vector<int64_t> t;
    for (size_t i = 0; i < count; ++i) t.push_back(kMin / 2 + int64_t(i * i) * 1000003 + int64_t(i % 7));
    if (count == 5) t = table;
    const std::vector<std::vector<uint8_t>> streams = EncodeValueTable(t, kAllFeatures);
    EXPECT_EQ(streams.size(), size_t(ValueTableStreams(format::kFeatureCompactFrames, t.size())));
    std::vector<ByteSpan> spans;
    for (const auto& s : streams) spans.push_back({s.data(), s.size()});
    std::vector<int64_t> decoded;
    Status s = DecodeValueTable(spans.data(), spans.size(), t.size(), kAllFeatures, &decoded);
    ASSERT_TRUE(s.ok()) << s.message();
    EXPECT_EQ(decoded, t);
    // Claimed longer than coded: an error, not zeros.
    EXPECT_FALSE(DecodeValueTable(spans.data(), spans.size(), t.size() + 1, kAllFeatures, &decoded).ok());
  }
  // A table must rise strictly: one coded out of order is refused.
  const std::vector<int64_t> unordered = {3, 9, 9, 12};
  const std::vector<std::vector<uint8_t>> streams = EncodeValueTable(unordered, kAllFeatures);
  const ByteSpan span{streams[0].data(), streams[0].size()};
  std::vector<int64_t> decoded;
  Status s = DecodeValueTable(&span, 1, unordered.size(), kAllFeatures, &decoded);
  EXPECT_EQ(s.code(), StatusCode::kCorruptData);
  EXPECT_NE(s.message().find("out of order"), std::string::npos) << s.message();
}

TEST(ValueTable, DenseOrDistinctValuesTakeNone) {
  std::vector<int64_t> table, dense, distinct;
  for (int i = 0; i < 1000; ++i) dense.push_back(i % 300);           // 300 values over 300 integers
  for (int i = 0; i < 1000; ++i) distinct.push_back(int64_t(i) << 20);  // no value repeats
  EXPECT_FALSE(SparseValues(dense.data(), dense.size(), &table));
  EXPECT_FALSE(SparseValues(distinct.data(), distinct.size(), &table));
  EXPECT_FALSE(SparseValues(dense.data(), 1, &table));
}

// An icosahedron subdivided `levels` times, its points pushed out onto the
// unit sphere: the solvers' favourite sphere. Its symmetries make its
// float32 coordinates repeat: a few distinct ones over the whole range.
testing::TestMesh Icosphere(int levels) {
  testing::TestMesh m{"icosphere", {}, {}};
  const double t = (1 + std::sqrt(5.0)) / 2;
  std::vector<std::array<double, 3>> points = {{-1, t, 0}, {1, t, 0}, {-1, -t, 0}, {1, -t, 0},
                                               {0, -1, t}, {0, 1, t}, {0, -1, -t}, {0, 1, -t},
                                               {t, 0, -1}, {t, 0, 1}, {-t, 0, -1}, {-t, 0, 1}};
  std::vector<uint32_t> faces = {0, 11, 5, 0, 5, 1, 0, 1, 7, 0, 7, 10, 0, 10, 11, 1, 5, 9, 5, 11, 4,
                                 11, 10, 2, 10, 7, 6, 7, 1, 8, 3, 9, 4, 3, 4, 2, 3, 2, 6, 3, 6, 8,
                                 3, 8, 9, 4, 9, 5, 2, 4, 11, 6, 2, 10, 8, 6, 7, 9, 8, 1};
  auto unit = [](std::array<double, 3> p) {
    const double len = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
    return std::array<double, 3>{p[0] / len, p[1] / len, p[2] / len};
  };
  for (auto& p : points) p = unit(p);
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> middles;
    auto middle = [&](uint32_t a, uint32_t b) {
      auto [it, added] = middles.try_emplace({std::min(a, b), std::max(a, b)}, uint32_t(points.size()));
      if (added)
        points.push_back(unit({points[a][0] + points[b][0], points[a][1] + points[b][1], points[a][2] + points[b][2]}));
      return it->second;
    };
    std::vector<uint32_t> finer;
    for (size_t f = 0; f < faces.size(); f += 3) {
      const uint32_t a = faces[f], b = faces[f + 1], c = faces[f + 2];
      const uint32_t ab = middle(a, b), bc = middle(b, c), ca = middle(c, a);
      finer.insert(finer.end(), {a, ab, ca, b, bc, ab, c, ca, bc, ab, bc, ca});
    }
    faces.swap(finer);
  }
  m.mesh.num_vertices = uint32_t(points.size());
  m.mesh.triangles = faces;
  for (const auto& p : points) m.positions.insert(m.positions.end(), p.begin(), p.end());
  return m;
}

// The sphere's coordinates as float32, each nudged by a few ulps (a hash of
// its index) when `jitter`: then hardly any two repeat.
std::vector<float> Sphere(const testing::TestMesh& m, bool jitter) {
  std::vector<float> xyz(m.positions.size());
  for (size_t i = 0; i < xyz.size(); ++i) {
    xyz[i] = float(m.positions[i]);
    if (jitter) {
      uint32_t bits;
      std::memcpy(&bits, &xyz[i], 4);
      bits += uint32_t((i * 2654435761u) >> 24) % 16 + 1;
      std::memcpy(&xyz[i], &bits, 4);
    }
  }
  return xyz;
}

PolyMesh PolyOf(const Mesh& mesh) {
  PolyMesh poly;
  poly.num_points = mesh.num_vertices;
  poly.cells.polys.connectivity = mesh.triangles;
  for (size_t t = 0; t <= mesh.triangles.size() / 3; ++t) poly.cells.polys.offsets.push_back(3 * t);
  return poly;
}

// A float64 field of six levels (NaN with a payload, +-Inf, -0, a
// denormal, 1.5) by the vertex's octant, changing with the frame.
std::vector<double> Levels(const std::vector<float>& xyz, int frame) {
  uint64_t nan_bits = 0x7ff0000000000abcull;
  double nan;
  std::memcpy(&nan, &nan_bits, 8);
  const double levels[6] = {nan, std::numeric_limits<double>::infinity(), -std::numeric_limits<double>::infinity(),
                            -0.0, std::numeric_limits<double>::denorm_min(), 1.5};
  std::vector<double> out(xyz.size() / 3);
  for (size_t p = 0; p < out.size(); ++p)
    out[p] = levels[(size_t(xyz[3 * p] > 0) + 2 * size_t(xyz[3 * p + 1] > 0) + 4 * size_t(xyz[3 * p + 2] > 0) +
                     size_t(frame)) % 6];
  return out;
}

std::vector<uint8_t> EncodeSphere(const testing::TestMesh& m, const std::vector<float>& xyz, int frames) {
  const PolyMesh poly = PolyOf(m.mesh);
  EncoderOptions options;
  options.lossless = true;
  options.keyframe_interval = 2;  // every other frame a keyframe: a table each
  MemorySink sink;
  auto encoder =
      Encoder::Open(&sink, poly, {testing::SpecOf("level", Association::kPoint, ValueType::kFloat64, 1)}, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (int f = 0; f < frames; ++f) {
    const std::vector<double> level = Levels(xyz, f);
    FrameAttributes a;
    a.values = {{level.data(), poly.num_points}};
    EXPECT_TRUE(encoder.value()->PushFrame(xyz.data(), 0.1 * f, a).ok());
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

TEST(ValueTable, RepeatedCoordinatesAndLevelsCostFewBitsAndComeBackBitForBit) {
  const testing::TestMesh m = Icosphere(4);
  const std::vector<float> repeated = Sphere(m, false), distinct = Sphere(m, true);
  constexpr int kFrames = 4;
  const std::vector<uint8_t> a = EncodeSphere(m, repeated, kFrames), b = EncodeSphere(m, distinct, kFrames);
  std::printf("value tables: %zu bytes with repeated coordinates, %zu with distinct ones\n", a.size(), b.size());
  // The distinct coordinates code as before (48,095 bytes, 49,429 repeated,
  // without tables); the repeated ones as ranks.
  EXPECT_LT(double(a.size()), 0.6 * double(b.size()));
  auto d = Decoder::OpenBuffer(a);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_GE(d.value()->info().version_minor, format::kVersionMinorValueTables);
  const uint32_t n = m.mesh.num_vertices;
  // Seeking backwards and across keyframes: each keyframe's table is its own.
  for (uint32_t f : {3u, 0u, 2u, 1u}) {
    SCOPED_TRACE(f);
    std::vector<float> xyz(3 * n);
    std::vector<double> level(n);
    ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
    ASSERT_TRUE(d.value()->DecodeAttribute(f, 0, level.data()).ok());
    EXPECT_EQ(std::memcmp(xyz.data(), repeated.data(), 4 * xyz.size()), 0);
    const std::vector<double> want = Levels(repeated, int(f));
    EXPECT_EQ(std::memcmp(level.data(), want.data(), 8 * n), 0);
  }
}

// Ids numbering the quads of a grid, in two far ranges (from 0 and from
// 2^30) by alternate rows: the space rule straddles the ranges on the
// values, not on the ranks, and the table, steps of 1 but one, costs a few
// bytes for its 2,025 values (less than the bit a value a parser might
// expect).
TEST(ValueTable, ATableOfSmallStepsComesBack) {
  const testing::TestMesh m = testing::Grid(46, 46);
  const PolyMesh poly = PolyOf(m.mesh);
  const uint32_t cells = m.mesh.num_triangles();
  std::vector<int32_t> ids(cells);
  for (uint32_t c = 0; c < cells; ++c) {
    const uint32_t quad = c / 2, row = quad / 45;  // two triangles a quad, 45 quads a row
    ids[c] = int32_t(quad % 45 + 45 * (row / 2) + (row % 2 ? 1u << 30 : 0u));
  }
  std::vector<float> xyz(m.positions.begin(), m.positions.end());
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, poly, {testing::SpecOf("id", Association::kCell, ValueType::kInt32, 1)}, {});
  ASSERT_TRUE(encoder.ok()) << encoder.status().message();
  FrameAttributes a;
  a.values = {{ids.data(), cells}};
  ASSERT_TRUE(encoder.value()->PushFrame(xyz.data(), 0, a).ok());
  ASSERT_TRUE(encoder.value()->Finish().ok());
  const std::vector<uint8_t> file = sink.TakeBytes();
  auto d = Decoder::OpenBuffer(file);
  ASSERT_TRUE(d.ok()) << d.status().message();
  Result<std::vector<uint64_t>> bytes = d.value()->MeasureAttributeBytes();
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  std::printf("ids on a table: %llu bytes\n", (unsigned long long)bytes.value()[0]);
  // Under 8 bits a value; without the table (2.11) they took 15 (7,656 bytes).
  EXPECT_LT(bytes.value()[0], uint64_t(cells));
  std::vector<int32_t> back(cells);
  ASSERT_TRUE(d.value()->DecodeAttribute(0, 0, back.data()).ok());
  EXPECT_EQ(back, ids);
}

}  // namespace
}  // namespace dynapack
