#include "pieces.h"

#include <algorithm>
#include <string>

#include "partition.h"

namespace dynapack {

namespace {

Status Corrupt(const std::string& why) { return Status(StatusCode::kCorruptData, why); }

// Ascending numbers as runs: count, then per run the gap from the end of
// the previous run (0 at first) and the run's length - 1.
template <typename T>
void WriteRuns(const std::vector<T>& numbers, ByteWriter* w) {
  std::vector<std::pair<uint64_t, uint64_t>> runs;  // start, length
  for (size_t i = 0; i < numbers.size(); ++i) {
    if (!runs.empty() && runs.back().first + runs.back().second == uint64_t(numbers[i]))
      ++runs.back().second;
    else
      runs.push_back({uint64_t(numbers[i]), 1});
  }
  w->VarU64(runs.size());
  uint64_t end = 0;
  for (const auto& [start, length] : runs) {
    w->VarU64(start - end);
    w->VarU64(length - 1);
    end = start + length;
  }
}

// The inverse, refusing numbers at or past `limit`; with `numbers` null it
// only counts them (`count`), so that counts can be checked before sizing.
template <typename T>
bool ReadRuns(ByteReader* r, uint64_t limit, std::vector<T>* numbers, uint64_t* count) {
  uint64_t runs = 0;
  // A run takes at least two bytes.
  if (!r->VarU64(&runs) || runs > r->remaining() / 2) return false;
  uint64_t end = 0, total = 0;
  std::vector<std::pair<uint64_t, uint64_t>> spans(runs);
  for (auto& [start, length] : spans) {
    uint64_t gap = 0, extra = 0;
    if (!r->VarU64(&gap) || !r->VarU64(&extra)) return false;
    if (gap > limit - end || extra >= limit - end - gap) return false;
    start = end + gap;
    length = extra + 1;
    end = start + length;
    total += length;
  }
  *count = total;
  if (!numbers) return true;
  numbers->clear();
  numbers->reserve(total);
  for (const auto& [start, length] : spans)
    for (uint64_t i = 0; i < length; ++i) numbers->push_back(T(start + i));
  return true;
}

}  // namespace

Status InPiece(uint32_t k, const Status& s) {
  return s.ok() ? s : Status(s.code(), "piece " + std::to_string(k) + ": " + s.message());
}

Status FirstPieceFailure(const std::vector<Status>& status) {
  for (uint32_t k = 0; k < status.size(); ++k)
    if (!status[k].ok()) return InPiece(k, status[k]);
  return Status::Ok();
}

std::vector<uint8_t> SerializePieceTable(const PieceTable& table) {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.U32(uint32_t(table.pieces.size()));
  w.U32(table.num_points);
  for (uint64_t c : table.cell_counts) w.U64(c);
  for (const PieceLayout& piece : table.pieces) {
    WriteRuns(piece.points, &w);
    WriteRuns(piece.cells, &w);
  }
  return out;
}

Result<PieceTable> ParsePieceTable(const std::vector<uint8_t>& payload, std::vector<PieceCounts>* counts_only) {
  ByteReader r(payload.data(), payload.size());
  PieceTable table;
  uint32_t pieces = 0;
  r.U32(&pieces);
  r.U32(&table.num_points);
  for (uint64_t& c : table.cell_counts) r.U64(&c);
  // Each piece takes at least two bytes.
  if (r.failed() || pieces < 1 || pieces > kMaxPieces || pieces > r.remaining() / 2 ||
      table.num_points > format::kMaxVertices)
    return Corrupt("piece table malformed");
  uint64_t cells = 0;
  for (uint64_t c : table.cell_counts) {
    if (c > (uint64_t(1) << 40)) return Corrupt("piece table: cell count out of range");
    cells += c;
  }
  if (counts_only) counts_only->assign(pieces, PieceCounts{});
  else table.pieces.resize(pieces);
  uint64_t listed_cells = 0;
  for (uint32_t k = 0; k < pieces; ++k) {
    PieceCounts n;
    if (!ReadRuns(&r, table.num_points, counts_only ? nullptr : &table.pieces[k].points, &n.points) ||
        !ReadRuns(&r, cells, counts_only ? nullptr : &table.pieces[k].cells, &n.cells))
      return Corrupt("piece table: piece " + std::to_string(k) + " malformed");
    if (counts_only) (*counts_only)[k] = n;
    listed_cells += n.cells;
  }
  if (r.remaining() != 0) return Corrupt("piece table size mismatch");
  // Every cell is in one piece: the counts must add up (before anything is
  // sized by them).
  if (listed_cells != cells) return Corrupt("piece table: the pieces do not hold every cell once");
  if (counts_only) return table;
  Status s = CheckPieceLayouts(table.pieces, table.num_points, cells);
  if (!s.ok()) return Corrupt("piece table: " + s.message());
  return table;
}

std::vector<uint8_t> SerializePieceIndex(const PieceIndex& index) {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.U32(index.num_pieces);
  w.U32(index.num_frames());
  WriteTimes(index.times, &w);
  for (uint64_t length : index.lengths) w.VarU64(length);
  std::vector<size_t> copies;
  for (size_t i = 0; i < index.copy_of.size(); ++i)
    if (index.copy_of[i] != format::kNotACopy) copies.push_back(i);
  w.VarU64(copies.size());
  for (size_t i : copies) {
    w.VarU64(i);  // frame * pieces + piece
    w.VarU64(index.copy_of[i]);
  }
  return out;
}

Result<PieceIndex> ParsePieceIndex(const std::vector<uint8_t>& payload, uint64_t first_frame_offset) {
  ByteReader r(payload.data(), payload.size());
  PieceIndex index;
  uint32_t frames = 0;
  r.U32(&index.num_pieces);
  r.U32(&frames);
  // Every chunk's length takes a byte at least.
  if (r.failed() || index.num_pieces < 1 || index.num_pieces > kMaxPieces || frames > format::kMaxFrames ||
      uint64_t(frames) * index.num_pieces > r.remaining())
    return Corrupt("piece index malformed");
  const size_t chunks = size_t(frames) * index.num_pieces;
  index.times.resize(frames);
  if (!ReadTimes(&r, &index.times)) return Corrupt("piece index malformed");
  for (size_t f = 1; f < index.times.size(); ++f)
    if (!(index.times[f] > index.times[f - 1])) return Corrupt("piece index: times do not increase");
  index.offsets.resize(chunks);
  index.lengths.resize(chunks);
  index.copy_of.assign(chunks, format::kNotACopy);
  uint64_t offset = first_frame_offset;
  for (size_t i = 0; i < chunks; ++i) {
    if (!r.VarU64(&index.lengths[i]) || index.lengths[i] < format::kChunkOverheadBytes ||
        index.lengths[i] > format::kMaxChunkPayload + uint64_t(format::kChunkOverheadBytes))
      return Corrupt("piece index: chunk length out of range");
    index.offsets[i] = offset;
    offset += index.lengths[i];
  }
  uint64_t copies = 0;
  if (!r.VarU64(&copies) || copies > chunks) return Corrupt("piece index malformed");
  for (uint64_t c = 0; c < copies; ++c) {
    uint64_t i = 0, source = 0;
    r.VarU64(&i);
    r.VarU64(&source);
    if (r.failed() || i >= chunks || source >= i / index.num_pieces) return Corrupt("piece index copy malformed");
    index.copy_of[i] = uint32_t(source);
  }
  if (r.remaining() != 0) return Corrupt("piece index size mismatch");
  return index;
}

namespace {

// A file assembled from pieces of bytes: in memory, or a range of another
// source.
class PieceSource : public ByteSource {
 public:
  explicit PieceSource(std::shared_ptr<ByteSource> file) : file_(std::move(file)) {}
  void AddMemory(std::vector<uint8_t> bytes) {
    const uint64_t n = bytes.size();
    segments_.push_back({size_, n, 0, memory_.size()});
    memory_.push_back(std::move(bytes));
    size_ += n;
  }
  void AddRange(uint64_t offset, uint64_t n) {
    segments_.push_back({size_, n, offset, kInFile});
    size_ += n;
  }
  uint64_t size() const override { return size_; }
  bool Read(uint64_t offset, size_t n, uint8_t* out) override {
    if (offset > size_ || n > size_ - offset) return false;
    auto it = std::upper_bound(segments_.begin(), segments_.end(), offset,
                               [](uint64_t o, const Segment& s) { return o < s.start; });
    for (--it; n > 0; ++it) {
      const uint64_t within = offset - it->start;
      const size_t take = size_t(std::min<uint64_t>(n, it->size - within));
      if (it->memory == kInFile) {
        if (!file_->Read(it->file_offset + within, take, out)) return false;
      } else {
        std::copy_n(memory_[it->memory].data() + within, take, out);
      }
      out += take, offset += take, n -= take;
    }
    return true;
  }

