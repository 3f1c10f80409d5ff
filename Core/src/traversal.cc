#include "traversal.h"

#include <algorithm>
#include <unordered_map>

namespace dynapack {
namespace {

constexpr uint32_t kUncoded = 0xffffffffu;

// The coding index of each input vertex a face uses: a table when the
// input's vertices are few next to the walk's, else a hash map, so that a
// count claimed for vertices no face uses sizes nothing here.
class CodingIndex {
 public:
  CodingIndex(uint32_t num_input_vertices, uint32_t num_walk_vertices)
      : dense_(num_input_vertices <= 4ull * num_walk_vertices + 65536) {
    if (dense_) table_.assign(num_input_vertices, kUncoded);
  }
  uint32_t Get(uint32_t input) const {
    if (dense_) return table_[input];
    auto it = map_.find(input);
    return it == map_.end() ? kUncoded : it->second;
  }
  void Set(uint32_t input, uint32_t index) {
    if (dense_) table_[input] = index;
    else map_[input] = index;
  }

 private:
  bool dense_;
  std::vector<uint32_t> table_;
  std::unordered_map<uint32_t, uint32_t> map_;
};

}  // namespace

void AppendUnusedVertices(uint32_t num_input_vertices, CodingOrder* order) {
  if (order->input_vertex.size() >= num_input_vertices) return;
  std::vector<bool> used(num_input_vertices, false);
  for (uint32_t v : order->input_vertex) used[v] = true;
  order->input_vertex.reserve(num_input_vertices);
  order->records.reserve(num_input_vertices);
  for (uint32_t v = 0; v < num_input_vertices; ++v) {
    if (used[v]) continue;
    order->input_vertex.push_back(v);
    order->records.push_back(VertexRecord{});
  }
}

Result<CodingOrder> BuildCodingOrder(const Walk& walk,
                                     const std::vector<uint32_t>& walk_input_vertex,
                                     uint32_t num_input_vertices, bool with_unused) {
  if (walk_input_vertex.size() != walk.num_vertices)
    return Status(StatusCode::kCorruptData, "vertex map does not match the walk");
  for (uint32_t v : walk_input_vertex)
    if (v != kDummyVertex && v >= num_input_vertices)
      return Status(StatusCode::kCorruptData, "vertex map points past the vertices");

  CodingOrder order;
  order.input_vertex.reserve(std::min(num_input_vertices, walk.num_vertices));
  order.records.reserve(std::min(num_input_vertices, walk.num_vertices));
  CodingIndex coding_index(num_input_vertices, walk.num_vertices);
  // Coding index of a walk vertex, or kUncoded for dummies.
  auto ref = [&](uint32_t w) {
    const uint32_t input = walk_input_vertex[w];
    return input == kDummyVertex ? kUncoded : coding_index.Get(input);
  };
  auto add = [&](uint32_t w, uint32_t a, uint32_t b, uint32_t o) {
    const uint32_t input = walk_input_vertex[w];
    if (input == kDummyVertex || coding_index.Get(input) != kUncoded) return;
    VertexRecord r;
    if (a == kUncoded) std::swap(a, b);  // keep the one neighbour in `a`
    if (a != kUncoded && b != kUncoded && o != kUncoded) {
      r = {a, b, o, Neighbourhood::kTriangle};
    } else if (a != kUncoded && b != kUncoded) {
      r = {a, b, 0, Neighbourhood::kEdge};
    } else if (a != kUncoded) {
      r = {a, 0, 0, Neighbourhood::kOne};
    }
    coding_index.Set(input, uint32_t(order.input_vertex.size()));
    order.input_vertex.push_back(input);
    order.records.push_back(r);
  };

  uint32_t next_new = 0;  // walk vertices are numbered as first met
  for (const WalkedFace& f : walk.faces) {
    if (f.tip >= walk.num_vertices || f.a >= walk.num_vertices || f.b >= walk.num_vertices ||
        (!f.is_seed() && f.opposite >= walk.num_vertices))
      return Status(StatusCode::kCorruptData, "walk face out of range");
    if (f.is_seed()) {
      // (tip, b, a) were created in that order.
      if (f.tip != next_new || f.b != next_new + 1 || f.a != next_new + 2)
        return Status(StatusCode::kCorruptData, "walk seed out of order");
      add(f.tip, kUncoded, kUncoded, kUncoded);
      add(f.b, ref(f.tip), kUncoded, kUncoded);
      add(f.a, ref(f.tip), ref(f.b), kUncoded);
      next_new += 3;
    } else if (f.tip == next_new) {
      add(f.tip, ref(f.a), ref(f.b), ref(f.opposite));
      ++next_new;
    }
  }
  // Vertices no face uses: predicted from time (or the previous vertex).
  if (with_unused) AppendUnusedVertices(num_input_vertices, &order);
  return order;
}

}  // namespace dynapack
