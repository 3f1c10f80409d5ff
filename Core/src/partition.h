// Splitting a mesh into pieces that are coded on their own (format 2.2):
// recursive bisection of the cells' adjacency graph, so pieces are compact
// patches and whole components stay together where the balance allows.
#ifndef DYNAPACK_PARTITION_H_
#define DYNAPACK_PARTITION_H_

#include <dynapack/dynapack.h>

#include <array>
#include <cstdint>
#include <vector>

namespace dynapack {

// The cells of a Cells numbered as one sequence (verts, lines, polys,
// strips), each as the span of its point ids.
class CellSequence {
 public:
  explicit CellSequence(const Cells& cells);
  uint64_t size() const { return starts_[4]; }
  std::array<uint64_t, 4> counts() const;
  // Cell c's kind (0 verts .. 3 strips) and its index within the kind.
  int Kind(uint64_t c) const;
  const uint32_t* Points(uint64_t c, uint32_t* count) const;

 private:
  std::array<const CellArray*, 4> kinds_;
  std::array<uint64_t, 5> starts_{};
};

// Splits into `pieces` pieces (1..kMaxPieces, at most one a cell) of about
// equal cell counts. Every cell goes to one piece; a piece holds the points
// its cells use, and points no cell uses go to piece 0.
Result<std::vector<PieceLayout>> PartitionCells(const Cells& cells, uint32_t num_points, uint32_t pieces);

// Piece `layout`'s own mesh: its cells, in the layout's order, on its points
// numbered in the layout's order.
PolyMesh ExtractPiece(const Cells& cells, const PieceLayout& layout);

// Checks that the layouts cover every point and every cell exactly once
// (a point may be in several pieces), with ascending numbers in range.
Status CheckPieceLayouts(const std::vector<PieceLayout>& pieces, uint32_t num_points, uint64_t num_cells);

}  // namespace dynapack

#endif  // DYNAPACK_PARTITION_H_
