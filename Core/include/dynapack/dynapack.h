// Dynapack: space-time compression of animated triangle meshes with fixed
// connectivity (Ibarria and Rossignac, SCA 2003).
//
// The public API of the Core library. It depends on the C++17 standard library
// only. No call throws across this API: failures come back as a Status (or a
// Result holding one) with a message that names what was wrong.
#ifndef DYNAPACK_DYNAPACK_H_
#define DYNAPACK_DYNAPACK_H_

#include <dynapack/version.h>

#include <array>
#include <cstddef>
#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace dynapack {

class ByteSource;  // Core's random access to a file's bytes (internal)

// ---------------------------------------------------------------------------
// Status and Result

enum class StatusCode {
  kOk = 0,
  kInvalidArgument,  // the caller passed something unusable
  kIoError,          // the operating system refused a read or write
  kCorruptData,      // a file or buffer is not a valid Dynapack stream
  kUnsupported,      // a valid stream uses a feature this build lacks
  kOutOfRange,       // an index (frame, chunk) past the end
};

class Status {
 public:
  Status() = default;
  Status(StatusCode code, std::string message)
      : code_(code), message_(std::move(message)) {}
  static Status Ok() { return Status(); }

  bool ok() const { return code_ == StatusCode::kOk; }
  StatusCode code() const { return code_; }
  const std::string& message() const { return message_; }

 private:
  StatusCode code_ = StatusCode::kOk;
  std::string message_;
};

// A value or the Status saying why there is none.
template <typename T>
class Result {
 public:
  Result(T value) : value_(std::move(value)) {}  // NOLINT: implicit on purpose
  Result(Status status) : status_(std::move(status)) {}  // NOLINT
  bool ok() const { return status_.ok(); }
  const Status& status() const { return status_; }
  T& value() { return *value_; }
  const T& value() const { return *value_; }
  T&& take() { return std::move(*value_); }

 private:
  Status status_;
  std::optional<T> value_;
};

// ---------------------------------------------------------------------------
// Options

enum class Predictor : uint8_t {
  kSpace = 0,    // parallelogram n + p - o in the same frame
  kTime = 1,     // the vertex's own position in the previous frame
  kElp = 2,      // Extended Lorenzo: exact for translations
  kReplica = 3,  // local frame of the opposite triangle: exact for rigid
                 // motion with uniform scaling
  // Per frame, the rule (time, space, ELP, a mean of the neighbours'
  // motion, or a fitted blend of time, space and ELP) that leaves the
  // smallest residuals, on the attribute codec (format 2.1). Decodes more
  // slowly than the fixed predictors.
  kAuto = 4,
  // EncoderOptions only, never in a file: auto for a file that codes
  // attributes (its positions then share the attribute codec with the
  // arrays, and a velocity array predicts them: format 2.8), ELP for
  // positions alone and for lossless positions.
  kDefault = 255,
};
const char* PredictorName(Predictor predictor);
// Parses "space", "time", "elp", "replica", "auto" or "default".
std::optional<Predictor> ParsePredictor(const std::string& name);

// The floating-point type the caller's points had; the decoder reports it so
// that readers can give points back in the type they came in.
enum class PointType : uint8_t { kFloat32 = 0, kFloat64 = 1 };

struct Bounds {
  std::array<double, 3> min{0, 0, 0};
  std::array<double, 3> max{0, 0, 0};
  double LargestExtent() const;
};

// The most frames back EncoderOptions::reference_window may reach.
constexpr uint32_t kMaxReferenceWindow = 255;
// The most EncoderOptions::bits (2^bits - 1 steps across the largest
// extent); every quantized coordinate lies within 2^kMaxBits steps of the
// origin, whatever the step.
constexpr int kMaxBits = 30;

