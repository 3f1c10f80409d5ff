#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <new>
#include <set>
#include <type_traits>
#include <string>
#include <unordered_map>

#include "array_chunks.h"
#include "attribute_codec.h"
#include "bytes.h"
#include "cell_order.h"
#include "cell_structure.h"
#include "connectivity_codec.h"
#include "container.h"
#include "format.h"
#include "frame_codec.h"
#include "frame_ring.h"
#include "partition.h"
#include "pieces.h"
#include "quantizer.h"
#include "release.h"
#include "thread_pool.h"
#include "value_mapping.h"
#include "value_table.h"
#include "velocity_rule.h"

namespace dynapack {
namespace {

struct Fingerprint {
  uint64_t a, b;
  bool operator==(const Fingerprint& o) const { return a == o.a && b == o.b; }
};
struct FingerprintHash {
  size_t operator()(const Fingerprint& f) const { return size_t(f.a); }
};

// Two coordinates a step, in two independent chains.
Fingerprint FingerprintOf(const int32_t* q, size_t n) {
  uint64_t a = 0x9e3779b97f4a7c15ull, b = 0xc2b2ae3d27d4eb4full;
  size_t i = 0;
  for (; i + 1 < n; i += 2) {
    const uint64_t x = uint64_t(uint32_t(q[i])) | uint64_t(uint32_t(q[i + 1])) << 32;
    a = (a ^ x) * 0x100000001b3ull;
    b = (b + x) * 0xff51afd7ed558ccdull;
    b ^= b >> 29;
  }
  if (i < n) a = (a ^ uint32_t(q[i])) * 0x100000001b3ull;
  return {a ^ (a >> 31), b};
}

// How far apart two frames are, on about a thousand vertices spread over the
// coding order: a cheap screen for which reference is worth a trial. Stops
// early once at `limit` (a candidate no better than the best so far).
uint64_t SampledDistance(const int32_t* a, const int32_t* b, size_t vertices, uint64_t limit) {
  const size_t stride = std::max<size_t>(1, vertices / 1024);
  uint64_t d = 0;
  for (size_t v = 0; v < vertices && d < limit; v += stride)
    for (int k = 0; k < 3; ++k) d += uint64_t(std::abs(int64_t(a[3 * v + k]) - b[3 * v + k]));
  return d;
}
// The same on 64-bit codes (lossless positions), distances taken modulo
// 2^64 as the codes' arithmetic is, and the sum saturating.
uint64_t SampledDistance(const int64_t* a, const int64_t* b, size_t vertices, uint64_t limit) {
  const size_t stride = std::max<size_t>(1, vertices / 1024);
  uint64_t d = 0;
  for (size_t v = 0; v < vertices && d < limit; v += stride)
    for (int k = 0; k < 3; ++k) {
      const uint64_t diff = uint64_t(a[3 * v + k]) - uint64_t(b[3 * v + k]);
      d += std::min({diff, uint64_t(0) - diff, ~uint64_t(0) - d});
    }
  return d;
}

Fingerprint Mix(Fingerprint f, Fingerprint g) {
  return {(f.a ^ g.a) * 0x9e3779b97f4a7c15ull + 1, (f.b + g.b) * 0xff51afd7ed558ccdull};
}
Fingerprint FingerprintOf64(const int64_t* q, size_t n) {
  return FingerprintOf(reinterpret_cast<const int32_t*>(q), 2 * n);
}

// The step that keeps every value of `spec` within its tolerance, or 0
// where the array is better kept lossless: integers, non-finite values, a
// tolerance of 0, or one finer than the type's own precision over the range.
Result<double> StepFor(AttributeSpec* spec) {
  Tolerance& t = spec->tolerance;
  if (!IsFloatType(spec->type) || spec->has_non_finite) t = Tolerance{};
  if (t.mode == Tolerance::Mode::kRelative) {
    if (!spec->range)
      return Status(StatusCode::kInvalidArgument,
                    "array '" + spec->name + "': a relative tolerance needs the array's range");
    const double extent = (*spec->range)[1] - (*spec->range)[0];
    t = Tolerance{Tolerance::Mode::kAbsolute, t.value * extent};
    if (!std::isfinite(t.value)) t = Tolerance{};
  }
  if (t.mode != Tolerance::Mode::kAbsolute || !(t.value > 0)) {
    t = Tolerance{};
    return 0.0;
  }
  // A little under 2 x tolerance: the slack absorbs the rounding of the
  // decoded value to its type.
  double slack = t.value / 1024;
  if (spec->range) {
    // The spacing of the type's values at the range's largest magnitude:
    // a tolerance within a few of them gains nothing over lossless.
    const double largest = std::max(std::fabs((*spec->range)[0]), std::fabs((*spec->range)[1]));
    const double epsilon = spec->type == ValueType::kFloat32 ? 1.1920929e-7 : 2.220446049250313e-16;
    if (t.value < 4 * epsilon * largest) {
      t = Tolerance{};
      return 0.0;
    }
    // Rounding to the type moves a value by up to half its spacing there,
    // which can be more than the slack above: a temperature near 300 at
    // 1e-4 of a range of 40 would otherwise leave values no code keeps
    // within the tolerance.
    slack = std::max(slack, epsilon * largest);
  }
  return 2 * (t.value - slack);
}

// A frame's attributes against the declared ones and the mesh's counts.
Status CheckFrameAttributes(uint32_t frame, const std::vector<AttributeSpec>& specs, uint32_t num_vertices,
                          uint64_t num_cells, const FrameAttributes* attributes) {
  const std::string at = "frame " + std::to_string(frame) + ": ";
  const size_t declared = specs.size();
  const size_t given = attributes ? attributes->values.size() : 0;
  if (given != declared)
    return Status(StatusCode::kInvalidArgument, at + std::to_string(given) + " attribute arrays given, " +
                                                    std::to_string(declared) + " declared");
  for (size_t i = 0; i < declared; ++i) {
    const ArrayValues& v = attributes->values[i];
    const uint64_t expected = specs[i].association == Association::kPoint ? num_vertices : num_cells;
    if (v.tuples != expected)
      return Status(StatusCode::kInvalidArgument,
                    at + "array '" + specs[i].name + "' has " + std::to_string(v.tuples) + " tuples, not " +
                        std::to_string(expected));
    if (!v.data && expected) return Status(StatusCode::kInvalidArgument, at + "array '" + specs[i].name + "' has no values");
  }
  if (attributes)
    for (const LooseArray& a : attributes->loose) {
      const uint64_t values = a.tuples * a.components;
      const bool fits = a.type == ValueType::kString ? a.strings.size() == values
                                                     : a.values.size() == values * ValueTypeSize(a.type);
      if (a.components == 0 || a.components > format::kMaxComponents || !fits || a.type > ValueType::kString)
        return Status(StatusCode::kInvalidArgument, at + "loose array '" + a.name + "' does not hold tuples x components values");
    }
  return Status::Ok();
}

size_t StreamBytes(const std::vector<std::vector<uint8_t>>& streams) {
  size_t n = 0;
  for (const auto& s : streams) n += s.size();
  return n;
}

Status CheckOptions(const EncoderOptions& options) {
  if (options.step <= 0 && (options.bits < 1 || options.bits > format::kMaxBits))
    return Status(StatusCode::kInvalidArgument,
                  "bits must be 1.." + std::to_string(format::kMaxBits));
  if (options.step < 0 || !std::isfinite(options.step))
    return Status(StatusCode::kInvalidArgument, "step must be finite and positive");
  if (int(options.predictor) > int(Predictor::kAuto))
    return Status(StatusCode::kInvalidArgument, "unknown predictor");
  if (options.reference_window < 1 || options.reference_window > format::kMaxReferenceWindow)
    return Status(StatusCode::kInvalidArgument,
                  "reference window must be 1.." + std::to_string(format::kMaxReferenceWindow));
  if (options.pieces < 1 || options.pieces > kMaxPieces)
    return Status(StatusCode::kInvalidArgument, "pieces must be 1.." + std::to_string(kMaxPieces));
  return Status::Ok();
}

// EncoderOptions::pieces > 1: the mesh split, each piece coded by a
// PieceEncoder on the pool, the bytes put together by a PiecedFileWriter.
// The pieces open at the first frame, when the box they share is known.
struct PiecedEncoding {
  EncoderOptions options;
  std::vector<AttributeSpec> specs;   // as given
  std::vector<PieceLayout> layouts;
  std::vector<PolyMesh> meshes;       // until the pieces open
  std::vector<std::unique_ptr<PieceEncoder>> pieces;
  std::unique_ptr<PiecedFileWriter> writer;
  std::unique_ptr<ThreadPool> pool;
  double step = 0;
  // Per piece: its share of this frame (positions, then each attribute).
  std::vector<std::vector<std::vector<uint8_t>>> buffers;
  std::vector<std::vector<uint8_t>> bytes;

