#include "chunk_file.h"

#include "bytes.h"
#include "container.h"
#include "crc32.h"
#include "format.h"

namespace dynapack::fuzz {
namespace {

uint32_t ReadU32(const uint8_t* p) {
  return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
}

// The index rewritten for the FRAM chunks as they now stand: their offsets
// give the lengths; frames added since get times after the last one. An
// index that does not parse is left as it is.
void FixIndex(const ChunkFile& file, const std::vector<uint64_t>& offsets, Chunk* index) {
  std::vector<uint64_t> frames;
  uint64_t end = 0;
  for (size_t i = 0; i < file.chunks.size(); ++i)
    if (file.chunks[i].tag == format::kTagFrame) {
      frames.push_back(offsets[i]);
      end = offsets[i] + format::kChunkOverheadBytes + file.chunks[i].payload.size();
    }
  if (frames.empty()) return;
  Result<std::vector<IndexEntry>> parsed = ParseIndex(index->payload, frames[0]);
  if (!parsed.ok()) return;
  std::vector<IndexEntry> entries = parsed.take();
  while (entries.size() < frames.size())
    entries.push_back({entries.empty() ? 0.0 : entries.back().time + 1, 0, format::kNotACopy});
  entries.resize(frames.size());
  for (size_t f = 0; f < frames.size(); ++f) entries[f].offset = frames[f];
  index->payload = SerializeIndex(entries, end);
}

}  // namespace

std::optional<ChunkFile> SplitChunks(const uint8_t* data, size_t size) {
  if (size < format::kPreambleBytes) return std::nullopt;
  ChunkFile file;
  file.preamble.assign(data, data + format::kPreambleBytes);
  size_t at = format::kPreambleBytes;
  while (size - at >= format::kChunkOverheadBytes) {
    const uint32_t length = ReadU32(data + at + 4);
    if (length > size - at - format::kChunkOverheadBytes) break;
    Chunk chunk;
    chunk.tag = ReadU32(data + at);
    chunk.payload.assign(data + at + format::kChunkHeaderBytes, data + at + format::kChunkHeaderBytes + length);
    file.chunks.push_back(std::move(chunk));
    at += format::kChunkOverheadBytes + length;
  }
  file.rest.assign(data + at, data + size);
  return file;
}

std::vector<uint64_t> ChunkOffsets(const ChunkFile& file) {
  std::vector<uint64_t> offsets;
  uint64_t at = file.preamble.size();
  for (const Chunk& chunk : file.chunks) {
    offsets.push_back(at);
    at += format::kChunkOverheadBytes + chunk.payload.size();
  }
  return offsets;
}

std::vector<uint8_t> JoinChunks(const ChunkFile& file, const JoinOptions& options) {
  const std::vector<uint64_t> offsets = ChunkOffsets(file);
  std::vector<uint8_t> out = file.preamble;
  uint64_t index_offset = 0;
  bool have_index = false;
  for (size_t i = 0; i < file.chunks.size(); ++i) {
    Chunk chunk = file.chunks[i];
    if (chunk.tag == format::kTagIndex) {
      if (options.fix_index) FixIndex(file, offsets, &chunk);
      index_offset = offsets[i];
      have_index = true;
    }
    if (chunk.tag == format::kTagTrailer && options.fix_trailer && have_index &&
        chunk.payload.size() == format::kTrailerPayloadBytes) {
      std::vector<uint8_t> offset;
      ByteWriter(&offset).U64(index_offset);
      std::copy(offset.begin(), offset.end(), chunk.payload.begin());
    }
    // (A fixed index may change its length: only what follows it moves,
    // the trailer in a well-formed file.)
    AppendChunk(chunk.tag, chunk.payload, &out);
  }
  out.insert(out.end(), file.rest.begin(), file.rest.end());
  return out;
}

bool AllCrcsValid(const uint8_t* data, size_t size) {
  std::optional<ChunkFile> file = SplitChunks(data, size);
  if (!file || !file->rest.empty()) return false;
  size_t at = format::kPreambleBytes;
  for (const Chunk& chunk : file->chunks) {
    const size_t body = format::kChunkHeaderBytes + chunk.payload.size();
    if (Crc32(data + at, body) != ReadU32(data + at + body)) return false;
    at += body + 4;
  }
  return true;
}

}  // namespace dynapack::fuzz
