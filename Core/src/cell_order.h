// The order cell attributes are coded in, and each cell's earlier
// neighbours: cells as the Edgebreaker walk first meets one of their
// triangles, each predicted from the cell of the nearest walked face before
// it on the walk's tree (its parent across the gate edge, past dummy faces
// and the cell's own triangles) and that cell's own neighbour. Cells
// without triangles (vertices, lines, polygons under three points) follow
// in their order, each predicted from the one before.
#ifndef DYNAPACK_CELL_ORDER_H_
#define DYNAPACK_CELL_ORDER_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "connectivity_codec.h"
#include "traversal.h"

namespace dynapack {

struct CellOrder {
  std::vector<uint32_t> input_cell;   // coding index -> cell
  std::vector<VertexRecord> records;  // per coding index
};

// triangle_cell: per input triangle, its cell.
Result<CellOrder> BuildCellOrder(const Connectivity& connectivity,
                                 const std::vector<uint64_t>& triangle_cell, uint64_t num_cells);

// Per triangle, its cell, from the cells the triangles were made of
// (cell_structure.h's numbering).
std::vector<uint64_t> TriangleCells(const Cells& cells);

}  // namespace dynapack

#endif  // DYNAPACK_CELL_ORDER_H_
