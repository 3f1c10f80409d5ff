#include "connectivity_codec.h"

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
};

}  // namespace

Result<Connectivity> EncodeConnectivity(const Mesh& mesh, std::vector<uint8_t>* payload) {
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
  for (uint32_t input : out.walk_input_vertex) {
    const bool dummy = input == kDummyVertex;
    rc.Encode(models.dummy, dummy ? 1 : 0);
    if (dummy) continue;
    EncodeSigned(rc, bits, models.vertex_delta, int64_t(input) - last - 1);
    last = input;
  }
  last = -1;
  for (size_t j = 0; j < out.walk.faces.size(); ++j) {
    const FaceIndex input = manifold.input_face[CornerTable::Face(out.walk.entry_corner[j]).value];
    if (!input.valid()) continue;  // dummy faces are known from their dummy vertex
    EncodeSigned(rc, bits, models.face_delta, int64_t(input.value) - last - 1);
    last = input.value;
    rc.Encode(models.rotation, int(out.walk.entry_corner[j].value % 3));
  }
  EncodeMagnitude(rc, bits, models.count, manifold.degenerate_faces.size());
  last = -1;
  for (FaceIndex f : manifold.degenerate_faces) {
    EncodeMagnitude(rc, bits, models.face_delta, uint64_t(int64_t(f.value) - last - 1));
    last = f.value;
    for (int k = 0; k < 3; ++k) EncodeMagnitude(rc, bits, models.count, mesh.triangles[3 * f.value + k]);
  }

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
  return out;
}

Result<Connectivity> DecodeConnectivity(const uint8_t* data, size_t size,
                                        uint32_t num_vertices, uint32_t num_triangles) {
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

  out.walk_input_vertex.resize(num_walk_vertices);
  int64_t last = -1;
  for (uint32_t& input : out.walk_input_vertex) {
    if (rc.Decode(models.dummy)) {
      input = kDummyVertex;
      continue;
    }
    const int64_t v = last + 1 + DecodeSigned(rc, bits, models.vertex_delta, &cls, &bad);
    if (v < 0 || v >= int64_t(num_vertices)) return corrupt("vertex map out of range");
    input = uint32_t(v);
    last = v;
  }
  Result<CodingOrder> order = BuildCodingOrder(out.walk, out.walk_input_vertex, num_vertices);
  if (!order.ok()) return order.status();
  out.order = order.take();

  // Rebuild the input's triangle list; every slot must be filled once.
  out.triangles.assign(3ull * num_triangles, 0);
  std::vector<bool> filled(num_triangles, false);
  auto place = [&](int64_t t, const uint32_t v[3], int rotation) {
    if (t < 0 || t >= int64_t(num_triangles) || filled[t]) return false;
    filled[t] = true;
    for (int k = 0; k < 3; ++k) out.triangles[3 * t + (rotation + k) % 3] = v[k];
    return true;
  };
  last = -1;
  for (const WalkedFace& f : out.walk.faces) {
    const uint32_t v[3] = {out.walk_input_vertex[f.tip], out.walk_input_vertex[f.b],
                           out.walk_input_vertex[f.a]};
    const bool dummy = v[0] == kDummyVertex || v[1] == kDummyVertex || v[2] == kDummyVertex;
    if (dummy) continue;
    const int64_t t = last + 1 + DecodeSigned(rc, bits, models.face_delta, &cls, &bad);
    const int rotation = rc.Decode(models.rotation);
    if (!place(t, v, rotation)) return corrupt("triangle order out of range");
    last = t;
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
