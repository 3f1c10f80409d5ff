#include "partition.h"

#include <algorithm>
#include <numeric>
#include <string>

#include "format.h"

namespace dynapack {

CellSequence::CellSequence(const Cells& cells)
    : kinds_{&cells.verts, &cells.lines, &cells.polys, &cells.strips} {
  for (int k = 0; k < 4; ++k) starts_[k + 1] = starts_[k] + kinds_[k]->num_cells();
}

std::array<uint64_t, 4> CellSequence::counts() const {
  return {starts_[1] - starts_[0], starts_[2] - starts_[1], starts_[3] - starts_[2], starts_[4] - starts_[3]};
}

int CellSequence::Kind(uint64_t c) const {
  int k = 0;
  while (c >= starts_[k + 1]) ++k;
  return k;
}

const uint32_t* CellSequence::Points(uint64_t c, uint32_t* count) const {
  const int k = Kind(c);
  const CellArray& a = *kinds_[k];
  const uint64_t i = c - starts_[k];
  *count = uint32_t(a.offsets[i + 1] - a.offsets[i]);
  return a.connectivity.data() + a.offsets[i];
}

namespace {

// Cells around each point (CSR), the graph the bisection walks.
struct PointCells {
  std::vector<uint32_t> start;  // num_points + 1
  std::vector<uint32_t> cells;
};

PointCells CellsAroundPoints(const CellSequence& sequence, uint32_t num_points) {
  PointCells pc;
  pc.start.assign(size_t(num_points) + 1, 0);
  uint32_t n;
  for (uint64_t c = 0; c < sequence.size(); ++c) {
    const uint32_t* p = sequence.Points(c, &n);
    for (uint32_t i = 0; i < n; ++i) ++pc.start[p[i] + 1];
  }
  for (size_t i = 1; i < pc.start.size(); ++i) pc.start[i] += pc.start[i - 1];
  pc.cells.resize(pc.start.back());
  std::vector<uint32_t> fill(pc.start.begin(), pc.start.end() - 1);
  for (uint64_t c = 0; c < sequence.size(); ++c) {
    const uint32_t* p = sequence.Points(c, &n);
    for (uint32_t i = 0; i < n; ++i) pc.cells[fill[p[i]]++] = uint32_t(c);
  }
  return pc;
}

class Bisection {
 public:
  Bisection(const CellSequence& sequence, const PointCells& around)
      : sequence_(sequence), around_(around), part_(sequence.size(), 0), seen_(sequence.size(), 0) {}

  // Splits cells[begin, end) (all of part `part`) into `pieces` parts
  // numbered from `first`; cells are reordered so each part is contiguous.
  void Split(std::vector<uint32_t>* cells, size_t begin, size_t end, uint32_t pieces, uint32_t first) {
    for (size_t i = begin; i < end; ++i) part_[(*cells)[i]] = first;
    if (pieces <= 1) return;
    std::vector<size_t> component_ends;
    // From a far cell: the cells the walk meets first and last are far
    // apart, so a cut of the walk's order is a short border.
    const uint32_t far = Walk(*cells, begin, end, first, (*cells)[begin], nullptr).back();
    std::vector<uint32_t> order = Walk(*cells, begin, end, first, far, &component_ends);
    const uint32_t low = pieces / 2;
    const size_t size = end - begin;
    size_t cut = size_t(uint64_t(size) * low / pieces);
    // A component border within a tenth of the size from the ideal cut keeps
    // the components whole.
    size_t best = cut, best_distance = size / 10 + 1;
    for (size_t e : component_ends)
      if (e > 0 && e < size) {
        const size_t d = e > cut ? e - cut : cut - e;
        if (d < best_distance) best_distance = d, best = e;
      }
    cut = std::clamp<size_t>(best, low, size - (pieces - low));
    std::copy(order.begin(), order.end(), cells->begin() + begin);
    // Both halves labelled before either is split: a walk stays in its own.
    for (size_t i = begin + cut; i < end; ++i) part_[(*cells)[i]] = first + low;
    Split(cells, begin, begin + cut, low, first);
    Split(cells, begin + cut, end, pieces - low, first + low);
  }

 private:
  // Breadth-first order of the part's cells from `start`; when a component
  // is done it goes on from the next unvisited cell in the part's order.
  std::vector<uint32_t> Walk(const std::vector<uint32_t>& cells, size_t begin, size_t end, uint32_t part,
                             uint32_t start, std::vector<size_t>* component_ends) {
    ++stamp_;
    std::vector<uint32_t> order;
    order.reserve(end - begin);
    size_t next_seed = begin;
    auto visit = [&](uint32_t c) {
      seen_[c] = stamp_;
      order.push_back(c);
    };
    visit(start);
    for (size_t head = 0; order.size() < end - begin; ++head) {
      if (head == order.size()) {  // a component ends
        if (component_ends) component_ends->push_back(order.size());
        while (seen_[cells[next_seed]] == stamp_) ++next_seed;
        visit(cells[next_seed]);
      }
      uint32_t n;
      const uint32_t* p = sequence_.Points(order[head], &n);
      for (uint32_t i = 0; i < n; ++i)
        for (uint32_t j = around_.start[p[i]]; j < around_.start[p[i] + 1]; ++j) {
          const uint32_t c = around_.cells[j];
          if (seen_[c] != stamp_ && part_[c] == part) visit(c);
        }
    }
    return order;
  }

