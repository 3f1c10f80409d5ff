#include "edgebreaker.h"

#include <gtest/gtest.h>

#include <map>

#include "connectivity_codec.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::TestMesh;

void ExpectRoundTrip(const TestMesh& m, MapLayout layout);
void ExpectRoundTrip(const TestMesh& m, MapLayout layout, bool number_runs, bool order_contexts);

// Encodes and decodes the connectivity in each layout of the maps; the
// triangles must come back exactly.
void ExpectRoundTrip(const TestMesh& m) {
  for (MapLayout layout : {MapLayout::kWalkOrder, MapLayout::kInputOrder, MapLayout::kAdjacentFaces})
    ExpectRoundTrip(m, layout);
}

void ExpectRoundTrip(const TestMesh& m, MapLayout layout) {
  // 2.1's coding, 2.3's runs, 2.4's order contexts (and contexts alone).
  for (bool runs : {false, true})
    for (bool contexts : {false, true}) ExpectRoundTrip(m, layout, runs, contexts);
}

void ExpectRoundTrip(const TestMesh& m, MapLayout layout, bool number_runs, bool order_contexts) {
  std::vector<uint8_t> payload;
  Result<Connectivity> encoded = EncodeConnectivity(m.mesh, &payload, layout, number_runs, order_contexts);
  ASSERT_TRUE(encoded.ok()) << m.name << ": " << encoded.status().message();
  Result<Connectivity> decoded =
      DecodeConnectivity(payload.data(), payload.size(), m.mesh.num_vertices, m.mesh.num_triangles(), layout,
                         encoded.value().cursor_numbers, encoded.value().order_contexts);
  ASSERT_TRUE(decoded.ok()) << m.name << ": " << decoded.status().message();
  EXPECT_EQ(decoded.value().triangles, m.mesh.triangles) << m.name;
  EXPECT_EQ(decoded.value().num_components, encoded.value().num_components) << m.name;
  // Encoder and decoder must agree on the coding order and the predictors'
  // neighbours, or the geometry would decode wrong.
  const CodingOrder& a = encoded.value().order;
  CodingOrder& b = decoded.value().order;
  AppendUnusedVertices(m.mesh.num_vertices, &b);
  ASSERT_EQ(a.input_vertex, b.input_vertex) << m.name;
  ASSERT_EQ(a.records.size(), b.records.size());
  for (size_t i = 0; i < a.records.size(); ++i) {
    EXPECT_EQ(a.records[i].level, b.records[i].level) << m.name << " vertex " << i;
    EXPECT_EQ(a.records[i].a, b.records[i].a);
    EXPECT_EQ(a.records[i].b, b.records[i].b);
    EXPECT_EQ(a.records[i].o, b.records[i].o);
    // Neighbours always come earlier in the coding order.
    if (a.records[i].level != Neighbourhood::kNone) { EXPECT_LT(a.records[i].a, i); }
  }
  // Every input vertex is coded exactly once.
  std::vector<int> seen(m.mesh.num_vertices, 0);
  for (uint32_t v : a.input_vertex) ++seen[v];
  for (int count : seen) EXPECT_EQ(count, 1) << m.name;
}

TEST(Edgebreaker, ClosedOpenMultiComponentAndNonManifoldMeshesRoundTrip) {
  for (const TestMesh& m : testing::AllTestMeshes()) ExpectRoundTrip(m);
}

TEST(Edgebreaker, RandomTriangleSoupsRoundTrip) {
  // Soups are as non-manifold as meshes get: fins, bowties, flips, repeats.
  for (uint32_t seed = 1; seed <= 60; ++seed) {
    ExpectRoundTrip(testing::RandomSoup(seed, 5 + seed % 17, 3 + seed * 2));
  }
}