  Status OpenPieces(const Bounds& box) {
    EncoderOptions piece_options = options;
    piece_options.pieces = 1;
    piece_options.threads = 1;  // the pieces are the threads' work
    if (!options.lossless) piece_options.bounds = box;
    const size_t n = meshes.size();
    pieces.resize(n);
    std::vector<Status> status(n);
    pool->Run(n, [&](size_t k) {
      Result<std::unique_ptr<PieceEncoder>> e = PieceEncoder::Open(meshes[k], specs, piece_options);
      if (e.ok()) pieces[k] = e.take();
      else status[k] = e.status();
      meshes[k] = PolyMesh();
    });
    return FirstPieceFailure(status);
  }

  template <typename T>
  Status Push(const T* xyz, uint32_t num_points, double time, const FrameAttributes& attributes) {
    if (pieces.empty()) {
      Bounds box = options.bounds ? *options.bounds : FiniteBounds(xyz, num_points);
      if (!options.lossless) {
        EncoderOptions whole = options;
        whole.bounds = box;
        Result<Quantizer> q = Quantizer::Choose(whole, xyz, num_points);
        if (!q.ok()) return q.status();
        step = q.value().step;
      }
      Status s = OpenPieces(box);
      if (!s.ok()) return s;
    }
    const size_t n = pieces.size();
    buffers.resize(n);
    bytes.resize(n);
    std::vector<Status> status(n);
    pool->Run(n, [&](size_t k) {
      const PieceLayout& layout = layouts[k];
      std::vector<std::vector<uint8_t>>& buffer = buffers[k];
      buffer.resize(1 + specs.size());
      // Gathered in the piece's order: its points, its cells.
      auto gather = [](const void* from, size_t element, const auto& numbers, std::vector<uint8_t>* to) {
        to->resize(numbers.size() * element);
        const uint8_t* source = static_cast<const uint8_t*>(from);
        for (size_t i = 0; i < numbers.size(); ++i)
          std::copy_n(source + size_t(numbers[i]) * element, element, to->data() + i * element);
      };
      gather(xyz, 3 * sizeof(T), layout.points, &buffer[0]);
      FrameAttributes share;
      for (size_t i = 0; i < specs.size(); ++i) {
        const size_t element = ValueTypeSize(specs[i].type) * specs[i].components;
        const bool point = specs[i].association == Association::kPoint;
        if (point) gather(attributes.values[i].data, element, layout.points, &buffer[1 + i]);
        else gather(attributes.values[i].data, element, layout.cells, &buffer[1 + i]);
        share.values.push_back({buffer[1 + i].data(), point ? layout.points.size() : layout.cells.size()});
      }
      if (k == 0) share.loose = attributes.loose;  // loose arrays go whole, with piece 0
      status[k] = pieces[k]->PushFrame(reinterpret_cast<const T*>(buffer[0].data()), time, share);
      if (status[k].ok()) bytes[k] = pieces[k]->TakeBytes();
    });
    Status failed = FirstPieceFailure(status);
    return failed.ok() ? writer->AddFrame(time, bytes) : failed;
  }
};

}  // namespace

struct Encoder::Impl {
  Sink* sink = nullptr;
  EncoderOptions options;
  uint32_t num_vertices = 0, num_triangles = 0;
  Connectivity connectivity;
  std::vector<uint8_t> connectivity_payload;
  std::vector<std::pair<uint32_t, std::vector<uint8_t>>> extra_chunks;
  std::optional<Quantizer> quantizer;
  std::unique_ptr<FrameCodec> codec;
  FrameRing held;  // this frame and the references before it
  std::vector<IndexEntry> index;
  // Fingerprints of the coded frames' quantized positions, to find exact
  // repeats (looped animations, still scenes): two independent 64-bit
  // hashes, 16 bytes a distinct frame, as the index itself grows.
  // Per fingerprint: the coded frame and the fresh start it decodes from.
  struct CodedFrame {
    uint32_t frame, restart;
  };
  std::unordered_map<Fingerprint, CodedFrame, FingerprintHash> coded_frames;
  bool previous_was_copy = false;
  uint32_t restart = 0;  // the last fresh start (keyframe or frame after a copy)
  // The coded frame a player reading in order holds the models of: a copy
  // is worth it only when it costs that player at most two frame decodes.
  int64_t player_state = -1;
  Fingerprint previous_fingerprint{0, 0};
  uint64_t bytes_written = 0;
  bool header_written = false, finished = false;
  uint32_t header_features = 0;  // HEAD's required features, once written
  Status failure;  // sticky: after an error the encoder refuses more work
  // Opened with a PolyMesh: cells and attributes.
  bool with_attributes = false;
  std::vector<uint8_t> cells_payload, attribute_table;
  uint64_t num_cells = 0;
  CellOrder cell_order;
  std::vector<AttributeSpec> specs;  // as coded
  std::vector<AttributeStream> coded;  // positions first when lossless, then specs
  // Loose arrays by association and name: the frame that stored them last.
  // Per loose array (association, name): the frame that stored it last, its
  // index in that frame's list, and what it stored.
  struct LooseStored {
    uint32_t frame = 0, entry = 0;
    LooseArray array;
  };
  std::map<std::pair<int, std::string>, LooseStored> loose_stored;
  std::vector<int64_t*> attribute_slots;  // this frame's, per coded attribute
  // Per coded attribute, its own since a frame's attributes code at once:
  // the velocity rule's source as numbers, a candidate's offsets, the best.
  struct VelocityBuffers {
    std::vector<double> numbers, now_numbers, kinematic;  // the last two: 2.14's
    std::vector<int64_t> candidate, best;
  };
  std::vector<VelocityBuffers> velocity_buffers;
  std::unique_ptr<ThreadPool> attribute_pool;  // made at the first frame worth threads
  std::vector<double> converted_positions;
  std::vector<float> converted_floats;
  std::unique_ptr<PiecedEncoding> pieced;  // options.pieces > 1
  template <typename T>
  Status PushPieced(const T* xyz, double time, const std::vector<uint8_t>& extra, const FrameAttributes* attributes);

