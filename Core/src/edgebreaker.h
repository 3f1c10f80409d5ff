// Edgebreaker (Rossignac, CLERS) on a closed oriented manifold.
//
// The encoder walks the corner table; the decoder rebuilds the same walk
// from the symbols. Both run one engine (the active boundary as linked
// loops of vertex occurrences, "nodes"), so they cannot drift apart. An S
// names the node of its tip vertex: that also covers handles (genus > 0),
// where the tip lies on another loop, and costs a few bits per S.
//
// The walk order is also the dynapack order: face by face, every new tip
// vertex is predicted from the gate's two vertices and the vertex opposite
// the gate in the parent face.
#ifndef DYNAPACK_EDGEBREAKER_H_
#define DYNAPACK_EDGEBREAKER_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "corner_table.h"

namespace dynapack {

enum class Clers : uint8_t { kC = 0, kL = 1, kE = 2, kR = 3, kS = 4 };
constexpr int kNumClersSymbols = 5;

// One face of the walk, in walk-vertex numbering (the order vertices are
// first met: a seed's three, then one per C). The face's corners are
// (tip, b, a) in the face's own order; the gate edge is a->b.
struct WalkedFace {
  uint32_t tip, b, a;
  uint32_t opposite;  // vertex facing the gate in the parent face; kNone for seeds
  static constexpr uint32_t kNone = 0xffffffffu;
  bool is_seed() const { return opposite == kNone; }
};

struct EdgebreakerCode {
  std::vector<Clers> symbols;     // one per face that is not a seed
  std::vector<uint32_t> s_nodes;  // per S: node of the tip, counted back from the newest
};

struct Walk {
  // Freed by the connectivity codec once it has built the coding order and
  // the maps: what stays of the walk is `parent`.
  std::vector<WalkedFace> faces;
  // Per face: the walked face on the other side of its gate (whose edge
  // the gate is), WalkedFace::kNone for seeds.
  std::vector<uint32_t> parent;
  uint32_t num_vertices = 0;
  uint32_t num_components = 0;
  // Encoder only, while the connectivity is coded (EncodeConnectivity
  // frees them): the table face and entry corner of each walked face, and
  // the table vertex of each walk vertex.
  std::vector<CornerIndex> entry_corner;
  std::vector<VertexIndex> table_vertex;
};

// Walks every component of `table` (closed manifold): seeds are the lowest
// unvisited faces.
Status EdgebreakerEncode(const CornerTable& table, EdgebreakerCode* code, Walk* walk);

// Rebuilds the walk of `num_faces` faces from the code; fails on any
// inconsistency instead of trusting the input.
Status EdgebreakerDecode(const EdgebreakerCode& code, uint32_t num_faces, Walk* walk);

}  // namespace dynapack

#endif  // DYNAPACK_EDGEBREAKER_H_