struct EncoderOptions {
  Predictor predictor = Predictor::kDefault;
  // Quantization. When step > 0 it is the absolute step (max error step/2 on
  // every coordinate) and wins. Otherwise step = largest extent / (2^bits - 1)
  // of `bounds` when given (the whole sequence's box, the paper's definition),
  // else of the first frame's box; the step then stays fixed for the file.
  double step = 0;
  int bits = 12;  // 1..30
  std::optional<Bounds> bounds;
  // Every keyframe_interval-th frame is coded space-only with fresh models,
  // so a seek decodes at most that many frames. 0: only frame 0 is a keyframe.
  uint32_t keyframe_interval = 0;
  // How many frames back a frame may be predicted from. 1: the frame just
  // before, the paper's scheme, and encoder and decoder hold two frames.
  // More lets a looped or periodic animation refer to its last cycle (the
  // encoder picks the reference per frame, never across a keyframe); both
  // sides then hold up to window + 1 frames. 1..kMaxReferenceWindow. The
  // space predictor uses no earlier frame, so its files get window 1.
  uint32_t reference_window = 1;
  PointType point_type = PointType::kFloat32;
  // Positions bit-exact (float32 or float64 as pushed, NaN and infinities
  // too): the quantization options are then unused.
  bool lossless = false;
  // Pieces (format 2.2): the mesh is split into this many spatially
  // coherent pieces (recursive bisection of the cells' adjacency graph,
  // whole components where possible). Each is coded on its own in every
  // frame, positions and attributes, so a reader can decode one piece of one
  // frame alone, and pieces code and decode on threads. Predictions never
  // cross a piece border; a point two pieces use is coded in both (the
  // decoder reports how many: FileInfo::shared_points). 1: one mesh.
  // 1..kMaxPieces, and at most one piece per cell.
  uint32_t pieces = 1;
  // Threads coding pieces at once, and in a file of one piece a frame's
  // arrays once the frame holds 2^15 values or more; 0: the machine's
  // cores. Any count gives the same bytes.
  uint32_t threads = 0;
};

// The most pieces a file may have.
constexpr uint32_t kMaxPieces = 4096;

// The connectivity, given once. Triangles index vertices 0..num_vertices-1.
// Anything an indexed triangle list can hold is accepted: several components,
// borders, non-manifold edges and vertices, degenerate triangles and vertices
// that no triangle uses. The decoder returns exactly these triangles, in this
// order, with this vertex numbering.
struct Mesh {
  uint32_t num_vertices = 0;
  std::vector<uint32_t> triangles;  // 3 indices per triangle
  uint32_t num_triangles() const {
    return static_cast<uint32_t>(triangles.size() / 3);
  }
};

// A four-character chunk type, e.g. ChunkTag("CELL").
constexpr uint32_t ChunkTag(const char (&s)[5]) {
  return uint32_t(uint8_t(s[0])) | uint32_t(uint8_t(s[1])) << 8 |
         uint32_t(uint8_t(s[2])) << 16 | uint32_t(uint8_t(s[3])) << 24;
}

// ---------------------------------------------------------------------------
// Cells and attributes (fields over time)

// One kind of cell as vtkCellArray holds it: offsets (cells + 1 of them,
// from 0) into the point ids of all its cells.
struct CellArray {
  std::vector<uint64_t> offsets;
  std::vector<uint32_t> connectivity;
  uint64_t num_cells() const { return offsets.empty() ? 0 : offsets.size() - 1; }
};

// A polygonal data set's cells. Cells are numbered verts, then lines, then
// polys, then strips (VTK's order), which is the order cell attributes
// follow. The codec fans polygons and splits strips into its triangles and
// gives every cell back exactly.
struct Cells {
  CellArray verts, lines, polys, strips;
  uint64_t num_cells() const {
    return verts.num_cells() + lines.num_cells() + polys.num_cells() + strips.num_cells();
  }
};

// The points and cells of an animation, given once.
struct PolyMesh {
  uint32_t num_points = 0;
  Cells cells;
};

enum class Association : uint8_t { kPoint = 0, kCell = 1, kField = 2 };
const char* AssociationName(Association association);

enum class ValueType : uint8_t {
  kInt8 = 0, kUInt8, kInt16, kUInt16, kInt32, kUInt32, kInt64, kUInt64,
  kFloat32, kFloat64,
  kString,  // loose arrays only
};
const char* ValueTypeName(ValueType type);
size_t ValueTypeSize(ValueType type);  // 0 for kString
inline bool IsFloatType(ValueType t) { return t == ValueType::kFloat32 || t == ValueType::kFloat64; }