  // Lossless or "auto" positions are attribute 0 of each frame's section.
  bool PositionsInSection() const { return options.lossless || options.predictor == Predictor::kAuto; }

  void AddCoded(const AttributeInfo& info, const std::vector<uint32_t>* order,
                const std::vector<VertexRecord>* records) {
    // Every coding feature; the header names those the attributes can use.
    coded.emplace_back(info, order, records, options.reference_window,
                       AttributeCoding{true, true, true, true, true, true, true, true, true, true});
  }

  Status Emit(const std::vector<uint8_t>& bytes) {
    Status s = sink->Write(bytes.data(), bytes.size());
    if (s.ok()) bytes_written += bytes.size();
    return s;
  }

  Status WriteHeader() {
    FileHeader h;
    h.num_vertices = num_vertices;
    h.num_triangles = num_triangles;
    h.predictor = options.predictor;
    h.point_type = options.point_type;
    h.bits = options.step > 0 ? 0 : uint8_t(options.bits);
    if (quantizer) {
      h.step = quantizer->step;
      h.origin = quantizer->origin;
    }
    h.keyframe_interval = options.keyframe_interval;
    h.num_components = connectivity.num_components;
    if (options.reference_window > 1) {
      h.required_features |= format::kFeatureReferences;
      h.reference_window = options.reference_window;
    }
    if (connectivity.layout == MapLayout::kInputOrder) h.required_features |= format::kFeatureInputOrderMaps;
    if (connectivity.layout == MapLayout::kAdjacentFaces) h.required_features |= format::kFeatureAdjacentFaceOrder;
    if (connectivity.cursor_numbers) h.required_features |= format::kFeatureNumberRuns;
    if (connectivity.order_contexts) h.required_features |= format::kFeatureOrderContexts;
    if (with_attributes) h.required_features |= format::kFeatureCells;
    if (with_attributes || PositionsInSection())
      h.required_features |= format::kFeatureAttributes | format::kFeatureCompactFrames;
    // Only a file with coded values uses the neighbour contexts and the rate caps.
    if (!coded.empty())
      h.required_features |= format::kFeatureNeighbourContexts | format::kFeatureRateCaps |
                             format::kFeatureStillBlocks | format::kFeatureTrendRule | format::kFeatureValueTables |
                             format::kFeatureLeanFrames;
    // The ratio rule may code lossless floats.
    for (const AttributeStream& a : coded)
      if (LosslessFloats(a.info) != FloatBits::kNone) h.required_features |= format::kFeatureRatioRule;
    // The Replica rule may code three components.
    for (const AttributeStream& a : coded)
      if (a.info.spec.components == 3) h.required_features |= format::kFeatureReplicaRule;
    // 2.14: the kinematic rule, predictor 7 reading its source's frame too.
    if (VelocityPairs()) h.required_features |= format::kFeatureVelocityRule | format::kFeatureKinematicRule;
    if (options.predictor == Predictor::kAuto && !options.lossless) h.required_features |= format::kFeatureAutoPositions;
    if (options.lossless) {
      h.required_features |= format::kFeatureLosslessPositions;
      h.bits = 0;
      h.step = 1;  // unused
      h.origin = {0, 0, 0};
    }
    header_features = h.required_features;
    std::vector<uint8_t> bytes = Preamble(MinorFor(h.required_features));
    AppendChunk(format::kTagHeader, h.Serialize(), &bytes);
    AppendChunk(format::kTagConnectivity, connectivity_payload, &bytes);
    if (with_attributes) AppendChunk(format::kTagCells, cells_payload, &bytes);
    if (with_attributes || PositionsInSection())
      AppendChunk(format::kTagAttributes, attribute_table.empty() ? SerializeAttributeTable({}) : attribute_table,
                  &bytes);
    for (const auto& [tag, payload] : extra_chunks) AppendChunk(tag, payload, &bytes);
    extra_chunks.clear();
    header_written = true;
    // What only the chunks and the cell order needed.
    Release(connectivity_payload);
    Release(cells_payload);
    Release(connectivity.walk.parent);
    Release(connectivity.face_triangle);
    Release(connectivity.walk_input_vertex);
    return Emit(bytes);
  }

  // Codes `current` from the frame just before or, when a frame between
  // `oldest` and that one looks closer, from whichever of the two codes
  // smaller (both are tried on the same models). Returns the reference.
  uint32_t Code(const int32_t* current, uint32_t frame, bool fresh, bool keyframe, uint32_t oldest,
                std::vector<std::vector<uint8_t>>* streams) {
    // (A copy frame is held too: its slot has the positions it repeats.)
    const uint32_t previous = frame ? frame - 1 : 0;
    const int32_t* previous_values = frame == 0 ? current : held.Find(previous);
    uint32_t best = previous;
    if (!keyframe && !fresh) {
      // Only a frame at under 3/4 of the distance is worth a second encode:
      // smooth motion (the frame before is nearest) then costs one pass.
      uint64_t best_distance = SampledDistance(current, previous_values, num_vertices, ~0ull) * 3 / 4;
      for (uint32_t r = oldest; r + 1 < frame && best_distance > 0; ++r) {
        const uint64_t d = SampledDistance(current, held.Find(r), num_vertices, best_distance);
        if (d < best_distance) best_distance = d, best = r;
      }
    }
    if (best == previous) {
      *streams = codec->Encode(current, previous_values, keyframe, fresh);
      return previous;
    }
    FrameCodec trial = *codec;
    *streams = codec->Encode(current, previous_values, false, false);
    std::vector<std::vector<uint8_t>> older = trial.Encode(current, held.Find(best), false, false);
    if (StreamBytes(older) < StreamBytes(*streams)) {
      std::swap(*codec, trial);
      std::swap(*streams, older);
      return best;
    }
    return previous;
  }

