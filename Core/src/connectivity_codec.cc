#include "connectivity_codec.h"

#include <algorithm>
#include <array>

#include "bytes.h"
#include "corner_table.h"
#include "edgebreaker.h"
#include "range_coder.h"
#include "release.h"
#include "residual_coder.h"
#include "symbol_bounds.h"

namespace dynapack {
namespace {

// The adaptive models of the CONN chunk, one per kind of value.
struct ConnectivityModels {
  AdaptiveModel<kNumClersSymbols> clers[kNumClersSymbols];  // by previous symbol
  ClassModel s_node, vertex_delta, face_delta, count;
  AdaptiveModel<2> dummy;
  AdaptiveModel<3> rotation;
  AdaptiveModel<2> next_vertex;  // input-order layout: the vertex is the next number
  // Adjacent-faces layout: the rank of a triangle among the faces around
  // the ones before it (by whether the last one escaped), in two levels of
  // 15 ranks, then the escape.
  AdaptiveModel<16> face_rank[2], face_rank_more;
  // Cursor numbers (2.3): which run a new vertex continues (by the run the
  // vertex before chose), whether it is that run's next number (by run),
  // and the jump to a new run.
  AdaptiveModel<5> cursor[5];
  AdaptiveModel<2> cursor_next[4];
  ClassModel new_run;
  // Order contexts (2.4): the ranks by the two ranks before (their
  // RankState), an escape's place in the rings around the recent faces,
  // and the rotation by the one before and the corners not yet numbered.
  AdaptiveModel<16> face_rank_after[17 * 17], face_rank_more_after[17];
  ClassModel ring;
  AdaptiveModel<3> rotation_after[9];
};
constexpr int kRanksPerLevel = 15;
constexpr int kFaceEscape = 2 * kRanksPerLevel;  // also the most candidates
constexpr int kFacesLookedBack = 4;

// Order contexts (2.4). Input orders repeat a pattern (the children of a
// subdivided triangle, the two halves of a split quad, a row of a grid),
// so the rank that follows two given ranks is much likelier than the rest.
constexpr int kRankStates = 17;  // ranks 0..14, a second-level rank, an escape
int RankState(int rank) { return rank < kRanksPerLevel ? rank : rank < kFaceEscape ? kRanksPerLevel : 16; }

// The rank's models: by the two rank states before with order contexts,
// else (2.1) by whether the one before escaped.
struct RankContext {
  bool on = false;
  int before = kRankStates - 1, before_that = kRankStates - 1;  // escapes
  AdaptiveModel<16>& First(ConnectivityModels& m) const {
    return on ? m.face_rank_after[before * kRankStates + before_that] : m.face_rank[before == kRankStates - 1];
  }
  AdaptiveModel<16>& More(ConnectivityModels& m) const { return on ? m.face_rank_more_after[before] : m.face_rank_more; }
  void Push(int rank) { before_that = before, before = RankState(rank); }
};

// The rotation's model: by the rotation before and by how many of the
// triangle's corners have no number yet (which is what RankCorners orders
// by), with order contexts; else the one model.
struct RotationContext {
  bool on = false;
  int before = 0;
  AdaptiveModel<3>& Model(ConnectivityModels& m, int unnumbered) const {
    return on ? m.rotation_after[before * 3 + std::min(unnumbered, 2)] : m.rotation;
  }
};

constexpr uint32_t kUnnumbered = 0xfffffffeu;  // not kDummyVertex

// a + b wrapping around: a corrupt difference gives a number the range
// checks refuse, never a signed overflow.
int64_t WrappingAdd(int64_t a, int64_t b) { return int64_t(uint64_t(a) + uint64_t(b)); }

// Cursor numbers (format 2.3): meshes are often numbered in several
// interleaved runs (a mesher's corner, edge and face nodes; the levels of a
// recursive subdivision), so the number of each newly met vertex is coded
// from the last number of one of the kCursors runs met most recently (the
// run chosen, then whether the number is its next, else the difference), or
// as the start of a new run (symbol kNewRun). Both sides keep the runs the
// same way.
constexpr int kCursors = 4;
constexpr int kNewRun = kCursors;
// A difference larger than this from every run starts a new one.
constexpr int64_t kRunReach = 64;

struct NumberRuns {
  std::array<int64_t, kCursors> last{};  // most recent first
  int count = 0;
  int previous = kNewRun;  // the symbol before, the context of the next