// How exactly an array is kept. Integer arrays are always lossless.
struct Tolerance {
  enum class Mode : uint8_t {
    kLossless = 0,  // bit-exact, NaN payloads, infinities, -0 and denormals included
    kAbsolute = 1,  // every value within `value`
    kRelative = 2,  // within value x (max - min of the array over all components and frames)
  };
  Mode mode = Mode::kLossless;
  double value = 0;
};
// Parses "lossless", "ABS" or "rel:REL".
std::optional<Tolerance> ParseTolerance(const std::string& text);
std::string ToleranceText(const Tolerance& tolerance);
// A number as the library's messages (and the CLI's) write it: 9
// significant digits, 1e+30 rather than thirty digits.
std::string NumberText(double v);

// What every array is: name, association, type, components, and two codes
// the application gives and gets back as they are.
struct ArrayDescription {
  std::string name;
  Association association = Association::kPoint;
  ValueType type = ValueType::kFloat32;
  uint32_t components = 1;
  int32_t role = -1;      // the application's attribute role (VTK: scalars, vectors, normals...)
  uint32_t app_type = 0;  // the application's own type code (VTK: its data type)
  bool operator==(const ArrayDescription& o) const {
    return name == o.name && association == o.association && type == o.type &&
           components == o.components && role == o.role && app_type == o.app_type;
  }
};

// A point or cell array coded in every frame, declared when the encoder
// opens (association kPoint or kCell, a numeric type).
struct AttributeSpec : ArrayDescription {
  Tolerance tolerance;
  // Min and max over all components and frames (a first pass over the
  // frames). Needed for kRelative; for a float tolerance it also lets the
  // encoder see that the type's precision is coarser than the tolerance and
  // keep the array lossless instead.
  std::optional<std::array<double, 2>> range;
  // The array has NaN or infinite values somewhere (a first pass saw them):
  // it is then kept lossless, which stores them exactly.
  bool has_non_finite = false;
};

// One frame's values of a declared attribute: tuples x components values of
// its type, in the machine's byte order. tuples must be the point count
// (kPoint) or cell count (kCell).
struct ArrayValues {
  const void* data = nullptr;
  uint64_t tuples = 0;
};

// Any other array of a frame, stored exactly as given: field data, string
// arrays, arrays that a frame has beyond the declared ones. An array equal
// to the same-named one of an earlier frame is stored as a reference.
struct LooseArray : ArrayDescription {
  uint64_t tuples = 0;
  std::vector<uint8_t> values;        // numeric: tuples x components values, the machine's byte order
  std::vector<std::string> strings;   // kString: tuples x components strings
  bool operator==(const LooseArray& o) const {
    return ArrayDescription::operator==(o) && tuples == o.tuples && values == o.values &&
           strings == o.strings;
  }
};

// What a frame carries besides its positions.
struct FrameAttributes {
  std::vector<ArrayValues> values;  // one per declared attribute, in order
  std::vector<LooseArray> loose;
};

// ---------------------------------------------------------------------------
// Output sinks

class Sink {
 public:
  virtual ~Sink() = default;
  virtual Status Write(const void* data, size_t size) = 0;
  // Called after each frame: a sink that can make the bytes durable so far
  // (a live capture) does it here.
  virtual Status Flush() { return Status::Ok(); }
  // Makes everything written so far durable and, for a file, visible under its
  // final name. Called by Encoder::Finish.
  virtual Status Commit() { return Status::Ok(); }
};

// Bytes collected in memory.
class MemorySink : public Sink {
 public:
  Status Write(const void* data, size_t size) override;
  const std::vector<uint8_t>& bytes() const { return bytes_; }
  // The bytes so far; the sink is empty after.
  std::vector<uint8_t> TakeBytes() {
    std::vector<uint8_t> out;
    out.swap(bytes_);
    return out;
  }

 private:
  std::vector<uint8_t> bytes_;
};

// A file. With atomic = true the bytes go to a temporary file beside `path`
// that replaces `path` only on Commit, so a failed or abandoned write never
// leaves a partial file in place of a good one. With atomic = false the file
// is written in place and flushed after every frame: a writer that dies
// leaves a file readable up to its last complete frame (live capture).
// Commit syncs the file to the disk before the rename and the directory
// after it; an atomic commit then removes the temporary files of `path` that
// earlier writers left (killed ones): those no running writer holds locked
// and last written before this one began (POSIX; none on Windows).
class FileSink : public Sink {
 public:
  static Result<std::unique_ptr<FileSink>> Open(const std::string& path,
                                                bool atomic);
  ~FileSink() override;  // removes the temporary file when not committed
  Status Write(const void* data, size_t size) override;
  Status Commit() override;
  Status Flush() override;  // only for atomic = false: nobody reads a temporary

