// The cell structure (Core/src/cell_structure.h). Two kinds of input, by
// the first byte's bit 1:
//   0: RestoreCells on a payload against triangles the input gives: an
//      error, or cells whose ids are in range and whose fans and strips
//      are exactly those triangles (FORMAT.md, CELS), and which serialize
//      and restore to themselves;
//   1: cells built from the input: triangulated, serialized and restored,
//      they come back exactly.
// Bit 0 picks the legacy CELL layout of format 2.0 in the first kind.
#include <vector>

#include "cell_structure.h"
#include "fuzz_cells.h"
#include "fuzz_check.h"

namespace dynapack::fuzz {
namespace {

void RestoreGivenPayload(FuzzInput& in, bool legacy) {
  const uint32_t num_points = 1 + uint32_t(in.Byte() | in.Byte() << 8);
  const uint32_t num_triangles = uint32_t(in.Byte() | in.Byte() << 8);
  std::vector<uint32_t> triangles;
  for (uint32_t t = 0; t < num_triangles && in.remaining() >= 6; ++t)
    for (int k = 0; k < 3; ++k) triangles.push_back(ReadPointId(in, num_points));
  const std::vector<uint8_t> payload = in.Rest();
  Result<Cells> restored = RestoreCells(payload.data(), payload.size(), triangles, num_points, legacy);
  if (!restored.ok()) return;
  const Cells& cells = restored.value();
  CheckCells(cells, num_points);
  Result<CellTriangles> fanned = TriangulateCells(cells, num_points);
  FUZZ_CHECK(fanned.ok(), "restored cells do not triangulate: %s", fanned.status().message().c_str());
  FUZZ_CHECK(fanned.value().triangles == triangles, "restored cells fan to other triangles than the file's");
  const std::vector<uint8_t> again = SerializeCells(cells);
  Result<Cells> twice = RestoreCells(again.data(), again.size(), triangles, num_points, false);
  FUZZ_CHECK(twice.ok() && SameCells(twice.value(), cells), "restored cells do not serialize to themselves");
}

void RoundTripGivenCells(FuzzInput& in) {
  const uint32_t num_points = 1 + in.Below(64);
  const Cells cells = ReadCells(in, num_points);
  Result<CellTriangles> fanned = TriangulateCells(cells, num_points);
  FUZZ_CHECK(fanned.ok(), "valid cells refused: %s", fanned.status().message().c_str());
  const std::vector<uint8_t> payload = SerializeCells(cells);
  Result<Cells> restored =
      RestoreCells(payload.data(), payload.size(), fanned.value().triangles, num_points, false);
  FUZZ_CHECK(restored.ok(), "cells not restored: %s", restored.status().message().c_str());
  FUZZ_CHECK(SameCells(restored.value(), cells), "cells come back otherwise");
}

}  // namespace
}  // namespace dynapack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dynapack::fuzz::FuzzInput in(data, size);
  const uint8_t mode = in.Byte();
  if (mode & 2) dynapack::fuzz::RoundTripGivenCells(in);
  else dynapack::fuzz::RestoreGivenPayload(in, mode & 1);
  return 0;
}
