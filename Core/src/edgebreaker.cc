#include "edgebreaker.h"

#include <algorithm>
#include <string>

namespace dynapack {
namespace {

constexpr uint32_t kNone = 0xffffffffu;

// One occurrence of a vertex on the active boundary. The boundary edge
// node -> next runs the way the visited faces do; `opposite` is the vertex
// facing it in its visited face; `generation` changes whenever `next` does,
// which tells a stacked gate that its edge is gone.
struct Node {
  uint32_t vertex, next, prev, opposite, generation;
  uint32_t face;  // the walked face the edge node -> next is an edge of
  bool alive;
};

struct Gate {
  uint32_t node, generation;
  CornerIndex corner;  // encoder only: the corner facing the gate, outside
};

class Boundary {
 public:
  void Reserve(size_t nodes) { nodes_.reserve(nodes); }
  uint32_t Add(uint32_t vertex) {
    nodes_.push_back({vertex, kNone, kNone, kNone, 0, kNone, true});
    return uint32_t(nodes_.size() - 1);
  }
  void Link(uint32_t from, uint32_t to, uint32_t opposite, uint32_t face) {
    nodes_[from].next = to;
    nodes_[from].opposite = opposite;
    nodes_[from].face = face;
    ++nodes_[from].generation;
    nodes_[to].prev = from;
  }
  void Kill(uint32_t n) {
    nodes_[n].alive = false;
    ++nodes_[n].generation;
  }
  const Node& operator[](uint32_t n) const { return nodes_[n]; }
  uint32_t size() const { return uint32_t(nodes_.size()); }
  bool GateIsLive(const Gate& g) const {
    return nodes_[g.node].alive && nodes_[g.node].generation == g.generation;
  }