 private:
  FileSink() = default;
  std::string final_path_, write_path_;
  std::FILE* file_ = nullptr;
  bool atomic_ = false, committed_ = false;
  int64_t opened_at_ = 0;  // the temporary file's creation, ns of the file clock
};

// ---------------------------------------------------------------------------
// Encoder: streaming, holds two frames whatever the animation's length.

class Encoder {
 public:
  // Codes the connectivity and writes the header. `sink` must outlive the
  // encoder.
  static Result<std::unique_ptr<Encoder>> Open(Sink* sink, const Mesh& mesh,
                                               const EncoderOptions& options);
  // Points, cells of every kind and the attributes each frame will carry.
  static Result<std::unique_ptr<Encoder>> Open(Sink* sink, const PolyMesh& mesh,
                                               const std::vector<AttributeSpec>& attributes,
                                               const EncoderOptions& options);
  ~Encoder();

  // An extra typed chunk placed before the frames (e.g. cell structure or
  // arrays of a VTK writer). Tags of the codec's own chunks are refused.
  Status AddChunk(uint32_t tag, const std::vector<uint8_t>& payload);

  // One frame: 3 x num_vertices coordinates (x0 y0 z0 x1 ...) and its time.
  // Times must increase. `extra` (may be empty) is stored with the frame and
  // given back by Decoder::FrameExtra, e.g. time-varying point data.
  Status PushFrame(const float* xyz, double time,
                   const std::vector<uint8_t>& extra = {});
  Status PushFrame(const double* xyz, double time,
                   const std::vector<uint8_t>& extra = {});
  // A frame with its attributes (Open with a PolyMesh).
  Status PushFrame(const float* xyz, double time, const FrameAttributes& attributes);
  Status PushFrame(const double* xyz, double time, const FrameAttributes& attributes);

  // Writes the frame index and trailer, then commits the sink.
  Status Finish();

  uint32_t frames_written() const;
  double step() const;  // 0 until known (before the first frame with bits)
  Predictor predictor() const;  // as coded (kDefault resolved)
  uint64_t bytes_written() const;
  // The attributes as the encoder codes them: tolerance turned absolute,
  // and kept lossless where the type's precision or non-finite values ask.
  const std::vector<AttributeSpec>& attributes() const;