  // Positions as the lossless path codes them: in the type of the first
  // frame, which later frames must match exactly.
  template <typename T>
  Status LosslessPositions(const T* xyz, uint32_t frame, const void** values) {
    AttributeStream& positions = coded[0];
    const ValueType pushed = std::is_same<T, float>::value ? ValueType::kFloat32 : ValueType::kFloat64;
    if (frame == 0) {
      positions.mapping.type = positions.info.spec.type = pushed;
      options.point_type = std::is_same<T, float>::value ? PointType::kFloat32 : PointType::kFloat64;
      // The ratio and Replica rules read the floats the integers are the
      // bits of, as the decoder will (by HEAD's point type).
      positions.codec->SetFloats(LosslessFloats(positions.info));
    }
    *values = xyz;
    if (positions.mapping.type == pushed) return Status::Ok();
    const size_t n = 3ull * num_vertices;
    if (positions.mapping.type == ValueType::kFloat64) {
      converted_positions.assign(xyz, xyz + n);
      *values = converted_positions.data();
      return Status::Ok();
    }
    converted_floats.resize(n);
    for (size_t i = 0; i < n; ++i) {
      converted_floats[i] = float(xyz[i]);
      if (!(double(converted_floats[i]) == double(xyz[i])) && !std::isnan(double(xyz[i])))
        return Status(StatusCode::kInvalidArgument,
                      "frame " + std::to_string(frame) + ", vertex " + std::to_string(i / 3) +
                          ": coordinate " + NumberText(xyz[i]) +
                          " is not a float32 value, as the first frame's points were");
    }
    *values = converted_floats.data();
    return Status::Ok();
  }

  // Lossless positions: the frame within reach that looks closest on the
  // sampled vertices, when it is under 3/4 of the distance to the frame
  // just before (else that one), as Code() screens quantized frames.
  uint32_t LosslessReference(uint32_t frame, uint32_t oldest) {
    const int64_t* current = attribute_slots[0];
    const uint32_t previous = frame - 1;
    uint32_t best = previous;
    uint64_t best_distance = SampledDistance(current, coded[0].held.Find(previous), num_vertices, ~0ull) / 4 * 3;
    for (uint32_t r = oldest; r + 1 < frame && best_distance > 0; ++r) {
      const uint64_t d = SampledDistance(current, coded[0].held.Find(r), num_vertices, best_distance);
      if (d < best_distance) best_distance = d, best = r;
    }
    if (best == previous) return previous;
    // Both tried on copies of the models; the smaller wins.
    auto trial = [&](uint32_t r) {
      AttributeCodec copy = *coded[0].codec;
      const int64_t* before = coded[0].held.Find(r);
      return StreamBytes(copy.Encode(current, before, copy.Choose(current, before)));
    };
    return trial(best) < trial(previous) ? best : previous;
  }

  // A frame coded with the models' finest rate at the base (5) and at the
  // finest cap (7), on copies of the models; the smaller is kept, with its
  // models. A steady field gains from slow adaptation, one that changes
  // from fast, and which one a frame is shows only in its bytes.
  static std::vector<std::vector<uint8_t>> EncodeAtBestRate(AttributeCodec* codec, const int64_t* values,
                                                            const int64_t* before, ValueRule* rule,
                                                            const int64_t* offsets) {
    AttributeCodec slow = *codec;
    ValueRule slow_rule = *rule;
    rule->rate_cap = format::kBaseRateCap;
    slow_rule.rate_cap = format::kFinestRateCap;  // 6 between them seldom wins by much
    std::vector<std::vector<uint8_t>> streams = codec->Encode(values, before, *rule, offsets);
    std::vector<std::vector<uint8_t>> slow_streams = slow.Encode(values, before, slow_rule, offsets);
    if (StreamBytes(slow_streams) >= StreamBytes(streams)) return streams;
    *codec = std::move(slow);
    *rule = slow_rule;
    return slow_streams;
  }

  // A frame predicted in space whose values are few (2.12): coded as it is
  // and as ranks on its value table, each on its own copy of the models;
  // the smaller is kept, with its models.
  static std::vector<std::vector<uint8_t>> EncodeOnBestTable(AttributeStream* a, const int64_t* values,
                                                             const int64_t* before,
                                                             const std::vector<int64_t>& table, ValueRule* rule,
                                                             CodedAttribute* c) {
    std::vector<int64_t> ranks(a->values);
    RanksOf(table, values, a->values, ranks.data());
    AttributeCodec ranked = *a->codec;
    ValueRule rank_rule = *rule;
    rank_rule.predictor = ValuePredictor::kSpace;  // ranks are no floats for the ratio rule
    std::vector<std::vector<uint8_t>> on_table = EncodeAtBestRate(&ranked, ranks.data(), nullptr, &rank_rule, nullptr);
    std::vector<std::vector<uint8_t>> table_streams = EncodeValueTable(table, a->codec->coding());
    std::vector<std::vector<uint8_t>> plain = EncodeAtBestRate(a->codec.get(), values, before, rule, nullptr);
    // The table's framing too: its length and its streams' sizes.
    size_t table_bytes = StreamBytes(table_streams) + ByteWriter::VarU64Bytes(table.size());
    for (const auto& s : table_streams) table_bytes += ByteWriter::VarU64Bytes(s.size());
    if (StreamBytes(on_table) + table_bytes >= StreamBytes(plain)) return plain;
    *a->codec = std::move(ranked);
    *rule = rank_rule;
    c->storage = AttributeStorage::kOnValueTable;
    c->table_values = table.size();
    for (auto& s : table_streams) on_table.push_back(std::move(s));
    return on_table;
  }

  // Whether an attribute may be predicted by another's velocity (2.8).
  bool VelocityPairs() const {
    for (size_t i = 0; i < coded.size(); ++i)
      for (size_t j = 0; j < coded.size(); ++j)
        if (i != j && VelocityPoints(coded[i].info) && VelocityPoints(coded[j].info)) return true;
    return false;
  }

  // The frame before `reference` of attribute i, which the trend rule
  // (2.11) reads: held, and within the run a frame of it (not fresh)
  // decodes in; null otherwise.
  const int64_t* TrendReach(size_t i, bool fresh, uint32_t reference) const {
    if (fresh || !(header_features & format::kFeatureTrendRule) || reference <= restart) return nullptr;
    return coded[i].held.Find(reference - 1);
  }