// Vertices numbered by first use in a triangle list whose triangles start
// at their lowest vertex (what many exporters write): the input-order layout
// codes the numbering in well under a bit a vertex, and is chosen.
TEST(Edgebreaker, FirstUseNumberingIsCodedInTheInputsOrder) {
  TestMesh m = testing::SphereLike(12);
  std::vector<uint32_t> number(m.mesh.num_vertices, 0xffffffffu);
  uint32_t next = 0;
  for (uint32_t& v : m.mesh.triangles) {
    if (number[v] == 0xffffffffu) number[v] = next++;
    v = number[v];
  }
  std::vector<uint8_t> by_walk, by_input, chosen;
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &by_walk, MapLayout::kWalkOrder).ok());
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &by_input, MapLayout::kInputOrder).ok());
  Result<Connectivity> c = EncodeConnectivity(m.mesh, &chosen);
  ASSERT_TRUE(c.ok());
  EXPECT_NE(c.value().layout, MapLayout::kWalkOrder);
  EXPECT_LE(chosen.size(), by_input.size());
  EXPECT_LT(double(by_input.size()), 0.8 * double(by_walk.size()))
      << by_input.size() << " vs " << by_walk.size() << " bytes";
  ExpectRoundTrip(m);
}

// An octahedron split recursively, each edge's midpoint numbered when
// first made: the numbering interleaves one run per level, as a
// subdivision (or a mesher's corner, edge and face nodes) numbers.
Mesh RecursivelySplitOctahedron(int levels) {
  Mesh m;
  m.num_vertices = 6;
  m.triangles = {0, 2, 4, 2, 1, 4, 1, 3, 4, 3, 0, 4, 2, 0, 5, 1, 2, 5, 3, 1, 5, 0, 3, 5};
  for (int level = 0; level < levels; ++level) {
    std::map<std::pair<uint32_t, uint32_t>, uint32_t> midpoint;
    auto mid = [&](uint32_t a, uint32_t b) {
      auto [it, made] = midpoint.try_emplace({std::min(a, b), std::max(a, b)}, m.num_vertices);
      if (made) ++m.num_vertices;
      return it->second;
    };
    std::vector<uint32_t> finer;
    for (size_t t = 0; t < m.triangles.size(); t += 3) {
      const uint32_t v0 = m.triangles[t], v1 = m.triangles[t + 1], v2 = m.triangles[t + 2];
      const uint32_t a = mid(v0, v1), b = mid(v1, v2), c = mid(v2, v0);
      finer.insert(finer.end(), {v0, a, c, v1, b, a, v2, c, b, a, b, c});
    }
    m.triangles = finer;
  }
  return m;
}

// A subdivision's triangle order repeats (the children of each parent in
// turn): order contexts learn it, and each next parent's first child,
// which touches none of the last faces, is found in the rings around them.
TEST(Edgebreaker, OrderContextsLearnASubdivisionsTriangleOrder) {
  TestMesh m;
  m.name = "split octahedron";
  m.mesh = RecursivelySplitOctahedron(5);
  std::vector<uint8_t> runs, contexts;
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &runs, MapLayout::kAdjacentFaces, true, false).ok());
  Result<Connectivity> c = EncodeConnectivity(m.mesh, &contexts, MapLayout::kAdjacentFaces);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c.value().order_contexts);
  EXPECT_LT(double(contexts.size()), 0.8 * double(runs.size())) << contexts.size() << " vs " << runs.size() << " bytes";
  ExpectRoundTrip(m, MapLayout::kAdjacentFaces);
}

// A grid's triangles tile by tile: every tile's first triangle lies a few
// rings from the last tile's last ones.
TEST(Edgebreaker, TiledTriangleOrdersRoundTrip) {
  const int n = 24, tile = 6;
  TestMesh m;
  m.name = "tiled grid";
  m.mesh.num_vertices = uint32_t((n + 1) * (n + 1));
  for (int ty = 0; ty < n; ty += tile)
    for (int tx = 0; tx < n; tx += tile)
      for (int y = ty; y < ty + tile; ++y)
        for (int x = tx; x < tx + tile; ++x) {
          const uint32_t a = uint32_t(y * (n + 1) + x), b = a + 1, c = a + uint32_t(n + 1), d = c + 1;
          m.mesh.triangles.insert(m.mesh.triangles.end(), {a, b, d, a, d, c});
        }
  std::vector<uint8_t> runs, contexts;
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &runs, MapLayout::kAdjacentFaces, true, false).ok());
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &contexts, MapLayout::kAdjacentFaces).ok());
  EXPECT_LT(contexts.size(), runs.size());
  ExpectRoundTrip(m, MapLayout::kAdjacentFaces);
}

