// PiecedFileWriter: one file from pieces coded apart (format 2.2). Each
// piece's bytes are an ordinary stream's, split here into the chunks before
// its first frame (kept whole in a PHDR) and its frame chunks.
#include <dynapack/dynapack.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "container.h"
#include "format.h"
#include "partition.h"
#include "pieces.h"

namespace dynapack {

namespace {

Status Invalid(const std::string& why) { return Status(StatusCode::kInvalidArgument, why); }

// What must agree between pieces for them to decode as one file.
bool SameCoding(const FileHeader& a, const FileHeader& b) {
  constexpr uint32_t kShared = format::kFeatureAttributes | format::kFeatureLosslessPositions |
                               format::kFeatureCells | format::kFeatureAutoPositions;
  return a.predictor == b.predictor && a.point_type == b.point_type && a.bits == b.bits && a.step == b.step &&
         a.origin == b.origin && a.keyframe_interval == b.keyframe_interval &&
         a.reference_window == b.reference_window && (a.required_features & kShared) == (b.required_features & kShared);
}

}  // namespace

struct PiecedFileWriter::Impl {
  Sink* sink = nullptr;
  // The piece table, serialized at open (the layouts are not kept), and
  // each piece's point count, which its HEAD must match.
  std::vector<uint8_t> table_payload;
  std::vector<uint64_t> piece_points;
  uint32_t num_points = 0;
  std::vector<std::pair<uint32_t, std::vector<uint8_t>>> extra_chunks;
  bool compact_frames = false;  // HEAD has format::kFeatureCompactFrames (the pieces' frames are compact)
  PieceIndex index;
  uint64_t bytes_written = 0;
  bool finished = false;
  Status failure;  // sticky

  Status Emit(const std::vector<uint8_t>& bytes) {
    Status s = sink->Write(bytes.data(), bytes.size());
    if (s.ok()) bytes_written += bytes.size();
    return s;
  }

  // Frame 0's bytes of piece k: its header chunks, and where its frame
  // chunk starts.
  Status SplitFirst(uint32_t k, const std::vector<uint8_t>& bytes, std::vector<uint8_t>* header_chunks,
                    FileHeader* header, size_t* frame_at) {
    const std::string at = "piece " + std::to_string(k) + ": ";
    std::unique_ptr<ByteSource> source = MakeBufferSource(bytes);
    uint16_t major = 0, minor = 0;
    Status s = CheckPreamble(*source, &major, &minor);
    if (!s.ok()) return Invalid(at + s.message());
    uint64_t offset = format::kPreambleBytes;
    bool have_header = false;
    while (offset < bytes.size()) {
      Result<ChunkRef> c = ReadChunkHeader(*source, offset);
      if (!c.ok()) return Invalid(at + c.status().message());
      if (c.value().tag == format::kTagFrame) break;
      std::vector<uint8_t> payload;
      if (!(s = ReadChunkPayload(*source, c.value(), &payload)).ok()) return Invalid(at + s.message());
      if (c.value().tag == format::kTagHeader) {
        Result<FileHeader> h = FileHeader::Parse(payload);
        if (!h.ok()) return Invalid(at + h.status().message());
        if (h.value().required_features & format::kFeaturePieces) return Invalid(at + "is itself made of pieces");
        *header = h.value();
        have_header = true;
      }
      offset = c.value().end();
    }
    if (!have_header || offset >= bytes.size()) return Invalid(at + "the first frame's bytes lack the piece's header or frame");
    header_chunks->assign(bytes.begin() + format::kPreambleBytes, bytes.begin() + offset);
    *frame_at = size_t(offset);
    return Status::Ok();
  }