 private:
  Encoder();
  static Result<std::unique_ptr<Encoder>> OpenPieced(Sink* sink, const PolyMesh& mesh,
                                                     const std::vector<AttributeSpec>& attributes,
                                                     std::vector<AttributeSpec> specs, const EncoderOptions& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------
// Decoder

// How a file is coded, as its header says: the container reads and writes
// these, FileInfo shows them (one set of fields, not a copy of each).
struct CodingParameters {
  uint32_t num_vertices = 0;
  uint32_t num_triangles = 0;
  uint32_t num_components = 0;  // of the manifold the codec traversed
  Predictor predictor = Predictor::kElp;
  PointType point_type = PointType::kFloat32;
  int bits = 0;                 // 0 when an absolute step was asked for (or lossless)
  double step = 0;              // 0 when lossless
  std::array<double, 3> origin{0, 0, 0};
  uint32_t keyframe_interval = 0;
  uint32_t reference_window = 1;  // frames a decoder holds: this + 1
};

struct FileInfo : CodingParameters {
  uint16_t version_major = 0, version_minor = 0;
  uint32_t num_frames = 0;      // complete frames present
  double max_error = 0;         // step / 2: bound on every coordinate
  uint64_t file_bytes = 0;
  uint64_t connectivity_bytes = 0;
  // True when the writer finished (the file has its trailer). False: it
  // stopped early, and the frames are those recovered up to the last whole one.
  bool complete = false;
  // Only when opened with DecoderOptions::salvage: what in a finished file
  // was damaged and which frames were lost with it; empty when intact.
  std::string damage;
  bool lossless = false;  // positions bit-exact (max_error 0)
  uint64_t num_cells = 0;
  std::array<uint64_t, 4> cell_kinds{};  // of them: verts, lines, polys, strips
  uint32_t num_pieces = 1;     // format 2.2 files may have more
  uint64_t shared_points = 0;  // points coded in more than one piece (each counted once)
  // bits per coordinate = 8 x file bytes / (3 x vertices x frames)
  double BitsPerCoordinate() const;
  // The tuples a frame's attribute of `association` has: one per vertex or
  // per cell (0 for field data, which is never coded).
  uint64_t TuplesOf(Association association) const {
    return association == Association::kPoint ? num_vertices : association == Association::kCell ? num_cells : 0;
  }
};

// A coded attribute as a file holds it.
struct AttributeInfo {
  AttributeSpec spec;  // the tolerance as coded: kLossless or kAbsolute
  double step = 0;     // quantization step; 0 when lossless
  double max_error = 0;  // bound on every value: step / 2, or 0
};

struct DecoderOptions {
  // Threads decoding a file's pieces at once, and in a file of one piece a
  // frame's parts (its positions and each array) once the frame holds 2^15
  // values or more; 0: the machine's cores. Any count gives the same values.
  uint32_t threads = 0;
  // A finished file (it has its trailer) that is damaged fails to open,
  // naming the first damaged frame. With salvage it opens with the frames
  // before that one, every frame's CRC checked, and FileInfo::damage says
  // what was lost. A file whose writer stopped early opens either way with
  // the frames that are whole (FileInfo::complete false).
  bool salvage = false;
};

class Decoder {
 public:
  static Result<std::unique_ptr<Decoder>> OpenFile(const std::string& path, const DecoderOptions& options = {});
  static Result<std::unique_ptr<Decoder>> OpenBuffer(std::vector<uint8_t> bytes,
                                                     const DecoderOptions& options = {});
  ~Decoder();

  const FileInfo& info() const;
  // The input's triangles, in their order and numbering.
  const std::vector<uint32_t>& triangles() const;
  const std::vector<double>& times() const;
  // Extra chunks the writer added (AddChunk); nullptr when absent.
  const std::vector<uint8_t>* Chunk(uint32_t tag) const;
  // Every cell as the writer gave it (a file of triangles: polys).
  const Cells& cells() const;
  const std::vector<AttributeInfo>& attributes() const;
  // An attribute not enabled is not decoded (all are, at first).
  void SetAttributeEnabled(size_t attribute, bool enabled);
  // Whether frames decode the attribute, enabled or not: one not enabled
  // still is when another's rule reads it (format 2.8, once a frame named
  // it) or when it shares its frames' stream with one that is decoded
  // (2.13), so leaving it out then saves no time.
  bool AttributeDecoded(size_t attribute) const;
  // Frame `frame`'s values of an enabled attribute, in its type: tuples x
  // components, the input's point or cell order.
  Status DecodeAttribute(uint32_t frame, size_t attribute, void* values);
  // The frame's loose arrays (and, in files of format 2.0, the arrays its
  // VTK writer stored).
  Result<std::vector<LooseArray>> DecodeLooseArrays(uint32_t frame);
  // Bytes each attribute takes over all frames (reads every frame chunk;
  // from 2.13, decodes the small attributes that share frames' streams, to
  // give each its part); one more entry at the end: the loose arrays' and
  // the sections' own framing.
  Result<std::vector<uint64_t>> MeasureAttributeBytes();

  // Decodes frame `frame` into 3 x num_vertices values, original vertex
  // order. Any order of calls works; in-order reads decode each frame once,
  // a jump decodes at most keyframe_interval frames.
  Status DecodeFrame(uint32_t frame, float* xyz);
  Status DecodeFrame(uint32_t frame, double* xyz);
  // The first frame of the run that decoding `frame` goes through when no
  // frame is held: the keyframe before it, or the frame after a copy (the
  // decoder brings the copy's source itself); a copy is its own. Decoding
  // from there to `frame` in order costs what one jump to `frame` does, and
  // gives every frame on the way.
  uint32_t DecodeStart(uint32_t frame) const;
  // The quantized integers (what the codec stores losslessly).
  Status DecodeFrameQuantized(uint32_t frame, int32_t* xyz);
  // The per-frame bytes given to PushFrame.
  Result<std::vector<uint8_t>> FrameExtra(uint32_t frame);

  // Reads every frame chunk and checks its CRC and place: the first damaged
  // frame is an error naming it.
  Status Verify();

  // Frames actually run through the entropy decoder so far (for tests of the
  // seek bound).
  uint64_t frames_decoded() const;

  // Pieces (format 2.2; a file without them has one, the whole mesh).
  // Piece k's points and cells as numbers of the whole file's, ascending.
  // Cells are numbered verts, lines, polys, strips, as Cells are.
  const std::vector<uint32_t>& PiecePoints(uint32_t piece) const;
  const std::vector<uint64_t>& PieceCells(uint32_t piece) const;
  // A decoder of piece k alone: its points are PiecePoints(k) in that order,
  // its cells PieceCells(k) in that order, its frames and attributes those
  // of the file. Loose arrays and per-frame extras are piece 0's only. It
  // shares this decoder's file (reads are serialized) and must not outlive
  // it. For a file without pieces, k = 0 gives a second decoder of it.
  Result<std::unique_ptr<Decoder>> OpenPiece(uint32_t piece) const;

 private:
  Decoder();
  static Result<std::unique_ptr<Decoder>> OpenShared(std::shared_ptr<ByteSource> file, const DecoderOptions& options);
  static Result<std::unique_ptr<Decoder>> OpenSource(std::unique_ptr<ByteSource> source,
                                                     const DecoderOptions& options);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// ---------------------------------------------------------------------------
// Pieces coded apart and written as one file, e.g. one per MPI rank: each
// rank codes its pieces with a PieceEncoder and sends the bytes, frame by
// frame, to the one PiecedFileWriter. (Encoder does both itself when
// EncoderOptions::pieces > 1.)

// Codes one piece. Every piece of a file must be opened with the same
// options, with `bounds` set to the same box (the animation's, or its first
// frame's) unless lossless: the pieces then share one quantization, and a
// point two pieces hold decodes the same in both. options.pieces must be 1.
class PieceEncoder {
 public:
  static Result<std::unique_ptr<PieceEncoder>> Open(const PolyMesh& mesh,
                                                    const std::vector<AttributeSpec>& attributes,
                                                    const EncoderOptions& options);
  ~PieceEncoder();
  Status PushFrame(const float* xyz, double time, const FrameAttributes& attributes);
  Status PushFrame(const double* xyz, double time, const FrameAttributes& attributes);
  // What the last PushFrame coded, for PiecedFileWriter::AddFrame: after
  // frame 0, the piece's header chunks and that frame; after the others,
  // the frame.
  std::vector<uint8_t> TakeBytes();
  const std::vector<AttributeSpec>& attributes() const;

 private:
  PieceEncoder();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Where a piece's points and cells sit in the whole file (ascending numbers
// of the file's points, and of its cells numbered verts, lines, polys,
// strips); the piece's own are in this order.
struct PieceLayout {
  std::vector<uint32_t> points;
  std::vector<uint64_t> cells;
};

// Writes one file from pieces coded apart. Every point must be in some
// piece and every cell in exactly one; cell_counts are the file's verts,
// lines, polys and strips.
class PiecedFileWriter {
 public:
  static Result<std::unique_ptr<PiecedFileWriter>> Open(Sink* sink, uint32_t num_points,
                                                        const std::array<uint64_t, 4>& cell_counts,
                                                        std::vector<PieceLayout> pieces);
  ~PiecedFileWriter();
  // An application chunk, before the first frame (as Encoder::AddChunk).
  Status AddChunk(uint32_t tag, const std::vector<uint8_t>& payload);
  // One frame: each piece's PieceEncoder::TakeBytes, in piece order.
  Status AddFrame(double time, const std::vector<std::vector<uint8_t>>& piece_bytes);
  // Writes the index and trailer, then commits the sink.
  Status Finish();
  uint32_t frames_written() const;
  uint64_t bytes_written() const;

 private:
  PiecedFileWriter();
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Library version string, e.g. "1.0.0".
const char* Version();

}  // namespace dynapack

#endif  // DYNAPACK_DYNAPACK_H_
