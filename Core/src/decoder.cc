#include <cstring>
#include <map>
#include <numeric>
#include <new>
#include <optional>
#include <stdexcept>
#include <string>
#include <type_traits>

#include "array_chunks.h"
#include "attribute_codec.h"
#include "cell_order.h"
#include "cell_structure.h"
#include "connectivity_codec.h"
#include "container.h"
#include "format.h"
#include "frame_codec.h"
#include "frame_ring.h"
#include "pieced_decoder.h"
#include "quantizer.h"
#include "release.h"
#include "symbol_bounds.h"
#include "thread_pool.h"
#include "value_mapping.h"
#include "value_table.h"
#include "velocity_rule.h"

namespace dynapack {

// A coded attribute (or the lossless positions): its integers for the
// frames held, in coding order.
struct DecodedAttributeState : AttributeStream {
  using AttributeStream::AttributeStream;
  const int64_t* current = nullptr;  // the current frame's, in `held`
  bool enabled = true;
  // 2.8: another attribute's velocity rule reads it (a frame named it), so
  // it is decoded even when not enabled (it is then not given out).
  bool drives = false;
  // 2.13: coded on its frames' shared streams (one stream of its own
  // otherwise), so decoded whenever any attribute there is
  // (group_decoded): the stream holds them in order.
  bool shared_member = false;
  bool group_decoded = false;
  bool Decoded() const { return enabled || drives || (shared_member && group_decoded); }
  // 2.8: the velocity rule's source as numbers, and its offsets; its own,
  // since the attributes of a frame decode at once.
  std::vector<double> velocity_numbers;
  std::vector<double> kinematic_numbers;  // 2.14: the source's numbers in the frame decoded
  std::vector<int64_t> velocity_offsets;
  std::vector<int64_t> value_table;  // 2.12: a frame's, while it decodes
};

// The rule a frame's attribute section gives a coded attribute.
inline ValueRule RuleOf(const CodedAttribute& c) {
  return ValueRule{ValuePredictor(c.predictor), c.weights[0], c.weights[1], c.rate_cap, c.source, c.weight};
}

struct Decoder::Impl {
  // The file, shared with the decoders of its pieces (OpenPiece).
  std::shared_ptr<ByteSource> file;
  std::unique_ptr<ByteSource> source;  // reads `file`
  std::unique_ptr<PiecedDecoder> pieced;  // a file of pieces (2.2)
  std::vector<uint8_t> piece_table;
  std::vector<std::vector<uint8_t>> piece_headers;
  mutable std::vector<uint32_t> all_points;  // PiecePoints(0) of a file without pieces
  mutable std::vector<uint64_t> all_cells;
  DecoderOptions options;
  FileHeader header;
  FileInfo info;
  Connectivity connectivity;
  Quantizer quantizer;
  std::vector<ChunkRef> frames;
  std::vector<double> times;
  std::vector<uint32_t> copy_of;  // per frame: format::kNotACopy or its source
  std::map<uint32_t, std::vector<uint8_t>> extra_chunks;
  std::unique_ptr<FrameCodec> codec;
  FrameCoding coding = FrameCoding::kRans;  // kRangeCoded in 1.0 files
  FrameRing held;  // the frames decoded last, references of the next
  const int32_t* current = nullptr;  // current_frame's positions, in `held`
  int64_t current_frame = -1;
  // The coded frame the models and `current` belong to: current_frame, or
  // the source when current_frame is a copy. Playing a looped clip on from
  // a copy continues from there instead of from the keyframe.
  int64_t state_frame = -1;
  uint64_t frames_decoded = 0;
  std::vector<uint8_t> payload;  // reused between frames
  std::vector<uint8_t> connectivity_bytes;  // until decoded, at the end of Open
  Cells cells;
  CellOrder cell_order;
  std::vector<AttributeInfo> attribute_infos;  // the file's, as ATTR lists them
  std::vector<DecodedAttributeState> coded;  // lossless positions first, then the attributes
  std::unique_ptr<ThreadPool> pool;  // made at the first such frame
  bool source_found = false;  // a frame named a source not decoded (Seek then starts again)
  // 2.13, while MeasureAttributeBytes decodes: per attribute, the bytes of
  // the shared streams its decoding read.
  std::vector<uint64_t>* shared_bytes = nullptr;
  std::vector<uint8_t> shared_counted;  // per frame, once shared_bytes has it
  bool lossless = false, with_attributes = false;
  bool auto_positions = false;  // quantized positions in the attribute section
  bool in_section = false;      // lossless or auto: positions are attribute 0
  std::vector<int32_t> quantized;  // auto: a frame's positions for the quantizer
  std::vector<uint8_t> attribute_table_bytes, cells_bytes;
  bool have_cells = false, have_table = false;
  bool cells_are_triangles = false;  // `cells` not made yet: one polygon per triangle
  bool cells_in_chunk = false;       // `cells` not held: CELS (cells_bytes) gives them
  std::vector<LooseArray> legacy_frame_zero;  // format 2.0's VTK arrays of frame 0
  bool legacy_frame_zero_loaded = false;

  Status Open() {
    Status s = CheckPreamble(*source, &info.version_major, &info.version_minor);
    if (!s.ok()) return s;
    // HEAD, CONN, then any chunks up to the first frame.
    uint64_t offset = format::kPreambleBytes;
    bool have_header = false, have_connectivity = false;
    uint64_t first_frame_offset = 0;
    while (offset < source->size()) {
      Result<ChunkRef> c = ReadChunkHeader(*source, offset);
      if (!c.ok()) return c.status();
      const ChunkRef chunk = c.value();
      if (chunk.tag == format::kTagFrame || chunk.tag == format::kTagIndex ||
          chunk.tag == format::kTagTrailer) {
        first_frame_offset = offset;
        break;
      }
      std::vector<uint8_t> bytes;
      if (!(s = ReadChunkPayload(*source, chunk, &bytes)).ok()) return s;
      if (chunk.tag == format::kTagHeader) {
        Result<FileHeader> h = FileHeader::Parse(bytes);
        if (!h.ok()) return h.status();
        header = h.value();
        have_header = true;
      } else if (chunk.tag == format::kTagConnectivity) {
        if (!have_header) return Status(StatusCode::kCorruptData, "connectivity before header");
        connectivity_bytes = std::move(bytes);
        have_connectivity = true;
        info.connectivity_bytes = chunk.size;
      } else if (chunk.tag == format::kTagAttributes) {
        attribute_table_bytes = std::move(bytes);
        have_table = true;
      } else if (chunk.tag == format::kTagCells) {
        cells_bytes = std::move(bytes);
        have_cells = true;
      } else if (chunk.tag == format::kTagPieces) {
        piece_table = std::move(bytes);
      } else if (chunk.tag == format::kTagPieceHeader) {
        piece_headers.push_back(std::move(bytes));
      } else {
        extra_chunks[chunk.tag] = std::move(bytes);  // unknown chunks are skipped, kept
      }
      offset = chunk.end();
    }
    if (first_frame_offset == 0) first_frame_offset = offset;
    if (have_header && (header.required_features & format::kFeaturePieces)) return OpenPieced(first_frame_offset);
    if (!have_header || !have_connectivity)
      return Status(StatusCode::kCorruptData, "header or connectivity missing");
    if (info.version_major == format::kVersionMajorRangeCodedFrames) {
      if (header.required_features) return Status(StatusCode::kCorruptData, "1.0 file with 2.0 features");
      coding = FrameCoding::kRangeCoded;
    }
    if (!(s = FindFrames(first_frame_offset)).ok()) return s;
    if (!(s = CheckClaims()).ok()) return s;
    Result<Connectivity> conn = DecodeConnectivity(
        connectivity_bytes.data(), connectivity_bytes.size(), header.num_vertices, header.num_triangles,
        header.required_features & format::kFeatureAdjacentFaceOrder ? MapLayout::kAdjacentFaces
        : header.required_features & format::kFeatureInputOrderMaps  ? MapLayout::kInputOrder
                                                                     : MapLayout::kWalkOrder,
        header.required_features & format::kFeatureNumberRuns, header.required_features & format::kFeatureOrderContexts);
    if (!conn.ok()) return conn.status();
    connectivity = conn.take();
    Release(connectivity_bytes);
    if (!(s = ShowUnusedVertices()).ok()) return s;
    AppendUnusedVertices(header.num_vertices, &connectivity.order);

    if (!(s = OpenCellsAndAttributes()).ok()) return s;
    // The walk's parents and maps have served the cell order.
    Release(connectivity.walk.parent);
    Release(connectivity.face_triangle);
    Release(connectivity.walk_input_vertex);
    quantizer.step = header.step;
    quantizer.origin = header.origin;
    codec.reset(new FrameCodec(&connectivity.order.records,
                               header.predictor == Predictor::kAuto ? Predictor::kElp : header.predictor));
    // No more slots than frames; each is sized when a frame is decoded into it.
    held = FrameRing(std::min<uint32_t>(header.reference_window, std::max<size_t>(1, frames.size())),
                     3ull * header.num_vertices);

    static_cast<CodingParameters&>(info) = header;
    info.num_components = connectivity.num_components;  // as decoded, not as claimed
    info.num_frames = uint32_t(frames.size());
    info.max_error = header.step / 2;
    info.file_bytes = source->size();
    info.lossless = lossless;
    if (lossless) info.step = info.max_error = 0, info.bits = 0;
    info.cell_kinds = cells_are_triangles ? std::array<uint64_t, 4>{0, 0, header.num_triangles, 0}
                                          : std::array<uint64_t, 4>{cells.verts.num_cells(), cells.lines.num_cells(),
                                                                    cells.polys.num_cells(), cells.strips.num_cells()};
    info.num_cells = info.cell_kinds[0] + info.cell_kinds[1] + info.cell_kinds[2] + info.cell_kinds[3];
    // The cells served the cell order; the chunk gives them again when asked
    // for (Decoder::cells): 40 bytes a triangle a player does not need.
    if (cells_in_chunk) Release(cells);
    return Status::Ok();
  }