  // The file's chunks before its first frame, appended to `out`.
  Status HeaderChunks(const std::vector<std::vector<uint8_t>>& piece_bytes, std::vector<size_t>* frame_at,
                      std::vector<uint8_t>* out) {
    const uint32_t pieces = uint32_t(piece_points.size());
    std::vector<std::vector<uint8_t>> header_chunks(pieces);
    std::vector<FileHeader> headers(pieces);
    frame_at->resize(pieces);
    for (uint32_t k = 0; k < pieces; ++k) {
      Status s = SplitFirst(k, piece_bytes[k], &header_chunks[k], &headers[k], &(*frame_at)[k]);
      if (!s.ok()) return s;
      if (headers[k].num_vertices != piece_points[k])
        return Invalid("piece " + std::to_string(k) + " has " + std::to_string(headers[k].num_vertices) +
                       " points, its layout " + std::to_string(piece_points[k]));
      if (!SameCoding(headers[k], headers[0]))
        return Invalid("piece " + std::to_string(k) + " is coded with other options than piece 0 (every piece needs the same, bounds included)");
    }
    // HEAD: piece 0's coding, the whole file's counts.
    FileHeader head = headers[0];
    head.num_vertices = num_points;
    uint64_t triangles = 0, components = 0;
    for (const FileHeader& h : headers) triangles += h.num_triangles, components += h.num_components;
    if (triangles > format::kMaxTriangles) return Invalid("the pieces have too many triangles for one file");
    head.num_triangles = uint32_t(triangles);
    head.num_components = uint32_t(std::min<uint64_t>(components, ~0u));
    head.required_features |= format::kFeaturePieces;
    // A piece's coding features show in the file's HEAD too: a reader
    // without them refuses the file at once.
    for (const FileHeader& h : headers) head.required_features |= h.required_features & format::kPieceCodingFeatures;
    compact_frames = head.required_features & format::kFeatureCompactFrames;
    *out = Preamble(MinorFor(head.required_features));
    AppendChunk(format::kTagHeader, head.Serialize(), out);
    AppendChunk(format::kTagPieces, table_payload, out);
    for (uint32_t k = 0; k < pieces; ++k) {
      std::vector<uint8_t> payload;
      ByteWriter(&payload).U32(k);
      // Copied into place, not appended (ByteWriter::Bytes): GCC 12 warns
      // falsely (-Wstringop-overread) of that append here.
      payload.resize(4 + header_chunks[k].size());
      std::copy(header_chunks[k].begin(), header_chunks[k].end(), payload.begin() + 4);
      if (payload.size() > format::kMaxChunkPayload) return Invalid("piece " + std::to_string(k) + ": header too large");
      AppendChunk(format::kTagPieceHeader, payload, out);
    }
    for (const auto& [tag, payload] : extra_chunks) AppendChunk(tag, payload, out);
    return Status::Ok();
  }