 private:
  std::vector<Node> nodes_;
};

// The walk both sides share. The Policy decides the symbols (encoder: from
// the corner table; decoder: from the code) and the S tips.
template <typename Policy>
Status RunWalk(Policy& policy, Walk* walk) {
  Boundary bd;
  // A node a vertex and one more a split (S): sized once for that, and a
  // few S, rather than grown to twice the walk's vertices.
  bd.Reserve(policy.ExpectedVertices() + policy.ExpectedVertices() / 8 + 16);
  std::vector<Gate> stack;
  CornerIndex c0;
  while (policy.NextSeed(&c0)) {
    ++walk->num_components;
    const uint32_t v0 = policy.NewVertex(c0, walk);
    const uint32_t v1 = policy.NewVertex(CornerTable::Next(c0), walk);
    const uint32_t v2 = policy.NewVertex(CornerTable::Prev(c0), walk);
    if (!policy.status().ok()) return policy.status();
    policy.EmitFace(c0, walk);
    const uint32_t seed = uint32_t(walk->faces.size());
    walk->faces.push_back({v0, v1, v2, WalkedFace::kNone});
    walk->parent.push_back(WalkedFace::kNone);
    const uint32_t n0 = bd.Add(v0), n1 = bd.Add(v1), n2 = bd.Add(v2);
    bd.Link(n0, n1, v2, seed);
    bd.Link(n1, n2, v0, seed);
    bd.Link(n2, n0, v1, seed);
    policy.SetOutside(n0, policy.Left(c0));
    policy.SetOutside(n1, policy.Opposite(c0));
    policy.SetOutside(n2, policy.Right(c0));
    stack.push_back({n1, bd[n1].generation, policy.Opposite(c0)});
    while (!stack.empty()) {
      const Gate gate = stack.back();
      stack.pop_back();
      if (!bd.GateIsLive(gate)) continue;
      uint32_t u = gate.node;
      CornerIndex c = gate.corner;
      for (;;) {
        const uint32_t a = u, b = bd[u].next;
        const Clers symbol = policy.Classify(c, bd, a, b);
        if (!policy.status().ok()) return policy.status();
        policy.EmitFace(c, walk);
        const uint32_t va = bd[a].vertex, vb = bd[b].vertex, parent = bd[a].opposite;
        const uint32_t face = uint32_t(walk->faces.size()), parent_face = bd[a].face;
        uint32_t tip_node = kNone;
        switch (symbol) {
          case Clers::kC: {
            const uint32_t tip = policy.NewVertex(c, walk);
            if (!policy.status().ok()) return policy.status();
            const uint32_t m = bd.Add(tip);
            bd.Link(a, m, vb, face);
            bd.Link(m, b, va, face);
            policy.SetOutside(a, policy.Right(c));
            policy.SetOutside(m, policy.Left(c));
            tip_node = m;
            c = policy.Right(c);
            break;
          }
          case Clers::kL: {  // the tip follows b on the loop
            tip_node = bd[b].next;
            bd.Link(a, tip_node, vb, face);
            bd.Kill(b);
            policy.SetOutside(a, policy.Right(c));
            c = policy.Right(c);
            break;
          }
          case Clers::kR: {  // the tip precedes a on the loop
            tip_node = bd[a].prev;
            bd.Link(tip_node, b, va, face);
            bd.Kill(a);
            policy.SetOutside(tip_node, policy.Left(c));
            u = tip_node;
            c = policy.Left(c);
            break;
          }
          case Clers::kE:
            tip_node = bd[b].next;
            bd.Kill(a);
            bd.Kill(b);
            bd.Kill(tip_node);
            break;
          case Clers::kS: {
            // The loop passes the tip twice now: split it there (or, for a
            // handle, join the tip's loop into this one). The tip's old
            // outgoing edge moves to a new node m.
            const uint32_t n = policy.SplitNode(c, bd, a, b);
            if (!policy.status().ok()) return policy.status();
            tip_node = n;
            const uint32_t m = bd.Add(bd[n].vertex);
            const uint32_t after = bd[n].next, after_opposite = bd[n].opposite, after_face = bd[n].face;
            policy.MoveOutside(n, m);
            bd.Link(m, after, after_opposite, after_face);
            bd.Link(a, m, vb, face);
            bd.Link(n, b, va, face);
            policy.SetOutside(a, policy.Right(c));
            policy.SetOutside(n, policy.Left(c));
            stack.push_back({n, bd[n].generation, policy.Left(c)});
            c = policy.Right(c);
            break;
          }
        }
        walk->faces.push_back({bd[tip_node].vertex, vb, va, parent});
        walk->parent.push_back(parent_face);
        if (symbol == Clers::kE) break;
      }
    }
  }
  return policy.status();
}

// ----------------------------------------------------------------------------
// Encoder side: the symbols follow from which faces and vertices are visited.

class EncoderPolicy {
 public:
  EncoderPolicy(const CornerTable& table, EdgebreakerCode* code)
      : table_(table),
        code_(code),
        face_visited_(table.num_faces(), false),
        vertex_visited_(table.num_vertices(), false),
        node_of_outside_(table.num_corners(), kNone) {}

  const Status& status() const { return status_; }
  size_t ExpectedVertices() const { return table_.num_vertices(); }

  bool NextSeed(CornerIndex* c0) {
    while (next_seed_ < table_.num_faces() && face_visited_[next_seed_]) ++next_seed_;
    if (next_seed_ == table_.num_faces()) return false;
    *c0 = CornerTable::FirstCorner(FaceIndex(next_seed_));
    return true;
  }

  uint32_t NewVertex(CornerIndex c, Walk* walk) {
    walk_ = walk;
    const VertexIndex v = table_.Vertex(c);
    if (vertex_visited_[v.value])
      Fail("vertex " + std::to_string(v.value) + " reached twice as new");
    vertex_visited_[v.value] = true;
    walk->table_vertex.push_back(v);
    return walk->num_vertices++;
  }

  void EmitFace(CornerIndex c, Walk* walk) {
    face_visited_[CornerTable::Face(c).value] = true;
    walk->entry_corner.push_back(c);
  }