  // The run number `number` continues best (or kNewRun), as the encoder
  // chooses: the smallest difference, the most recent run on a tie.
  int Choose(int64_t number) const {
    int best = kNewRun;
    uint64_t best_distance = uint64_t(kRunReach) + 1;
    for (int i = 0; i < count; ++i) {
      const int64_t d = number - last[i] - 1;
      const uint64_t distance = d < 0 ? uint64_t(-d) : uint64_t(d);
      if (distance < best_distance) best = i, best_distance = distance;
    }
    return best;
  }
  // The number a new run starts from (its difference is coded from this).
  int64_t NewRunBase() const { return count ? last[0] : -1; }
  // Run `run` (or a new one) got `number`: it moves to the front.
  void Use(int run, int64_t number) {
    int from = run;
    if (run == kNewRun) {
      from = std::min(count, kCursors - 1);
      count = std::min(count + 1, kCursors);
    }
    for (int k = from; k > 0; --k) last[k] = last[k - 1];
    last[0] = number;
    previous = run;
  }
};

void EncodeNumber(RangeEncoder& rc, BitWriter& bits, ConnectivityModels& models, NumberRuns& runs, int64_t number) {
  const int run = runs.Choose(number);
  rc.Encode(models.cursor[runs.previous], run);
  if (run == kNewRun) {
    EncodeSigned(rc, bits, models.new_run, number - runs.NewRunBase() - 1);
  } else {
    const int64_t d = number - runs.last[run] - 1;
    rc.Encode(models.cursor_next[run], d == 0);
    if (d != 0) EncodeSigned(rc, bits, models.vertex_delta, d);
  }
  runs.Use(run, number);
}

}  // namespace

namespace {

// The input triangle and entry corner of walk face j; invalid for dummies.
FaceIndex InputFace(const ManifoldMesh& manifold, const Walk& walk, size_t j) {
  return manifold.input_face[CornerTable::Face(walk.entry_corner[j]).value];
}

// Input-order layout, shared by both sides: the walk corner (0 tip, 1 b,
// 2 a) that is the input's first corner, given as its rank among the three
// corners ordered by input vertex (numbered ones first, by number; then the
// others in walk order). Meshes whose triangles start at their lowest vertex
// make this nearly free.
void RankCorners(const std::vector<uint32_t>& numbering, const uint32_t corner[3], int ranked[3]) {
  auto key = [&](int k) {
    const uint32_t n = numbering[corner[k]];
    return n == kUnnumbered ? (uint64_t(1) << 32) + uint64_t(k) : uint64_t(n);
  };
  ranked[0] = 0, ranked[1] = 1, ranked[2] = 2;
  std::sort(ranked, ranked + 3, [&](int x, int y) { return key(x) < key(y); });
}

// Real walk faces around each walk vertex, in walk order (compressed rows).
struct FaceIncidence {
  std::vector<uint32_t> start, faces;
  FaceIncidence(const Walk& walk, const std::vector<bool>& real) : start(walk.num_vertices + 1, 0) {
    for (size_t j = 0; j < walk.faces.size(); ++j)
      if (real[j])
        for (uint32_t v : {walk.faces[j].tip, walk.faces[j].b, walk.faces[j].a}) ++start[v + 1];
    for (size_t v = 0; v < walk.num_vertices; ++v) start[v + 1] += start[v];
    faces.resize(start.back());
    std::vector<uint32_t> fill(start.begin(), start.end() - 1);
    for (size_t j = 0; j < walk.faces.size(); ++j)
      if (real[j])
        for (uint32_t v : {walk.faces[j].tip, walk.faces[j].b, walk.faces[j].a}) faces[fill[v]++] = uint32_t(j);
  }
  uint32_t count(uint32_t v) const { return start[v + 1] - start[v]; }
  // The faces with both corners of edge u-v, in walk order, are the same
  // around either corner: the one with fewer faces (its list is scanned),
  // and the other in *other.
  uint32_t Shorter(uint32_t u, uint32_t v, uint32_t* other) const {
    const bool u_first = count(u) <= count(v);
    *other = u_first ? v : u;
    return u_first ? u : v;
  }
};

bool HasCorner(const WalkedFace& f, uint32_t v) { return f.tip == v || f.b == v || f.a == v; }

// A mark per walk face that a new round clears at once (a counter bumped,
// the marks refilled only when it wraps).
class FaceStamps {
 public:
  void NewRound(size_t num_faces) {
    if (stamp_.empty()) stamp_.assign(num_faces, 0);
    if (++current_ == 0) std::fill(stamp_.begin(), stamp_.end(), 0), current_ = 1;
  }
  void Mark(uint32_t j) { stamp_[j] = current_; }
  bool Marked(uint32_t j) const { return stamp_[j] == current_; }

 private:
  std::vector<uint32_t> stamp_;
  uint32_t current_ = 0;
};

// The unplaced faces around each walk vertex, in walk order. Placed ones
// are skipped in amortized constant time (each entry points at the next
// that may be unplaced, path-halved), so a vertex with thousands of faces
// (a fan's hub) costs its unplaced faces at each triangle, not all of them:
// the scans below would otherwise be quadratic in its faces. Which faces
// they give is unchanged.
class UnplacedAround {
 public:
  UnplacedAround(const FaceIncidence& around, size_t num_faces)
      : around_(around), next_(around.faces.size() + 1), entries_(3 * num_faces, 0) {
    for (size_t p = 0; p < next_.size(); ++p) next_[p] = uint32_t(p);
    std::vector<uint8_t> seen(num_faces, 0);
    for (size_t p = 0; p < around.faces.size(); ++p) {
      const uint32_t j = around.faces[p];
      entries_[3 * size_t(j) + seen[j]++] = uint32_t(p);  // a real face is listed three times
    }
  }
  void Place(uint32_t j) {
    for (int c = 0; c < 3; ++c) {
      const uint32_t p = entries_[3 * size_t(j) + c];
      next_[p] = p + 1;
    }
  }
  // Calls visit(face) for the unplaced faces around v, in order, while it
  // returns true.
  template <class Visit>
  void ForEach(uint32_t v, Visit visit) {
    const uint32_t end = around_.start[v + 1];
    for (uint32_t p = Next(around_.start[v]); p < end; p = Next(p + 1))
      if (!visit(around_.faces[p])) return;
  }

