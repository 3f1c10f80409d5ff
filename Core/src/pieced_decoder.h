// Decoding a file of pieces (format 2.2): one ordinary decoder per piece,
// each over its piece seen as a file of its own, run on a thread pool; the
// whole file's frames and arrays scattered from theirs.
#ifndef DYNAPACK_PIECED_DECODER_H_
#define DYNAPACK_PIECED_DECODER_H_

#include <dynapack/dynapack.h>

#include <functional>
#include <map>
#include <memory>
#include <vector>

#include "container.h"
#include "pieces.h"
#include "thread_pool.h"

namespace dynapack {

class PiecedDecoder {
 public:
  using DecoderFactory =
      std::function<Result<std::unique_ptr<Decoder>>(std::unique_ptr<ByteSource>, const DecoderOptions&)>;
  // The file's chunks before its first frame are given: its HEAD, PIEC and
  // PHDRs, and the applications' (kept for Chunk()).
  static Result<std::unique_ptr<PiecedDecoder>> Open(std::shared_ptr<ByteSource> file, const FileHeader& header,
                                                     const std::vector<uint8_t>& piece_table,
                                                     std::vector<std::vector<uint8_t>> piece_headers,
                                                     uint64_t first_frame_offset, const DecoderOptions& options,
                                                     DecoderFactory open);

  const FileInfo& info() const { return info_; }
  const std::vector<double>& times() const { return times_; }
  // Made when first asked for (a player of positions needs neither).
  const Cells& cells() const;
  const std::vector<uint32_t>& triangles() const;
  const std::vector<AttributeInfo>& attributes() const { return pieces_[0]->attributes(); }
  const PieceTable& table() const { return table_; }

  template <typename T>
  Status DecodeFrame(uint32_t frame, T* xyz);
  Status DecodeFrameQuantized(uint32_t frame, int32_t* xyz);
  Status DecodeAttribute(uint32_t frame, size_t attribute, void* values);
  void SetAttributeEnabled(size_t attribute, bool enabled);
  bool AttributeDecoded(size_t attribute) const;  // in any piece
  Result<std::vector<LooseArray>> DecodeLooseArrays(uint32_t frame) { return pieces_[0]->DecodeLooseArrays(frame); }
  Result<std::vector<uint8_t>> FrameExtra(uint32_t frame) { return pieces_[0]->FrameExtra(frame); }
  Result<std::vector<uint64_t>> MeasureAttributeBytes();
  uint32_t DecodeStart(uint32_t frame) const;
  Status Verify();
  uint64_t frames_decoded() const;
  Result<std::unique_ptr<Decoder>> OpenPiece(uint32_t piece) const;

 private:
  PiecedDecoder() = default;
  Status FindFrames(uint64_t first_frame_offset);
  Status Scan(uint64_t first_frame_offset, std::string* why);
  Status OpenPieces();
  Status DescribeFile();
  Status CheckCells() const;
  void AssembleCells() const;
  // Runs `task` on every piece at once.
  Status EachPiece(const std::function<Status(uint32_t)>& task);
  // Every piece's frame through `decode`, scattered into `xyz`.
  template <typename T, typename Decode>
  Status DecodePositions(uint32_t frame, T* xyz, Decode decode);
  // The points piece `piece` owns, from its order into the file's.
  template <typename T>
  void ScatterOwned(uint32_t piece, const T* local, size_t per_point, T* out) const;

  std::shared_ptr<ByteSource> file_;
  DecoderOptions options_;
  DecoderFactory open_;
  FileHeader header_;
  PieceTable table_;
  std::vector<PieceCounts> counts_;  // per piece, from the table before its numbers are read
  PieceIndex index_;
  std::vector<std::vector<uint8_t>> piece_headers_;
  std::vector<std::unique_ptr<Decoder>> pieces_;
  std::unique_ptr<ThreadPool> pool_;
  FileInfo info_;
  std::vector<double> times_;
  mutable Cells cells_;
  mutable std::vector<uint32_t> triangles_;
  mutable bool cells_made_ = false, triangles_made_ = false;
  // Per piece and point: whether the piece owns it (the first piece to
  // have a point does), so that each point is written once.
  std::vector<std::vector<bool>> owns_;
  std::vector<std::vector<uint8_t>> buffers_;  // per piece, reused between frames
};

}  // namespace dynapack

#endif  // DYNAPACK_PIECED_DECODER_H_
