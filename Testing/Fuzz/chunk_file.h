// A .dpk file as its chunks, for tools that change a file behind the CRCs:
// split it, edit payloads, and join it with every length, CRC, the index's
// frame lengths and the trailer's index offset made to agree again, so that
// a reader gets past the container to the decoding logic.
#ifndef DYNAPACK_TESTING_CHUNK_FILE_H_
#define DYNAPACK_TESTING_CHUNK_FILE_H_

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

namespace dynapack::fuzz {

struct Chunk {
  uint32_t tag = 0;
  std::vector<uint8_t> payload;
};

struct ChunkFile {
  std::vector<uint8_t> preamble;  // the 16 bytes before the first chunk
  std::vector<Chunk> chunks;
  std::vector<uint8_t> rest;      // bytes after the last whole chunk (a torn write)
};

// Null when the bytes are shorter than a preamble. Chunks are taken as long
// as their lengths fit; CRCs are not checked.
std::optional<ChunkFile> SplitChunks(const uint8_t* data, size_t size);

struct JoinOptions {
  bool fix_index = true;    // INDX frame lengths (and count) from the FRAM chunks
  bool fix_trailer = true;  // TAIL's offset to the INDX chunk
};
std::vector<uint8_t> JoinChunks(const ChunkFile& file, const JoinOptions& options = {});

// Where each chunk of `file` starts in JoinChunks' output.
std::vector<uint64_t> ChunkOffsets(const ChunkFile& file);

// True when every chunk of the bytes is whole and passes its CRC.
bool AllCrcsValid(const uint8_t* data, size_t size);

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_CHUNK_FILE_H_