  // Piece k's points or cells (`list`): the piece table's, or for a file
  // without pieces, piece 0's: all `count` of them (`all`, made once).
  template <typename T>
  const std::vector<T>& PieceNumbers(uint32_t piece, std::vector<T> PieceLayout::*list, std::vector<T>* all,
                                     uint64_t count) const {
    static const std::vector<T> none;
    if (pieced) {
      const auto& pieces = pieced->table().pieces;
      return piece < pieces.size() ? pieces[piece].*list : none;
    }
    if (piece != 0) return none;
    if (all->size() != count) {
      all->resize(count);
      std::iota(all->begin(), all->end(), T(0));
    }
    return *all;
  }

  Status OpenPieced(uint64_t first_frame_offset) {
    if (piece_table.empty()) return Status(StatusCode::kCorruptData, "piece table missing");
    Result<std::unique_ptr<PiecedDecoder>> p =
        PiecedDecoder::Open(file, header, piece_table, std::move(piece_headers), first_frame_offset, options,
                            [](std::unique_ptr<ByteSource> source, const DecoderOptions& o) {
                              return Decoder::OpenSource(std::move(source), o);
                            });
    if (!p.ok()) return p.status();
    pieced = p.take();
    Release(piece_table);
    info = pieced->info();
    return Status::Ok();
  }

  Status OpenCellsAndAttributes() {
    const uint32_t features = header.required_features;
    lossless = features & format::kFeatureLosslessPositions;
    auto_positions = features & format::kFeatureAutoPositions;
    in_section = lossless || auto_positions;
    with_attributes = features & format::kFeatureAttributes;
    if ((features & format::kFeatureCells) && !have_cells)
      return Status(StatusCode::kCorruptData, "cells chunk missing");
    if ((in_section && !with_attributes) || (with_attributes && !have_table))
      return Status(StatusCode::kCorruptData, "attribute table missing");
    if (features & format::kFeatureCells) {
      Result<Cells> c = RestoreCells(cells_bytes.data(), cells_bytes.size(), connectivity.triangles,
                                     header.num_vertices, false);
      if (!c.ok()) return c.status();
      cells = c.take();
      cells_in_chunk = true;
    } else if (const std::vector<uint8_t>* legacy = Find(format::kTagLegacyCells)) {
      // Format 2.0's VTK writer: a file of it whose CELL chunk does not fit
      // its triangles gives them as they are.
      Result<Cells> c = RestoreCells(legacy->data(), legacy->size(), connectivity.triangles,
                                     header.num_vertices, true);
      if (!c.ok()) return c.status();
      cells = c.take();
    } else {
      // One polygon per triangle, made when asked for (Decoder::cells):
      // 40 bytes a triangle that a plain animation's readers rarely want.
      cells_are_triangles = true;
    }
    if (!cells_in_chunk) Release(cells_bytes);
    if (!with_attributes) return Status::Ok();
    Result<std::vector<AttributeInfo>> table =
        ParseAttributeTable(attribute_table_bytes.data(), attribute_table_bytes.size());
    if (!table.ok()) return table.status();
    attribute_infos = table.take();
    Release(attribute_table_bytes);
    const uint32_t window = std::min<uint32_t>(header.reference_window, std::max<size_t>(1, frames.size()));
    if (in_section) AddCoded(SectionPositions(), &connectivity.order.input_vertex, &connectivity.order.records, window);
    bool any_cell = false;
    for (const AttributeInfo& a : attribute_infos) any_cell = any_cell || a.spec.association == Association::kCell;
    if (any_cell) {
      Result<CellOrder> order = BuildCellOrder(connectivity, TriangleCells(cells), cells.num_cells());
      if (!order.ok()) return order.status();
      cell_order = order.take();
    }

    Status s = CheckAttributeClaims();
    if (!s.ok()) return s;
    for (const AttributeInfo& a : attribute_infos) {
      const bool point = a.spec.association == Association::kPoint;
      AddCoded(a, point ? &connectivity.order.input_vertex : &cell_order.input_cell,
               point ? &connectivity.order.records : &cell_order.records, window);
    }
    return Status::Ok();
  }

  // An attribute's components are a bare claim of the ATTR chunk: frame 0,
  // a keyframe, must have the bytes to code every value (symbol_bounds.h)
  // before its state is sized by elements x components.
  Status CheckAttributeClaims() {
    if (frames.empty()) return Status::Ok();
    Result<FrameChunk> f = LoadFrame(0);
    if (!f.ok()) return Status(f.status().code(), "frame 0: " + f.status().message());
    Result<AttributeSection> section = ParseSection(f.value().attributes, 0);
    if (!section.ok()) return Status(section.status().code(), "frame 0: " + section.status().message());
    const size_t first = in_section ? 1 : 0;
    const bool still_blocks = header.required_features & format::kFeatureStillBlocks;
    const bool lean = header.required_features & format::kFeatureLeanFrames;
    uint64_t shared_values = 0;
    if (section.value().coded.size() != first + attribute_infos.size())
      return Status(StatusCode::kCorruptData, "frame 0 holds the wrong number of attributes");
    for (size_t i = 0; i < attribute_infos.size(); ++i) {
      const AttributeSpec& spec = attribute_infos[i].spec;
      const uint64_t elements =
          spec.association == Association::kPoint ? connectivity.order.records.size() : cell_order.records.size();
      const std::vector<ByteSpan>& streams = section.value().coded[first + i].streams;
      uint64_t most = 0;
      for (const ByteSpan& stream : streams) most += MaxValuesIn(stream.size, still_blocks);
      const bool one_stream = OneStream(AttributeCodingOf(header.required_features), spec.components, elements);
      if (one_stream && lean) {  // 2.13: on the shared stream, checked below
        if (!streams.empty())
          return Status(StatusCode::kCorruptData, "array '" + spec.name + "': wrong number of attribute streams");
        shared_values += elements * spec.components;
        continue;
      }
      if (streams.size() != (one_stream ? 1 : AttributeStreams(spec.components)) || elements * spec.components > most)
        return Status(StatusCode::kCorruptData, "array '" + spec.name + "': more values than frame 0 can hold");
    }
    if (shared_values > MaxValuesIn(section.value().shared.size, still_blocks))
      return Status(StatusCode::kCorruptData, "the arrays of frame 0's shared stream hold more values than it can");
    return Status::Ok();
  }

