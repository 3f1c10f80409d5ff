// Files of pieces (format 2.2): the piece table (PIEC), the index of every
// piece's frames (PIDX), and the view of one piece as a file of its own
// that the ordinary decoder reads. docs/FORMAT.md specifies the payloads.
#ifndef DYNAPACK_PIECES_H_
#define DYNAPACK_PIECES_H_

#include <dynapack/dynapack.h>

#include <array>
#include <memory>
#include <mutex>
#include <vector>

#include "container.h"

namespace dynapack {

struct PieceTable {
  uint32_t num_points = 0;
  std::array<uint64_t, 4> cell_counts{};  // verts, lines, polys, strips
  std::vector<PieceLayout> pieces;
  uint64_t num_cells() const { return cell_counts[0] + cell_counts[1] + cell_counts[2] + cell_counts[3]; }
};
// Numbers as runs of consecutive ones: a patch of a structured mesh is a
// few runs.
std::vector<uint8_t> SerializePieceTable(const PieceTable& table);
// Checks the layouts (CheckPieceLayouts). With `counts_only` it gives each
// piece's point and cell counts instead of their numbers and sizes nothing
// by the claims: a decoder checks those counts against the pieces' own
// (which their bytes back) before it reads the numbers.
struct PieceCounts {
  uint64_t points = 0, cells = 0;
};
Result<PieceTable> ParsePieceTable(const std::vector<uint8_t>& payload,
                                   std::vector<PieceCounts>* counts_only = nullptr);

// Where every piece's frame chunk is: frames follow each other from the
// first FRAM, each as its pieces' chunks in piece order.
struct PieceIndex {
  uint32_t num_pieces = 0;
  std::vector<double> times;        // per frame
  std::vector<uint64_t> offsets;    // [frame * pieces + piece]: the chunk's first byte
  std::vector<uint64_t> lengths;    // its bytes, header and CRC included
  std::vector<uint32_t> copy_of;    // format::kNotACopy, or the frame the piece's frame repeats
  uint32_t num_frames() const { return uint32_t(times.size()); }
  // One frame's pieces, as a scan finds them.
  struct Frame {
    double time = 0;
    std::vector<uint64_t> offsets, lengths;
    std::vector<uint32_t> copy_of;
  };
  void Add(const Frame& f) {
    times.push_back(f.time);
    offsets.insert(offsets.end(), f.offsets.begin(), f.offsets.end());
    lengths.insert(lengths.end(), f.lengths.begin(), f.lengths.end());
    copy_of.insert(copy_of.end(), f.copy_of.begin(), f.copy_of.end());
  }
};
std::vector<uint8_t> SerializePieceIndex(const PieceIndex& index);
Result<PieceIndex> ParsePieceIndex(const std::vector<uint8_t>& payload, uint64_t first_frame_offset);

// The first failure of a batch run piece by piece, naming its piece (Ok
// when every piece succeeded).
Status FirstPieceFailure(const std::vector<Status>& status);
// `s` naming piece k (as it is when Ok).
Status InPiece(uint32_t k, const Status& s);

// A ByteSource several decoders share across threads: reads are serialized.
class SharedSource : public ByteSource {
 public:
  explicit SharedSource(std::unique_ptr<ByteSource> source) : source_(std::move(source)) {}
  uint64_t size() const override { return source_->size(); }
  bool Read(uint64_t offset, size_t n, uint8_t* out) override {
    std::lock_guard<std::mutex> lock(mutex_);
    return source_->Read(offset, n, out);
  }

 private:
  std::unique_ptr<ByteSource> source_;
  std::mutex mutex_;
};

// A source reading a shared one (each decoder owns its own view).
std::unique_ptr<ByteSource> ViewOf(std::shared_ptr<ByteSource> file);

// Piece k of a file of pieces seen as a file of its own: the preamble, its
// PHDR's chunks, its frame chunks (read from the file), an INDX and a TAIL.
std::unique_ptr<ByteSource> MakePieceSource(std::shared_ptr<ByteSource> file, const std::vector<uint8_t>& header_chunks,
                                            const PieceIndex& index, uint32_t piece);

// A piece's frame chunk: the frame number and copy source its payload's
// head gives (FrameChunk's first fields), without the streams.
struct FrameHead {
  uint32_t index = 0;
  double time = 0;
  uint32_t copy_of = format::kNotACopy;
};
// compact: the file has format::kFeatureCompactFrames (varint numbers and
// stream sizes).
Result<FrameHead> ReadFrameHead(const uint8_t* chunk, size_t size, bool compact);

}  // namespace dynapack

#endif  // DYNAPACK_PIECES_H_
