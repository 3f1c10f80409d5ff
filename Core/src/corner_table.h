// Corner table (Rossignac): per corner its vertex and its opposite corner;
// next, previous and face are computed. Built from any indexed triangle list
// into a closed, oriented manifold that Edgebreaker can traverse:
//  - degenerate triangles (a repeated index) are set aside, kept verbatim;
//  - an edge shared by two consistently oriented triangles is joined; any
//    other edge (border, non-manifold, flipped neighbour) is cut;
//  - a vertex whose corners form several fans is split into one copy a fan;
//  - every border loop is closed by a dummy vertex and a fan of dummy faces.
// The maps back to the input let the decoder merge copies and drop dummies.
#ifndef DYNAPACK_CORNER_TABLE_H_
#define DYNAPACK_CORNER_TABLE_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "indices.h"

namespace dynapack {

class CornerTable {
 public:
  static CornerIndex Next(CornerIndex c) {
    return CornerIndex(c.value % 3 == 2 ? c.value - 2 : c.value + 1);
  }
  static CornerIndex Prev(CornerIndex c) {
    return CornerIndex(c.value % 3 == 0 ? c.value + 2 : c.value - 1);
  }
  static FaceIndex Face(CornerIndex c) { return FaceIndex(c.value / 3); }
  static CornerIndex FirstCorner(FaceIndex f) { return CornerIndex(3 * f.value); }

  VertexIndex Vertex(CornerIndex c) const { return VertexIndex(vertex_[c.value]); }
  CornerIndex Opposite(CornerIndex c) const { return CornerIndex(opposite_[c.value]); }
  uint32_t num_corners() const { return uint32_t(vertex_.size()); }
  uint32_t num_faces() const { return num_corners() / 3; }
  uint32_t num_vertices() const { return num_vertices_; }

  // The next corner around Vertex(c), crossing the edge Vertex(c)->Vertex(Next(c)).
  CornerIndex SwingLeft(CornerIndex c) const {
    const CornerIndex o = Opposite(Prev(c));
    return o.valid() ? Prev(o) : kNoCorner;
  }
  // The other way round, crossing the edge Vertex(Prev(c))->Vertex(c).
  CornerIndex SwingRight(CornerIndex c) const {
    const CornerIndex o = Opposite(Next(c));
    return o.valid() ? Next(o) : kNoCorner;
  }

  // For the builder and tests.
  std::vector<uint32_t>& vertex_array() { return vertex_; }
  std::vector<uint32_t>& opposite_array() { return opposite_; }
  void set_num_vertices(uint32_t n) { num_vertices_ = n; }
  // True when every corner has an opposite and O(O(c)) == c with the shared
  // edge reversed: the closed oriented manifold Edgebreaker needs.
  bool IsClosedManifold() const;

 private:
  std::vector<uint32_t> vertex_;
  std::vector<uint32_t> opposite_;
  uint32_t num_vertices_ = 0;
};

struct ManifoldMesh {
  CornerTable table;
  // Per table vertex: the input vertex it copies, or kNoVertex for a dummy.
  std::vector<VertexIndex> input_vertex;
  // Per table face: the input triangle, or kNoFace for a dummy.
  std::vector<FaceIndex> input_face;
  // Input triangles not in the table (a repeated vertex index).
  std::vector<FaceIndex> degenerate_faces;
  uint32_t num_real_faces = 0;  // real faces come first, then dummies
  uint32_t num_split_copies = 0;
  uint32_t num_border_loops = 0;
};

// Fails only on indices out of range.
Result<ManifoldMesh> BuildManifold(const Mesh& mesh);

}  // namespace dynapack

#endif  // DYNAPACK_CORNER_TABLE_H_
