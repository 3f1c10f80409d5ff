#include "container.h"

#include <cerrno>
#include <cmath>
#include <optional>
#include <string>
#include <cstring>

#include "bytes.h"
#include "crc32.h"
#include "format.h"

namespace dynapack {
namespace {

class FileSource : public ByteSource {
 public:
  FileSource(std::FILE* f, uint64_t size) : file_(f), size_(size) {}
  ~FileSource() override { std::fclose(file_); }
  uint64_t size() const override { return size_; }
  bool Read(uint64_t offset, size_t n, uint8_t* out) override {
    if (offset > size_ || n > size_ - offset) return false;
    if (std::fseek(file_, long(offset), SEEK_SET) != 0) return false;
    return std::fread(out, 1, n, file_) == n;
  }

 private:
  std::FILE* file_;
  uint64_t size_;
};

class BufferSource : public ByteSource {
 public:
  explicit BufferSource(std::vector<uint8_t> bytes) : bytes_(std::move(bytes)) {}
  uint64_t size() const override { return bytes_.size(); }
  bool Read(uint64_t offset, size_t n, uint8_t* out) override {
    if (offset > bytes_.size() || n > bytes_.size() - offset) return false;
    if (n) std::memcpy(out, bytes_.data() + offset, n);
    return true;
  }