  // Attribute 0 of a file whose positions are in the attribute section.
  AttributeInfo SectionPositions() const {
    return PositionsAttribute(header.required_features & format::kFeatureAutoPositions ? ValueType::kInt32
                              : header.point_type == PointType::kFloat64             ? ValueType::kFloat64
                                                                                     : ValueType::kFloat32);
  }
  void AddCoded(const AttributeInfo& info, const std::vector<uint32_t>* order,
                const std::vector<VertexRecord>* records, uint32_t window) {
    coded.emplace_back(info, order, records, window, AttributeCodingOf(header.required_features));
    DecodedAttributeState& a = coded.back();
    a.shared_member = (header.required_features & format::kFeatureLeanFrames) && a.codec->num_streams() == 1;
    a.group_decoded = a.shared_member;  // every attribute starts enabled
  }

  // 2.13: the shared stream's members are decoded when any of them is.
  void RefreshSharedGroup() {
    bool any = false;
    for (const DecodedAttributeState& a : coded) any = any || (a.shared_member && (a.enabled || a.drives));
    for (DecodedAttributeState& a : coded) a.group_decoded = a.shared_member && any;
  }

  const std::vector<uint8_t>* Find(uint32_t tag) const {
    auto it = extra_chunks.find(tag);
    return it == extra_chunks.end() ? nullptr : &it->second;
  }

  // Forgets every frame held, so the next seek decodes from a fresh start
  // (after an attribute was enabled: it has no values for the frames held).
  void ForgetFrames() {
    held.Forget();
    for (DecodedAttributeState& a : coded) a.held.Forget();
    current = nullptr;
    current_frame = state_frame = -1;
  }

  // Counts in the header are checked against the bytes that must back them
  // before anything is sized by them (symbol_bounds.h): a triangle takes a
  // symbol or more in CONN; a vertex one in each of the three position
  // streams of frame 0, a keyframe (vertices no face uses cost nothing in
  // CONN, so a file without frames may not claim more of them than its
  // faces could use).
  Status CheckClaims() const {
    if (header.num_triangles > MaxSymbolsIn(connectivity_bytes.size()))
      return Status(StatusCode::kCorruptData, "more triangles than the connectivity can hold");
    // Positions in the attribute section may hold still blocks (2.9).
    const bool still_blocks = (header.required_features & format::kFeatureStillBlocks) &&
                              (header.required_features &
                               (format::kFeatureLosslessPositions | format::kFeatureAutoPositions));
    const uint64_t vertex_limit =
        frames.empty() ? 3ull * header.num_triangles + 65536 : MaxValuesIn(frames[0].size / 3, still_blocks);
    if (header.num_vertices > vertex_limit)
      return Status(StatusCode::kCorruptData, "more vertices than the frames can hold");
    return Status::Ok();
  }

  // A finished file's frames come from its index; any damage in them is an
  // error naming the first damaged frame, or, when salvaging, ends the
  // frames there. A file whose writer stopped early (no trailer) keeps
  // every frame that is whole, as the recovery scan finds them.
  Status FindFrames(uint64_t first_frame_offset) {
    const Trailer trailer = ReadTrailer(*source);
    info.complete = trailer.state != Trailer::State::kAbsent;
    std::string why;
    if (!info.complete) {
      RecoverFrames(first_frame_offset, &why);
      return Status::Ok();
    }
    std::optional<uint32_t> indexed;
    if (trailer.state == Trailer::State::kPresent) {
      if (ReadIndex(first_frame_offset, trailer.index_offset, &indexed, &why))
        return options.salvage ? Verify() : Status::Ok();
    } else {
      why = "the trailer is damaged";
    }
    const std::string index_damage = why;
    const bool every_frame = RecoverFrames(first_frame_offset, &why);
    const uint32_t kept = uint32_t(frames.size());
    if (every_frame) return Damaged(index_damage + "; every frame is whole", kept, kept);
    return Damaged(FrameDamage(kept, indexed, why), kept, indexed);
  }

  static std::string FrameDamage(uint32_t frame, std::optional<uint32_t> of, const std::string& why) {
    return "frame " + std::to_string(frame) + (of ? " of " + std::to_string(*of) : "") + " is damaged (" + why + ")";
  }

  // A finished file found damaged at frame `kept`: an error, or when
  // salvaging the frames before it, and what was lost in info.damage.
  Status Damaged(const std::string& damage, uint32_t kept, std::optional<uint32_t> indexed) {
    if (!options.salvage) return Status(StatusCode::kCorruptData, damage);
    frames.resize(kept);
    times.resize(kept);
    copy_of.resize(kept);
    info.damage = damage;
    if (!indexed)
      info.damage += "; the frames from " + std::to_string(kept) + " on are lost";
    else if (kept < *indexed)
      info.damage += "; frames " + std::to_string(kept) + ".." + std::to_string(*indexed - 1) + " are lost";
    return Status::Ok();
  }

  // Every frame chunk read and checked against the index, in order.
  Status Verify() {
    std::vector<uint8_t> bytes;
    const uint32_t count = uint32_t(frames.size());
    for (uint32_t g = 0; g < count; ++g) {
      std::string why;
      Status s = ReadChunkPayload(*source, frames[g], &bytes);
      if (s.ok()) {
        Result<FrameChunk> f = FrameChunk::Parse(bytes, Sectioned(), Compact());
        if (!f.ok()) why = f.status().message();
        else if (f.value().index != g || f.value().copy_of != copy_of[g] || !(f.value().time == times[g]))
          why = "it does not match the index";
      } else {
        why = s.message();
      }
      if (!why.empty()) return Damaged(FrameDamage(g, count, why), g, count);
    }
    return Status::Ok();
  }

  // The index the trailer points at, which must agree with every frame
  // chunk header it names. `indexed` gets its frame count when the index
  // itself reads; `why` says what disagreed.
  bool ReadIndex(uint64_t first_frame_offset, uint64_t at, std::optional<uint32_t>* indexed, std::string* why) {
    Result<ChunkRef> c = ReadChunkHeader(*source, at);
    std::vector<uint8_t> bytes;
    if (!c.ok() || c.value().tag != format::kTagIndex || !ReadChunkPayload(*source, c.value(), &bytes).ok()) {
      *why = "the index chunk is damaged";
      return false;
    }
    Result<std::vector<IndexEntry>> entries = ParseIndex(bytes, first_frame_offset);
    if (!entries.ok()) {
      *why = "the index is damaged: " + entries.status().message();
      return false;
    }
    *indexed = uint32_t(entries.value().size());
    std::vector<ChunkRef> refs;
    uint64_t expected = first_frame_offset;
    for (const IndexEntry& e : entries.value()) {
      // Frames are contiguous; checking each header here keeps seeks honest.
      Result<ChunkRef> f = ReadChunkHeader(*source, e.offset);
      if (e.offset != expected || !f.ok() || f.value().tag != format::kTagFrame ||
          (!times.empty() && !(e.time > times.back())) || !ValidCopy(e.copy_of, uint32_t(times.size()))) {
        *why = "frame " + std::to_string(refs.size()) + "'s chunk does not match the index";
        break;
      }
      refs.push_back(f.value());
      expected = f.value().end();
      times.push_back(e.time);
      copy_of.push_back(e.copy_of);
    }
    if (refs.size() == entries.value().size() && expected != at) *why = "the index does not follow the last frame";
    if (!why->empty()) {
      times.clear();
      copy_of.clear();
      return false;
    }
    frames = std::move(refs);
    return true;
  }

  // Every frame chunk that is whole and passes its checks, up to the first
  // one that does not (`why` then says what failed). True when the scan
  // ended at the index, every frame whole.
  bool RecoverFrames(uint64_t offset, std::string* why) {
    frames.clear();
    times.clear();
    copy_of.clear();
    std::vector<uint8_t> bytes;
    while (offset < source->size()) {
      Result<ChunkRef> c = ReadChunkHeader(*source, offset);
      if (!c.ok()) {
        *why = c.status().message();
        return false;
      }
      if (c.value().tag != format::kTagFrame) {
        *why = "a chunk that is not a frame stands in its place";
        return c.value().tag == format::kTagIndex;
      }
      Status s = ReadChunkPayload(*source, c.value(), &bytes);
      Result<FrameChunk> f = s.ok() ? FrameChunk::Parse(bytes, Sectioned(), Compact()) : Result<FrameChunk>(s);
      if (!f.ok()) {
        *why = f.status().message();
        return false;
      }
      if (f.value().index != frames.size() || (!times.empty() && !(f.value().time > times.back())) ||
          !ValidCopy(f.value().copy_of, uint32_t(times.size()))) {
        *why = "out of place";
        return false;
      }
      frames.push_back(c.value());
      times.push_back(f.value().time);
      copy_of.push_back(f.value().copy_of);
      offset = c.value().end();
    }
    *why = "the file ends";
    return false;
  }