 private:
  uint32_t Next(uint32_t p) {
    while (next_[p] != p) {
      next_[p] = next_[next_[p]];
      p = next_[p];
    }
    return p;
  }
  const FaceIncidence& around_;
  std::vector<uint32_t> next_, entries_;
};

// The faces a triangle is looked for among, given the walk faces of the
// triangles before it in the input (`recent`, newest first), in rank order:
// for each of them in turn, the unplaced real faces sharing an edge with it
// (edges tip-b, b-a, a-tip), then those sharing a vertex (tip, b, a), each
// group in walk order. At most kFaceEscape of them. A mark per face tells
// the candidates, so that adding one and asking whether a face is one cost
// the same whatever the count.
class Candidates {
 public:
  const std::vector<uint32_t>& faces() const { return faces_; }
  bool Has(uint32_t j) const { return listed_.Marked(j); }

  // (UnplacedAround gives unplaced faces only.) With `wanted` below
  // kFaceEscape the list stops after that many: the first ones are the same,
  // and a decoder that knows a triangle's rank needs no more (the others
  // cost most of the search).
  void Find(const Walk& walk, const FaceIncidence& around, UnplacedAround& unplaced,
            const std::vector<uint32_t>& recent, size_t wanted = kFaceEscape) {
    listed_.NewRound(walk.faces.size());
    faces_.clear();
    auto add = [&](uint32_t j) {
      if (faces_.size() < wanted && !listed_.Marked(j)) listed_.Mark(j), faces_.push_back(j);
    };
    // Once full, nothing more is added: the scan stops.
    auto full = [&] { return faces_.size() == wanted; };
    for (uint32_t prev : recent) {
      if (full()) return;
      const WalkedFace& p = walk.faces[prev];
      const uint32_t corner[3] = {p.tip, p.b, p.a};
      for (int e = 0; e < 3; ++e) {
        uint32_t other;
        const uint32_t scanned = around.Shorter(corner[e], corner[(e + 1) % 3], &other);
        unplaced.ForEach(scanned, [&](uint32_t g) {
          if (HasCorner(walk.faces[g], other)) add(g);
          return !full();
        });
      }
      for (uint32_t u : corner)
        unplaced.ForEach(u, [&](uint32_t g) {
          add(g);
          return !full();
        });
    }
  }

 private:
  std::vector<uint32_t> faces_;
  FaceStamps listed_;
};

// An escaped triangle (not among the candidates) is looked for in rings
// around the recent faces: breadth first over the faces across each face's
// edges, from the newest. Its place among the unplaced faces met that are
// not candidates is coded, or 0 when the search gave up. The search looks
// across at most `reach` edges; reach halves after a miss and doubles
// after a find, and all searches of a chunk look across at most
// kRingLooksPerFace edges a face, the same on both sides, so that orders
// with no locality stay fast.
constexpr uint32_t kMinRingReach = 64, kMaxRingReach = 1 << 14;
constexpr uint64_t kRingLooksPerFace = 256;
constexpr uint32_t kNoFace = 0xffffffffu;

class RingSearch {
 public:
  explicit RingSearch(size_t faces) : budget_(kRingLooksPerFace * faces) {}
  // Visits unplaced non-candidate faces in ring order until `stop` says so;
  // true when it did.
  template <class Stop>
  bool Walk(const Walk& walk, const FaceIncidence& around, const std::vector<bool>& placed,
            const std::vector<uint32_t>& recent, const Candidates& candidates, Stop stop);
  void Found(bool found) { reach_ = found ? std::min(kMaxRingReach, 2 * reach_) : std::max(kMinRingReach, reach_ / 2); }

 private:
  // Per real face and edge (tip-b, b-a, a-tip), the first other real face
  // around the edge's first corner that has its second, or kNoFace. Made
  // at the first search: orders without escapes never pay for it.
  void FindAcross(const dynapack::Walk& walk, const FaceIncidence& around);

