#include "connectivity_codec.h"

#include <algorithm>

#include "bytes.h"
#include "corner_table.h"
#include "edgebreaker.h"
#include "range_coder.h"
#include "residual_coder.h"

namespace dynapack {
namespace {

constexpr uint64_t kMinSymbolsPerBit = 5700;  // 5-ary model: >= 1.76e-4 bits each

// The adaptive models of the CONN chunk, one per kind of value.
struct ConnectivityModels {
  AdaptiveModel<kNumClersSymbols> clers[kNumClersSymbols];  // by previous symbol
  ClassModel s_node, vertex_delta, face_delta, count;
  AdaptiveModel<2> dummy;
  AdaptiveModel<3> rotation;
  AdaptiveModel<2> next_vertex;  // input-order layout: the vertex is the next number
};

constexpr uint32_t kUnnumbered = 0xfffffffeu;  // not kDummyVertex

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

void SerializeConnectivity(const Mesh& mesh, const ManifoldMesh& manifold, const EdgebreakerCode& code,
                           const Connectivity& out, MapLayout layout, std::vector<uint8_t>* payload) {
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
  last = -1;
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const FaceIndex input = InputFace(manifold, out.walk, j);
    if (!input.valid()) continue;  // dummy faces are known from their dummy vertex
    EncodeSigned(rc, bits, models.face_delta, int64_t(input.value) - last - 1);
    last = input.value;
    if (layout == MapLayout::kWalkOrder)
      rc.Encode(models.rotation, int(out.walk.entry_corner[j].value % 3));
  }
  if (layout == MapLayout::kInputOrder) {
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
    for (uint32_t j : walk_face) {
      if (j == kUnnumbered) continue;  // degenerate
      const WalkedFace& f = out.walk.faces[j];
      const uint32_t corner[3] = {f.tip, f.b, f.a};
      int ranked[3];
      RankCorners(numbering, corner, ranked);
      const int rotation = int(out.walk.entry_corner[j].value % 3);
      const int first = (3 - rotation) % 3;
      rc.Encode(models.rotation, int(std::find(ranked, ranked + 3, first) - ranked));
      for (int c = 0; c < 3; ++c) {
        const uint32_t w = corner[(c + first) % 3];
        if (numbering[w] != kUnnumbered) continue;
        const int64_t input = out.walk_input_vertex[w];
        rc.Encode(models.next_vertex, input == last_numbered + 1);
        if (input != last_numbered + 1) EncodeSigned(rc, bits, models.vertex_delta, input - last_numbered - 1);
        numbering[w] = uint32_t(input);
        last_numbered = input;
      }
    }
  }
  EncodeMagnitude(rc, bits, models.count, manifold.degenerate_faces.size());
  last = -1;
  for (FaceIndex f : manifold.degenerate_faces) {
    EncodeMagnitude(rc, bits, models.face_delta, uint64_t(int64_t(f.value) - last - 1));
    last = f.value;
    for (int k = 0; k < 3; ++k) EncodeMagnitude(rc, bits, models.count, mesh.triangles[3 * f.value + k]);
  }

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
                                        std::optional<MapLayout> layout) {
  Result<ManifoldMesh> built = BuildManifold(mesh);
  if (!built.ok()) return built.status();
  const ManifoldMesh& manifold = built.value();
  Connectivity out;
  EdgebreakerCode code;
  Status s = EdgebreakerEncode(manifold.table, &code, &out.walk);
  if (!s.ok()) return s;
  out.num_components = out.walk.num_components;
  out.walk_input_vertex.resize(out.walk.num_vertices);
  for (uint32_t w = 0; w < out.walk.num_vertices; ++w) {
    const VertexIndex input = manifold.input_vertex[out.walk.table_vertex[w].value];
    out.walk_input_vertex[w] = input.valid() ? input.value : kDummyVertex;
  }
  Result<CodingOrder> order = BuildCodingOrder(out.walk, out.walk_input_vertex, mesh.num_vertices);
  if (!order.ok()) return order.status();
  out.order = order.take();
  out.triangles = mesh.triangles;
  out.face_triangle.resize(out.walk.faces.size());
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const FaceIndex input = InputFace(manifold, out.walk, j);
    out.face_triangle[j] = input.valid() ? input.value : Connectivity::kNoTriangle;
  }