  Status Add(double time, const std::vector<std::vector<uint8_t>>& piece_bytes) {
    const uint32_t pieces = uint32_t(piece_points.size());
    const uint32_t frame = index.num_frames();
    const std::string at = "frame " + std::to_string(frame) + ": ";
    if (piece_bytes.size() != pieces)
      return Invalid(at + std::to_string(piece_bytes.size()) + " pieces given, the layout has " + std::to_string(pieces));
    if (!std::isfinite(time) || (frame > 0 && !(time > index.times.back())))
      return Invalid(at + "time " + NumberText(time) + " is not finite or does not increase");
    if (frame >= format::kMaxFrames) return Invalid("too many frames");
    std::vector<size_t> frame_at(pieces, 0);
    std::vector<uint8_t> out;
    Status s;
    if (frame == 0 && !(s = HeaderChunks(piece_bytes, &frame_at, &out)).ok()) return s;
    const size_t first_offsets = index.offsets.size();
    for (uint32_t k = 0; k < pieces; ++k) {
      const std::vector<uint8_t>& bytes = piece_bytes[k];
      Result<FrameHead> head = ReadFrameHead(bytes.data() + frame_at[k], bytes.size() - frame_at[k], compact_frames);
      if (!head.ok() || head.value().index != frame || head.value().time != time) {
        index.offsets.resize(first_offsets), index.lengths.resize(first_offsets), index.copy_of.resize(first_offsets);
        if (!head.ok()) return Invalid(at + "piece " + std::to_string(k) + ": " + head.status().message());
        return Invalid(at + "piece " + std::to_string(k) + " gave its frame " + std::to_string(head.value().index) +
                       " at time " + NumberText(head.value().time));
      }
      index.offsets.push_back(bytes_written + out.size());
      index.lengths.push_back(bytes.size() - frame_at[k]);
      index.copy_of.push_back(head.value().copy_of);
      out.insert(out.end(), bytes.begin() + frame_at[k], bytes.end());
    }
    index.times.push_back(time);
    if (frame == 0) extra_chunks.clear();
    if (!(s = Emit(out)).ok()) return s;
    return sink->Flush();
  }
};

PiecedFileWriter::PiecedFileWriter() : impl_(new Impl) {}
PiecedFileWriter::~PiecedFileWriter() = default;

Result<std::unique_ptr<PiecedFileWriter>> PiecedFileWriter::Open(Sink* sink, uint32_t num_points,
                                                                 const std::array<uint64_t, 4>& cell_counts,
                                                                 std::vector<PieceLayout> pieces) {
  if (!sink) return Invalid("no sink");
  if (num_points > format::kMaxVertices) return Invalid("too many points for this format version");
  uint64_t cells = 0;
  for (uint64_t c : cell_counts) cells += c;
  Status s = CheckPieceLayouts(pieces, num_points, cells);
  if (!s.ok()) return s;
  std::unique_ptr<PiecedFileWriter> writer(new PiecedFileWriter());
  Impl& d = *writer->impl_;
  d.sink = sink;
  PieceTable table;
  table.num_points = num_points;
  table.cell_counts = cell_counts;
  table.pieces = std::move(pieces);
  d.table_payload = SerializePieceTable(table);
  if (d.table_payload.size() > format::kMaxChunkPayload) return Invalid("the piece table is too large for one chunk");
  for (const PieceLayout& piece : table.pieces) d.piece_points.push_back(piece.points.size());
  d.num_points = num_points;
  d.index.num_pieces = uint32_t(table.pieces.size());
  return writer;
}

Status PiecedFileWriter::AddChunk(uint32_t tag, const std::vector<uint8_t>& payload) {
  if (IsCodecChunkTag(tag)) return Invalid("chunk tag '" + TagName(tag) + "' is the codec's own");
  if (impl_->index.num_frames() > 0) return Invalid("chunks must be added before the first frame");
  if (payload.size() > format::kMaxChunkPayload) return Invalid("chunk too large");
  impl_->extra_chunks.emplace_back(tag, payload);
  return Status::Ok();
}

Status PiecedFileWriter::AddFrame(double time, const std::vector<std::vector<uint8_t>>& piece_bytes) {
  Impl& d = *impl_;
  if (!d.failure.ok()) return d.failure;
  if (d.finished) return Invalid("writer already finished");
  Status s = d.Add(time, piece_bytes);
  // A refused frame before anything was written leaves the writer usable;
  // after a write failure the stream is broken.
  if (!s.ok() && s.code() != StatusCode::kInvalidArgument) d.failure = s;
  return s;
}

Status PiecedFileWriter::Finish() {
  Impl& d = *impl_;
  if (!d.failure.ok()) return d.failure;
  if (d.finished) return Status::Ok();
  if (d.index.num_frames() == 0) return d.failure = Invalid("no frames were added");
  Status s = d.Emit(FileTail(format::kTagPieceIndex, SerializePieceIndex(d.index), d.bytes_written));
  if (s.ok()) s = d.sink->Commit();
  if (!s.ok()) return d.failure = s;
  d.finished = true;
  return Status::Ok();
}

uint32_t PiecedFileWriter::frames_written() const { return impl_->index.num_frames(); }
uint64_t PiecedFileWriter::bytes_written() const { return impl_->bytes_written; }

}  // namespace dynapack