  bool Sectioned() const { return header.required_features & format::kFeatureAttributes; }
  bool Compact() const { return header.required_features & format::kFeatureCompactFrames; }
  Result<AttributeSection> ParseSection(const ByteSpan& span, uint32_t frame) const {
    return ParseAttributeSection(span, frame, header.required_features);
  }

  // A copy repeats an earlier frame that is itself coded, and never stands
  // in for a keyframe.
  bool ValidCopy(uint32_t source, uint32_t frame) const {
    if (source == format::kNotACopy) return true;
    return source < frame && copy_of[source] == format::kNotACopy && !header.IsKeyframe(frame);
  }
  bool IsCopy(uint32_t frame) const { return copy_of[frame] != format::kNotACopy; }
  // Keyframes and frames right after a copy start with fresh models.
  bool Fresh(uint32_t frame) const {
    return header.IsKeyframe(frame) || (frame > 0 && IsCopy(frame - 1));
  }

  Result<FrameChunk> LoadFrame(uint32_t frame) {
    Status s = ReadChunkPayload(*source, frames[frame], &payload);
    if (!s.ok()) return s;
    Result<FrameChunk> f = FrameChunk::Parse(payload, Sectioned(), Compact());
    if (!f.ok()) return f.status();
    const bool keyframe = (f.value().flags & format::kFrameFlagKeyframe) != 0;
    if (f.value().index != frame || keyframe != header.IsKeyframe(frame) ||
        f.value().copy_of != copy_of[frame])
      return Status(StatusCode::kCorruptData, "frame " + std::to_string(frame) + " is out of place");
    return f;
  }

  // Vertices no face uses cost nothing in CONN, so the header's count of
  // them is a bare claim until frame 0 (a keyframe) is shown to hold them:
  // their residuals are read without being kept before anything is sized
  // by that count. A few are taken as they are.
  Status ShowUnusedVertices() {
    constexpr uint64_t kTakenAsClaimed = 1 << 16;
    const uint64_t used = connectivity.order.records.size();
    const uint64_t unused = header.num_vertices - std::min<uint64_t>(header.num_vertices, used);
    if (unused <= kTakenAsClaimed || frames.empty()) return Status::Ok();
    const bool points_in_section =
        header.required_features & (format::kFeatureLosslessPositions | format::kFeatureAutoPositions);
    Result<FrameChunk> f = LoadFrame(0);
    if (!f.ok()) return Status(f.status().code(), "frame 0: " + f.status().message());
    const FrameChunk& c = f.value();
    if (!points_in_section) {
      if (c.streams.size() != size_t(StreamsPerFrame(coding)) || !StreamsCanHold(c, header.num_vertices))
        return Status(StatusCode::kCorruptData, "more vertices than the frames can hold");
      const uint8_t* data[kStreamsPerRangeCodedFrame];
      size_t sizes[kStreamsPerRangeCodedFrame];
      for (int k = 0; k < StreamsPerFrame(coding); ++k) data[k] = c.streams[k].data, sizes[k] = c.streams[k].size;
      return FrameCodec(&connectivity.order.records, Predictor::kSpace).ShowKeyframeTail(data, sizes, unused, coding);
    }
    Result<AttributeSection> section = ParseSection(c.attributes, 0);
    if (!section.ok()) return section.status();
    // (Ranks on a value table are coded by the same walk.)
    if (section.value().coded.empty() || section.value().coded[0].storage == AttributeStorage::kSameAsReference)
      return Status(StatusCode::kCorruptData, "frame 0 holds no points");
    const CodedAttribute& points = section.value().coded[0];
    return AttributeCodec(&connectivity.order.records, 3, AttributeCodingOf(header.required_features),
                          LosslessFloats(SectionPositions()))
        .ShowKeyframeTail(points.streams.data(), points.streams.size(), RuleOf(points), unused);
  }

  // A header that claims more vertices than a frame's streams can hold
  // (symbol_bounds.h) fails here, at once, instead of decoding zeros.
  bool StreamsCanHold(const FrameChunk& c, uint64_t n) const {
    for (int k = 0; k < 3; ++k)
      if (MaxSymbolsIn(c.streams[k].size) < n) return false;
    return true;
  }

  uint32_t DecodeStart(uint32_t frame) const {
    if (frame >= frames.size() || IsCopy(frame)) return frame;
    while (!Fresh(frame)) --frame;  // frame 0 is a keyframe
    return frame;
  }

  // Brings `current` to `frame`: a copy brings its source; a frame still
  // held is there already; a coded frame is decoded from the nearest fresh
  // start (a keyframe, or the frame after a copy, whose previous positions
  // the copy's source gives), or on from the last frame decoded when that is
  // on the way (its references are then held).
  Status Seek(uint32_t frame, int depth = 0) {
    for (;;) {
      Status s = SeekOnce(frame, depth);
      if (s.ok() || !source_found) return s;
      // A velocity rule named a source that was not decoded: it is from now
      // on, from the start of the run (once per attribute at most).
      source_found = false;
      ForgetFrames();
    }
  }
  Status SeekOnce(uint32_t frame, int depth) {
    if (frame >= frames.size())
      return Status(StatusCode::kOutOfRange, "frame " + std::to_string(frame) + " of " +
                                                 std::to_string(frames.size()));
    if (current_frame == frame) return Status::Ok();
    if (depth > format::kMaxCopyDepth)
      return Status(StatusCode::kCorruptData, "copy frames nest too deep");
    if (IsCopy(frame)) {
      Status s = Seek(copy_of[frame], depth + 1);
      if (s.ok()) current_frame = frame;
      return s;
    }
    if (HoldsFrame(frame)) {
      current = held.Find(frame);
      for (DecodedAttributeState& a : coded)
        if (a.Decoded()) a.current = a.held.Find(frame);
      current_frame = frame;
      return Status::Ok();
    }
    uint32_t restart = frame;
    while (!Fresh(restart)) --restart;  // frame 0 is a keyframe
    uint32_t start = restart;
    if (state_frame >= int64_t(restart) && state_frame < int64_t(frame)) {
      start = uint32_t(state_frame + 1);
    } else if (!header.IsKeyframe(restart)) {
      Status s = Seek(restart - 1, depth + 1);  // the copy before: its values
      if (!s.ok()) return s;
      if (!in_section) {
        int32_t* copy = held.Slot(restart - 1);
        if (copy != current) std::memcpy(copy, current, 12ull * header.num_vertices);
        held.Hold(restart - 1);
      }
      for (DecodedAttributeState& a : coded) {
        if (!a.Decoded()) continue;
        int64_t* copy = a.held.Slot(restart - 1);
        if (copy != a.current) std::memcpy(copy, a.current, 8 * a.values);
        a.held.Hold(restart - 1);
        a.current = copy;
      }
    }
    for (uint32_t g = start; g <= frame; ++g) {
      Status s = DecodeInto(g, restart);
      if (!s.ok()) {
        current_frame = state_frame = -1;
        current = nullptr;
        return Status(s.code(), "frame " + std::to_string(g) + ": " + s.message());
      }
      current = held.Find(g);
      for (DecodedAttributeState& a : coded)
        if (a.Decoded()) a.current = a.held.Find(g);
      current_frame = state_frame = g;
    }
    return Status::Ok();
  }

