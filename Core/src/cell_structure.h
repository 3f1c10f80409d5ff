// Cells of every kind around the codec's triangles: polygons are fanned and
// strips split into the triangles Edgebreaker codes, and the CELS chunk
// holds what gives every cell back exactly (polygon sizes, the cells that
// have no triangles, the strips). docs/FORMAT.md specifies the payload.
#ifndef DYNAPACK_CELL_STRUCTURE_H_
#define DYNAPACK_CELL_STRUCTURE_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <vector>

namespace dynapack {

struct CellTriangles {
  std::vector<uint32_t> triangles;      // polygons fanned, then strips split
  std::vector<uint64_t> triangle_cell;  // per triangle: its cell (verts, lines, polys, strips order)
};

// Checks the cells against the point count and builds the triangles.
Result<CellTriangles> TriangulateCells(const Cells& cells, uint32_t num_points);

// The CELS payload of `cells`.
std::vector<uint8_t> SerializeCells(const Cells& cells);

// The inverse of SerializeCells given the decoded triangles. `legacy` reads
// the CELL chunk of format 2.0's VTK writer (a version byte, plain ids).
Result<Cells> RestoreCells(const uint8_t* data, size_t size, const std::vector<uint32_t>& triangles,
                           uint32_t num_points, bool legacy);

// The cells of a plain triangle list.
Cells CellsOfTriangles(const std::vector<uint32_t>& triangles);

}  // namespace dynapack

#endif  // DYNAPACK_CELL_STRUCTURE_H_
