#include "pieced_decoder.h"

#include <algorithm>
#include <string>

#include "cell_structure.h"
#include "format.h"
#include "partition.h"

namespace dynapack {

namespace {

Status Corrupt(const std::string& why) { return Status(StatusCode::kCorruptData, why); }

}  // namespace

Result<std::unique_ptr<PiecedDecoder>> PiecedDecoder::Open(std::shared_ptr<ByteSource> file, const FileHeader& header,
                                                           const std::vector<uint8_t>& piece_table,
                                                           std::vector<std::vector<uint8_t>> piece_headers,
                                                           uint64_t first_frame_offset, const DecoderOptions& options,
                                                           DecoderFactory open) {
  std::unique_ptr<PiecedDecoder> d(new PiecedDecoder());
  d->file_ = std::move(file);
  d->options_ = options;
  d->open_ = std::move(open);
  d->header_ = header;
  // The counts first; the numbers once the pieces have shown they hold them.
  std::vector<PieceCounts> counts;
  Result<PieceTable> table = ParsePieceTable(piece_table, &counts);
  if (!table.ok()) return table.status();
  d->table_ = table.take();
  d->counts_ = counts;
  const uint32_t pieces = uint32_t(counts.size());
  if (d->table_.num_points != header.num_vertices) return Corrupt("piece table and header disagree on the points");
  if (piece_headers.size() != pieces)
    return Corrupt(std::to_string(pieces) + " pieces in the table, " + std::to_string(piece_headers.size()) +
                   " piece headers");
  for (uint32_t k = 0; k < pieces; ++k) {
    std::vector<uint8_t>& h = piece_headers[k];
    ByteReader r(h.data(), h.size());
    uint32_t number = 0;
    if (!r.U32(&number) || number != k) return Corrupt("piece header " + std::to_string(k) + " is out of order");
    h.erase(h.begin(), h.begin() + 4);
  }
  d->piece_headers_ = std::move(piece_headers);
  d->pool_.reset(new ThreadPool(options.threads, pieces));
  Status s = d->FindFrames(first_frame_offset);
  if (s.ok()) s = d->OpenPieces();
  if (s.ok()) {
    table = ParsePieceTable(piece_table);
    if (table.ok()) d->table_ = table.take();
    else s = table.status();
  }
  if (s.ok()) s = d->DescribeFile();
  if (s.ok()) s = d->CheckCells();
  if (!s.ok()) return s;
  return d;
}

Status PiecedDecoder::FindFrames(uint64_t first_frame_offset) {
  const Trailer trailer = ReadTrailer(*file_);
  info_.complete = trailer.state != Trailer::State::kAbsent;
  std::string why;
  if (trailer.state == Trailer::State::kPresent) {
    Result<ChunkRef> c = ReadChunkHeader(*file_, trailer.index_offset);
    std::vector<uint8_t> bytes;
    if (c.ok() && c.value().tag == format::kTagPieceIndex && ReadChunkPayload(*file_, c.value(), &bytes).ok()) {
      Result<PieceIndex> index = ParsePieceIndex(bytes, first_frame_offset);
      if (index.ok() && index.value().num_pieces == counts_.size() &&
          (index.value().offsets.empty() ||
           index.value().offsets.back() + index.value().lengths.back() == trailer.index_offset)) {
        index_ = index.take();
        return Status::Ok();
      }
      why = index.ok() ? "the piece index does not fit the file" : "the piece index is damaged: " + index.status().message();
    } else {
      why = "the piece index chunk is damaged";
    }
  } else if (trailer.state == Trailer::State::kDamaged) {
    why = "the trailer is damaged";
  }
  // No usable index: the frames are those the scan finds whole.
  std::string scan_why;
  Status s = Scan(first_frame_offset, &scan_why);
  if (!s.ok()) return s;
  if (!info_.complete) return Status::Ok();  // the writer stopped early: what is whole
  const std::string damage = why + "; " + std::to_string(index_.num_frames()) + " frames are whole" +
                             (scan_why.empty() ? "" : ", then " + scan_why);
  if (!options_.salvage) return Corrupt(damage);
  info_.damage = damage;
  return Status::Ok();
}

Status PiecedDecoder::Scan(uint64_t first_frame_offset, std::string* why) {
  const uint32_t pieces = uint32_t(counts_.size());
  index_ = PieceIndex();
  index_.num_pieces = pieces;
  uint64_t offset = first_frame_offset;
  std::vector<uint8_t> chunk;
  for (uint32_t frame = 0;; ++frame) {
    PieceIndex::Frame whole;
    for (uint32_t k = 0; k < pieces; ++k) {
      Result<ChunkRef> c = ReadChunkHeader(*file_, offset);
      if (!c.ok() || c.value().tag != format::kTagFrame) return Status::Ok();
      chunk.resize(size_t(c.value().end() - offset));
      if (!file_->Read(offset, chunk.size(), chunk.data())) return Status::Ok();
      Result<FrameHead> head =
          ReadFrameHead(chunk.data(), chunk.size(), header_.required_features & format::kFeatureCompactFrames);
      if (!ChunkCrcMatches(chunk.data(), chunk.size()) || !head.ok() || head.value().index != frame ||
          (k > 0 && head.value().time != whole.time)) {
        *why = "frame " + std::to_string(frame) + " of piece " + std::to_string(k) + " is damaged";
        return Status::Ok();
      }
      whole.time = head.value().time;
      whole.offsets.push_back(offset);
      whole.lengths.push_back(chunk.size());
      whole.copy_of.push_back(head.value().copy_of);
      offset = c.value().end();
    }
    if (frame > 0 && !(whole.time > index_.times.back())) return Status::Ok();
    index_.Add(whole);
  }
}

Status PiecedDecoder::OpenPieces() {
  const uint32_t pieces = uint32_t(counts_.size());
  pieces_.resize(pieces);
  DecoderOptions piece_options = options_;
  piece_options.threads = 1;
  std::vector<Status> status(pieces);
  pool_->Run(pieces, [&](size_t k) {
    Result<std::unique_ptr<Decoder>> d =
        open_(MakePieceSource(file_, piece_headers_[k], index_, uint32_t(k)), piece_options);
    if (!d.ok()) {
      status[k] = d.status();
      return;
    }
    const FileInfo& i = d.value()->info();
    if (i.num_vertices != counts_[k].points || i.num_cells != counts_[k].cells)
      status[k] = Corrupt("its points or cells do not match the piece table");
    else if (i.num_pieces != 1)
      status[k] = Corrupt("is itself made of pieces");
    pieces_[k] = d.take();
  });
  return FirstPieceFailure(status);
}

Status PiecedDecoder::DescribeFile() {
  const uint32_t pieces = uint32_t(pieces_.size());
  // The file's description: the pieces' coding, the whole's counts.
  info_ = [&] {
    FileInfo i = pieces_[0]->info();
    i.complete = info_.complete;
    i.damage = info_.damage;
    return i;
  }();
  static_cast<CodingParameters&>(info_).num_vertices = table_.num_points;
  uint64_t triangles = 0;
  info_.num_components = 0;
  info_.connectivity_bytes = 0;
  info_.num_frames = index_.num_frames();
  for (uint32_t k = 0; k < pieces; ++k) {
    const FileInfo& i = pieces_[k]->info();
    info_.num_components += i.num_components;
    triangles += i.num_triangles;
    info_.connectivity_bytes += i.connectivity_bytes;
    // Salvaged pieces may keep fewer frames: the file has those all keep.
    if (i.num_frames < info_.num_frames) info_.num_frames = i.num_frames;
    if (!i.damage.empty() && info_.damage.empty()) info_.damage = "piece " + std::to_string(k) + ": " + i.damage;
  }
  // Every piece's frames are the file's: the same times, read from its own
  // frame chunks when its index was rebuilt.
  for (uint32_t k = 0; k < pieces; ++k) {
    const std::vector<double>& t = pieces_[k]->times();
    if (!std::equal(t.begin(), t.begin() + info_.num_frames, index_.times.begin()))
      return Corrupt("piece " + std::to_string(k) + "'s frame times are not the file's");
  }
  // The file's triangles are its pieces', as the header says.
  if (triangles != header_.num_triangles)
    return Corrupt("the pieces have " + std::to_string(triangles) + " triangles, the header " +
                   std::to_string(header_.num_triangles));
  info_.num_triangles = header_.num_triangles;
  info_.file_bytes = file_->size();
  info_.num_cells = table_.num_cells();
  info_.cell_kinds = table_.cell_counts;
  info_.num_pieces = pieces;
  uint16_t major = 0, minor = 0;
  CheckPreamble(*file_, &major, &minor);
  info_.version_major = major, info_.version_minor = minor;
  times_.assign(index_.times.begin(), index_.times.begin() + info_.num_frames);
  std::vector<bool> seen(table_.num_points, false), shared(table_.num_points, false);
  owns_.resize(pieces);
  buffers_.resize(pieces);
  info_.shared_points = 0;
  for (uint32_t k = 0; k < pieces; ++k) {
    const std::vector<uint32_t>& points = table_.pieces[k].points;
    owns_[k].resize(points.size());
    for (uint32_t i = 0; i < points.size(); ++i) {
      const uint32_t g = points[i];
      owns_[k][i] = !seen[g];
      // A point is shared when a piece holds it that does not own it.
      if (seen[g]) info_.shared_points += !shared[g], shared[g] = true;
      seen[g] = true;
    }
  }
  return Status::Ok();
}

// Each piece's cells must be of the kinds the table gives them: then the
// whole file's cells can always be made (AssembleCells). Both list their
// cells by kind, so the counts of each kind must agree.
Status PiecedDecoder::CheckCells() const {
  const std::array<uint64_t, 4>& counts = table_.cell_counts;
  const std::array<uint64_t, 4> starts{0, counts[0], counts[0] + counts[1], counts[0] + counts[1] + counts[2]};
  for (uint32_t k = 0; k < pieces_.size(); ++k) {
    std::array<uint64_t, 4> kinds{};
    for (uint64_t c : table_.pieces[k].cells) ++kinds[c >= starts[3] ? 3 : c >= starts[2] ? 2 : c >= starts[1] ? 1 : 0];
    if (kinds != pieces_[k]->info().cell_kinds)
      return Corrupt("piece " + std::to_string(k) + ": its cells are not of the kinds the piece table gives");
  }
  return Status::Ok();
}

void PiecedDecoder::AssembleCells() const {
  // Every global cell from its piece, its points made global.
  const std::array<uint64_t, 4>& counts = table_.cell_counts;
  struct Place {
    uint32_t piece;
    uint64_t local;
  };
  std::vector<Place> where(table_.num_cells());
  for (uint32_t k = 0; k < table_.pieces.size(); ++k)
    for (uint64_t i = 0; i < table_.pieces[k].cells.size(); ++i) where[table_.pieces[k].cells[i]] = {k, i};
  std::vector<CellSequence> sequences;
  for (const auto& p : pieces_) sequences.emplace_back(p->cells());
  CellArray* kinds[4] = {&cells_.verts, &cells_.lines, &cells_.polys, &cells_.strips};
  uint64_t c = 0;
  for (int kind = 0; kind < 4; ++kind) {
    CellArray& a = *kinds[kind];
    if (counts[kind] == 0) continue;
    a.offsets.reserve(counts[kind] + 1);
    a.offsets.push_back(0);
    for (uint64_t end = c + counts[kind]; c < end; ++c) {
      const Place& p = where[c];
      uint32_t n = 0;
      const uint32_t* points = sequences[p.piece].Points(p.local, &n);
      const std::vector<uint32_t>& global = table_.pieces[p.piece].points;
      for (uint32_t i = 0; i < n; ++i) a.connectivity.push_back(global[points[i]]);
      a.offsets.push_back(a.connectivity.size());
    }
  }
}

const Cells& PiecedDecoder::cells() const {
  if (!cells_made_) AssembleCells();
  cells_made_ = true;
  return cells_;
}

const std::vector<uint32_t>& PiecedDecoder::triangles() const {
  if (!triangles_made_) {
    // The cells were checked against the points when their pieces opened.
    Result<CellTriangles> t = TriangulateCells(cells(), table_.num_points);
    if (t.ok()) triangles_ = std::move(t.value().triangles);
    triangles_made_ = true;
  }
  return triangles_;
}

Status PiecedDecoder::EachPiece(const std::function<Status(uint32_t)>& task) {
  const uint32_t pieces = uint32_t(pieces_.size());
  std::vector<Status> status(pieces);
  pool_->Run(pieces, [&](size_t k) { status[k] = task(uint32_t(k)); });
  return FirstPieceFailure(status);
}

namespace {
Status FrameInRange(uint32_t frame, uint32_t frames) {
  if (frame < frames) return Status::Ok();
  return Status(StatusCode::kOutOfRange, "frame " + std::to_string(frame) + " of " + std::to_string(frames));
}
}  // namespace

template <typename T>
void PiecedDecoder::ScatterOwned(uint32_t piece, const T* local, size_t per_point, T* out) const {
  const std::vector<uint32_t>& points = table_.pieces[piece].points;
  const std::vector<bool>& owns = owns_[piece];
  for (size_t i = 0; i < points.size(); ++i)
    if (owns[i]) std::copy_n(local + i * per_point, per_point, out + size_t(points[i]) * per_point);
}

template <typename T, typename Decode>
Status PiecedDecoder::DecodePositions(uint32_t frame, T* xyz, Decode decode) {
  Status s = FrameInRange(frame, info_.num_frames);
  if (!s.ok()) return s;
  return EachPiece([&](uint32_t k) {
    std::vector<uint8_t>& buffer = buffers_[k];
    buffer.resize(table_.pieces[k].points.size() * 3 * sizeof(T));
    T* local = reinterpret_cast<T*>(buffer.data());
    Status decoded = decode(*pieces_[k], frame, local);
    if (!decoded.ok()) return decoded;
    ScatterOwned(k, local, 3, xyz);
    return Status::Ok();
  });
}

template <typename T>
Status PiecedDecoder::DecodeFrame(uint32_t frame, T* xyz) {
  return DecodePositions(frame, xyz, [](Decoder& d, uint32_t f, T* out) { return d.DecodeFrame(f, out); });
}
template Status PiecedDecoder::DecodeFrame(uint32_t, float*);
template Status PiecedDecoder::DecodeFrame(uint32_t, double*);

Status PiecedDecoder::DecodeFrameQuantized(uint32_t frame, int32_t* xyz) {
  return DecodePositions(frame, xyz,
                         [](Decoder& d, uint32_t f, int32_t* out) { return d.DecodeFrameQuantized(f, out); });
}

Status PiecedDecoder::DecodeAttribute(uint32_t frame, size_t attribute, void* values) {
  Status s = FrameInRange(frame, info_.num_frames);
  if (!s.ok()) return s;
  if (attribute >= attributes().size())
    return Status(StatusCode::kOutOfRange, "attribute " + std::to_string(attribute) + " of " +
                                               std::to_string(attributes().size()));
  const AttributeSpec& spec = attributes()[attribute].spec;
  const size_t element = ValueTypeSize(spec.type) * spec.components;
  const bool point = spec.association == Association::kPoint;
  uint8_t* out = static_cast<uint8_t*>(values);
  return EachPiece([&](uint32_t k) {
    const size_t tuples = point ? table_.pieces[k].points.size() : table_.pieces[k].cells.size();
    std::vector<uint8_t>& buffer = buffers_[k];
    buffer.resize(tuples * element);
    Status decoded = pieces_[k]->DecodeAttribute(frame, attribute, buffer.data());
    if (!decoded.ok()) return decoded;
    if (point) {
      ScatterOwned(k, buffer.data(), element, out);
    } else {
      const std::vector<uint64_t>& cells = table_.pieces[k].cells;
      for (size_t i = 0; i < cells.size(); ++i)
        std::copy_n(buffer.data() + i * element, element, out + size_t(cells[i]) * element);
    }
    return Status::Ok();
  });
}

void PiecedDecoder::SetAttributeEnabled(size_t attribute, bool enabled) {
  for (auto& p : pieces_) p->SetAttributeEnabled(attribute, enabled);
}

bool PiecedDecoder::AttributeDecoded(size_t attribute) const {
  for (const auto& p : pieces_)
    if (p->AttributeDecoded(attribute)) return true;
  return false;
}

Result<std::vector<uint64_t>> PiecedDecoder::MeasureAttributeBytes() {
  std::vector<uint64_t> total(attributes().size() + 1, 0);
  for (uint32_t k = 0; k < pieces_.size(); ++k) {
    Result<std::vector<uint64_t>> bytes = pieces_[k]->MeasureAttributeBytes();
    if (!bytes.ok()) return InPiece(k, bytes.status());
    for (size_t i = 0; i < total.size() && i < bytes.value().size(); ++i) total[i] += bytes.value()[i];
  }
  return total;
}

uint32_t PiecedDecoder::DecodeStart(uint32_t frame) const {
  uint32_t start = frame;
  for (const auto& p : pieces_) start = std::min(start, p->DecodeStart(frame));
  return start;
}

Status PiecedDecoder::Verify() {
  for (uint32_t k = 0; k < pieces_.size(); ++k) {
    Status s = pieces_[k]->Verify();
    if (!s.ok()) return InPiece(k, s);
  }
  return Status::Ok();
}

uint64_t PiecedDecoder::frames_decoded() const {
  uint64_t n = 0;
  for (const auto& p : pieces_) n += p->frames_decoded();
  return n;
}

Result<std::unique_ptr<Decoder>> PiecedDecoder::OpenPiece(uint32_t piece) const {
  if (piece >= pieces_.size())
    return Status(StatusCode::kOutOfRange, "piece " + std::to_string(piece) + " of " + std::to_string(pieces_.size()));
  DecoderOptions piece_options = options_;
  piece_options.threads = 1;
  return open_(MakePieceSource(file_, piece_headers_[piece], index_, piece), piece_options);
}

}  // namespace dynapack