  // Decodes frame g of the run that starts at `restart` into the ring; its
  // reference must be held.
  Status DecodeInto(uint32_t g, uint32_t restart) {
    Result<FrameChunk> f = LoadFrame(g);
    if (!f.ok()) return f.status();
    const FrameChunk& c = f.value();
    if (c.streams.size() != (in_section ? 0 : size_t(StreamsPerFrame(coding))))
      return Status(StatusCode::kCorruptData, "wrong number of streams");
    if (!in_section && !StreamsCanHold(c, connectivity.order.records.size()))
      return Status(StatusCode::kCorruptData, "frame too short for its vertex count");
    const bool keyframe = header.IsKeyframe(g);
    if (c.reference + 1 != g && (Fresh(g) || c.reference < restart || g - c.reference > held.window()))
      return Status(StatusCode::kCorruptData, "reference frame " + std::to_string(c.reference) + " out of reach");
    ++frames_decoded;
    // The frame's parts (its positions, each decoded attribute) read only
    // their own state and frames already held, so they decode at once. The
    // checks, and the velocity rules' offsets (which read their source's
    // reference), come first; then each part on the pool.
    const int32_t* previous_positions = nullptr;
    if (!in_section) {
      previous_positions = keyframe ? nullptr : held.Find(c.reference);
      if (!keyframe && !previous_positions)
        return Status(StatusCode::kCorruptData, "reference frame " + std::to_string(c.reference) + " not held");
    }
    std::optional<AttributeSection> section;
    if (with_attributes) {
      Result<AttributeSection> parsed = ParseSection(c.attributes, g);
      if (!parsed.ok()) return parsed.status();
      section = parsed.take();
      if (section->coded.size() != coded.size())
        return Status(StatusCode::kCorruptData, "frame holds the wrong number of attributes");
      // 2.13: the shared stream is there exactly when a member is coded,
      // and no coded member has streams of its own (decoded or not).
      bool coded_member = false;
      for (size_t i = 0; i < coded.size(); ++i) {
        if (!coded[i].shared_member || section->coded[i].storage == AttributeStorage::kSameAsReference) continue;
        if (!section->coded[i].streams.empty())
          return AttributeError(i, Status(StatusCode::kCorruptData, "wrong number of attribute streams"));
        coded_member = true;
      }
      if ((section->shared.size != 0) != coded_member)
        return Status(StatusCode::kCorruptData, "shared attribute stream damaged");
    }
    // A part: the positions (kPositionsPart) or an attribute, with what its
    // decoding reads, and its cost for the schedule (its time goes with its
    // values and bytes: each coded bit costs some 60 instructions, a value
    // some 25 besides).
    constexpr size_t kPositionsPart = ~size_t(0);
    // 2.13: the attributes on the frame's shared stream, decoded in order as
    // one part (their own parts are in `members`).
    constexpr size_t kSharedPart = ~size_t(0) - 1;
    struct Part {
      size_t attribute;
      const int64_t* previous = nullptr;
      const int64_t* offsets = nullptr;  // the velocity rule's
      uint64_t cost = 0;
      // 2.14: the kinematic rule's target, which decodes after its source
      // (its offsets made then): on the shared stream after the members
      // that are not, else in a second round of parts.
      bool now = false;
      const int64_t* source_now = nullptr;  // its source's slot, taken here (Slot writes the ring)
    };
    std::vector<Part> members;
    // Per attribute, the bytes of the shared stream it took (for
    // MeasureAttributeBytes, which counts a frame decoded again once).
    std::vector<uint64_t> frame_shared_bytes(shared_bytes ? coded.size() : 0, 0);
    auto bytes_of = [](const std::vector<ByteSpan>& streams) {
      uint64_t bytes = 0;
      for (const ByteSpan& stream : streams) bytes += stream.size;
      return bytes;
    };
    std::vector<Part> parts;
    size_t frame_values = 0;
    if (!in_section) {
      parts.push_back({kPositionsPart, nullptr, nullptr, 3ull * header.num_vertices + 20 * bytes_of(c.streams)});
      frame_values += 3ull * header.num_vertices;
    }
    for (size_t i = 0; section && i < coded.size(); ++i) {
      DecodedAttributeState& a = coded[i];
      if (!a.Decoded()) continue;
      const CodedAttribute& stored = section->coded[i];
      Part part{i, keyframe ? nullptr : a.held.Find(c.reference)};
      if (!keyframe && !part.previous)
        return Status(StatusCode::kCorruptData, "reference frame " + std::to_string(c.reference) + " not held");
      if (stored.storage == AttributeStorage::kSameAsReference) {
        if (!part.previous)
          return Status(StatusCode::kCorruptData, "a keyframe's attribute refers to an earlier frame");
        part.cost = a.values / 8;  // a copy
      } else {
        if (stored.predictor == uint8_t(ValuePredictor::kVelocity)) {
          Status s = stored.now ? KinematicSourceOf(i, *section)
                                : VelocityOffsetsOf(i, stored, c.reference, restart, part.previous, nullptr,
                                                    &part.offsets);
          if (!s.ok()) return AttributeError(i, s);
          part.now = stored.now && part.previous;
          if (part.now) part.source_now = coded[stored.source].held.Slot(g);
        }
        if (stored.storage == AttributeStorage::kOnValueTable &&
            (stored.predictor != uint8_t(ValuePredictor::kSpace) || stored.table_values > a.values))
          return AttributeError(i, Status(StatusCode::kCorruptData, "value table damaged"));
        part.cost = a.values + 20 * (bytes_of(stored.streams) + bytes_of(stored.table_streams));
      }
      frame_values += a.values;
      if (a.shared_member) {
        members.push_back(part);
        continue;
      }
      parts.push_back(part);
    }
    // 2.14: the kinematic rule's targets after the members they read.
    std::stable_partition(members.begin(), members.end(), [](const Part& m) { return !m.now; });
    if (!members.empty()) {
      uint64_t cost = 20 * section->shared.size;
      for (const Part& m : members) cost += m.cost;
      parts.push_back({kSharedPart, nullptr, nullptr, cost});
    }
    const bool fresh = Fresh(g);
    // A part's velocity offsets: made with the parts, or for a kinematic
    // target (2.14) now, from its source decoded in this frame
    // (KinematicSourceOf checked the pair when the parts were made).
    auto offsets_of = [&](const Part& part, const int64_t** offsets) -> Status {
      *offsets = part.offsets;
      if (!part.now) return Status::Ok();
      const CodedAttribute& stored = section->coded[part.attribute];
      Status s = VelocityOffsetsOf(part.attribute, stored, c.reference, restart, part.previous, part.source_now,
                                   offsets);
      return s.ok() ? s : AttributeError(part.attribute, s);
    };
    auto decode_part = [&](const Part& part) -> Status {
      if (part.attribute == kPositionsPart) {
        int32_t* values = held.Slot(g);
        const uint8_t* data[kStreamsPerRangeCodedFrame];
        size_t sizes[kStreamsPerRangeCodedFrame];
        for (int k = 0; k < StreamsPerFrame(coding); ++k) {
          data[k] = c.streams[k].data;
          sizes[k] = c.streams[k].size;
        }
        return codec->Decode(data, sizes, previous_positions ? previous_positions : values, keyframe, fresh, values,
                             coding);
      }
      if (part.attribute == kSharedPart) {
        // 2.13: the members in order on one stream, which must end with the last.
        // (Each member's streams and the stream's presence are checked above.)
        RansDecoder shared(section->shared.data, section->shared.size);
        for (const Part& m : members) {
          const uint64_t before = shared.consumed();
          const int64_t* offsets;
          Status s = offsets_of(m, &offsets);
          if (s.ok()) s = DecodeAttributePart(g, fresh, *section, m.attribute, m.previous, offsets, &shared);
          if (!s.ok()) return s;
          if (shared_bytes) frame_shared_bytes[m.attribute] = shared.consumed() - before;  // 0 for a copy
        }
        if (section->shared.size != 0 && !shared.Finished())
          return Status(StatusCode::kCorruptData, "shared attribute stream damaged");
        return Status::Ok();
      }
      const int64_t* offsets;
      Status s = offsets_of(part, &offsets);
      return s.ok() ? DecodeAttributePart(g, fresh, *section, part.attribute, part.previous, offsets, nullptr) : s;
    };
    // The longest first, so that the threads end together; the kinematic
    // rule's targets (2.14) in a second round, once their sources are in.
    std::vector<Status> status(parts.size());
    for (const bool later : {false, true}) {
      std::vector<size_t> schedule;
      for (size_t k = 0; k < parts.size(); ++k)
        if (parts[k].now == later) schedule.push_back(k);
      if (schedule.empty()) continue;
      std::stable_sort(schedule.begin(), schedule.end(),
                       [&](size_t x, size_t y) { return parts[x].cost > parts[y].cost; });
      RunFrameParts(&pool, options.threads, coded.size() + 1, frame_values, schedule.size(),
                    [&](size_t k) { status[schedule[k]] = decode_part(parts[schedule[k]]); });
    }
    for (size_t k = 0; k < parts.size(); ++k) {
      if (!status[k].ok()) return status[k];  // the first part's error, as decoding in order would give
      if (parts[k].attribute == kPositionsPart) held.Hold(g);
      else if (parts[k].attribute == kSharedPart)
        for (const Part& m : members) coded[m.attribute].held.Hold(g);
      else coded[parts[k].attribute].held.Hold(g);
    }
    if (shared_bytes && !shared_counted[g]) {
      shared_counted[g] = 1;
      for (size_t i = 0; i < frame_shared_bytes.size(); ++i) (*shared_bytes)[i] += frame_shared_bytes[i];
    }
    return Status::Ok();
  }