  // The input's numbering in the layout that codes it smaller.
  std::vector<uint8_t> by_walk, by_input;
  if (layout != MapLayout::kInputOrder)
    SerializeConnectivity(mesh, manifold, code, out, MapLayout::kWalkOrder, &by_walk);
  if (layout != MapLayout::kWalkOrder)
    SerializeConnectivity(mesh, manifold, code, out, MapLayout::kInputOrder, &by_input);
  out.input_order_maps = layout ? *layout == MapLayout::kInputOrder : by_input.size() < by_walk.size();
  *payload = std::move(out.input_order_maps ? by_input : by_walk);
  return out;
}

Result<Connectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t num_vertices,
                                        uint32_t num_triangles, MapLayout layout) {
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
  // A CLERS symbol costs at least -log2(1 - 4/32768) bits, so the bytes
  // present bound how many symbols can follow: no allocation from a bare claim.
  if (num_faces > (arithmetic_size + 8) * 8 * kMinSymbolsPerBit)
    return corrupt("more faces than the bytes can hold");
  const uint8_t* arithmetic;
  r.Span(arithmetic_size, &arithmetic);
  const uint8_t* raw;
  const size_t raw_size = r.remaining();
  r.Span(raw_size, &raw);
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
    if (layout == MapLayout::kInputOrder) continue;  // numbered with the triangles
    const int64_t v = last + 1 + DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad);
    if (v < 0 || v >= int64_t(num_vertices)) return corrupt("vertex map out of range");
    input = uint32_t(v);
    last = v;
  }

  // The input's triangle of each walked face that is not a dummy, and
  // (walk-order layout) its rotation.
  std::vector<uint32_t> walk_face(num_triangles, kUnnumbered);
  std::vector<int8_t> rotation(out.walk.faces.size(), -1);
  last = -1;
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const WalkedFace& f = out.walk.faces[j];
    if (out.walk_input_vertex[f.tip] == kDummyVertex || out.walk_input_vertex[f.b] == kDummyVertex ||
        out.walk_input_vertex[f.a] == kDummyVertex)
      continue;
    const int64_t t = last + 1 + DecodeSigned(rc, bits, models.face_delta, &cls, &bad);
    if (t < 0 || t >= int64_t(num_triangles) || walk_face[t] != kUnnumbered)
      return corrupt("triangle order out of range");
    walk_face[t] = uint32_t(j);
    last = t;
    if (layout == MapLayout::kWalkOrder) rotation[j] = int8_t(rc.Decode(models.rotation));
  }
  if (layout == MapLayout::kInputOrder) {
    // The mirror of the encoder's pass (SerializeConnectivity).
    int64_t last_numbered = -1;
    for (uint32_t j : walk_face) {
      if (j == kUnnumbered) continue;
      const WalkedFace& f = out.walk.faces[j];
      const uint32_t corner[3] = {f.tip, f.b, f.a};
      int ranked[3];
      RankCorners(out.walk_input_vertex, corner, ranked);
      const int rank = rc.Decode(models.rotation);
      if (rank > 2) return corrupt("rotation out of range");
      const int first = ranked[rank];
      rotation[j] = int8_t((3 - first) % 3);
      for (int c = 0; c < 3; ++c) {
        uint32_t& input = out.walk_input_vertex[corner[(c + first) % 3]];
        if (input != kUnnumbered) continue;
        int64_t v = last_numbered + 1;
        if (!rc.Decode(models.next_vertex)) v += DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad);
        if (v < 0 || v >= int64_t(num_vertices)) return corrupt("vertex map out of range");
        input = uint32_t(v);
        last_numbered = v;
      }
    }
    for (uint32_t input : out.walk_input_vertex)
      if (input == kUnnumbered) return corrupt("vertex map incomplete");
  }
  Result<CodingOrder> order = BuildCodingOrder(out.walk, out.walk_input_vertex, num_vertices);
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
  const uint64_t num_degenerate = DecodeMagnitude(rc, bits, models.count, &cls, &bad);
  if (num_degenerate > num_triangles) return corrupt("degenerate count out of range");
  last = -1;
  for (uint64_t i = 0; i < num_degenerate; ++i) {
    const int64_t t = last + 1 + int64_t(DecodeMagnitude(rc, bits, models.face_delta, &cls, &bad));
    uint32_t v[3];
    for (uint32_t& x : v) {
      const uint64_t value = DecodeMagnitude(rc, bits, models.count, &cls, &bad);
      if (value >= num_vertices) return corrupt("degenerate triangle out of range");
      x = uint32_t(value);
    }
    if (!place(t, v, 0)) return corrupt("degenerate triangle out of place");
    last = t;
  }
  for (uint32_t t = 0; t < num_triangles; ++t)
    if (!filled[t]) return corrupt("triangles missing");
  if (bad || rc.overran() || bits.overran()) return corrupt("stream damaged");
  return out;
}

}  // namespace dynapack
