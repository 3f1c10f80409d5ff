#include <cmath>
#include <new>
#include <string>
#include <unordered_map>

#include "bytes.h"
#include "connectivity_codec.h"
#include "container.h"
#include "format.h"
#include "frame_codec.h"
#include "frame_ring.h"
#include "quantizer.h"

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

size_t StreamBytes(const std::vector<std::vector<uint8_t>>& streams) {
  size_t n = 0;
  for (const auto& s : streams) n += s.size();
  return n;
}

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
  Status failure;  // sticky: after an error the encoder refuses more work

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
    h.step = quantizer->step;
    h.origin = quantizer->origin;
    h.keyframe_interval = options.keyframe_interval;
    h.num_components = connectivity.num_components;
    if (options.reference_window > 1) {
      h.required_features |= format::kFeatureReferences;
      h.reference_window = options.reference_window;
    }
    if (connectivity.input_order_maps) h.required_features |= format::kFeatureInputOrderMaps;
    std::vector<uint8_t> bytes = Preamble();
    AppendChunk(format::kTagHeader, h.Serialize(), &bytes);
    AppendChunk(format::kTagConnectivity, connectivity_payload, &bytes);
    for (const auto& [tag, payload] : extra_chunks) AppendChunk(tag, payload, &bytes);
    extra_chunks.clear();
    header_written = true;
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

  template <typename T>
  Status Push(const T* xyz, double time, const std::vector<uint8_t>& extra) {
    if (!failure.ok()) return failure;
    if (finished) return Status(StatusCode::kInvalidArgument, "encoder already finished");
    const uint32_t frame = uint32_t(index.size());
    if (!std::isfinite(time))
      return Status(StatusCode::kInvalidArgument, "frame " + std::to_string(frame) + ": time is not finite");
    if (frame > 0 && !(time > index.back().time))
      return Status(StatusCode::kInvalidArgument,
                    "frame " + std::to_string(frame) + ": time " + std::to_string(time) +
                        " does not increase (previous " + std::to_string(index.back().time) + ")");
    if (frame >= format::kMaxFrames) return Status(StatusCode::kInvalidArgument, "too many frames");
    if (!xyz && num_vertices) return Status(StatusCode::kInvalidArgument, "no coordinates");
    if (!quantizer) {
      Result<Quantizer> q = Quantizer::Choose(options, xyz, num_vertices);
      if (!q.ok()) return q.status();
      quantizer = q.value();
    }
    // The slot held a frame older than any reference: a refused frame
    // leaves the stream valid.
    int32_t* current = held.Slot(frame);
    Status s = quantizer->Quantize(xyz, connectivity.order.input_vertex, frame, current);
    if (!s.ok()) return s;
    if (!header_written && !(s = WriteHeader()).ok()) return failure = s;
    const bool keyframe = FileHeader::IsKeyframe(frame, options.keyframe_interval);
    const Fingerprint fingerprint = FingerprintOf(current, 3ull * num_vertices);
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
    uint8_t flags = keyframe ? format::kFrameFlagKeyframe : 0;
    uint32_t reference = frame - 1;
    if (copy_of != format::kNotACopy) {
      // An exact repeat: name the frame, code nothing.
      streams.emplace_back(4);
      for (int k = 0; k < 4; ++k) streams[0][k] = uint8_t(copy_of >> (8 * k));
      flags |= format::kFrameFlagCopy;
    } else {
      reference = Code(current, frame, fresh, keyframe, oldest_reference, &streams);
      if (reference + 1 != frame && !keyframe) flags |= format::kFrameFlagReference;
      if (fresh) restart = frame;
      coded_frames.emplace(fingerprint, CodedFrame{frame, restart});
    }
    std::vector<uint8_t> chunk;
    AppendChunk(format::kTagFrame,
                FrameChunk::Serialize(frame, time, flags, reference, extra, streams), &chunk);
    const uint64_t offset = bytes_written;
    if (!(s = Emit(chunk)).ok() || !(s = sink->Flush()).ok()) return failure = s;
    held.Hold(frame);
    previous_was_copy = copy_of != format::kNotACopy;
    previous_fingerprint = fingerprint;
    player_state = previous_was_copy ? copy_of : frame;
    index.push_back({time, offset, copy_of});
    return Status::Ok();
  }
};