  CornerIndex Opposite(CornerIndex c) const { return table_.Opposite(c); }
  CornerIndex Right(CornerIndex c) const { return table_.Opposite(CornerTable::Next(c)); }
  CornerIndex Left(CornerIndex c) const { return table_.Opposite(CornerTable::Prev(c)); }

  void SetOutside(uint32_t node, CornerIndex outside) {
    node_of_outside_[outside.value] = node;
    if (outside_of_node_.size() <= node) outside_of_node_.resize(node + 1, kNone);
    outside_of_node_[node] = outside.value;
  }
  void MoveOutside(uint32_t from, uint32_t to) {
    SetOutside(to, CornerIndex(outside_of_node_[from]));
  }

  Clers Classify(CornerIndex c, const Boundary&, uint32_t, uint32_t) {
    Clers symbol;
    if (!vertex_visited_[table_.Vertex(c).value]) {
      symbol = Clers::kC;
    } else {
      const bool right = face_visited_[CornerTable::Face(Right(c)).value];
      const bool left = face_visited_[CornerTable::Face(Left(c)).value];
      symbol = right ? (left ? Clers::kE : Clers::kR) : (left ? Clers::kL : Clers::kS);
    }
    code_->symbols.push_back(symbol);
    return symbol;
  }

  // Finds the tip's occurrence on the boundary: turn round the tip through
  // unvisited faces from c until a visited one; the edge crossed then is a
  // boundary edge y->tip, whose node's successor is the tip's node.
  uint32_t SplitNode(CornerIndex c, const Boundary& bd, uint32_t, uint32_t) {
    CornerIndex k = c;
    for (uint32_t guard = 0; !face_visited_[CornerTable::Face(Left(k)).value]; ++guard) {
      if (guard > table_.num_corners()) {
        Fail("no visited face around an S tip");
        return 0;
      }
      k = table_.SwingLeft(k);
    }
    const uint32_t y = node_of_outside_[CornerTable::Prev(k).value];
    const uint32_t n = y == kNone ? kNone : bd[y].next;
    if (n == kNone || !bd[n].alive || bd[n].vertex >= walk_->table_vertex.size() ||
        walk_table_vertex(bd[n].vertex) != table_.Vertex(c)) {
      Fail("boundary lost track of an S tip");
      return 0;
    }
    code_->s_nodes.push_back(bd.size() - 1 - n);
    return n;
  }

 private:
  void Fail(const std::string& why) {
    if (status_.ok()) status_ = Status(StatusCode::kInvalidArgument, "edgebreaker: " + why);
  }
  VertexIndex walk_table_vertex(uint32_t walk_vertex) const {
    return walk_->table_vertex[walk_vertex];
  }
  const CornerTable& table_;
  EdgebreakerCode* code_;
  Walk* walk_ = nullptr;
  std::vector<bool> face_visited_, vertex_visited_;
  std::vector<uint32_t> node_of_outside_, outside_of_node_;
  uint32_t next_seed_ = 0;
  Status status_;
};

// ----------------------------------------------------------------------------
// Decoder side: symbols and S tips come from the code, each checked.

class DecoderPolicy {
 public:
  DecoderPolicy(const EdgebreakerCode& code, uint32_t num_faces)
      : code_(code), num_faces_(num_faces) {}

  const Status& status() const { return status_; }
  // A closed manifold has about half as many vertices as faces.
  size_t ExpectedVertices() const { return std::min<size_t>(num_faces_, 2 * code_.symbols.size() + 1) / 2 + 2; }

  bool NextSeed(CornerIndex* c0) {
    *c0 = kNoCorner;
    return status_.ok() && faces_ < num_faces_;
  }
  uint32_t NewVertex(CornerIndex, Walk* walk) { return walk->num_vertices++; }
  void EmitFace(CornerIndex, Walk*) {
    if (++faces_ > num_faces_) Fail("more faces than the header says");
  }
  CornerIndex Opposite(CornerIndex) const { return kNoCorner; }
  CornerIndex Right(CornerIndex) const { return kNoCorner; }
  CornerIndex Left(CornerIndex) const { return kNoCorner; }
  void SetOutside(uint32_t, CornerIndex) {}
  void MoveOutside(uint32_t, uint32_t) {}