  std::vector<uint32_t> across_, queue_;
  FaceStamps met_;
  uint32_t reach_ = kMaxRingReach;
  uint64_t budget_;
};

void RingSearch::FindAcross(const dynapack::Walk& walk, const FaceIncidence& around) {
  across_.assign(3 * walk.faces.size(), kNoFace);
  // The faces around a walk vertex are the real ones: only they are listed.
  std::vector<bool> listed(walk.faces.size(), false);
  for (uint32_t j : around.faces) listed[j] = true;
  for (uint32_t j = 0; j < walk.faces.size(); ++j) {
    if (!listed[j]) continue;
    const WalkedFace& f = walk.faces[j];
    const uint32_t corner[3] = {f.tip, f.b, f.a};
    for (int e = 0; e < 3; ++e) {
      uint32_t other;
      const uint32_t scanned = around.Shorter(corner[e], corner[(e + 1) % 3], &other);
      for (uint32_t k = around.start[scanned]; k < around.start[scanned + 1]; ++k) {
        const uint32_t g = around.faces[k];
        if (g != j && HasCorner(walk.faces[g], other)) {
          across_[3 * j + e] = g;
          break;
        }
      }
    }
  }
}

template <class Stop>
bool RingSearch::Walk(const dynapack::Walk& walk, const FaceIncidence& around, const std::vector<bool>& placed,
                      const std::vector<uint32_t>& recent, const Candidates& candidates, Stop stop) {
  if (across_.empty()) FindAcross(walk, around);
  met_.NewRound(walk.faces.size());
  queue_.clear();
  for (uint32_t j : recent) met_.Mark(j), queue_.push_back(j);
  const uint64_t limit = std::min<uint64_t>(reach_, budget_);
  uint64_t looked = 0;
  bool found = false;
  for (size_t head = 0; head < queue_.size() && !found && looked < limit; ++head) {
    const uint32_t f = queue_[head];
    for (int e = 0; e < 3 && !found && looked < limit; ++e) {
      ++looked;
      const uint32_t g = across_[3 * f + e];
      if (g == kNoFace || met_.Marked(g)) continue;
      met_.Mark(g);
      queue_.push_back(g);
      found = !placed[g] && !candidates.Has(g) && stop(g);
    }
  }
  budget_ -= looked;
  return found;
}

// How many of a triangle's corners have no number yet.
int Unnumbered(const std::vector<uint32_t>& numbering, const uint32_t corner[3]) {
  return (numbering[corner[0]] == kUnnumbered) + (numbering[corner[1]] == kUnnumbered) +
         (numbering[corner[2]] == kUnnumbered);
}

// The walk faces of the last kFacesLookedBack triangles, newest first.
void Remember(std::vector<uint32_t>* recent, uint32_t j) {
  recent->insert(recent->begin(), j);
  if (recent->size() > size_t(kFacesLookedBack)) recent->pop_back();
}

void SerializeConnectivity(const Mesh& mesh, const ManifoldMesh& manifold, const EdgebreakerCode& code,
                           const Connectivity& out, MapLayout layout, bool cursor_numbers, bool order_contexts,
                           std::vector<uint8_t>* payload) {
  ConnectivityModels models;
  RangeEncoder rc;
  BitWriter bits;
  int previous = int(Clers::kC);
  for (Clers symbol : code.symbols) {
    rc.Encode(models.clers[previous], int(symbol));
    previous = int(symbol);
  }
  for (uint32_t back : code.s_nodes) EncodeMagnitude(rc, bits, models.s_node, back);
  int64_t last = -1;
  if (layout == MapLayout::kWalkOrder) {
    for (uint32_t input : out.walk_input_vertex) {
      const bool dummy = input == kDummyVertex;
      rc.Encode(models.dummy, dummy ? 1 : 0);
      if (dummy) continue;
      EncodeSigned(rc, bits, models.vertex_delta, int64_t(input) - last - 1);
      last = input;
    }
  } else {
    for (uint32_t input : out.walk_input_vertex) rc.Encode(models.dummy, input == kDummyVertex);
  }
  auto degenerate_list = [&] {
    EncodeMagnitude(rc, bits, models.count, manifold.degenerate_faces.size());
    int64_t before = -1;
    for (FaceIndex f : manifold.degenerate_faces) {
      EncodeMagnitude(rc, bits, models.face_delta, uint64_t(int64_t(f.value) - before - 1));
      before = f.value;
      for (int k = 0; k < 3; ++k) EncodeMagnitude(rc, bits, models.count, mesh.triangles[3 * f.value + k]);
    }
  };
  last = -1;
  if (layout == MapLayout::kAdjacentFaces) {
    // The degenerate triangles first: the order pass skips them.
    degenerate_list();
    std::vector<bool> real(out.walk.faces.size()), placed(out.walk.faces.size(), false);
    std::vector<uint32_t> walk_face(mesh.num_triangles(), kUnnumbered);
    for (size_t j = 0; j < out.walk.faces.size(); ++j) {
      const FaceIndex input = InputFace(manifold, out.walk, j);
      real[j] = input.valid();
      if (input.valid()) walk_face[input.value] = uint32_t(j);
    }
    const FaceIncidence around(out.walk, real);
    UnplacedAround unplaced(around, out.walk.faces.size());
    Candidates candidates;
    std::vector<uint32_t> recent;
    int64_t previous_face = -1;
    RankContext context{order_contexts};
    RingSearch rings(out.walk.faces.size());
    for (uint32_t j : walk_face) {
      if (j == kUnnumbered) continue;
      candidates.Find(out.walk, around, unplaced, recent);
      const std::vector<uint32_t>& listed = candidates.faces();
      const int rank = candidates.Has(j) ? int(std::find(listed.begin(), listed.end(), j) - listed.begin()) : kFaceEscape;
      rc.Encode(context.First(models), std::min(rank, kRanksPerLevel));
      if (rank >= kRanksPerLevel) rc.Encode(context.More(models), rank - kRanksPerLevel);
      bool delta = rank == kFaceEscape;
      if (delta && order_contexts) {
        uint64_t place = 0;
        const bool found = rings.Walk(out.walk, around, placed, recent, candidates, [&](uint32_t g) {
          ++place;
          return g == j;
        });
        rings.Found(found);
        EncodeMagnitude(rc, bits, models.ring, found ? place : 0);
        delta = !found;
      }
      if (delta) EncodeSigned(rc, bits, models.face_delta, int64_t(j) - previous_face - 1);
      context.Push(rank);
      placed[j] = true;
      unplaced.Place(j);
      previous_face = j;
      Remember(&recent, j);
    }
  } else {
    for (size_t j = 0; j < out.walk.faces.size(); ++j) {
      const FaceIndex input = InputFace(manifold, out.walk, j);
      if (!input.valid()) continue;  // dummy faces are known from their dummy vertex
      EncodeSigned(rc, bits, models.face_delta, int64_t(input.value) - last - 1);
      last = input.value;
      if (layout == MapLayout::kWalkOrder)
        rc.Encode(models.rotation, int(out.walk.entry_corner[j].value % 3));
    }
  }
  if (layout != MapLayout::kWalkOrder) {
    // Triangle by triangle in the input's order: the first corner, then each
    // corner's vertex where it has no number yet, predicted to be the next
    // number after the last one given (vertices numbered by first use cost
    // a bit each, or less).
    std::vector<uint32_t> walk_face(mesh.num_triangles(), kUnnumbered);
    for (size_t j = 0; j < out.walk.faces.size(); ++j) {
      const FaceIndex input = InputFace(manifold, out.walk, j);
      if (input.valid()) walk_face[input.value] = uint32_t(j);
    }
    std::vector<uint32_t> numbering(out.walk.num_vertices, kUnnumbered);
    int64_t last_numbered = -1;
    NumberRuns runs;
    RotationContext rotation_context{order_contexts};
    for (uint32_t j : walk_face) {
      if (j == kUnnumbered) continue;  // degenerate
      const WalkedFace& f = out.walk.faces[j];
      const uint32_t corner[3] = {f.tip, f.b, f.a};
      int ranked[3];
      RankCorners(numbering, corner, ranked);
      const int rotation = int(out.walk.entry_corner[j].value % 3);
      const int first = (3 - rotation) % 3;
      const int rotation_rank = int(std::find(ranked, ranked + 3, first) - ranked);
      rc.Encode(rotation_context.Model(models, Unnumbered(numbering, corner)), rotation_rank);
      rotation_context.before = rotation_rank;
      for (int c = 0; c < 3; ++c) {
        const uint32_t w = corner[(c + first) % 3];
        if (numbering[w] != kUnnumbered) continue;
        const int64_t input = out.walk_input_vertex[w];
        if (cursor_numbers) {
          EncodeNumber(rc, bits, models, runs, input);
        } else {
          rc.Encode(models.next_vertex, input == last_numbered + 1);
          if (input != last_numbered + 1) EncodeSigned(rc, bits, models.vertex_delta, input - last_numbered - 1);
        }
        numbering[w] = uint32_t(input);
        last_numbered = input;
      }
    }
  }
  if (layout != MapLayout::kAdjacentFaces) degenerate_list();

  payload->clear();
  ByteWriter w(payload);
  w.VarU64(out.walk.faces.size());
  w.VarU64(out.walk.num_vertices);
  w.VarU64(code.symbols.size());
  w.VarU64(code.s_nodes.size());
  const std::vector<uint8_t> arithmetic = rc.Finish();
  const std::vector<uint8_t> raw = bits.Finish();
  w.VarU64(arithmetic.size());
  w.Bytes(arithmetic.data(), arithmetic.size());
  w.Bytes(raw.data(), raw.size());
}

}  // namespace

Result<Connectivity> EncodeConnectivity(const Mesh& mesh, std::vector<uint8_t>* payload,
                                        std::optional<MapLayout> layout, bool number_runs, bool order_contexts) {
  Result<ManifoldMesh> built = BuildManifold(mesh);
  if (!built.ok()) return built.status();
  ManifoldMesh& manifold = built.value();
  Connectivity out;
  EdgebreakerCode code;
  Status s = EdgebreakerEncode(manifold.table, &code, &out.walk);
  if (!s.ok()) return s;
  // The corner table (8 bytes a corner) only served the walk.
  manifold.table = CornerTable();
  out.num_components = out.walk.num_components;
  out.walk_input_vertex.resize(out.walk.num_vertices);
  for (uint32_t w = 0; w < out.walk.num_vertices; ++w) {
    const VertexIndex input = manifold.input_vertex[out.walk.table_vertex[w].value];
    out.walk_input_vertex[w] = input.valid() ? input.value : kDummyVertex;
  }
  Release(out.walk.table_vertex);
  Release(manifold.input_vertex);
  Result<CodingOrder> order = BuildCodingOrder(out.walk, out.walk_input_vertex, mesh.num_vertices);
  if (!order.ok()) return order.status();
  out.order = order.take();
  // (out.triangles stays empty: the encoder has the mesh's.)
  out.face_triangle.resize(out.walk.faces.size());
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const FaceIndex input = InputFace(manifold, out.walk, j);
    out.face_triangle[j] = input.valid() ? input.value : Connectivity::kNoTriangle;
  }

