#include "cell_structure.h"

#include <algorithm>
#include <string>

#include "bytes.h"

namespace dynapack {
namespace {

constexpr uint8_t kLegacyCellVersion = 1;

Status CheckArray(const CellArray& cells, uint32_t num_points, const char* kind) {
  auto bad = [&](const std::string& why) {
    return Status(StatusCode::kInvalidArgument, std::string(kind) + " cells: " + why);
  };
  if (cells.offsets.empty()) {
    if (!cells.connectivity.empty()) return bad("point ids without offsets");
    return Status::Ok();
  }
  if (cells.offsets.front() != 0) return bad("offsets must start at 0");
  if (cells.offsets.back() != cells.connectivity.size())
    return bad("the last offset is not the number of point ids");
  for (size_t c = 0; c + 1 < cells.offsets.size(); ++c)
    if (cells.offsets[c + 1] < cells.offsets[c]) return bad("offsets decrease at cell " + std::to_string(c));
  for (size_t i = 0; i < cells.connectivity.size(); ++i)
    if (cells.connectivity[i] >= num_points)
      return bad("point id " + std::to_string(cells.connectivity[i]) + " at " + std::to_string(i) +
                 " is past the " + std::to_string(num_points) + " points");
  return Status::Ok();
}

uint64_t ZigZag(int64_t v) { return (uint64_t(v) << 1) ^ uint64_t(v >> 63); }
int64_t UnZigZag(uint64_t v) { return int64_t(v >> 1) ^ -int64_t(v & 1); }

// A list of cells as they are: count, then per cell its size and ids
// (zigzag deltas from the list's previous id; plain ids in legacy files).
void WriteList(const CellArray& cells, const std::vector<uint64_t>* only, ByteWriter* out) {
  auto one = [&](uint64_t c, int64_t* last) {
    const uint64_t begin = cells.offsets[c], end = cells.offsets[c + 1];
    out->VarU64(end - begin);
    for (uint64_t i = begin; i < end; ++i) {
      out->VarU64(ZigZag(int64_t(cells.connectivity[i]) - *last));
      *last = cells.connectivity[i];
    }
  };
  int64_t last = 0;
  if (only) {
    out->VarU64(only->size());
    for (uint64_t c : *only) one(c, &last);
  } else {
    out->VarU64(cells.num_cells());
    for (uint64_t c = 0; c < cells.num_cells(); ++c) one(c, &last);
  }
}

bool ReadList(ByteReader* in, uint32_t num_points, bool legacy, CellArray* cells) {
  uint64_t count;
  if (!in->VarU64(&count) || count > in->remaining()) return false;  // a cell takes a byte at least
  cells->offsets.assign(1, 0);
  cells->offsets.reserve(count + 1);
  cells->connectivity.clear();
  int64_t last = 0;
  for (uint64_t c = 0; c < count; ++c) {
    uint64_t size;
    if (!in->VarU64(&size) || size > in->remaining()) return false;
    for (uint64_t i = 0; i < size; ++i) {
      uint64_t v;
      if (!in->VarU64(&v)) return false;
      // Wrapping, so a corrupt difference is refused below, not an overflow.
      const int64_t id = legacy ? int64_t(v) : int64_t(uint64_t(last) + uint64_t(UnZigZag(v)));
      if (id < 0 || id >= int64_t(num_points)) return false;
      cells->connectivity.push_back(uint32_t(id));
      last = id;
    }
    cells->offsets.push_back(cells->connectivity.size());
  }
  if (count == 0) cells->offsets.clear();
  return true;
}

void AddCell(CellArray* cells, const uint32_t* ids, uint64_t size) {
  if (cells->offsets.empty()) cells->offsets.push_back(0);
  cells->connectivity.insert(cells->connectivity.end(), ids, ids + size);
  cells->offsets.push_back(cells->connectivity.size());
}

// Triangle i of a strip: strips alternate their orientation.
void StripTriangle(const uint32_t* ids, uint64_t i, uint32_t out[3]) {
  const bool even = i % 2 == 0;
  out[0] = ids[even ? i : i + 1];
  out[1] = ids[even ? i + 1 : i];
  out[2] = ids[i + 2];
}

uint64_t StripTriangles(const CellArray& strips) {
  uint64_t n = 0;
  for (uint64_t c = 0; c < strips.num_cells(); ++c) {
    const uint64_t size = strips.offsets[c + 1] - strips.offsets[c];
    n += size > 2 ? size - 2 : 0;
  }
  return n;
}

}  // namespace

Result<CellTriangles> TriangulateCells(const Cells& cells, uint32_t num_points) {
  Status s;
  if (!(s = CheckArray(cells.verts, num_points, "vertex")).ok() ||
      !(s = CheckArray(cells.lines, num_points, "line")).ok() ||
      !(s = CheckArray(cells.polys, num_points, "polygon")).ok() ||
      !(s = CheckArray(cells.strips, num_points, "strip")).ok())
    return s;
  CellTriangles out;
  // Sized once: a polygon of s points gives s - 2 triangles, a strip too.
  uint64_t triangles = 0;
  for (const CellArray* a : {&cells.polys, &cells.strips})
    for (uint64_t c = 0; c < a->num_cells(); ++c) {
      const uint64_t size = a->offsets[c + 1] - a->offsets[c];
      triangles += size > 2 ? size - 2 : 0;
    }
  out.triangles.reserve(3 * triangles);
  out.triangle_cell.reserve(triangles);
  uint64_t cell = cells.verts.num_cells() + cells.lines.num_cells();
  const CellArray& polys = cells.polys;
  for (uint64_t c = 0; c < polys.num_cells(); ++c, ++cell) {
    const uint32_t* ids = polys.connectivity.data() + polys.offsets[c];
    const uint64_t size = polys.offsets[c + 1] - polys.offsets[c];
    for (uint64_t i = 1; i + 1 < size; ++i) {
      out.triangles.insert(out.triangles.end(), {ids[0], ids[i], ids[i + 1]});
      out.triangle_cell.push_back(cell);
    }
  }
  const CellArray& strips = cells.strips;
  for (uint64_t c = 0; c < strips.num_cells(); ++c, ++cell) {
    const uint32_t* ids = strips.connectivity.data() + strips.offsets[c];
    const uint64_t size = strips.offsets[c + 1] - strips.offsets[c];
    for (uint64_t i = 0; i + 2 < size; ++i) {
      uint32_t t[3];
      StripTriangle(ids, i, t);
      out.triangles.insert(out.triangles.end(), t, t + 3);
      out.triangle_cell.push_back(cell);
    }
  }
  return out;
}

std::vector<uint8_t> SerializeCells(const Cells& cells) {
  std::vector<uint8_t> payload;
  ByteWriter out(&payload);
  // Polygon sizes as runs (size, count); polygons of fewer than three
  // points have no triangles and are listed after the runs.
  std::vector<std::pair<uint64_t, uint64_t>> runs;
  std::vector<uint64_t> small;
  const CellArray& polys = cells.polys;
  for (uint64_t c = 0; c < polys.num_cells(); ++c) {
    const uint64_t size = polys.offsets[c + 1] - polys.offsets[c];
    if (!runs.empty() && runs.back().first == size) ++runs.back().second;
    else runs.emplace_back(size, 1);
    if (size < 3) small.push_back(c);
  }
  out.VarU64(runs.size());
  for (const auto& [size, count] : runs) {
    out.VarU64(size);
    out.VarU64(count);
  }
  WriteList(polys, &small, &out);
  WriteList(cells.verts, nullptr, &out);
  WriteList(cells.lines, nullptr, &out);
  WriteList(cells.strips, nullptr, &out);
  return payload;
}

Result<Cells> RestoreCells(const uint8_t* data, size_t size, const std::vector<uint32_t>& triangles,
                           uint32_t num_points, bool legacy) {
  auto corrupt = [](const char* why) { return Status(StatusCode::kCorruptData, std::string("cells: ") + why); };
  ByteReader in(data, size);
  if (legacy) {
    uint8_t version;
    if (!in.U8(&version) || version != kLegacyCellVersion) return corrupt("unsupported cell chunk version");
  }
  uint64_t num_runs;
  if (!in.VarU64(&num_runs) || num_runs > in.remaining() / 2) return corrupt("truncated polygon sizes");
  std::vector<std::pair<uint64_t, uint64_t>> runs(num_runs);
  for (auto& run : runs)
    if (!in.VarU64(&run.first) || !in.VarU64(&run.second)) return corrupt("truncated polygon sizes");
  Cells out;
  CellArray small;
  if (!ReadList(&in, num_points, legacy, &small) || !ReadList(&in, num_points, legacy, &out.verts) ||
      !ReadList(&in, num_points, legacy, &out.lines) || !ReadList(&in, num_points, legacy, &out.strips))
    return corrupt("truncated or damaged cell lists");
  if (!legacy && in.remaining() != 0) return corrupt("bytes after the cell lists");

  // Polygons of three or more points come back from their fans.
  // The runs' sizes first, bounded by the triangles and small polygons
  // present: the polygon lists are then allocated once, to their size.
  const uint64_t num_triangles = triangles.size() / 3;
  uint64_t fan_triangles = 0, smalls = 0, polygons = 0, points = 0;
  for (const auto& [poly_size, count] : runs) {
    if (poly_size >= 3 && (poly_size - 2 > num_triangles || count > (num_triangles - fan_triangles) / (poly_size - 2)))
      return corrupt("more polygons than the file has triangles");
    if (poly_size < 3 && count > small.num_cells() - smalls) return corrupt("more small polygons than listed");
    (poly_size >= 3 ? fan_triangles : smalls) += poly_size >= 3 ? count * (poly_size - 2) : count;
    polygons += count;
    points += count * poly_size;
  }
  if (polygons) {
    out.polys.offsets.reserve(polygons + 1);
    out.polys.connectivity.reserve(points);
  }
  uint64_t triangle = 0, next_small = 0;
  for (const auto& [poly_size, count] : runs) {
    for (uint64_t c = 0; c < count; ++c) {
      if (poly_size < 3) {
        const uint64_t begin = small.offsets[next_small], end = small.offsets[next_small + 1];
        if (end - begin != poly_size) return corrupt("small polygon of the wrong size");
        AddCell(&out.polys, small.connectivity.data() + begin, end - begin);
        ++next_small;
        continue;
      }
      const uint32_t* fan = &triangles[3 * triangle];
      // Each triangle from the polygon's first point, on from the one before.
      for (uint64_t i = 1; i + 2 < poly_size; ++i)
        if (fan[3 * i] != fan[0] || fan[3 * i + 1] != fan[3 * i - 1])
          return corrupt("a polygon's triangles are not its fan");
      if (out.polys.offsets.empty()) out.polys.offsets.push_back(0);
      out.polys.connectivity.push_back(fan[0]);
      out.polys.connectivity.push_back(fan[1]);
      for (uint64_t i = 0; i + 2 < poly_size; ++i) out.polys.connectivity.push_back(fan[3 * i + 2]);
      out.polys.offsets.push_back(out.polys.connectivity.size());
      triangle += poly_size - 2;
    }
  }
  if (next_small != small.num_cells()) return corrupt("small polygons left over");
  if (triangle + StripTriangles(out.strips) != num_triangles)
    return corrupt("the cells do not match the file's triangles");
  // The strips' triangles come after the fans, in order.
  const CellArray& strips = out.strips;
  for (uint64_t c = 0; c < strips.num_cells(); ++c) {
    const uint32_t* ids = strips.connectivity.data() + strips.offsets[c];
    for (uint64_t i = 0; i + 2 < strips.offsets[c + 1] - strips.offsets[c]; ++i, ++triangle) {
      uint32_t t[3];
      StripTriangle(ids, i, t);
      if (!std::equal(t, t + 3, &triangles[3 * triangle])) return corrupt("a strip's triangles are not the file's");
    }
  }
  return out;
}

Cells CellsOfTriangles(const std::vector<uint32_t>& triangles) {
  Cells cells;
  const size_t n = triangles.size() / 3;
  cells.polys.connectivity = triangles;
  cells.polys.offsets.resize(n ? n + 1 : 0);
  for (size_t t = 0; t < cells.polys.offsets.size(); ++t) cells.polys.offsets[t] = 3 * t;
  return cells;
}

}  // namespace dynapack