  // The velocity rule's offsets for attribute i against `reference`: from
  // the source whose fitted offsets leave the smallest residuals (by their
  // bit lengths), into velocity_buffers[i].best; null when none applies.
  // The sources: another three-component point attribute's values in the
  // reference (2.8), and the attribute's own change into the reference
  // (2.11, the trend rule: the source is the attribute itself). Reads only
  // held reference frames, so attributes ask at once.
  const int64_t* VelocityCandidate(size_t i, bool fresh, uint32_t reference, const int64_t* values,
                                   const int64_t* before, ValueRule* rule) {
    if (!before) return nullptr;
    const bool velocity = (header_features & format::kFeatureVelocityRule) && VelocityPoints(coded[i].info);
    const int64_t* before_reference = TrendReach(i, fresh, reference);
    if (!velocity && !before_reference) return nullptr;
    const FloatBits floats = LosslessFloats(coded[i].info);
    const size_t count = coded[i].values;
    uint64_t best_cost = ~uint64_t(0);
    VelocityBuffers& buffers = velocity_buffers[i];
    std::vector<double>& numbers = buffers.numbers;
    std::vector<int64_t>& offsets = buffers.candidate;
    offsets.resize(count);
    numbers.resize(count);
    // 2.11 stores the weights as float32s: the offsets are made with them
    // (a weight past float32's range, which no conversion may take, none).
    auto stored_weight = [&](double* weight) {
      if (!(header_features & format::kFeatureTrendRule)) return true;
      if (!(std::fabs(*weight) <= std::numeric_limits<float>::max())) return false;
      *weight = double(float(*weight));
      return true;
    };
    // Keeps the offsets of source j when they leave the smallest residuals.
    auto keep_cheapest = [&](size_t j, double weight, bool now, double now_weight) {
      uint64_t cost = 0;
      for (size_t v = 0; v < count; ++v)
        cost += MagnitudeBits(int64_t(uint64_t(values[v]) - uint64_t(before[v]) - uint64_t(offsets[v])));
      if (cost < best_cost) {
        best_cost = cost;
        rule->source = uint32_t(j);
        rule->weight = weight;
        rule->now = now;
        rule->now_weight = now_weight;
        buffers.best.swap(offsets);
        offsets.resize(count);
      }
    };
    auto try_source = [&](size_t j) {
      double weight = FitVelocityWeight(floats, values, before, numbers.data(), count);
      if (!stored_weight(&weight) || weight == 0) return;
      VelocityOffsets(floats, before, numbers.data(), weight, count, offsets.data());
      keep_cheapest(j, weight, false, 0);
    };
    // 2.14: the source in this frame too (its values are what the decoder
    // will have decoded first).
    auto try_kinematic = [&](size_t j, const int64_t* now) {
      const AttributeStream& source = coded[j];
      buffers.now_numbers.resize(count);
      buffers.kinematic.resize(count);
      NumbersOf(source.mapping, LosslessFloats(source.info) != FloatBits::kNone, now, count,
                buffers.now_numbers.data());
      double weight, now_weight;
      if (!FitKinematicWeights(floats, values, before, numbers.data(), buffers.now_numbers.data(), count, &weight,
                               &now_weight) ||
          !stored_weight(&weight) || !stored_weight(&now_weight) || now_weight == 0)
        return;
      KinematicNumbers(numbers.data(), buffers.now_numbers.data(), weight, now_weight, count,
                       buffers.kinematic.data());
      VelocityOffsets(floats, before, buffers.kinematic.data(), 1.0, count, offsets.data());
      keep_cheapest(j, weight, true, now_weight);
    };
    // The kinematic rule's targets: the positions of the attribute section,
    // whose sources (arrays) are then never targets themselves.
    const bool kinematic = (header_features & format::kFeatureKinematicRule) && i == 0 && PositionsInSection();
    for (size_t j = 0; velocity && j < coded.size(); ++j) {
      const AttributeStream& source = coded[j];
      const int64_t* driving = source.held.Find(reference);
      if (j == i || !VelocityPoints(source.info) || !driving || source.values != count) continue;
      NumbersOf(source.mapping, LosslessFloats(source.info) != FloatBits::kNone, driving, count, numbers.data());
      try_source(j);
      if (kinematic && source.codec->num_streams() == coded[i].codec->num_streams()) try_kinematic(j, attribute_slots[j]);
    }
    if (before_reference) {
      TrendNumbers(floats, before, before_reference, count, numbers.data());
      try_source(i);
    }
    return best_cost == ~uint64_t(0) ? nullptr : buffers.best.data();
  }

  // Attribute section of a coded frame predicted from `reference`. Each
  // attribute reads its own state and held frames alone, so a frame large
  // enough codes them at once; the bytes are the same on any thread count.
  void CodeAttributes(bool keyframe, bool fresh, uint32_t reference,
                      std::vector<CodedAttribute>* section,
                      std::vector<std::vector<std::vector<uint8_t>>>* streams, std::vector<uint8_t>* shared) {
    section->assign(coded.size(), CodedAttribute());
    streams->assign(coded.size(), {});
    velocity_buffers.resize(coded.size());
    auto code = [&](size_t i) {
      AttributeStream& a = coded[i];
      const int64_t* values = attribute_slots[i];
      const int64_t* before = keyframe ? nullptr : a.held.Find(reference);
      if (fresh) a.codec->Reset();
      CodedAttribute& c = (*section)[i];
      if (before && std::equal(values, values + a.values, before)) {
        c.storage = AttributeStorage::kSameAsReference;
        return;
      }
      ValueRule velocity;
      const int64_t* offsets = VelocityCandidate(i, fresh, reference, values, before, &velocity);
      ValueRule rule = a.codec->Choose(values, before, offsets);
      if (rule.predictor == ValuePredictor::kVelocity) {
        rule.source = velocity.source;
        rule.weight = velocity.weight;
        rule.now = velocity.now;
        rule.now_weight = velocity.now_weight;
      } else {
        offsets = nullptr;
      }
      std::vector<int64_t> table;
      const bool space = rule.predictor == ValuePredictor::kSpace || rule.predictor == ValuePredictor::kRatio;
      if ((header_features & format::kFeatureValueTables) && space && SparseValues(values, a.values, &table))
        (*streams)[i] = EncodeOnBestTable(&a, values, before, table, &rule, &c);
      else
        (*streams)[i] = EncodeAtBestRate(a.codec.get(), values, before, &rule, offsets);
      c.predictor = uint8_t(rule.predictor);
      c.source = rule.source;
      c.weight = rule.weight;
      c.now = rule.predictor == ValuePredictor::kVelocity && rule.now;
      c.now_weight = rule.now_weight;
      c.weights[0] = rule.change_weight;
      c.weights[1] = rule.space_weight;
      c.rate_cap = rule.rate_cap;
    };
    size_t frame_values = 0;
    for (const AttributeStream& a : coded) frame_values += a.values;
    RunFrameParts(&attribute_pool, options.threads, coded.size(), frame_values, coded.size(), code);
    // 2.13: the attributes coded on one stream go on the frame's shared
    // stream, in order; each had its own only to be sized.
    shared->clear();
    if (!(header_features & format::kFeatureLeanFrames)) return;
    RansEncoder shared_coder;
    bool any = false;
    // In order, the kinematic rule's targets (2.14) after the others.
    for (const bool now : {false, true})
      for (size_t i = 0; i < coded.size(); ++i) {
        const CodedAttribute& c = (*section)[i];
        if (c.storage == AttributeStorage::kSameAsReference || coded[i].codec->num_streams() != 1 || c.now != now)
          continue;
        shared_coder.Append(coded[i].codec->last_steps());
        (*streams)[i].erase((*streams)[i].begin());  // a value table's streams stay its own
        any = true;
      }
    if (any) *shared = shared_coder.Finish();
  }

  std::vector<LooseEntry> LooseEntries(uint32_t frame, const std::vector<LooseArray>& arrays) {
    std::vector<LooseEntry> entries;
    for (const LooseArray& a : arrays) {
      LooseEntry e;
      e.array = a;
      e.frame = frame;
      e.entry = uint32_t(entries.size());
      LooseStored& stored = loose_stored[{int(a.association), a.name}];
      if (frame > 0 && stored.array == a && stored.frame < frame) {
        e.stored_here = false;
        e.frame = stored.frame;
        e.entry = stored.entry;
        e.array.values.clear();
        e.array.strings.clear();
      } else {
        stored = {frame, e.entry, a};
      }
      entries.push_back(std::move(e));
    }
    return entries;
  }