// A fan of thousands of triangles around one vertex, in order and in an
// interleaved order: the candidates skip the hub's placed faces (their
// scan was quadratic in the hub's faces), and every layout round-trips.
TEST(Edgebreaker, LargeFansRoundTrip) {
  const uint32_t n = 3000;
  for (bool interleaved : {false, true}) {
    TestMesh m;
    m.name = interleaved ? "interleaved fan" : "fan";
    m.mesh.num_vertices = n + 1;
    for (uint32_t k = 0; k < n - 1; ++k) {
      const uint32_t i = interleaved ? (k % 2 ? n / 2 + k / 2 : k / 2) : k;
      m.mesh.triangles.insert(m.mesh.triangles.end(), {0, i + 1, i + 2});
    }
    ExpectRoundTrip(m);
  }
}

TEST(Edgebreaker, NumberRunsFollowInterleavedNumberings) {
  TestMesh m;
  m.name = "split octahedron";
  m.mesh = RecursivelySplitOctahedron(5);
  std::vector<uint8_t> plain, runs;
  ASSERT_TRUE(EncodeConnectivity(m.mesh, &plain, std::nullopt, false).ok());
  Result<Connectivity> c = EncodeConnectivity(m.mesh, &runs);
  ASSERT_TRUE(c.ok());
  EXPECT_TRUE(c.value().cursor_numbers);
  EXPECT_LT(double(runs.size()), 0.9 * double(plain.size())) << runs.size() << " vs " << plain.size() << " bytes";
  ExpectRoundTrip(m);
}

TEST(Edgebreaker, GenusTwoSurfaceIsOneComponent) {
  const TestMesh m = testing::DoubleTorusLike(6);
  std::vector<uint8_t> payload;
  Result<Connectivity> encoded = EncodeConnectivity(m.mesh, &payload);
  ASSERT_TRUE(encoded.ok());
  EXPECT_EQ(encoded.value().num_components, 1u);
}

TEST(Edgebreaker, SymbolsOfATetrahedron) {
  // Seed face, then C (the fourth vertex), then R, E close it.
  Result<ManifoldMesh> built = BuildManifold(testing::Tetrahedron().mesh);
  ASSERT_TRUE(built.ok());
  EdgebreakerCode code;
  Walk walk;
  ASSERT_TRUE(EdgebreakerEncode(built.value().table, &code, &walk).ok());
  EXPECT_EQ(walk.faces.size(), 4u);
  EXPECT_EQ(walk.num_vertices, 4u);
  ASSERT_EQ(code.symbols.size(), 3u);
  EXPECT_EQ(code.symbols[0], Clers::kC);
  EXPECT_EQ(code.symbols[2], Clers::kE);
}

TEST(Edgebreaker, CorruptSymbolsAreRefusedNotTrusted) {
  EdgebreakerCode code;
  code.symbols = {Clers::kE};  // an E on the seed's loop is fine ...
  Walk walk;
  EXPECT_TRUE(EdgebreakerDecode(code, 2, &walk).ok());
  code.symbols = {Clers::kL, Clers::kL, Clers::kE};  // ... an L on a 3-loop closes nothing new
  Walk walk2;
  EXPECT_FALSE(EdgebreakerDecode(code, 4, &walk2).ok());
  code.symbols = {Clers::kS};
  code.s_nodes = {1000};
  Walk walk3;
  EXPECT_FALSE(EdgebreakerDecode(code, 2, &walk3).ok());
}

}  // namespace
}  // namespace dynapack
