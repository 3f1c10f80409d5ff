// Checks on cells shared by the fuzz targets.
#ifndef DYNAPACK_TESTING_FUZZ_CELLS_H_
#define DYNAPACK_TESTING_FUZZ_CELLS_H_

#include <dynapack/dynapack.h>

#include "fuzz_check.h"
#include "fuzz_input.h"

namespace dynapack::fuzz {

// Offsets from 0, not decreasing, up to the point ids; ids below num_points.
inline void CheckCellArray(const CellArray& cells, uint32_t num_points) {
  if (cells.offsets.empty()) {
    FUZZ_CHECK(cells.connectivity.empty());
    return;
  }
  FUZZ_CHECK(cells.offsets.front() == 0 && cells.offsets.back() == cells.connectivity.size());
  for (size_t c = 0; c + 1 < cells.offsets.size(); ++c) FUZZ_CHECK(cells.offsets[c] <= cells.offsets[c + 1]);
  for (uint32_t id : cells.connectivity) FUZZ_CHECK(id < num_points, "cell point %u of %u", id, num_points);
}

inline void CheckCells(const Cells& cells, uint32_t num_points) {
  for (const CellArray* a : {&cells.verts, &cells.lines, &cells.polys, &cells.strips})
    CheckCellArray(*a, num_points);
}

// Offsets {} and {0} both say "no cells".
inline bool SameCells(const Cells& a, const Cells& b) {
  auto same = [](const CellArray& x, const CellArray& y) {
    return x.num_cells() == y.num_cells() && x.connectivity == y.connectivity &&
           (x.num_cells() == 0 || x.offsets == y.offsets);
  };
  return same(a.verts, b.verts) && same(a.lines, b.lines) && same(a.polys, b.polys) && same(a.strips, b.strips);
}

// A point id of the input, two bytes, below num_points (> 0).
inline uint32_t ReadPointId(FuzzInput& in, uint32_t num_points) {
  return uint32_t(in.Byte() | in.Byte() << 8) % num_points;
}

// Up to 15 cells of up to 7 points each.
inline CellArray ReadCellArray(FuzzInput& in, uint32_t num_points) {
  CellArray cells;
  const uint32_t count = in.Below(16);
  if (count == 0) return cells;
  cells.offsets.push_back(0);
  for (uint32_t c = 0; c < count; ++c) {
    const uint32_t size = in.Below(8);
    for (uint32_t i = 0; i < size; ++i) cells.connectivity.push_back(ReadPointId(in, num_points));
    cells.offsets.push_back(cells.connectivity.size());
  }
  return cells;
}

inline Cells ReadCells(FuzzInput& in, uint32_t num_points) {
  Cells cells;
  for (CellArray* a : {&cells.verts, &cells.lines, &cells.polys, &cells.strips}) *a = ReadCellArray(in, num_points);
  return cells;
}

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_FUZZ_CELLS_H_