  // The input's numbering in the layout that codes it smaller.
  std::vector<uint8_t> best;
  for (MapLayout candidate : {MapLayout::kWalkOrder, MapLayout::kInputOrder, MapLayout::kAdjacentFaces}) {
    if (layout && *layout != candidate) continue;
    std::vector<uint8_t> bytes;
    // Layouts that number the vertices by the triangles do it with runs.
    const bool runs = number_runs && candidate != MapLayout::kWalkOrder;
    const bool contexts = order_contexts && candidate != MapLayout::kWalkOrder;
    SerializeConnectivity(mesh, manifold, code, out, candidate, runs, contexts, &bytes);
    if (best.empty() || bytes.size() < best.size()) {
      best = std::move(bytes);
      out.layout = candidate;
      out.cursor_numbers = runs;
      out.order_contexts = contexts;
    }
  }
  *payload = std::move(best);
  // The serialization's, done; cell orders need the parents alone.
  Release(out.walk.entry_corner);
  Release(out.walk.faces);
  return out;
}

namespace {

// Decodes the CLERS symbols without keeping them, in constant memory, and
// checks that they are there and can close `components` manifolds. With C
// new vertices and total genus G, Euler's formula gives 2C + components +
// 4G symbols; every E closes a branch, of which each component opens one
// and each S one more, and each handle takes two away (the S that joins two
// loops across it leaves branches found dead): E = components + S - 2G.
// Only then are the symbols and the walk sized by the claimed counts.
Status CheckClersString(const uint8_t* data, size_t size, uint64_t num_symbols, uint64_t components) {
  RangeDecoder rc(data, size);
  AdaptiveModel<kNumClersSymbols> clers[kNumClersSymbols];
  int previous = int(Clers::kC);
  uint64_t count[kNumClersSymbols] = {};
  for (uint64_t i = 0; i < num_symbols; ++i) {
    previous = rc.Decode(clers[previous]);
    if (rc.overran())
      return Status(StatusCode::kCorruptData, "connectivity: symbols end early");
    ++count[previous];
  }
  const uint64_t c = count[int(Clers::kC)], e = count[int(Clers::kE)], s = count[int(Clers::kS)];
  const uint64_t rest = num_symbols - std::min(num_symbols, 2 * c + components);
  if (num_symbols < 2 * c + components || rest % 4 != 0 || e + rest / 2 != components + s)
    return Status(StatusCode::kCorruptData, "connectivity: symbols do not close a manifold");
  return Status::Ok();
}

}  // namespace

