#include "corner_table.h"

#include <algorithm>
#include <string>

namespace dynapack {

bool CornerTable::IsClosedManifold() const {
  for (uint32_t i = 0; i < num_corners(); ++i) {
    const CornerIndex c(i);
    const CornerIndex o = Opposite(c);
    if (!o.valid() || o.value >= num_corners() || Opposite(o) != c) return false;
    if (Vertex(Next(c)) != Vertex(Prev(o)) || Vertex(Prev(c)) != Vertex(Next(o))) return false;
  }
  return true;
}

namespace {

// Joins the two corners facing each edge used by exactly two triangles in
// opposite directions; every other edge stays cut (opposite = invalid).
void JoinManifoldEdges(CornerTable* table) {
  const uint32_t n = table->num_corners();
  std::vector<uint32_t>& vertex = table->vertex_array();
  struct EdgeCorner {
    uint64_t key;  // undirected edge
    uint32_t corner;
  };
  std::vector<EdgeCorner> edges(n);
  for (uint32_t i = 0; i < n; ++i) {
    const CornerIndex c(i);
    const uint32_t a = vertex[CornerTable::Next(c).value], b = vertex[CornerTable::Prev(c).value];
    edges[i] = {uint64_t(std::min(a, b)) << 32 | std::max(a, b), i};
  }
  std::sort(edges.begin(), edges.end(), [](const EdgeCorner& x, const EdgeCorner& y) {
    return x.key != y.key ? x.key < y.key : x.corner < y.corner;
  });
  std::vector<uint32_t>& opposite = table->opposite_array();
  opposite.assign(n, CornerIndex::kInvalidValue);
  for (size_t i = 0; i < n;) {
    size_t j = i;
    while (j < n && edges[j].key == edges[i].key) ++j;
    if (j - i == 2) {
      const CornerIndex c(edges[i].corner), d(edges[i + 1].corner);
      const bool reversed = vertex[CornerTable::Next(c).value] == vertex[CornerTable::Prev(d).value];
      if (reversed) {
        opposite[c.value] = d.value;
        opposite[d.value] = c.value;
      }
    }
    i = j;
  }
}

// Gives every fan of corners around an input vertex a table vertex of its own.
void SplitNonManifoldVertices(ManifoldMesh* out, uint32_t num_input_vertices) {
  CornerTable& table = out->table;
  std::vector<uint32_t>& vertex = table.vertex_array();
  const uint32_t n = table.num_corners();
  std::vector<uint32_t> fan_vertex(n, CornerIndex::kInvalidValue);
  std::vector<bool> input_seen(num_input_vertices, false);
  // Fans of input vertices keep the input's number when first seen, so a
  // plain manifold maps to itself; extra fans get numbers past the input's.
  out->input_vertex.resize(num_input_vertices);
  for (uint32_t v = 0; v < num_input_vertices; ++v) out->input_vertex[v] = VertexIndex(v);
  uint32_t next_vertex = num_input_vertices;
  for (uint32_t i = 0; i < n; ++i) {
    if (fan_vertex[i] != CornerIndex::kInvalidValue) continue;
    const uint32_t input = vertex[i];
    uint32_t id = input;
    if (input_seen[input]) {
      id = next_vertex++;
      out->input_vertex.push_back(VertexIndex(input));
      ++out->num_split_copies;
    }
    input_seen[input] = true;
    // Walk both ways round the vertex from corner i.
    CornerIndex c(i);
    do {
      fan_vertex[c.value] = id;
      c = table.SwingLeft(c);
    } while (c.valid() && c.value != i);
    if (!c.valid()) {
      for (c = table.SwingRight(CornerIndex(i)); c.valid(); c = table.SwingRight(c))
        fan_vertex[c.value] = id;
    }
  }
  vertex = std::move(fan_vertex);
  table.set_num_vertices(next_vertex);
}

// Closes each border loop with a dummy vertex and a fan of dummy faces.
void FillHoles(ManifoldMesh* out) {
  CornerTable& table = out->table;
  std::vector<uint32_t>& vertex = table.vertex_array();
  std::vector<uint32_t>& opposite = table.opposite_array();
  const uint32_t real_corners = table.num_corners();
  uint32_t num_vertices = table.num_vertices();
  std::vector<uint32_t> loop;  // border corners of one loop, in order
  for (uint32_t start = 0; start < real_corners; ++start) {
    if (opposite[start] != CornerIndex::kInvalidValue) continue;
    // The border edge facing corner c runs Vertex(Next(c)) -> Vertex(Prev(c));
    // the next border edge starts at Vertex(Prev(c)), at the far end of its fan.
    loop.clear();
    CornerIndex c(start);
    do {
      loop.push_back(c.value);
      CornerIndex k = CornerTable::Prev(c);
      while (table.Opposite(CornerTable::Prev(k)).valid()) k = table.SwingLeft(k);
      c = CornerTable::Prev(k);
    } while (c.value != start && loop.size() <= real_corners);
    const uint32_t dummy = num_vertices++;
    out->input_vertex.push_back(kNoVertex);
    const uint32_t first_face = table.num_faces();
    const uint32_t m = uint32_t(loop.size());
    // Dummy face k for border edge a->b: corners (dummy, b, a).
    for (uint32_t k = 0; k < m; ++k) {
      const CornerIndex border(loop[k]);
      const uint32_t a = vertex[CornerTable::Next(border).value];
      const uint32_t b = vertex[CornerTable::Prev(border).value];
      vertex.insert(vertex.end(), {dummy, b, a});
      opposite.push_back(border.value);
      opposite.push_back(CornerIndex::kInvalidValue);
      opposite.push_back(CornerIndex::kInvalidValue);
      opposite[border.value] = 3 * (first_face + k);
      out->input_face.push_back(kNoFace);
    }
    // Edge a->dummy of face k pairs with edge dummy->a of the previous face.
    for (uint32_t k = 0; k < m; ++k) {
      const uint32_t prev = (k + m - 1) % m;
      const uint32_t here = 3 * (first_face + k) + 1, there = 3 * (first_face + prev) + 2;
      opposite[here] = there;
      opposite[there] = here;
    }
    ++out->num_border_loops;
  }
  table.set_num_vertices(num_vertices);
}

}  // namespace

Result<ManifoldMesh> BuildManifold(const Mesh& mesh) {
  if (mesh.triangles.size() % 3 != 0)
    return Status(StatusCode::kInvalidArgument, "triangle index count is not a multiple of 3");
  ManifoldMesh out;
  CornerTable& table = out.table;
  std::vector<uint32_t>& vertex = table.vertex_array();
  const uint32_t num_triangles = mesh.num_triangles();
  vertex.reserve(mesh.triangles.size());
  out.input_face.reserve(num_triangles);
  for (uint32_t t = 0; t < num_triangles; ++t) {
    const uint32_t* tri = &mesh.triangles[3 * t];
    for (int k = 0; k < 3; ++k)
      if (tri[k] >= mesh.num_vertices)
        return Status(StatusCode::kInvalidArgument,
                      "triangle " + std::to_string(t) + " uses vertex " +
                          std::to_string(tri[k]) + " but there are only " +
                          std::to_string(mesh.num_vertices) + " vertices");
    if (tri[0] == tri[1] || tri[1] == tri[2] || tri[2] == tri[0]) {
      out.degenerate_faces.push_back(FaceIndex(t));
      continue;
    }
    vertex.insert(vertex.end(), tri, tri + 3);
    out.input_face.push_back(FaceIndex(t));
  }
  out.num_real_faces = table.num_faces();
  table.set_num_vertices(mesh.num_vertices);
  JoinManifoldEdges(&table);
  SplitNonManifoldVertices(&out, mesh.num_vertices);
  FillHoles(&out);
  return out;
}

}  // namespace dynapack