  const CellSequence& sequence_;
  const PointCells& around_;
 public:
  std::vector<uint32_t> TakeParts() { return std::move(part_); }

 private:
  std::vector<uint32_t> part_;
  std::vector<uint32_t> seen_;
  uint32_t stamp_ = 0;
};

}  // namespace

Result<std::vector<PieceLayout>> PartitionCells(const Cells& cells, uint32_t num_points, uint32_t pieces) {
  const CellSequence sequence(cells);
  if (pieces < 1 || pieces > kMaxPieces)
    return Status(StatusCode::kInvalidArgument, "pieces must be 1.." + std::to_string(kMaxPieces));
  uint64_t ids = 0;
  for (const CellArray* a : {&cells.verts, &cells.lines, &cells.polys, &cells.strips}) ids += a->connectivity.size();
  if (sequence.size() >= (uint64_t(1) << 32) || ids >= (uint64_t(1) << 32))
    return Status(StatusCode::kInvalidArgument, "too many cells to split into pieces");
  if (pieces > sequence.size())
    return Status(StatusCode::kInvalidArgument, std::to_string(pieces) + " pieces asked of a mesh of " +
                                                    std::to_string(sequence.size()) + " cells (at most one a cell)");
  std::vector<uint32_t> piece_of;
  {
    std::vector<uint32_t> order(sequence.size());
    std::iota(order.begin(), order.end(), uint32_t(0));
    const PointCells around = CellsAroundPoints(sequence, num_points);
    Bisection bisection(sequence, around);
    bisection.Split(&order, 0, order.size(), pieces, 0);
    piece_of = bisection.TakeParts();
  }
  std::vector<PieceLayout> layouts(pieces);
  for (uint64_t c = 0; c < sequence.size(); ++c) layouts[piece_of[c]].cells.push_back(c);
  // A piece's points: those its cells use, ascending.
  std::vector<uint32_t> mark(num_points, ~0u);
  uint32_t n;
  for (uint32_t k = 0; k < pieces; ++k) {
    std::vector<uint32_t>& points = layouts[k].points;
    for (uint64_t c : layouts[k].cells) {
      const uint32_t* p = sequence.Points(c, &n);
      for (uint32_t i = 0; i < n; ++i)
        if (mark[p[i]] != k) mark[p[i]] = k, points.push_back(p[i]);
    }
  }
  for (uint32_t v = 0; v < num_points; ++v)
    if (mark[v] == ~0u) layouts[0].points.push_back(v);
  for (PieceLayout& layout : layouts) std::sort(layout.points.begin(), layout.points.end());
  return layouts;
}

PolyMesh ExtractPiece(const Cells& cells, const PieceLayout& layout) {
  const CellSequence sequence(cells);
  PolyMesh piece;
  piece.num_points = uint32_t(layout.points.size());
  CellArray* kinds[4] = {&piece.cells.verts, &piece.cells.lines, &piece.cells.polys, &piece.cells.strips};
  for (CellArray* a : kinds) a->offsets.push_back(0);
  uint32_t n;
  for (uint64_t c : layout.cells) {
    CellArray& a = *kinds[sequence.Kind(c)];
    const uint32_t* p = sequence.Points(c, &n);
    // The points ascend: a point's local number is its rank among them.
    for (uint32_t i = 0; i < n; ++i)
      a.connectivity.push_back(uint32_t(std::lower_bound(layout.points.begin(), layout.points.end(), p[i]) -
                                        layout.points.begin()));
    a.offsets.push_back(a.connectivity.size());
  }
  for (CellArray* a : kinds)
    if (a->offsets.size() == 1) a->offsets.clear();
  return piece;
}

Status CheckPieceLayouts(const std::vector<PieceLayout>& pieces, uint32_t num_points, uint64_t num_cells) {
  if (pieces.empty() || pieces.size() > kMaxPieces)
    return Status(StatusCode::kInvalidArgument, "pieces must be 1.." + std::to_string(kMaxPieces));
  std::vector<bool> point_seen(num_points, false), cell_seen(num_cells, false);
  for (size_t k = 0; k < pieces.size(); ++k) {
    const std::string at = "piece " + std::to_string(k) + ": ";
    for (size_t i = 0; i < pieces[k].points.size(); ++i) {
      const uint32_t v = pieces[k].points[i];
      if (v >= num_points || (i && v <= pieces[k].points[i - 1]))
        return Status(StatusCode::kInvalidArgument, at + "point numbers must ascend below " + std::to_string(num_points));
      point_seen[v] = true;
    }
    for (size_t i = 0; i < pieces[k].cells.size(); ++i) {
      const uint64_t c = pieces[k].cells[i];
      if (c >= num_cells || (i && c <= pieces[k].cells[i - 1]))
        return Status(StatusCode::kInvalidArgument, at + "cell numbers must ascend below " + std::to_string(num_cells));
      if (cell_seen[c]) return Status(StatusCode::kInvalidArgument, at + "cell " + std::to_string(c) + " is in two pieces");
      cell_seen[c] = true;
    }
  }
  for (uint32_t v = 0; v < num_points; ++v)
    if (!point_seen[v]) return Status(StatusCode::kInvalidArgument, "point " + std::to_string(v) + " is in no piece");
  for (uint64_t c = 0; c < num_cells; ++c)
    if (!cell_seen[c]) return Status(StatusCode::kInvalidArgument, "cell " + std::to_string(c) + " is in no piece");
  return Status::Ok();
}

}  // namespace dynapack