Result<Connectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t num_vertices,
                                        uint32_t num_triangles, MapLayout layout, bool cursor_numbers,
                                        bool order_contexts) {
  auto corrupt = [](const char* why) {
    return Status(StatusCode::kCorruptData, std::string("connectivity: ") + why);
  };
  ByteReader r(data, size);
  uint64_t num_faces, num_walk_vertices, num_symbols, num_s, arithmetic_size;
  if (!r.VarU64(&num_faces) || !r.VarU64(&num_walk_vertices) || !r.VarU64(&num_symbols) ||
      !r.VarU64(&num_s) || !r.VarU64(&arithmetic_size))
    return corrupt("truncated header");
  // Dummy faces are at most one per real face edge: 4 faces per triangle
  // bound everything; walk vertices are at most 3 per face.
  if (num_faces > 4ull * num_triangles || num_walk_vertices > 3 * num_faces ||
      num_symbols > num_faces || num_s > num_symbols || arithmetic_size > r.remaining())
    return corrupt("counts out of range");
  // Every walk face but a seed has a symbol: the bytes present bound them.
  if (num_symbols > MaxSymbolsIn(arithmetic_size) || num_faces - num_symbols > num_symbols)
    return corrupt("more faces than the bytes can hold");
  const uint8_t* arithmetic;
  r.Span(arithmetic_size, &arithmetic);
  const uint8_t* raw;
  const size_t raw_size = r.remaining();
  r.Span(raw_size, &raw);
  Status shown = CheckClersString(arithmetic, arithmetic_size, num_symbols, num_faces - num_symbols);
  if (!shown.ok()) return shown;
  RangeDecoder rc(arithmetic, arithmetic_size);
  const std::vector<uint8_t> padded_raw = BitReader::PaddedCopy(raw, raw_size);
  BitReader bits(padded_raw.data(), raw_size);
  ConnectivityModels models;
  bool bad = false;
  int cls;

  EdgebreakerCode code;
  code.symbols.resize(num_symbols);
  int previous = int(Clers::kC);
  for (Clers& symbol : code.symbols) {
    previous = rc.Decode(models.clers[previous]);
    symbol = Clers(previous);
  }
  code.s_nodes.resize(num_s);
  for (uint32_t& back : code.s_nodes) {
    const uint64_t v = DecodeMagnitude(rc, bits, models.s_node, &cls, &bad);
    back = v > num_faces + 3 ? 0xffffffffu : uint32_t(v);
  }
  Connectivity out;
  Status s = EdgebreakerDecode(code, uint32_t(num_faces), &out.walk);
  if (!s.ok()) return s;
  if (out.walk.num_vertices != num_walk_vertices) return corrupt("vertex count mismatch");
  out.num_components = out.walk.num_components;

  out.walk_input_vertex.assign(num_walk_vertices, kUnnumbered);
  int64_t last = -1;
  for (uint32_t& input : out.walk_input_vertex) {
    if (rc.Decode(models.dummy)) {
      input = kDummyVertex;
      continue;
    }
    if (layout != MapLayout::kWalkOrder) continue;  // numbered with the triangles
    const int64_t v = WrappingAdd(last + 1, DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad));
    if (v < 0 || v >= int64_t(num_vertices)) return corrupt("vertex map out of range");
    input = uint32_t(v);
    last = v;
  }

  // The input's triangle of each walked face that is not a dummy, and
  // (walk-order layout) its rotation.
  std::vector<uint32_t> walk_face(num_triangles, kUnnumbered);
  std::vector<int8_t> rotation(out.walk.faces.size(), -1);
  std::vector<bool> real(out.walk.faces.size());
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const WalkedFace& f = out.walk.faces[j];
    real[j] = out.walk_input_vertex[f.tip] != kDummyVertex && out.walk_input_vertex[f.b] != kDummyVertex &&
              out.walk_input_vertex[f.a] != kDummyVertex;
  }
  std::vector<bool> degenerate(num_triangles, false);
  std::vector<std::array<uint32_t, 3>> degenerate_vertices;
  std::vector<int64_t> degenerate_at;
  auto read_degenerates = [&]() -> Status {
    const uint64_t count = DecodeMagnitude(rc, bits, models.count, &cls, &bad);
    if (count > num_triangles) return corrupt("degenerate count out of range");
    int64_t before = -1;
    for (uint64_t i = 0; i < count; ++i) {
      const int64_t t = WrappingAdd(before + 1, int64_t(DecodeMagnitude(rc, bits, models.face_delta, &cls, &bad)));
      std::array<uint32_t, 3> v;
      for (uint32_t& x : v) {
        const uint64_t value = DecodeMagnitude(rc, bits, models.count, &cls, &bad);
        if (value >= num_vertices) return corrupt("degenerate triangle out of range");
        x = uint32_t(value);
      }
      if (t < 0 || t >= int64_t(num_triangles) || degenerate[t]) return corrupt("degenerate triangle out of place");
      degenerate[t] = true;
      degenerate_at.push_back(t);
      degenerate_vertices.push_back(v);
      before = t;
    }
    return Status::Ok();
  };
  last = -1;
  if (layout == MapLayout::kAdjacentFaces) {
    if (!(s = read_degenerates()).ok()) return s;
    std::vector<bool> placed(out.walk.faces.size(), false);
    const FaceIncidence around(out.walk, real);
    UnplacedAround unplaced(around, out.walk.faces.size());
    Candidates candidates;
    std::vector<uint32_t> recent;
    int64_t previous_face = -1;
    RankContext context{order_contexts};
    RingSearch rings(out.walk.faces.size());
    for (uint32_t t = 0; t < num_triangles; ++t) {
      if (degenerate[t]) continue;
      int rank = rc.Decode(context.First(models));
      if (rank == kRanksPerLevel) rank += rc.Decode(context.More(models));
      context.Push(rank);
      int64_t j = -1;
      if (rank == kFaceEscape) {
        uint64_t place = 0;
        if (order_contexts) {
          place = DecodeMagnitude(rc, bits, models.ring, &cls, &bad);
          if (place > kMaxRingReach) return corrupt("triangle order out of range");  // more than it looks at
        }
        if (place > 0) {
          candidates.Find(out.walk, around, unplaced, recent);
          const bool found = rings.Walk(out.walk, around, placed, recent, candidates, [&](uint32_t g) {
            j = g;
            return --place == 0;
          });
          rings.Found(found);
          if (!found) return corrupt("triangle order out of range");
        } else {
          if (order_contexts) rings.Found(false);
          j = WrappingAdd(previous_face + 1, DecodeSigned(rc, bits, models.face_delta, &cls, &bad));
        }
      } else {
        candidates.Find(out.walk, around, unplaced, recent, size_t(rank) + 1);
        if (size_t(rank) >= candidates.faces().size()) return corrupt("triangle order out of range");
        j = candidates.faces()[rank];
      }
      if (j < 0 || j >= int64_t(out.walk.faces.size()) || !real[j] || placed[j])
        return corrupt("triangle order out of range");
      placed[j] = true;
      unplaced.Place(j);
      walk_face[t] = uint32_t(j);
      previous_face = j;
      Remember(&recent, uint32_t(j));
    }
    for (size_t j = 0; j < placed.size(); ++j)
      if (real[j] && !placed[j]) return corrupt("walked faces left without a triangle");
  } else {
    for (size_t j = 0; j < out.walk.faces.size(); ++j) {
      if (!real[j]) continue;
      const int64_t t = WrappingAdd(last + 1, DecodeSigned(rc, bits, models.face_delta, &cls, &bad));
      if (t < 0 || t >= int64_t(num_triangles) || walk_face[t] != kUnnumbered)
        return corrupt("triangle order out of range");
      walk_face[t] = uint32_t(j);
      last = t;
      if (layout == MapLayout::kWalkOrder) rotation[j] = int8_t(rc.Decode(models.rotation));
    }
  }
  if (layout != MapLayout::kWalkOrder) {
    // The mirror of the encoder's pass (SerializeConnectivity).
    int64_t last_numbered = -1;
    NumberRuns runs;
    RotationContext rotation_context{order_contexts};
    for (uint32_t j : walk_face) {
      if (j == kUnnumbered) continue;
      const WalkedFace& f = out.walk.faces[j];
      const uint32_t corner[3] = {f.tip, f.b, f.a};
      int ranked[3];
      RankCorners(out.walk_input_vertex, corner, ranked);
      const int rank = rc.Decode(rotation_context.Model(models, Unnumbered(out.walk_input_vertex, corner)));
      if (rank > 2) return corrupt("rotation out of range");
      rotation_context.before = rank;
      const int first = ranked[rank];
      rotation[j] = int8_t((3 - first) % 3);
      for (int c = 0; c < 3; ++c) {
        uint32_t& input = out.walk_input_vertex[corner[(c + first) % 3]];
        if (input != kUnnumbered) continue;
        int64_t v = last_numbered + 1;
        if (cursor_numbers) {
          const int run = rc.Decode(models.cursor[runs.previous]);
          if (run != kNewRun && run >= runs.count) return corrupt("vertex run out of range");
          if (run == kNewRun) {
            v = WrappingAdd(runs.NewRunBase() + 1, DecodeSigned(rc, bits, models.new_run, &cls, &bad));
          } else {
            v = runs.last[run] + 1;
            if (!rc.Decode(models.cursor_next[run]))
              v = WrappingAdd(v, DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad));
          }
          if (v >= 0 && v < int64_t(num_vertices)) runs.Use(run, v);
        } else if (!rc.Decode(models.next_vertex)) {
          v = WrappingAdd(v, DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad));
        }
        if (v < 0 || v >= int64_t(num_vertices)) return corrupt("vertex map out of range");
        input = uint32_t(v);
        last_numbered = v;
      }
    }
    for (uint32_t input : out.walk_input_vertex)
      if (input == kUnnumbered) return corrupt("vertex map incomplete");
  }
  // Vertices no face uses follow once the frames have shown them (decoder.cc).
  Result<CodingOrder> order = BuildCodingOrder(out.walk, out.walk_input_vertex, num_vertices, false);
  if (!order.ok()) return order.status();
  out.order = order.take();
  out.face_triangle.assign(out.walk.faces.size(), Connectivity::kNoTriangle);
  for (uint32_t t = 0; t < num_triangles; ++t)
    if (walk_face[t] != kUnnumbered) out.face_triangle[walk_face[t]] = t;

  // Rebuild the input's triangle list; every slot must be filled once.
  out.triangles.assign(3ull * num_triangles, 0);
  std::vector<bool> filled(num_triangles, false);
  auto place = [&](int64_t t, const uint32_t v[3], int rotation) {
    if (t < 0 || t >= int64_t(num_triangles) || filled[t]) return false;
    filled[t] = true;
    for (int k = 0; k < 3; ++k) out.triangles[3 * t + (rotation + k) % 3] = v[k];
    return true;
  };
  for (uint32_t t = 0; t < num_triangles; ++t) {
    const uint32_t j = walk_face[t];
    if (j == kUnnumbered) continue;
    const WalkedFace& f = out.walk.faces[j];
    const uint32_t v[3] = {out.walk_input_vertex[f.tip], out.walk_input_vertex[f.b],
                           out.walk_input_vertex[f.a]};
    if (!place(t, v, rotation[j]))  // every listed face got its rotation above
      return corrupt("triangle order out of range");
  }
  if (layout != MapLayout::kAdjacentFaces && !(s = read_degenerates()).ok()) return s;
  for (size_t i = 0; i < degenerate_at.size(); ++i)
    if (!place(degenerate_at[i], degenerate_vertices[i].data(), 0)) return corrupt("degenerate triangle out of place");
  for (uint32_t t = 0; t < num_triangles; ++t)
    if (!filled[t]) return corrupt("triangles missing");
  if (bad || rc.overran() || bits.overran()) return corrupt("stream damaged");
  Release(out.walk.faces);  // cell orders need the parents alone
  return out;
}

}  // namespace dynapack