 private:
  std::vector<uint8_t> bytes_;
};

Status Corrupt(const std::string& why) { return Status(StatusCode::kCorruptData, why); }

}  // namespace

Result<std::unique_ptr<ByteSource>> OpenFileSource(const std::string& path) {
  std::FILE* f = std::fopen(path.c_str(), "rb");
  if (!f) return Status(StatusCode::kIoError, "cannot open '" + path + "': " + std::strerror(errno));
  if (std::fseek(f, 0, SEEK_END) != 0) {
    std::fclose(f);
    return Status(StatusCode::kIoError, "cannot seek in '" + path + "'");
  }
  const long size = std::ftell(f);
  if (size < 0) {
    std::fclose(f);
    return Status(StatusCode::kIoError, "cannot size '" + path + "'");
  }
  return std::unique_ptr<ByteSource>(new FileSource(f, uint64_t(size)));
}

std::unique_ptr<ByteSource> MakeBufferSource(std::vector<uint8_t> bytes) {
  return std::unique_ptr<ByteSource>(new BufferSource(std::move(bytes)));
}

bool IsCodecChunkTag(uint32_t tag) {
  for (uint32_t own : {format::kTagHeader, format::kTagConnectivity, format::kTagFrame, format::kTagIndex,
                       format::kTagTrailer, format::kTagAttributes, format::kTagCells, format::kTagLegacyCells,
                       format::kTagPieces, format::kTagPieceHeader, format::kTagPieceIndex})
    if (tag == own) return true;
  return false;
}

std::string TagName(uint32_t tag) {
  std::string s;
  for (int i = 0; i < 4; ++i) {
    const char c = char(tag >> (8 * i));
    s += (c >= 32 && c < 127) ? c : '?';
  }
  return s;
}

std::vector<uint8_t> FileHeader::Serialize() const {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.U32(num_vertices);
  w.U32(num_triangles);
  w.U8(uint8_t(predictor));
  w.U8(uint8_t(point_type));
  w.U8(uint8_t(bits));
  w.U8(0);
  w.F64(step);
  for (double o : origin) w.F64(o);
  w.U32(keyframe_interval);
  w.U32(required_features);
  w.U32(num_components);
  if (required_features & format::kFeatureReferences) w.U32(reference_window);
  return out;
}

Result<FileHeader> FileHeader::Parse(const std::vector<uint8_t>& payload) {
  ByteReader r(payload.data(), payload.size());
  FileHeader h;
  uint8_t predictor = 0, point_type = 0, bits = 0, reserved = 0;  // a short payload leaves them unread
  r.U32(&h.num_vertices);
  r.U32(&h.num_triangles);
  r.U8(&predictor);
  r.U8(&point_type);
  r.U8(&bits);
  r.U8(&reserved);
  h.bits = bits;
  r.F64(&h.step);
  for (double& o : h.origin) r.F64(&o);
  r.U32(&h.keyframe_interval);
  r.U32(&h.required_features);
  r.U32(&h.num_components);
  if (h.required_features & format::kFeatureReferences) r.U32(&h.reference_window);
  // Later minor versions may append fields: extra bytes are fine.
  if (r.failed()) return Corrupt("header chunk too short");
  if (h.required_features & ~format::kKnownRequiredFeatures)
    return Status(StatusCode::kUnsupported, "file needs features this reader lacks");
  if (h.reference_window < 1 || h.reference_window > format::kMaxReferenceWindow)
    return Corrupt("reference window out of range");
  const bool auto_positions = h.required_features & format::kFeatureAutoPositions;
  const bool lossless_positions = h.required_features & format::kFeatureLosslessPositions;
  // Predictor 4 (auto) codes the positions in the attribute section: with
  // the auto bit, or in a lossless file (whose positions are there anyway).
  if (predictor > uint8_t(Predictor::kAuto) ||
      (predictor == uint8_t(Predictor::kAuto) && !auto_positions && !lossless_positions) ||
      (auto_positions && predictor != uint8_t(Predictor::kAuto)) ||
      (auto_positions && ((h.required_features & format::kFeatureLosslessPositions) ||
                          !(h.required_features & format::kFeatureAttributes))))
    return Corrupt("unknown predictor");
  if (point_type > uint8_t(PointType::kFloat64)) return Corrupt("unknown point type");
  // Number runs and order contexts code the input-order layouts only (a
  // file of pieces shows any piece's, and piece 0's layout).
  if ((h.required_features & format::kConnectivityCodingFeatures) &&
      !(h.required_features & (format::kFeatureInputOrderMaps | format::kFeatureAdjacentFaceOrder |
                               format::kFeaturePieces)))
    return Corrupt("number runs or order contexts without an input-order layout");
  // Neighbour contexts code attributes (a file of pieces shows its pieces').
  if ((h.required_features & format::kAttributeCodingFeatures) &&
      !(h.required_features & (format::kFeatureAttributes | format::kFeaturePieces)))
    return Corrupt("attribute coding features without attributes");
  h.predictor = Predictor(predictor);
  h.point_type = PointType(point_type);
  if (h.num_vertices > format::kMaxVertices || h.num_triangles > format::kMaxTriangles)
    return Corrupt("vertex or triangle count out of range");
  if (h.bits > format::kMaxBits) return Corrupt("bits out of range");
  if (!std::isfinite(h.step) || !(h.step > 0)) return Corrupt("quantization step is not positive");
  for (double o : h.origin)
    if (!std::isfinite(o)) return Corrupt("origin is not finite");
  return h;
}

std::vector<uint8_t> FrameChunk::Serialize(uint32_t index, double time, uint8_t flags,
                                           uint32_t reference, const std::vector<uint8_t>& extra,
                                           const std::vector<std::vector<uint8_t>>& streams,
                                           const std::vector<uint8_t>* attributes, bool compact) {
  std::vector<uint8_t> out;
  size_t total = 32 + extra.size() + (attributes ? attributes->size() : 0);
  for (const auto& stream : streams) total += 4 + stream.size();
  out.reserve(total);
  ByteWriter w(&out);
  // Compact frames (2.10): the numbers and sizes as varints.
  w.U32OrVarint(compact, index);
  w.F64(time);
  w.U8(flags);
  if (flags & format::kFrameFlagReference) w.U32OrVarint(compact, reference);
  w.U32OrVarint(compact, uint32_t(extra.size()));
  w.Bytes(extra.data(), extra.size());
  w.U8(uint8_t(streams.size()));
  for (const auto& stream : streams) {
    w.U32OrVarint(compact, uint32_t(stream.size()));
    w.Bytes(stream.data(), stream.size());
  }
  if (attributes) w.Bytes(attributes->data(), attributes->size());
  return out;
}

std::vector<std::vector<uint8_t>> FrameChunk::CopyStreams(uint32_t copy_of) {
  std::vector<std::vector<uint8_t>> streams(1);
  ByteWriter(&streams[0]).U32(copy_of);
  return streams;
}

Result<FrameChunk> FrameChunk::Parse(const std::vector<uint8_t>& payload, bool with_attributes, bool compact) {
  ByteReader r(payload.data(), payload.size());
  FrameChunk f;
  uint32_t extra_size = 0;
  uint8_t count = 0;
  r.U32OrVarint(compact, &f.index);
  r.F64(&f.time);
  r.U8(&f.flags);
  f.reference = f.index - 1;
  if (f.flags & format::kFrameFlagReference) r.U32OrVarint(compact, &f.reference);
  r.U32OrVarint(compact, &extra_size);
  r.Span(extra_size, &f.extra.data);
  f.extra.size = extra_size;
  r.U8(&count);
  if (r.failed() || count > kMaxStreams) return Corrupt("frame chunk too short");
  f.streams.resize(count);
  for (ByteSpan& stream : f.streams) {
    uint32_t size = 0;
    r.U32OrVarint(compact, &size);
    r.Span(size, &stream.data);
    stream.size = size;
  }
  if (with_attributes) {
    f.attributes.size = r.remaining();
    r.Span(f.attributes.size, &f.attributes.data);
  }
  if (r.failed() || r.remaining() != 0) return Corrupt("frame chunk sizes do not add up");
  if (f.flags & format::kFrameFlagCopy) {
    if (f.streams.size() != 1 || f.streams[0].size != 4) return Corrupt("copy frame malformed");
    ByteReader source(f.streams[0].data, 4);
    source.U32(&f.copy_of);
    if (f.copy_of >= f.index) return Corrupt("copy frame repeats a later frame");
  }
  if ((f.flags & format::kFrameFlagReference) &&
      ((f.flags & (format::kFrameFlagCopy | format::kFrameFlagKeyframe)) || f.index < 2 ||
       f.reference >= f.index - 1))
    return Corrupt("frame reference malformed");
  return f;
}

namespace {
constexpr uint8_t kTimesExplicit = 0, kTimesEven = 1;

// True when every time is t0 + i * dt, bit for bit.
bool EvenlySpaced(const std::vector<double>& t) {
  if (t.size() < 2) return false;
  const double t0 = t[0], dt = t[1] - t[0];
  for (size_t i = 0; i < t.size(); ++i)
    if (t0 + double(i) * dt != t[i]) return false;
  return true;
}
}  // namespace

void WriteTimes(const std::vector<double>& times, ByteWriter* w) {
  if (EvenlySpaced(times)) {
    w->U8(kTimesEven);
    w->F64(times[0]);
    w->F64(times[1] - times[0]);
  } else {
    w->U8(kTimesExplicit);
    for (double t : times) w->F64(t);
  }
}

bool ReadTimes(ByteReader* r, std::vector<double>* times) {
  uint8_t mode = 0;
  if (!r->U8(&mode) || mode > kTimesEven) return false;
  if (mode == kTimesEven) {
    double t0 = 0, dt = 0;
    r->F64(&t0);
    r->F64(&dt);
    for (size_t i = 0; i < times->size(); ++i) (*times)[i] = t0 + double(i) * dt;
  } else {
    for (double& t : *times) r->F64(&t);
  }
  return !r->failed();
}

std::vector<uint8_t> SerializeIndex(const std::vector<IndexEntry>& entries, uint64_t end) {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.U32(uint32_t(entries.size()));
  std::vector<double> times;
  for (const IndexEntry& e : entries) times.push_back(e.time);
  WriteTimes(times, &w);
  for (size_t i = 0; i < entries.size(); ++i)
    w.VarU64((i + 1 < entries.size() ? entries[i + 1].offset : end) - entries[i].offset);
  uint32_t copies = 0;
  for (const IndexEntry& e : entries) copies += e.copy_of != format::kNotACopy;
  w.U32(copies);
  for (size_t i = 0; i < entries.size(); ++i) {
    if (entries[i].copy_of == format::kNotACopy) continue;
    w.VarU64(i);
    w.VarU64(entries[i].copy_of);
  }
  return out;
}

Result<std::vector<IndexEntry>> ParseIndex(const std::vector<uint8_t>& payload,
                                           uint64_t first_frame_offset) {
  ByteReader r(payload.data(), payload.size());
  uint32_t count = 0;
  r.U32(&count);
  // Each frame takes at least one byte of length here: bound before sizing.
  if (r.failed() || count > r.remaining()) return Corrupt("index malformed");
  std::vector<IndexEntry> entries(count, IndexEntry{0, 0, format::kNotACopy});
  std::vector<double> times(count);
  if (!ReadTimes(&r, &times)) return Corrupt("index malformed");
  for (uint32_t i = 0; i < count; ++i) entries[i].time = times[i];
  uint64_t offset = first_frame_offset;
  for (IndexEntry& e : entries) {
    uint64_t length = 0;
    r.VarU64(&length);
    e.offset = offset;
    offset += length;
  }
  uint32_t copies = 0;
  r.U32(&copies);
  if (r.failed() || copies > count) return Corrupt("index malformed");
  for (uint32_t c = 0; c < copies; ++c) {
    uint64_t frame = 0, source = 0;
    r.VarU64(&frame);
    r.VarU64(&source);
    if (r.failed() || frame >= count || source >= frame) return Corrupt("index copy malformed");
    entries[frame].copy_of = uint32_t(source);
  }
  if (r.failed() || r.remaining() != 0) return Corrupt("index size mismatch");
  return entries;
}

uint16_t MinorFor(uint32_t required_features) {
  if (required_features & format::kFeatureKinematicRule) return format::kVersionMinorKinematicRule;
  if (required_features & format::kFeatureLeanFrames) return format::kVersionMinorLeanFrames;
  if (required_features & format::kFeatureValueTables) return format::kVersionMinorValueTables;
  if (required_features & format::kFeatureTrendRule) return format::kVersionMinorTrendRule;
  if (required_features & format::kFeatureCompactFrames) return format::kVersionMinorCompactFrames;
  if (required_features & format::kFeatureStillBlocks) return format::kVersionMinorStillBlocks;
  if (required_features & format::kFeatureVelocityRule) return format::kVersionMinorVelocityRule;
  if (required_features & format::kFeatureRateCaps) return format::kVersionMinorRateCaps;
  if (required_features & format::kFeatureReplicaRule) return format::kVersionMinorReplicaRule;
  if (required_features & (format::kFeatureNeighbourContexts | format::kFeatureRatioRule))
    return format::kVersionMinorNeighbourContexts;
  if (required_features & format::kFeatureOrderContexts) return format::kVersionMinorOrderContexts;
  if (required_features & format::kFeatureNumberRuns) return format::kVersionMinorNumberRuns;
  if (required_features & format::kFeaturePieces) return format::kVersionMinorPieces;
  return format::kVersionMinorBase;
}

std::vector<uint8_t> Preamble(uint16_t minor) {
  std::vector<uint8_t> out(format::kMagic, format::kMagic + 8);
  ByteWriter w(&out);
  w.U16(format::kVersionMajor);
  w.U16(minor);
  w.U32(0);  // reserved
  return out;
}

Status CheckPreamble(ByteSource& source, uint16_t* major, uint16_t* minor) {
  uint8_t p[format::kPreambleBytes];
  if (!source.Read(0, sizeof p, p)) return Corrupt("file too short to be a Dynapack file");
  if (std::memcmp(p, format::kMagic, 8) != 0) return Corrupt("not a Dynapack file (bad magic)");
  *major = uint16_t(p[8] | p[9] << 8);
  if (*major != format::kVersionMajor && *major != format::kVersionMajorRangeCodedFrames)
    return Status(StatusCode::kUnsupported,
                  "format version " + std::to_string(*major) + " is not supported (this reader: " +
                      std::to_string(format::kVersionMajorRangeCodedFrames) + " and " +
                      std::to_string(format::kVersionMajor) + ")");
  *minor = uint16_t(p[10] | p[11] << 8);
  return Status::Ok();
}

void AppendChunk(uint32_t tag, const std::vector<uint8_t>& payload, std::vector<uint8_t>* out) {
  const size_t start = out->size();
  ByteWriter w(out);
  w.U32(tag);
  w.U32(uint32_t(payload.size()));
  w.Bytes(payload.data(), payload.size());
  w.U32(Crc32(out->data() + start, out->size() - start));
}

std::vector<uint8_t> FileTail(uint32_t tag, const std::vector<uint8_t>& index_payload, uint64_t index_offset) {
  std::vector<uint8_t> tail;
  AppendChunk(tag, index_payload, &tail);
  const std::vector<uint8_t> trailer = TrailerChunk(index_offset);
  tail.insert(tail.end(), trailer.begin(), trailer.end());
  return tail;
}

std::vector<uint8_t> TrailerChunk(uint64_t index_offset) {
  std::vector<uint8_t> payload;
  ByteWriter w(&payload);
  w.U64(index_offset);
  w.Bytes(format::kTrailerMarker, 8);
  std::vector<uint8_t> out;
  AppendChunk(format::kTagTrailer, payload, &out);
  return out;
}

uint64_t ChunkRef::end() const { return offset + format::kChunkOverheadBytes + size; }

Result<ChunkRef> ReadChunkHeader(ByteSource& source, uint64_t offset) {
  uint8_t h[format::kChunkHeaderBytes];
  if (!source.Read(offset, sizeof h, h)) return Corrupt("chunk header past the end of the file");
  ByteReader r(h, sizeof h);
  ChunkRef c;
  c.offset = offset;
  r.U32(&c.tag);
  r.U32(&c.size);
  if (c.size > format::kMaxChunkPayload || c.end() > source.size())
    return Corrupt("chunk '" + TagName(c.tag) + "' at byte " + std::to_string(offset) +
                   " runs past the end of the file");
  return c;
}

bool ChunkCrcMatches(const uint8_t* chunk, size_t size) {
  if (size < format::kChunkOverheadBytes) return false;
  const uint8_t* crc = chunk + size - 4;
  const uint32_t stored = uint32_t(crc[0]) | uint32_t(crc[1]) << 8 | uint32_t(crc[2]) << 16 | uint32_t(crc[3]) << 24;
  return Crc32(chunk, size - 4) == stored;
}

Status ReadChunkPayload(ByteSource& source, const ChunkRef& c, std::vector<uint8_t>* payload) {
  std::vector<uint8_t> bytes(format::kChunkOverheadBytes + size_t(c.size));
  if (!source.Read(c.offset, bytes.size(), bytes.data()))
    return Corrupt("chunk '" + TagName(c.tag) + "' cannot be read");
  const size_t body = bytes.size() - 4;
  if (!ChunkCrcMatches(bytes.data(), bytes.size()))
    return Corrupt("chunk '" + TagName(c.tag) + "' at byte " + std::to_string(c.offset) +
                   " fails its CRC check");
  payload->assign(bytes.begin() + format::kChunkHeaderBytes, bytes.begin() + body);
  return Status::Ok();
}

Trailer ReadTrailer(ByteSource& source) {
  Trailer t;
  if (source.size() < format::kPreambleBytes + format::kTrailerChunkBytes) return t;
  const uint64_t at = source.size() - format::kTrailerChunkBytes;
  uint8_t bytes[format::kTrailerChunkBytes];
  if (!source.Read(at, sizeof bytes, bytes)) return t;
  ByteReader r(bytes, sizeof bytes);
  uint32_t tag = 0, size = 0;
  uint64_t offset = 0;
  r.U32(&tag);
  r.U32(&size);
  r.U64(&offset);
  const uint8_t* marker = bytes + 16;
  if (tag != format::kTagTrailer && std::memcmp(marker, format::kTrailerMarker, 8) != 0) return t;
  std::vector<uint8_t> payload;
  Result<ChunkRef> c = ReadChunkHeader(source, at);
  const bool valid = c.ok() && c.value().tag == format::kTagTrailer &&
                     c.value().size == format::kTrailerPayloadBytes &&
                     ReadChunkPayload(source, c.value(), &payload).ok() &&
                     std::memcmp(marker, format::kTrailerMarker, 8) == 0;
  t.state = valid ? Trailer::State::kPresent : Trailer::State::kDamaged;
  t.index_offset = offset;
  return t;
}

}  // namespace dynapack