  Status CheckAttributes(uint32_t frame, const FrameAttributes* attributes) const {
    return CheckFrameAttributes(frame, specs, num_vertices, num_cells, attributes);
  }

  template <typename T>
  Status Push(const T* xyz, double time, const std::vector<uint8_t>& extra,
              const FrameAttributes* attributes) {
    if (!failure.ok()) return failure;
    if (finished) return Status(StatusCode::kInvalidArgument, "encoder already finished");
    const uint32_t frame = uint32_t(index.size());
    if (!std::isfinite(time))
      return Status(StatusCode::kInvalidArgument, "frame " + std::to_string(frame) + ": time is not finite");
    if (frame > 0 && !(time > index.back().time))
      return Status(StatusCode::kInvalidArgument,
                    "frame " + std::to_string(frame) + ": time " + NumberText(time) +
                        " does not increase (previous " + NumberText(index.back().time) + ")");
    if (frame >= format::kMaxFrames) return Status(StatusCode::kInvalidArgument, "too many frames");
    if (!xyz && num_vertices) return Status(StatusCode::kInvalidArgument, "no coordinates");
    if (attributes && !with_attributes)
      return Status(StatusCode::kInvalidArgument, "attributes need an encoder opened with a PolyMesh");
    Status s;
    if (with_attributes && !(s = CheckAttributes(frame, attributes)).ok()) return s;
    const bool lossless = options.lossless, in_section = PositionsInSection();
    if (!lossless && !quantizer) {
      Result<Quantizer> q = Quantizer::Choose(options, xyz, num_vertices);
      if (!q.ok()) return q.status();
      quantizer = q.value();
    }
    // The slots held frames older than any reference: a refused frame
    // leaves the stream valid.
    int32_t* current = lossless ? nullptr : held.Slot(frame);
    if (!lossless && !(s = quantizer->Quantize(xyz, connectivity.order.input_vertex, frame, current)).ok())
      return s;
    attribute_slots.resize(coded.size());
    for (size_t i = 0; i < coded.size(); ++i) {
      AttributeStream& a = coded[i];
      attribute_slots[i] = a.held.Slot(frame);
      const void* values = nullptr;
      const bool is_positions = in_section && i == 0;
      if (is_positions && !lossless) {  // auto: the quantized positions, widened
        for (size_t v = 0; v < 3ull * num_vertices; ++v) attribute_slots[0][v] = current[v];
        continue;
      }
      if (is_positions) {
        if (!(s = LosslessPositions(xyz, frame, &values)).ok()) return s;
      } else {
        values = attributes->values[i - (in_section ? 1 : 0)].data;
      }
      s = a.mapping.ToCodes(values, *a.order, a.info.spec.components, attribute_slots[i]);
      if (!s.ok())
        return Status(s.code(), "frame " + std::to_string(frame) + ", " +
                                    (is_positions ? std::string("points") : "array '" + a.info.spec.name + "'") +
                                    ": " + s.message());
    }
    if (!header_written && !(s = WriteHeader()).ok()) return failure = s;
    const bool keyframe = FileHeader::IsKeyframe(frame, options.keyframe_interval);
    Fingerprint fingerprint = lossless ? Fingerprint{1, 2} : FingerprintOf(current, 3ull * num_vertices);
    for (size_t i = 0; i < coded.size(); ++i)
      fingerprint = Mix(fingerprint, FingerprintOf64(attribute_slots[i], coded[i].values));
    // References reach back to the run's fresh start, within the window.
    const bool fresh = keyframe || previous_was_copy;
    const uint32_t oldest_reference =
        fresh ? frame
              : std::max<uint32_t>(restart, frame - std::min(frame, options.reference_window));
    // A repeat of the frame just before is cheap to code (zero residuals, the
    // models keep learning); a copy pays off for older repeats (loops).
    const bool still = frame > 0 && fingerprint == previous_fingerprint;
    const auto repeat = keyframe || still ? coded_frames.end() : coded_frames.find(fingerprint);
    uint32_t copy_of = format::kNotACopy;
    if (repeat != coded_frames.end()) {
      const CodedFrame& source = repeat->second;
      const bool on_the_way = player_state >= source.restart && player_state < source.frame;
      const int64_t decodes = on_the_way ? source.frame - player_state : source.frame - source.restart + 1;
      // A repeat within reach of a reference is coded from it instead (all
      // residuals zero), so the models go on learning.
      const bool in_reach = source.frame >= oldest_reference && source.restart == restart;
      if (decodes <= 2 && !in_reach) copy_of = source.frame;
    }
    std::vector<std::vector<uint8_t>> streams;
    std::vector<CodedAttribute> section;
    std::vector<std::vector<std::vector<uint8_t>>> section_streams;
    std::vector<uint8_t> shared_stream;
    uint8_t flags = keyframe ? format::kFrameFlagKeyframe : 0;
    uint32_t reference = frame - 1;
    if (copy_of != format::kNotACopy) {
      // An exact repeat: name the frame, code nothing.
      streams = FrameChunk::CopyStreams(copy_of);
      flags |= format::kFrameFlagCopy;
    } else {
      if (!in_section) reference = Code(current, frame, fresh, keyframe, oldest_reference, &streams);
      else if (!keyframe && !fresh) reference = LosslessReference(frame, oldest_reference);
      if (reference + 1 != frame && !keyframe) flags |= format::kFrameFlagReference;
      CodeAttributes(keyframe, fresh, reference, &section, &section_streams, &shared_stream);
      if (fresh) restart = frame;
      coded_frames.emplace(fingerprint, CodedFrame{frame, restart});
    }
    std::vector<uint8_t> attribute_bytes;
    const bool has_section = with_attributes || in_section;
    if (has_section)
      SerializeAttributeSection(section, section_streams,
                                LooseEntries(frame, attributes ? attributes->loose : std::vector<LooseArray>{}),
                                header_features, &attribute_bytes, shared_stream);
    std::vector<uint8_t> chunk;
    AppendChunk(format::kTagFrame,
                FrameChunk::Serialize(frame, time, flags, reference, extra, streams,
                                      has_section ? &attribute_bytes : nullptr,
                                      header_features & format::kFeatureCompactFrames),
                &chunk);
    const uint64_t offset = bytes_written;
    if (!(s = Emit(chunk)).ok() || !(s = sink->Flush()).ok()) return failure = s;
    if (!lossless) held.Hold(frame);  // (auto: the quantized frame, for the fingerprint)
    for (AttributeStream& a : coded) a.held.Hold(frame);
    previous_was_copy = copy_of != format::kNotACopy;
    previous_fingerprint = fingerprint;
    player_state = previous_was_copy ? copy_of : frame;
    index.push_back({time, offset, copy_of});
    return Status::Ok();
  }
};

Encoder::Encoder() : impl_(new Impl) {}
Encoder::~Encoder() = default;

// EncoderOptions::predictor kDefault as coded: auto in a file that codes
// attributes, ELP otherwise (lossless positions take no predictor).
static EncoderOptions Resolved(EncoderOptions options, bool codes_attributes) {
  if (options.predictor == Predictor::kDefault)
    options.predictor = codes_attributes && !options.lossless ? Predictor::kAuto : Predictor::kElp;
  return options;
}

Result<std::unique_ptr<Encoder>> Encoder::Open(Sink* sink, const Mesh& mesh, const EncoderOptions& given) {
  const EncoderOptions options = Resolved(given, false);
  if (!sink) return Status(StatusCode::kInvalidArgument, "no sink");
  if (mesh.num_vertices > format::kMaxVertices || mesh.num_triangles() > format::kMaxTriangles)
    return Status(StatusCode::kInvalidArgument, "mesh too large for this format version");
  Status checked = CheckOptions(options);
  if (!checked.ok()) return checked;
  if (options.pieces > 1) {  // pieces go through cells
    PolyMesh poly;
    poly.num_points = mesh.num_vertices;
    poly.cells = CellsOfTriangles(mesh.triangles);
    return Open(sink, poly, {}, options);
  }
  std::unique_ptr<Encoder> encoder(new Encoder());
  Impl& d = *encoder->impl_;
  d.sink = sink;
  d.options = options;
  // The space predictor uses no earlier frame: it has no reference to reach,
  // and its files (and players) hold two frames.
  if (options.predictor == Predictor::kSpace) d.options.reference_window = 1;
  d.num_vertices = mesh.num_vertices;
  d.num_triangles = mesh.num_triangles();
  Result<Connectivity> c = Status(StatusCode::kInvalidArgument, "mesh too large for memory");
  try {
    c = EncodeConnectivity(mesh, &d.connectivity_payload);
  } catch (const std::bad_alloc&) {
  }
  if (!c.ok()) return c.status();
  d.connectivity = c.take();
  Release(d.connectivity.triangles);  // the encoder needs the order only
  // (The frame codec is not used for positions in the attribute section.)
  d.codec.reset(new FrameCodec(&d.connectivity.order.records,
                               options.predictor == Predictor::kAuto ? Predictor::kElp : options.predictor));
  if (!options.lossless) d.held = FrameRing(d.options.reference_window, 3ull * mesh.num_vertices);
  if (d.PositionsInSection()) {
    // Auto: the quantized integers as they are.
    const AttributeInfo positions =
        PositionsAttribute(!options.lossless ? ValueType::kInt32
                           : options.point_type == PointType::kFloat64 ? ValueType::kFloat64
                                                                       : ValueType::kFloat32);
    d.AddCoded(positions, &d.connectivity.order.input_vertex, &d.connectivity.order.records);
  }
  return encoder;
}

Result<std::unique_ptr<Encoder>> Encoder::Open(Sink* sink, const PolyMesh& poly,
                                               const std::vector<AttributeSpec>& attributes,
                                               const EncoderOptions& given) {
  const EncoderOptions options = Resolved(given, !attributes.empty());
  Result<CellTriangles> cells = Status(StatusCode::kInvalidArgument, "cells too large for memory");
  try {
    cells = TriangulateCells(poly.cells, poly.num_points);
  } catch (const std::bad_alloc&) {
  }
  if (!cells.ok()) return cells.status();
  std::vector<AttributeSpec> specs = attributes;
  if (options.pieces > 1) {
    Status checked = CheckOptions(options);
    if (!checked.ok()) return checked;
  }
  std::set<std::pair<int, std::string>> names;
  bool any_cell = false;
  for (AttributeSpec& spec : specs) {
    const std::string what = "array '" + spec.name + "': ";
    if (spec.association != Association::kPoint && spec.association != Association::kCell)
      return Status(StatusCode::kInvalidArgument, what + "only point and cell arrays are coded (field data goes as loose arrays)");
    if (spec.type >= ValueType::kString)
      return Status(StatusCode::kInvalidArgument, what + "only numeric arrays are coded (strings go as loose arrays)");
    if (spec.components < 1 || spec.components > format::kMaxComponents)
      return Status(StatusCode::kInvalidArgument, what + "components must be 1.." + std::to_string(format::kMaxComponents));
    if (!names.insert({int(spec.association), spec.name}).second)
      return Status(StatusCode::kInvalidArgument, what + "declared twice");
    if (!(spec.tolerance.value >= 0) || !std::isfinite(spec.tolerance.value))
      return Status(StatusCode::kInvalidArgument, what + "tolerance must be finite and not negative");
    any_cell = any_cell || spec.association == Association::kCell;
  }
  if (options.pieces > 1) return OpenPieced(sink, poly, attributes, specs, options);
  Mesh mesh;
  mesh.num_vertices = poly.num_points;
  mesh.triangles = std::move(cells.value().triangles);
  // Made again for the cell order, after the connectivity's peak.
  Release(cells.value().triangle_cell);
  Result<std::unique_ptr<Encoder>> opened = Open(sink, mesh, options);
  if (!opened.ok()) return opened;
  Impl& d = *opened.value()->impl_;
  d.with_attributes = true;
  d.num_cells = poly.cells.num_cells();
  d.cells_payload = SerializeCells(poly.cells);
  if (d.cells_payload.size() > format::kMaxChunkPayload)
    return Status(StatusCode::kInvalidArgument, "too many cells for one file");
  if (any_cell) {
    Result<CellOrder> order = BuildCellOrder(d.connectivity, TriangleCells(poly.cells), d.num_cells);
    if (!order.ok()) return order.status();
    d.cell_order = order.take();
  }
  std::vector<AttributeInfo> table;
  for (AttributeSpec& spec : specs) {
    AttributeInfo info;
    Result<double> step = StepFor(&spec);
    if (!step.ok()) return step.status();
    info.spec = spec;
    info.step = step.value();
    info.max_error = info.step > 0 ? spec.tolerance.value : 0;
    const bool point = spec.association == Association::kPoint;
    d.AddCoded(info, point ? &d.connectivity.order.input_vertex : &d.cell_order.input_cell,
               point ? &d.connectivity.order.records : &d.cell_order.records);
    table.push_back(info);
  }
  d.specs = specs;
  d.attribute_table = SerializeAttributeTable(table);
  return opened;
}

Result<std::unique_ptr<Encoder>> Encoder::OpenPieced(Sink* sink, const PolyMesh& poly,
                                                     const std::vector<AttributeSpec>& attributes,
                                                     std::vector<AttributeSpec> specs, const EncoderOptions& options) {
  if (!sink) return Status(StatusCode::kInvalidArgument, "no sink");
  if (poly.num_points > format::kMaxVertices) return Status(StatusCode::kInvalidArgument, "mesh too large for this format version");
  for (AttributeSpec& spec : specs) {  // as the pieces will code them
    Result<double> step = StepFor(&spec);
    if (!step.ok()) return step.status();
  }
  std::unique_ptr<Encoder> encoder(new Encoder());
  Impl& d = *encoder->impl_;
  d.options = options;
  d.sink = sink;
  d.num_vertices = poly.num_points;
  d.num_cells = poly.cells.num_cells();
  d.with_attributes = true;
  d.specs = std::move(specs);
  d.pieced.reset(new PiecedEncoding());
  PiecedEncoding& p = *d.pieced;
  p.options = options;
  p.specs = attributes;
  Result<std::vector<PieceLayout>> layouts = Status(StatusCode::kInvalidArgument, "mesh too large for memory");
  try {
    layouts = PartitionCells(poly.cells, poly.num_points, options.pieces);
    if (layouts.ok())
      for (const PieceLayout& layout : layouts.value()) p.meshes.push_back(ExtractPiece(poly.cells, layout));
  } catch (const std::bad_alloc&) {
    layouts = Status(StatusCode::kInvalidArgument, "mesh too large for memory");
  }
  if (!layouts.ok()) return layouts.status();
  p.layouts = layouts.take();
  const CellSequence sequence(poly.cells);
  Result<std::unique_ptr<PiecedFileWriter>> writer = PiecedFileWriter::Open(sink, poly.num_points, sequence.counts(), p.layouts);
  if (!writer.ok()) return writer.status();
  p.writer = writer.take();
  p.pool.reset(new ThreadPool(options.threads, p.layouts.size()));
  return encoder;
}

Status Encoder::AddChunk(uint32_t tag, const std::vector<uint8_t>& payload) {
  if (impl_->pieced) return impl_->pieced->writer->AddChunk(tag, payload);
  if (IsCodecChunkTag(tag))
    return Status(StatusCode::kInvalidArgument, "chunk tag '" + TagName(tag) + "' is the codec's own");
  if (impl_->header_written)
    return Status(StatusCode::kInvalidArgument, "chunks must be added before the first frame");
  if (payload.size() > format::kMaxChunkPayload)
    return Status(StatusCode::kInvalidArgument, "chunk too large");
  impl_->extra_chunks.emplace_back(tag, payload);
  return Status::Ok();
}

template <typename T>
Status Encoder::Impl::PushPieced(const T* xyz, double time, const std::vector<uint8_t>& extra,
                                 const FrameAttributes* attributes) {
  if (!failure.ok()) return failure;
  if (finished) return Status(StatusCode::kInvalidArgument, "encoder already finished");
  const uint32_t frame = pieced->writer->frames_written();
  if (!extra.empty())
    return Status(StatusCode::kInvalidArgument, "per-frame extra bytes cannot go with pieces (use loose arrays)");
  if (!xyz && num_vertices) return Status(StatusCode::kInvalidArgument, "no coordinates");
  const FrameAttributes none;
  Status s = CheckAttributes(frame, attributes ? attributes : &none);
  if (!s.ok()) return s;
  s = pieced->Push(xyz, num_vertices, time, attributes ? *attributes : none);
  // A piece that refused its frame has coded nothing; one that failed
  // later, or a failed write, breaks the stream.
  if (!s.ok() && (frame == 0 || s.code() != StatusCode::kInvalidArgument)) failure = s;
  return s;
}

Status Encoder::PushFrame(const float* xyz, double time, const std::vector<uint8_t>& extra) {
  return impl_->pieced ? impl_->PushPieced(xyz, time, extra, nullptr) : impl_->Push(xyz, time, extra, nullptr);
}
Status Encoder::PushFrame(const double* xyz, double time, const std::vector<uint8_t>& extra) {
  return impl_->pieced ? impl_->PushPieced(xyz, time, extra, nullptr) : impl_->Push(xyz, time, extra, nullptr);
}
Status Encoder::PushFrame(const float* xyz, double time, const FrameAttributes& attributes) {
  return impl_->pieced ? impl_->PushPieced(xyz, time, {}, &attributes) : impl_->Push(xyz, time, {}, &attributes);
}
Status Encoder::PushFrame(const double* xyz, double time, const FrameAttributes& attributes) {
  return impl_->pieced ? impl_->PushPieced(xyz, time, {}, &attributes) : impl_->Push(xyz, time, {}, &attributes);
}
const std::vector<AttributeSpec>& Encoder::attributes() const { return impl_->specs; }

Status Encoder::Finish() {
  Impl& d = *impl_;
  if (!d.failure.ok()) return d.failure;
  if (d.finished) return Status::Ok();
  if (d.pieced) {
    Status s = d.pieced->writer->Finish();
    if (!s.ok()) return d.failure = s;
    d.finished = true;
    return s;
  }
  if (d.index.empty())
    return d.failure = Status(StatusCode::kInvalidArgument, "no frames were pushed");
  Status s = d.Emit(FileTail(format::kTagIndex, SerializeIndex(d.index, d.bytes_written), d.bytes_written));
  if (s.ok()) s = d.sink->Commit();
  if (!s.ok()) return d.failure = s;
  d.finished = true;
  return Status::Ok();
}

uint32_t Encoder::frames_written() const {
  return impl_->pieced ? impl_->pieced->writer->frames_written() : uint32_t(impl_->index.size());
}
Predictor Encoder::predictor() const {
  return impl_->pieced ? impl_->pieced->options.predictor : impl_->options.predictor;
}
double Encoder::step() const {
  if (impl_->pieced) return impl_->pieced->step;
  return impl_->quantizer ? impl_->quantizer->step : 0.0;
}
uint64_t Encoder::bytes_written() const {
  return impl_->pieced ? impl_->pieced->writer->bytes_written() : impl_->bytes_written;
}

// ---------------------------------------------------------------------------
// PieceEncoder: an ordinary stream into memory, drained frame by frame.

struct PieceEncoder::Impl {
  MemorySink sink;
  std::unique_ptr<Encoder> encoder;
};

PieceEncoder::PieceEncoder() : impl_(new Impl) {}
PieceEncoder::~PieceEncoder() = default;

Result<std::unique_ptr<PieceEncoder>> PieceEncoder::Open(const PolyMesh& mesh,
                                                         const std::vector<AttributeSpec>& attributes,
                                                         const EncoderOptions& options) {
  if (options.pieces != 1) return Status(StatusCode::kInvalidArgument, "a piece is coded whole (pieces must be 1)");
  if (!options.lossless && !options.bounds)
    return Status(StatusCode::kInvalidArgument,
                  "a piece needs the bounds every piece shares (EncoderOptions::bounds), so that they share one quantization");
  std::unique_ptr<PieceEncoder> piece(new PieceEncoder());
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&piece->impl_->sink, mesh, attributes, options);
  if (!e.ok()) return e.status();
  piece->impl_->encoder = e.take();
  return piece;
}

Status PieceEncoder::PushFrame(const float* xyz, double time, const FrameAttributes& attributes) {
  return impl_->encoder->PushFrame(xyz, time, attributes);
}
Status PieceEncoder::PushFrame(const double* xyz, double time, const FrameAttributes& attributes) {
  return impl_->encoder->PushFrame(xyz, time, attributes);
}

std::vector<uint8_t> PieceEncoder::TakeBytes() {
  return impl_->sink.TakeBytes();
}

const std::vector<AttributeSpec>& PieceEncoder::attributes() const { return impl_->encoder->attributes(); }

}  // namespace dynapack