 private:
  static constexpr size_t kInFile = ~size_t(0);
  struct Segment {
    uint64_t start, size, file_offset;
    size_t memory;
  };
  std::shared_ptr<ByteSource> file_;
  std::vector<Segment> segments_;
  std::vector<std::vector<uint8_t>> memory_;
  uint64_t size_ = 0;
};

}  // namespace

namespace {
class SourceView : public ByteSource {
 public:
  explicit SourceView(std::shared_ptr<ByteSource> file) : file_(std::move(file)) {}
  uint64_t size() const override { return file_->size(); }
  bool Read(uint64_t offset, size_t n, uint8_t* out) override { return file_->Read(offset, n, out); }

 private:
  std::shared_ptr<ByteSource> file_;
};
}  // namespace

std::unique_ptr<ByteSource> ViewOf(std::shared_ptr<ByteSource> file) {
  return std::unique_ptr<ByteSource>(new SourceView(std::move(file)));
}

std::unique_ptr<ByteSource> MakePieceSource(std::shared_ptr<ByteSource> file, const std::vector<uint8_t>& header_chunks,
                                            const PieceIndex& index, uint32_t piece) {
  std::unique_ptr<PieceSource> source(new PieceSource(std::move(file)));
  source->AddMemory(Preamble());
  source->AddMemory(header_chunks);
  std::vector<IndexEntry> entries;
  for (uint32_t f = 0; f < index.num_frames(); ++f) {
    const size_t i = size_t(f) * index.num_pieces + piece;
    entries.push_back({index.times[f], source->size(), index.copy_of[i]});
    source->AddRange(index.offsets[i], index.lengths[i]);
  }
  const uint64_t index_offset = source->size();
  source->AddMemory(FileTail(format::kTagIndex, SerializeIndex(entries, index_offset), index_offset));
  return source;
}

Result<FrameHead> ReadFrameHead(const uint8_t* chunk, size_t size, bool compact) {
  ByteReader r(chunk, size);
  uint32_t tag = 0, length = 0, extra = 0, first_stream = 0, reference = 0;
  uint8_t flags = 0, streams = 0;
  FrameHead head;
  r.U32(&tag);
  r.U32(&length);
  if (r.failed() || tag != format::kTagFrame || size != format::kChunkOverheadBytes + uint64_t(length))
    return Corrupt("a piece's frame is not one FRAM chunk");
  // FrameChunk's head: index, time, flags, [reference], extra, streams.
  r.U32OrVarint(compact, &head.index);
  r.F64(&head.time);
  r.U8(&flags);
  if (flags & format::kFrameFlagReference) r.U32OrVarint(compact, &reference);
  const uint8_t* skipped = nullptr;
  r.U32OrVarint(compact, &extra);
  r.Span(extra, &skipped);
  r.U8(&streams);
  if (flags & format::kFrameFlagCopy) {
    r.U32OrVarint(compact, &first_stream);
    r.U32(&head.copy_of);
    if (streams != 1 || first_stream != 4) return Corrupt("a piece's copy frame is malformed");
  }
  if (r.failed()) return Corrupt("a piece's frame chunk is too short");
  return head;
}

}  // namespace dynapack