  // Decodes attribute i of frame g into its ring's slot: from its own
  // streams, or (2.13) from the frame's shared stream when `shared` is given.
  Status DecodeAttributePart(uint32_t g, bool fresh, const AttributeSection& section, size_t i,
                             const int64_t* previous, const int64_t* offsets, RansDecoder* shared) {
    DecodedAttributeState& a = coded[i];
    const CodedAttribute& stored = section.coded[i];
    if (fresh) a.codec->Reset();
    int64_t* values = a.held.Slot(g);
    if (stored.storage == AttributeStorage::kSameAsReference) {
      std::memcpy(values, previous, 8 * a.values);
      return Status::Ok();
    }
    const bool table = stored.storage == AttributeStorage::kOnValueTable;
    // Ranks are predicted in space alone (no reference), then made values.
    if (table) previous = nullptr, offsets = nullptr;
    Status s;
    if (table && !(s = DecodeValueTable(stored.table_streams.data(), stored.table_streams.size(),
                                        stored.table_values, a.codec->coding(), &a.value_table))
                      .ok())
      return AttributeError(i, s);
    s = shared ? a.codec->DecodeShared(shared, previous, RuleOf(stored), values, offsets)
               : a.codec->Decode(stored.streams.data(), stored.streams.size(), previous, RuleOf(stored), values,
                                 offsets);
    if (s.ok() && table) s = ValuesOfRanks(a.value_table, values, a.values);
    return s.ok() ? s : AttributeError(i, s);
  }

  Status AttributeError(size_t i, const Status& s) const {
    return Status(s.code(), (in_section && i == 0 ? std::string("points") : "array '" + coded[i].info.spec.name + "'") +
                                ": " + s.message());
  }

  // The velocity rule's offsets for attribute i of a frame predicted from
  // `reference` (2.8): its source's values there, times the frame's weight;
  // or, when the source is the attribute itself (2.11, the trend rule), its
  // change from the frame before the reference, which must be of the run
  // that starts at `restart`.
  // 2.14 (the kinematic rule, stored.now): the source's values in this
  // frame too, `now`.
  Status VelocityOffsetsOf(size_t i, const CodedAttribute& stored, uint32_t reference, uint32_t restart,
                           const int64_t* previous, const int64_t* now, const int64_t** offsets) {
    constexpr uint32_t kPredictorSeven = format::kFeatureVelocityRule | format::kFeatureTrendRule;
    if (!previous || !(header.required_features & kPredictorSeven)) return Status::Ok();  // the codec refuses it
    DecodedAttributeState& target = coded[i];
    const bool kinematic = now && stored.now;
    std::vector<double>& velocity_numbers = target.velocity_numbers;
    std::vector<int64_t>& velocity_offsets = target.velocity_offsets;
    const FloatBits floats = LosslessFloats(target.info);
    const bool trend = stored.source == i;
    if (trend && !(header.required_features & format::kFeatureTrendRule))
      return Status(StatusCode::kCorruptData, "the velocity rule names a source it cannot read");
    if (trend) {
      if (reference <= restart)
        return Status(StatusCode::kCorruptData, "the trend rule reaches before the run's fresh start");
      const int64_t* earlier = target.held.Find(reference - 1);
      if (!earlier) return Status(StatusCode::kCorruptData, "the trend rule's earlier frame is not held");
      velocity_numbers.resize(target.values);
      TrendNumbers(floats, previous, earlier, target.values, velocity_numbers.data());
    } else {
      if (!(header.required_features & format::kFeatureVelocityRule)) return Status::Ok();  // the codec refuses it
      const DecodedAttributeState& source = coded[stored.source];  // the section parser checked the index
      if (!VelocityPoints(target.info) || !VelocityPoints(source.info) || source.values != target.values)
        return Status(StatusCode::kCorruptData, "the velocity rule names a source it cannot read");
      if (!source.Decoded()) return SourceNotDecoded(stored.source);
      const int64_t* driving = source.held.Find(reference);
      if (!driving) return Status(StatusCode::kCorruptData, "the velocity rule's source is not held");
      velocity_numbers.resize(source.values);
      const bool source_floats = LosslessFloats(source.info) != FloatBits::kNone;
      NumbersOf(source.mapping, source_floats, driving, source.values, velocity_numbers.data());
      if (kinematic) {
        std::vector<double>& now_numbers = target.kinematic_numbers;
        now_numbers.resize(source.values);
        NumbersOf(source.mapping, source_floats, now, source.values, now_numbers.data());
        KinematicNumbers(velocity_numbers.data(), now_numbers.data(), stored.weight, stored.now_weight,
                         source.values, velocity_numbers.data());
      }
    }
    velocity_offsets.resize(target.values);
    // The kinematic rule's numbers carry their weights.
    VelocityOffsets(floats, previous, velocity_numbers.data(), kinematic ? 1.0 : stored.weight, target.values,
                    velocity_offsets.data());
    *offsets = velocity_offsets.data();
    return Status::Ok();
  }

  // 2.14: the checks of a kinematic rule's pair as the parts are made (in
  // order, before any decodes): a file whose features allow it; a source
  // that is another three-component point attribute of as many values,
  // decoded (else Seek decodes the run again with it), not itself a
  // target (it decodes first), and on the shared stream exactly when its
  // target is.
  Status KinematicSourceOf(size_t i, const AttributeSection& section) {
    const CodedAttribute& stored = section.coded[i];
    const DecodedAttributeState& target = coded[i];
    if (!(header.required_features & format::kFeatureKinematicRule) || stored.source == i)
      return Status(StatusCode::kCorruptData, "the kinematic rule names a source it cannot read");
    const DecodedAttributeState& source = coded[stored.source];  // the section parser checked the index
    const CodedAttribute& driven = section.coded[stored.source];
    if (!VelocityPoints(target.info) || !VelocityPoints(source.info) || source.values != target.values ||
        (driven.storage != AttributeStorage::kSameAsReference && driven.now) ||
        source.shared_member != target.shared_member)
      return Status(StatusCode::kCorruptData, "the kinematic rule names a source it cannot read");
    return source.Decoded() ? Status::Ok() : SourceNotDecoded(stored.source);
  }

  // A frame's velocity or kinematic rule names a source this decoder was
  // not decoding: it drives from now on, and Seek decodes the run again.
  Status SourceNotDecoded(uint32_t source) {
    coded[source].drives = source_found = true;
    RefreshSharedGroup();
    return Status(StatusCode::kCorruptData, "the velocity rule's source was not decoded");
  }

  bool HoldsFrame(uint32_t frame) const {
    if (!in_section && !held.Find(frame)) return false;
    for (const DecodedAttributeState& a : coded)
      if (a.Decoded() && !a.held.Find(frame)) return false;
    return in_section ? !coded.empty() : true;
  }