Encoder::Encoder() : impl_(new Impl) {}
Encoder::~Encoder() = default;

Result<std::unique_ptr<Encoder>> Encoder::Open(Sink* sink, const Mesh& mesh,
                                               const EncoderOptions& options) {
  if (!sink) return Status(StatusCode::kInvalidArgument, "no sink");
  if (mesh.num_vertices > format::kMaxVertices || mesh.num_triangles() > format::kMaxTriangles)
    return Status(StatusCode::kInvalidArgument, "mesh too large for this format version");
  if (options.step <= 0 && (options.bits < 1 || options.bits > format::kMaxBits))
    return Status(StatusCode::kInvalidArgument,
                  "bits must be 1.." + std::to_string(format::kMaxBits));
  if (options.step < 0 || !std::isfinite(options.step))
    return Status(StatusCode::kInvalidArgument, "step must be finite and positive");
  if (int(options.predictor) > int(Predictor::kReplica))
    return Status(StatusCode::kInvalidArgument, "unknown predictor");
  if (options.reference_window < 1 || options.reference_window > format::kMaxReferenceWindow)
    return Status(StatusCode::kInvalidArgument,
                  "reference window must be 1.." + std::to_string(format::kMaxReferenceWindow));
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
  d.connectivity.triangles.clear();  // the encoder needs the order only
  d.codec.reset(new FrameCodec(&d.connectivity.order.records, options.predictor));
  d.held = FrameRing(d.options.reference_window, 3ull * mesh.num_vertices);
  return encoder;
}

Status Encoder::AddChunk(uint32_t tag, const std::vector<uint8_t>& payload) {
  for (uint32_t own : {format::kTagHeader, format::kTagConnectivity, format::kTagFrame,
                       format::kTagIndex, format::kTagTrailer})
    if (tag == own)
      return Status(StatusCode::kInvalidArgument, "chunk tag '" + TagName(tag) + "' is the codec's own");
  if (impl_->header_written)
    return Status(StatusCode::kInvalidArgument, "chunks must be added before the first frame");
  if (payload.size() > format::kMaxChunkPayload)
    return Status(StatusCode::kInvalidArgument, "chunk too large");
  impl_->extra_chunks.emplace_back(tag, payload);
  return Status::Ok();
}

Status Encoder::PushFrame(const float* xyz, double time, const std::vector<uint8_t>& extra) {
  return impl_->Push(xyz, time, extra);
}
Status Encoder::PushFrame(const double* xyz, double time, const std::vector<uint8_t>& extra) {
  return impl_->Push(xyz, time, extra);
}

Status Encoder::Finish() {
  Impl& d = *impl_;
  if (!d.failure.ok()) return d.failure;
  if (d.finished) return Status::Ok();
  if (d.index.empty())
    return d.failure = Status(StatusCode::kInvalidArgument, "no frames were pushed");
  std::vector<uint8_t> tail;
  const uint64_t index_offset = d.bytes_written;
  AppendChunk(format::kTagIndex, SerializeIndex(d.index, index_offset), &tail);
  const std::vector<uint8_t> trailer = TrailerChunk(index_offset);
  tail.insert(tail.end(), trailer.begin(), trailer.end());
  Status s = d.Emit(tail);
  if (s.ok()) s = d.sink->Commit();
  if (!s.ok()) return d.failure = s;
  d.finished = true;
  return Status::Ok();
}

uint32_t Encoder::frames_written() const { return uint32_t(impl_->index.size()); }
double Encoder::step() const { return impl_->quantizer ? impl_->quantizer->step : 0.0; }
uint64_t Encoder::bytes_written() const { return impl_->bytes_written; }

}  // namespace dynapack