  Clers Classify(CornerIndex, const Boundary& bd, uint32_t a, uint32_t b) {
    if (next_symbol_ >= code_.symbols.size()) {
      Fail("symbols end early");
      return Clers::kE;
    }
    const Clers symbol = code_.symbols[next_symbol_++];
    const uint32_t va = bd[a].vertex, vb = bd[b].vertex;
    // The tip must exist and differ from the gate's ends, or faces degenerate.
    auto distinct = [&](uint32_t n) {
      return n != a && n != b && bd[n].vertex != va && bd[n].vertex != vb;
    };
    switch (symbol) {
      case Clers::kC: break;
      case Clers::kL:
        if (!distinct(bd[b].next)) Fail("L without a loop to close");
        break;
      case Clers::kR:
        if (!distinct(bd[a].prev)) Fail("R without a loop to close");
        break;
      case Clers::kE:
        if (!distinct(bd[b].next) || bd[a].prev != bd[b].next) Fail("E on a loop longer than 3");
        break;
      case Clers::kS: break;
      default: Fail("unknown symbol");
    }
    return symbol;
  }

  uint32_t SplitNode(CornerIndex, const Boundary& bd, uint32_t a, uint32_t b) {
    if (next_s_ >= code_.s_nodes.size()) {
      Fail("S tips end early");
      return 0;
    }
    const uint32_t back = code_.s_nodes[next_s_++];
    if (back >= bd.size()) {
      Fail("S tip out of range");
      return 0;
    }
    const uint32_t n = bd.size() - 1 - back;
    if (!bd[n].alive || n == a || n == b || bd[n].vertex == bd[a].vertex ||
        bd[n].vertex == bd[b].vertex) {
      Fail("S tip is not a third vertex on the boundary");
      return 0;
    }
    return n;
  }

  Status Finish() const {
    if (!status_.ok()) return status_;
    if (next_symbol_ != code_.symbols.size() || next_s_ != code_.s_nodes.size())
      return Status(StatusCode::kCorruptData, "edgebreaker: unused symbols");
    return Status::Ok();
  }

 private:
  void Fail(const std::string& why) {
    if (status_.ok()) status_ = Status(StatusCode::kCorruptData, "edgebreaker: " + why);
  }
  const EdgebreakerCode& code_;
  uint32_t num_faces_, faces_ = 0;
  size_t next_symbol_ = 0, next_s_ = 0;
  Status status_;
};

}  // namespace

Status EdgebreakerEncode(const CornerTable& table, EdgebreakerCode* code, Walk* walk) {
  if (!table.IsClosedManifold())
    return Status(StatusCode::kInvalidArgument, "edgebreaker: the corner table is not closed");
  EncoderPolicy policy(table, code);
  // Every table face is walked once, and the vertices are the table's.
  walk->faces.reserve(table.num_faces());
  walk->parent.reserve(table.num_faces());
  walk->entry_corner.reserve(table.num_faces());
  walk->table_vertex.reserve(table.num_vertices());
  code->symbols.reserve(table.num_faces());
  Status status = RunWalk(policy, walk);
  if (status.ok() && walk->faces.size() != table.num_faces())
    status = Status(StatusCode::kInvalidArgument, "edgebreaker: walk missed faces");
  return status;
}

Status EdgebreakerDecode(const EdgebreakerCode& code, uint32_t num_faces, Walk* walk) {
  DecoderPolicy policy(code, num_faces);
  // Faces are the symbols and the seeds, and a seed is followed by a symbol
  // (or ends the walk), whatever num_faces claims.
  walk->faces.reserve(std::min<size_t>(num_faces, 2 * code.symbols.size() + 1));
  walk->parent.reserve(walk->faces.capacity());
  Status status = RunWalk(policy, walk);
  return status.ok() ? policy.Finish() : status;
}

}  // namespace dynapack