  template <typename T>
  Status Decode(uint32_t frame, T* xyz) {
    Status s = Seek(frame);
    if (!s.ok()) return s;
    if (!in_section) {
      quantizer.Dequantize(current, connectivity.order.input_vertex, xyz);
      return s;
    }
    if (auto_positions) {
      quantizer.Dequantize(QuantizedPositions(), connectivity.order.input_vertex, xyz);
      return s;
    }
    const DecodedAttributeState& positions = coded[0];
    const bool same_type = (positions.info.spec.type == ValueType::kFloat32) == std::is_same<T, float>::value;
    if (same_type) {
      positions.mapping.FromCodes(positions.current, *positions.order, 3, xyz);
      return s;
    }
    // The other float type: through the stored one.
    const size_t n = 3ull * header.num_vertices;
    if (positions.info.spec.type == ValueType::kFloat32) {
      std::vector<float> stored(n);
      positions.mapping.FromCodes(positions.current, *positions.order, 3, stored.data());
      for (size_t i = 0; i < n; ++i) xyz[i] = T(stored[i]);
    } else {
      std::vector<double> stored(n);
      positions.mapping.FromCodes(positions.current, *positions.order, 3, stored.data());
      for (size_t i = 0; i < n; ++i) xyz[i] = T(stored[i]);
    }
    return s;
  }

  size_t FirstAttribute() const { return in_section ? 1 : 0; }

  // Auto positions: the current frame's codes as the quantizer's integers.
  const int32_t* QuantizedPositions() {
    const size_t n = 3ull * header.num_vertices;
    quantized.resize(n + 1);
    for (size_t v = 0; v < n; ++v) quantized[v] = int32_t(uint32_t(uint64_t(coded[0].current[v])));
    return quantized.data();
  }

  Status DecodeAttribute(uint32_t frame, size_t attribute, void* values) {
    if (attribute >= attribute_infos.size())
      return Status(StatusCode::kOutOfRange, "attribute " + std::to_string(attribute) + " of " +
                                                 std::to_string(attribute_infos.size()));
    DecodedAttributeState& a = coded[FirstAttribute() + attribute];
    if (!a.enabled)
      return Status(StatusCode::kInvalidArgument, "array '" + a.info.spec.name + "' is not enabled");
    Status s = Seek(frame);
    if (!s.ok()) return s;
    a.mapping.FromCodes(a.current, *a.order, a.info.spec.components, values);
    return s;
  }

