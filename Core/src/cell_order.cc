#include "cell_order.h"


namespace dynapack {

std::vector<uint64_t> TriangleCells(const Cells& cells) {
  std::vector<uint64_t> out;
  uint64_t cell = cells.verts.num_cells() + cells.lines.num_cells();
  for (const CellArray* kind : {&cells.polys, &cells.strips}) {
    for (uint64_t c = 0; c < kind->num_cells(); ++c, ++cell) {
      const uint64_t size = kind->offsets[c + 1] - kind->offsets[c];
      const uint64_t triangles = size > 2 ? size - 2 : 0;
      out.insert(out.end(), triangles, cell);
    }
  }
  return out;
}

Result<CellOrder> BuildCellOrder(const Connectivity& connectivity,
                                 const std::vector<uint64_t>& triangle_cell, uint64_t num_cells) {
  constexpr uint32_t kNone = 0xffffffffu;
  if (num_cells >= kNone) return Status(StatusCode::kInvalidArgument, "too many cells");
  const std::vector<uint32_t>& parent = connectivity.walk.parent;
  const size_t num_faces = parent.size();
  CellOrder order;
  order.input_cell.reserve(num_cells);
  order.records.reserve(num_cells);
  std::vector<uint32_t> coding_index(num_cells, kNone);
  // Per face: the nearest real cell on its way back to the seed, itself
  // included.
  std::vector<uint32_t> nearest(num_faces, kNone);
  for (size_t j = 0; j < num_faces; ++j) {
    // The nearest real cell before this face (parents come first).
    const uint32_t ancestor = parent[j] < j ? nearest[parent[j]] : kNone;
    const uint32_t t = j < connectivity.face_triangle.size() ? connectivity.face_triangle[j]
                                                             : Connectivity::kNoTriangle;
    if (t == Connectivity::kNoTriangle || t >= triangle_cell.size()) {
      nearest[j] = ancestor;
      continue;
    }
    const uint64_t cell = triangle_cell[t];
    if (cell >= num_cells) return Status(StatusCode::kCorruptData, "triangle of no cell");
    if (coding_index[cell] == kNone) {
      VertexRecord r;
      if (ancestor != kNone) {
        r.a = ancestor;
        const VertexRecord& up = order.records[ancestor];
        if (up.level != Neighbourhood::kNone) {
          r.b = up.a;
          r.level = Neighbourhood::kEdge;
        } else {
          r.level = Neighbourhood::kOne;
        }
      }
      coding_index[cell] = uint32_t(order.input_cell.size());
      order.input_cell.push_back(uint32_t(cell));
      order.records.push_back(r);
    }
    nearest[j] = coding_index[cell];
  }
  // The rest in their order, each from the one before.
  for (uint64_t c = 0; c < num_cells; ++c) {
    if (coding_index[c] != kNone) continue;
    VertexRecord r;
    if (!order.input_cell.empty()) {
      r.a = uint32_t(order.input_cell.size() - 1);
      r.level = Neighbourhood::kOne;
    }
    coding_index[c] = uint32_t(order.input_cell.size());
    order.input_cell.push_back(uint32_t(c));
    order.records.push_back(r);
  }
  return order;
}

}  // namespace dynapack
