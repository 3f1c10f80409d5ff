// The file's container: preamble, typed chunks with a CRC32 each, and the
// frame index at the end. docs/FORMAT.md is the specification.
#ifndef DYNAPACK_CONTAINER_H_
#define DYNAPACK_CONTAINER_H_

#include <dynapack/dynapack.h>

#include "bytes.h"
#include "format.h"

#include <array>
#include <cstdio>
#include <memory>
#include <vector>

namespace dynapack {

// Random access to the bytes of a file or a buffer.
class ByteSource {
 public:
  virtual ~ByteSource() = default;
  virtual uint64_t size() const = 0;
  // Reads exactly n bytes at offset, or returns false.
  virtual bool Read(uint64_t offset, size_t n, uint8_t* out) = 0;
};
Result<std::unique_ptr<ByteSource>> OpenFileSource(const std::string& path);
std::unique_ptr<ByteSource> MakeBufferSource(std::vector<uint8_t> bytes);

// The HEAD chunk.
// HEAD: the coding parameters (reference_window is stored only with
// format::kFeatureReferences; 1 otherwise: the previous frame) and the
// features a reader must know.
struct FileHeader : CodingParameters {
  uint32_t required_features = 0;

  std::vector<uint8_t> Serialize() const;
  static Result<FileHeader> Parse(const std::vector<uint8_t>& payload);
  static bool IsKeyframe(uint32_t frame, uint32_t interval) {
    return frame == 0 || (interval && frame % interval == 0);
  }
  bool IsKeyframe(uint32_t frame) const { return IsKeyframe(frame, keyframe_interval); }
};

// A FRAM chunk; the spans point into the payload it was parsed from.
struct ByteSpan {
  const uint8_t* data = nullptr;
  size_t size = 0;
};
struct FrameChunk {
  static constexpr size_t kMaxStreams = 16;
  uint32_t index = 0;
  double time = 0;
  uint8_t flags = 0;
  ByteSpan extra;
  std::vector<ByteSpan> streams;  // the frame codec's, in its order
  uint32_t copy_of = 0xffffffffu;  // with kFrameFlagCopy: the repeated frame
  // The frame this one is predicted from: index - 1 unless kFrameFlagReference.
  uint32_t reference = 0;
  // With format::kFeatureAttributes: what follows the streams.
  ByteSpan attributes;

  // The one stream of a copy frame: the frame it repeats (Parse reads it
  // into copy_of).
  static std::vector<std::vector<uint8_t>> CopyStreams(uint32_t copy_of);
  // `reference` is written when flags has kFrameFlagReference.
  static std::vector<uint8_t> Serialize(uint32_t index, double time, uint8_t flags,
                                        uint32_t reference,
                                        const std::vector<uint8_t>& extra,
                                        const std::vector<std::vector<uint8_t>>& streams,
                                        const std::vector<uint8_t>* attributes = nullptr, bool compact = false);
  // with_attributes: the file has format::kFeatureAttributes; compact:
  // format::kFeatureCompactFrames (the head's numbers and the streams'
  // sizes are varints).
  static Result<FrameChunk> Parse(const std::vector<uint8_t>& payload, bool with_attributes = false,
                                  bool compact = false);
};

struct IndexEntry {
  double time;
  uint64_t offset;   // of the FRAM chunk's first byte
  uint32_t copy_of;  // format::kNotACopy, or the frame this one repeats
};
// The INDX payload, compact: times (two numbers when they are evenly
// spaced), chunk lengths as varints (frames are contiguous from the first),
// and the copies only. `end` is the offset just past the last frame.
// Frame times as INDX (and PIDX) hold them: a mode byte, then t0 and dt
// when they are evenly spaced, else every time. ReadTimes fills `times`,
// sized by the caller.
void WriteTimes(const std::vector<double>& times, ByteWriter* w);
bool ReadTimes(ByteReader* r, std::vector<double>* times);
std::vector<uint8_t> SerializeIndex(const std::vector<IndexEntry>& entries, uint64_t end);
Result<std::vector<IndexEntry>> ParseIndex(const std::vector<uint8_t>& payload,
                                           uint64_t first_frame_offset);

std::vector<uint8_t> Preamble(uint16_t minor = format::kVersionMinorBase);
// The oldest minor version that has these HEAD features.
uint16_t MinorFor(uint32_t required_features);
// Checks magic and major version (one this reader knows); gives both.
Status CheckPreamble(ByteSource& source, uint16_t* major, uint16_t* minor);

// Appends tag, length, payload and CRC to `out`.
void AppendChunk(uint32_t tag, const std::vector<uint8_t>& payload, std::vector<uint8_t>* out);
std::vector<uint8_t> TrailerChunk(uint64_t index_offset);
// A finished file's last bytes: its index chunk (`tag`, INDX or PIDX) at
// `index_offset`, then the trailer pointing at it.
std::vector<uint8_t> FileTail(uint32_t tag, const std::vector<uint8_t>& index_payload, uint64_t index_offset);

struct ChunkRef {
  uint32_t tag = 0;
  uint64_t offset = 0;  // first byte of the chunk
  uint32_t size = 0;    // payload bytes
  uint64_t end() const;
};
// Reads a chunk's header at `offset`, checking that the chunk fits the file.
Result<ChunkRef> ReadChunkHeader(ByteSource& source, uint64_t offset);
// Whether a whole chunk in memory (header, payload, CRC) passes its CRC.
bool ChunkCrcMatches(const uint8_t* chunk, size_t size);
// Reads the payload and checks the CRC.
Status ReadChunkPayload(ByteSource& source, const ChunkRef& chunk, std::vector<uint8_t>* payload);
// The trailer at the very end: a finished writer's, pointing at the INDX
// chunk; absent when the writer stopped early; damaged when its tag or its
// marker is there but the chunk fails its checks (the file was finished).
struct Trailer {
  enum class State { kAbsent, kDamaged, kPresent } state = State::kAbsent;
  uint64_t index_offset = 0;
};
Trailer ReadTrailer(ByteSource& source);

std::string TagName(uint32_t tag);
// The tags the codec writes or reads itself (applications choose others).
bool IsCodecChunkTag(uint32_t tag);

}  // namespace dynapack

#endif  // DYNAPACK_CONTAINER_H_