  Result<std::vector<LooseArray>> DecodeLooseArrays(uint32_t frame) {
    if (frame >= frames.size())
      return Status(StatusCode::kOutOfRange, "frame " + std::to_string(frame) + " of " +
                                                 std::to_string(frames.size()));
    if (!with_attributes) {
      // Format 2.0's VTK arrays, in the frame's application bytes.
      if (!legacy_frame_zero_loaded) {
        Result<FrameChunk> zero = LoadFrame(0);
        if (!zero.ok()) return zero.status();
        Result<std::vector<LooseArray>> arrays = ParseLegacyArrays(zero.value().extra, nullptr);
        if (!arrays.ok()) return arrays.status();
        legacy_frame_zero = arrays.take();
        legacy_frame_zero_loaded = true;
      }
      if (frame == 0) return legacy_frame_zero;
      Result<FrameChunk> f = LoadFrame(frame);
      if (!f.ok()) return f.status();
      return ParseLegacyArrays(f.value().extra, &legacy_frame_zero);
    }
    Result<FrameChunk> f = LoadFrame(frame);
    if (!f.ok()) return f.status();
    Result<AttributeSection> section = ParseSection(f.value().attributes, frame);
    if (!section.ok()) return section.status();
    std::vector<LooseArray> out;
    for (LooseEntry& e : section.value().loose) {
      if (e.stored_here) {
        out.push_back(std::move(e.array));
        continue;
      }
      // Stored in an earlier frame: it must be there, stored, and the same array.
      Result<FrameChunk> earlier = LoadFrame(e.frame);
      if (!earlier.ok()) return earlier.status();
      Result<AttributeSection> there = ParseSection(earlier.value().attributes, e.frame);
      if (!there.ok()) return there.status();
      std::vector<LooseEntry>& stored = there.value().loose;
      if (Compact()) {
        // 2.10: by its index there, where it is described and stored.
        if (e.entry >= stored.size() || !stored[e.entry].stored_here)
          return Status(StatusCode::kCorruptData, "frame " + std::to_string(frame) + ": a loose array refers to entry " +
                                                      std::to_string(e.entry) + " of frame " + std::to_string(e.frame) +
                                                      ", which does not store one");
        out.push_back(std::move(stored[e.entry].array));
        continue;
      }
      bool found = false;
      for (LooseEntry& t : stored) {
        if (t.stored_here && t.array.name == e.array.name && t.array.association == e.array.association) {
          out.push_back(std::move(t.array));
          found = true;
          break;
        }
      }
      if (!found)
        return Status(StatusCode::kCorruptData, "frame " + std::to_string(frame) + ": array '" + e.array.name +
                                                    "' refers to frame " + std::to_string(e.frame) + ", which lacks it");
    }
    return out;
  }
};

Decoder::Decoder() : impl_(new Impl) {}
Decoder::~Decoder() = default;

// A header may claim counts the bytes cannot back (unused vertices cost
// almost nothing to code); an allocation that fails then is an error of the
// file, reported, never an exception across the API.
template <typename F>
Status Guarded(F&& f) {
  try {
    return f();
  } catch (const std::bad_alloc&) {
    return Status(StatusCode::kCorruptData, "file claims more data than memory can hold");
  } catch (const std::length_error&) {
    return Status(StatusCode::kCorruptData, "file claims more data than memory can hold");
  }
}

namespace {
// A decoder's file, which the decoders of its pieces read too.
std::shared_ptr<ByteSource> Shared(std::unique_ptr<ByteSource> source) {
  return std::make_shared<SharedSource>(std::move(source));
}
}  // namespace

Result<std::unique_ptr<Decoder>> Decoder::OpenSource(std::unique_ptr<ByteSource> source,
                                                     const DecoderOptions& options) {
  return OpenShared(Shared(std::move(source)), options);
}

Result<std::unique_ptr<Decoder>> Decoder::OpenShared(std::shared_ptr<ByteSource> file, const DecoderOptions& options) {
  std::unique_ptr<Decoder> d(new Decoder());
  d->impl_->file = file;
  d->impl_->source = ViewOf(file);
  d->impl_->options = options;
  Status s = Guarded([&] { return d->impl_->Open(); });
  if (!s.ok()) return s;
  return d;
}

Result<std::unique_ptr<Decoder>> Decoder::OpenFile(const std::string& path, const DecoderOptions& options) {
  Result<std::unique_ptr<ByteSource>> source = OpenFileSource(path);
  if (!source.ok()) return source.status();
  Result<std::unique_ptr<Decoder>> d = OpenShared(Shared(source.take()), options);
  if (!d.ok()) return Status(d.status().code(), "'" + path + "': " + d.status().message());
  return d;
}

Result<std::unique_ptr<Decoder>> Decoder::OpenBuffer(std::vector<uint8_t> bytes, const DecoderOptions& options) {
  return OpenShared(Shared(MakeBufferSource(std::move(bytes))), options);
}

const std::vector<uint32_t>& Decoder::PiecePoints(uint32_t piece) const {
  return impl_->PieceNumbers(piece, &PieceLayout::points, &impl_->all_points, impl_->info.num_vertices);
}

const std::vector<uint64_t>& Decoder::PieceCells(uint32_t piece) const {
  return impl_->PieceNumbers(piece, &PieceLayout::cells, &impl_->all_cells, impl_->info.num_cells);
}

Result<std::unique_ptr<Decoder>> Decoder::OpenPiece(uint32_t piece) const {
  if (impl_->pieced) return impl_->pieced->OpenPiece(piece);
  if (piece != 0) return Status(StatusCode::kOutOfRange, "piece " + std::to_string(piece) + " of 1");
  if (!impl_->file) return Status(StatusCode::kUnsupported, "this decoder's file cannot be shared");
  return OpenShared(impl_->file, impl_->options);
}

const FileInfo& Decoder::info() const { return impl_->info; }
uint32_t Decoder::DecodeStart(uint32_t frame) const {
  return impl_->pieced ? impl_->pieced->DecodeStart(frame) : impl_->DecodeStart(frame);
}
Status Decoder::Verify() {
  return Guarded([&] { return impl_->pieced ? impl_->pieced->Verify() : impl_->Verify(); });
}
const std::vector<uint32_t>& Decoder::triangles() const {
  return impl_->pieced ? impl_->pieced->triangles() : impl_->connectivity.triangles;
}
const std::vector<double>& Decoder::times() const {
  return impl_->pieced ? impl_->pieced->times() : impl_->times;
}

const std::vector<uint8_t>* Decoder::Chunk(uint32_t tag) const {
  auto it = impl_->extra_chunks.find(tag);
  return it == impl_->extra_chunks.end() ? nullptr : &it->second;
}

Status Decoder::DecodeFrame(uint32_t frame, float* xyz) {
  return Guarded([&] { return impl_->pieced ? impl_->pieced->DecodeFrame(frame, xyz) : impl_->Decode(frame, xyz); });
}
Status Decoder::DecodeFrame(uint32_t frame, double* xyz) {
  return Guarded([&] { return impl_->pieced ? impl_->pieced->DecodeFrame(frame, xyz) : impl_->Decode(frame, xyz); });
}

Status Decoder::DecodeFrameQuantized(uint32_t frame, int32_t* xyz) {
  if (impl_->pieced) return Guarded([&] { return impl_->pieced->DecodeFrameQuantized(frame, xyz); });
  Status s = Guarded([&] { return impl_->Seek(frame); });
  if (!s.ok()) return s;
  const std::vector<uint32_t>& order = impl_->connectivity.order.input_vertex;
  if (impl_->lossless) return Status(StatusCode::kUnsupported, "lossless positions are not quantized");
  const int32_t* q = impl_->auto_positions ? impl_->QuantizedPositions() : impl_->current;
  for (size_t i = 0; i < order.size(); ++i)
    for (int k = 0; k < 3; ++k) xyz[3 * size_t(order[i]) + k] = q[3 * i + k];
  return Status::Ok();
}

Result<std::vector<uint8_t>> Decoder::FrameExtra(uint32_t frame) {
  if (impl_->pieced) return impl_->pieced->FrameExtra(frame);
  if (frame >= impl_->frames.size())
    return Status(StatusCode::kOutOfRange, "frame " + std::to_string(frame) + " of " +
                                               std::to_string(impl_->frames.size()));
  Result<FrameChunk> f = impl_->LoadFrame(frame);
  if (!f.ok()) return f.status();
  return std::vector<uint8_t>(f.value().extra.data, f.value().extra.data + f.value().extra.size);
}

uint64_t Decoder::frames_decoded() const {
  return impl_->pieced ? impl_->pieced->frames_decoded() : impl_->frames_decoded;
}

const Cells& Decoder::cells() const {
  if (impl_->pieced) return impl_->pieced->cells();
  Impl& d = *impl_;
  if (d.cells_are_triangles) {
    d.cells = CellsOfTriangles(d.connectivity.triangles);
    d.cells_are_triangles = false;
  } else if (d.cells_in_chunk) {
    // Restored once already at open, so it cannot fail now.
    Result<Cells> c = RestoreCells(d.cells_bytes.data(), d.cells_bytes.size(), d.connectivity.triangles,
                                   d.info.num_vertices, false);
    if (c.ok()) d.cells = c.take();
    Release(d.cells_bytes);
    d.cells_in_chunk = false;
  }
  return d.cells;
}
const std::vector<AttributeInfo>& Decoder::attributes() const {
  return impl_->pieced ? impl_->pieced->attributes() : impl_->attribute_infos;
}

void Decoder::SetAttributeEnabled(size_t attribute, bool enabled) {
  if (impl_->pieced) return impl_->pieced->SetAttributeEnabled(attribute, enabled);
  Impl& d = *impl_;
  if (attribute >= d.attribute_infos.size()) return;
  DecodedAttributeState& a = d.coded[d.FirstAttribute() + attribute];
  if (a.enabled == enabled) return;
  const bool was_decoded = a.Decoded();
  a.enabled = enabled;
  d.RefreshSharedGroup();
  if (a.drives) return;  // decoded all along
  if (a.shared_member) {
    // On a shared stream: decoded all along if its group was.
    if (was_decoded && a.Decoded()) return;
    for (DecodedAttributeState& m : d.coded)
      if (m.shared_member && !m.Decoded()) m.current = nullptr;
    if (!was_decoded && a.Decoded()) d.ForgetFrames();  // the group has no values for the frames held
    return;
  }
  a.current = nullptr;
  if (enabled) d.ForgetFrames();  // it has no values for the frames held
}

bool Decoder::AttributeDecoded(size_t attribute) const {
  if (impl_->pieced) return impl_->pieced->AttributeDecoded(attribute);
  const Impl& d = *impl_;
  return attribute < d.attribute_infos.size() && d.coded[d.FirstAttribute() + attribute].Decoded();
}

Status Decoder::DecodeAttribute(uint32_t frame, size_t attribute, void* values) {
  return Guarded([&] {
    return impl_->pieced ? impl_->pieced->DecodeAttribute(frame, attribute, values)
                         : impl_->DecodeAttribute(frame, attribute, values);
  });
}

Result<std::vector<LooseArray>> Decoder::DecodeLooseArrays(uint32_t frame) {
  Result<std::vector<LooseArray>> out = Status(StatusCode::kCorruptData, "file claims more data than memory can hold");
  Status s = Guarded([&] {
    out = impl_->pieced ? impl_->pieced->DecodeLooseArrays(frame) : impl_->DecodeLooseArrays(frame);
    return out.status();
  });
  if (!s.ok()) return s;
  return out;
}

Result<std::vector<uint64_t>> Decoder::MeasureAttributeBytes() {
  if (impl_->pieced) return impl_->pieced->MeasureAttributeBytes();
  Impl& d = *impl_;
  std::vector<uint64_t> bytes(d.attribute_infos.size() + 1, 0);
  auto damaged = [](uint32_t f, const Status& s) {
    return Status(s.code(), "frame " + std::to_string(f) + ": " + s.message());
  };
  if (!d.with_attributes) {
    for (uint32_t f = 0; f < d.frames.size(); ++f) {
      Result<FrameChunk> c = d.LoadFrame(f);
      if (!c.ok()) return damaged(f, c.status());
      bytes.back() += c.value().extra.size;
    }
    return bytes;
  }
  for (uint32_t f = 0; f < d.frames.size(); ++f) {
    Result<FrameChunk> c = d.LoadFrame(f);
    if (!c.ok()) return damaged(f, c.status());
    Result<AttributeSection> section = d.ParseSection(c.value().attributes, f);
    if (!section.ok()) return damaged(f, section.status());
    uint64_t coded_bytes = 0;
    for (size_t i = 0; i < section.value().coded.size(); ++i) {
      const uint64_t n = CodedAttributeBytes(section.value().coded[i], d.header.required_features);
      coded_bytes += n;
      if (i >= d.FirstAttribute() && i - d.FirstAttribute() < d.attribute_infos.size())
        bytes[i - d.FirstAttribute()] += n;
    }
    bytes.back() += c.value().attributes.size - coded_bytes;
  }
  // 2.13: the shared streams' bytes, each attribute's as far as decoding
  // them reads (a decoder of its own decodes every frame, every array on).
  bool members = false;
  for (const DecodedAttributeState& a : d.coded) members = members || a.shared_member;
  if (!members || !d.file) return bytes;
  Result<std::unique_ptr<Decoder>> second = OpenShared(d.file, d.options);
  if (!second.ok()) return second.status();
  Impl& e = *second.value()->impl_;
  // The members alone (a velocity rule's source comes back by itself).
  for (size_t i = 0; i < d.attribute_infos.size(); ++i)
    if (!e.coded[d.FirstAttribute() + i].shared_member) second.value()->SetAttributeEnabled(i, false);
  std::vector<uint64_t> shared(e.coded.size(), 0);
  e.shared_bytes = &shared;
  e.shared_counted.assign(e.frames.size(), 0);
  for (uint32_t f = 0; f < e.frames.size(); ++f) {
    Status s = Guarded([&] { return e.Seek(f); });
    if (!s.ok()) return damaged(f, s);
  }
  // (The positions' part goes nowhere, as their own streams'.)
  for (size_t i = 0; i < shared.size(); ++i) {
    if (i >= d.FirstAttribute()) bytes[i - d.FirstAttribute()] += shared[i];
    bytes.back() -= shared[i];
  }
  return bytes;
}

}  // namespace dynapack
