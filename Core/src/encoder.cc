#include <cmath>
#include <new>
#include <string>
#include <unordered_map>

#include "bytes.h"
#include "connectivity_codec.h"
#include "container.h"
#include "format.h"
#include "frame_codec.h"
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
Fingerprint FingerprintOf(const std::vector<int32_t>& q) {
  uint64_t a = 0x9e3779b97f4a7c15ull, b = 0xc2b2ae3d27d4eb4full;
  size_t i = 0;
  for (; i + 1 < q.size(); i += 2) {
    const uint64_t x = uint64_t(uint32_t(q[i])) | uint64_t(uint32_t(q[i + 1])) << 32;
    a = (a ^ x) * 0x100000001b3ull;
    b = (b + x) * 0xff51afd7ed558ccdull;
    b ^= b >> 29;
  }
  if (i < q.size()) a = (a ^ uint32_t(q[i])) * 0x100000001b3ull;
  return {a ^ (a >> 31), b};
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
  std::vector<int32_t> current, previous;  // the two frames held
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
    std::vector<uint8_t> bytes = Preamble();
    AppendChunk(format::kTagHeader, h.Serialize(), &bytes);
    AppendChunk(format::kTagConnectivity, connectivity_payload, &bytes);
    for (const auto& [tag, payload] : extra_chunks) AppendChunk(tag, payload, &bytes);
    extra_chunks.clear();
    header_written = true;
    return Emit(bytes);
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
    std::swap(current, previous);
    Status s = quantizer->Quantize(xyz, connectivity.order.input_vertex, frame, current.data());
    if (!s.ok()) {
      std::swap(current, previous);  // the frame is refused, the stream stays valid
      return s;
    }
    if (!header_written && !(s = WriteHeader()).ok()) return failure = s;
    const bool keyframe = FileHeader::IsKeyframe(frame, options.keyframe_interval);
    const Fingerprint fingerprint = FingerprintOf(current);
    // A repeat of the frame just before is cheap to code (zero residuals, the
    // models keep learning); a copy pays off for older repeats (loops).
    const bool still = frame > 0 && fingerprint == previous_fingerprint;
    const auto repeat = keyframe || still ? coded_frames.end() : coded_frames.find(fingerprint);
    uint32_t copy_of = format::kNotACopy;
    if (repeat != coded_frames.end()) {
      const CodedFrame& source = repeat->second;
      const bool on_the_way = player_state >= source.restart && player_state < source.frame;
      const int64_t decodes = on_the_way ? source.frame - player_state : source.frame - source.restart + 1;
      if (decodes <= 2) copy_of = source.frame;
    }
    std::vector<std::vector<uint8_t>> streams;
    uint8_t flags = keyframe ? format::kFrameFlagKeyframe : 0;
    if (copy_of != format::kNotACopy) {
      // An exact repeat: name the frame, code nothing.
      streams.emplace_back(4);
      for (int k = 0; k < 4; ++k) streams[0][k] = uint8_t(copy_of >> (8 * k));
      flags |= format::kFrameFlagCopy;
    } else {
      streams = codec->Encode(current.data(), previous.data(), keyframe, previous_was_copy);
      if (keyframe || previous_was_copy) restart = frame;
      coded_frames.emplace(fingerprint, CodedFrame{frame, restart});
    }
    std::vector<uint8_t> chunk;
    AppendChunk(format::kTagFrame, FrameChunk::Serialize(frame, time, flags, extra, streams), &chunk);
    const uint64_t offset = bytes_written;
    if (!(s = Emit(chunk)).ok() || !(s = sink->Flush()).ok()) return failure = s;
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
  std::unique_ptr<Encoder> encoder(new Encoder());
  Impl& d = *encoder->impl_;
  d.sink = sink;
  d.options = options;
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
  d.current.assign(3ull * mesh.num_vertices, 0);
  d.previous.assign(3ull * mesh.num_vertices, 0);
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
