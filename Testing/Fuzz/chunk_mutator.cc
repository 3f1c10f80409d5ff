#include "chunk_mutator.h"

#include <algorithm>
#include <optional>

#include "bytes.h"
#include "chunk_file.h"
#include "crc32.h"
#include "format.h"

namespace dynapack::fuzz {
namespace {

uint32_t Uniform(std::minstd_rand& rng, size_t n) { return uint32_t(rng() % n); }

// A chunk picked by tag first, so that the one HEAD, CONN, CELS and ATTR
// are mutated as often as the many FRAM chunks.
size_t PickChunk(const ChunkFile& file, std::minstd_rand& rng) {
  std::vector<uint32_t> tags;
  for (const Chunk& c : file.chunks)
    if (std::find(tags.begin(), tags.end(), c.tag) == tags.end()) tags.push_back(c.tag);
  const uint32_t tag = tags[Uniform(rng, tags.size())];
  std::vector<size_t> of_tag;
  for (size_t i = 0; i < file.chunks.size(); ++i)
    if (file.chunks[i].tag == tag) of_tag.push_back(i);
  return of_tag[Uniform(rng, of_tag.size())];
}

void PutU32(uint32_t v, uint8_t* p) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}

// Small changes, which reach the "just one off" checks, most of the time.
uint64_t NearbyValue(uint64_t v, std::minstd_rand& rng) {
  switch (Uniform(rng, 4)) {
    case 0: return v + 1 + Uniform(rng, 16);
    case 1: return v - 1 - Uniform(rng, 16);
    case 2: return v * 2;
    default: return uint64_t(rng()) << 32 | rng();
  }
}

std::vector<uint8_t> MutatePayload(ChunkFile file, size_t size, size_t max_size, std::minstd_rand& rng,
                                   ByteMutator mutate) {
  Chunk& chunk = file.chunks[PickChunk(file, rng)];
  const size_t before = chunk.payload.size();
  const size_t room = before + (max_size > size ? max_size - size : 0);  // the payload may grow into the spare bytes
  if (room == 0) return {};
  chunk.payload.resize(room);
  chunk.payload.resize(mutate(chunk.payload.data(), before, room));
  JoinOptions options;
  options.fix_index = chunk.tag != format::kTagIndex;
  options.fix_trailer = chunk.tag != format::kTagTrailer;
  return JoinChunks(file, options);
}

std::vector<uint8_t> MutateLength(const ChunkFile& file, size_t max_size, std::minstd_rand& rng) {
  std::vector<uint8_t> out = JoinChunks(file);
  const size_t i = PickChunk(file, rng);
  const uint64_t at = ChunkOffsets(file)[i];
  const uint32_t length = uint32_t(NearbyValue(file.chunks[i].payload.size(), rng));
  PutU32(length, &out[at + 4]);
  const uint64_t crc_at = at + format::kChunkHeaderBytes + uint64_t(length);
  if (crc_at + 4 > out.size() && crc_at + 4 <= max_size) out.resize(crc_at + 4);
  if (crc_at + 4 <= out.size()) PutU32(Crc32(&out[at], format::kChunkHeaderBytes + length), &out[crc_at]);
  return out;
}

std::vector<uint8_t> MutateTrailerOffset(ChunkFile file, std::minstd_rand& rng) {
  std::optional<size_t> trailer;
  for (size_t i = 0; i < file.chunks.size(); ++i)
    if (file.chunks[i].tag == format::kTagTrailer && file.chunks[i].payload.size() == format::kTrailerPayloadBytes)
      trailer = i;
  if (!trailer) return {};
  const std::vector<uint64_t> offsets = ChunkOffsets(file);
  ByteReader reader(file.chunks[*trailer].payload.data(), 8);
  uint64_t offset = 0;
  reader.U64(&offset);
  offset = rng() % 2 ? offsets[Uniform(rng, offsets.size())] : NearbyValue(offset, rng);
  std::vector<uint8_t> bytes;
  ByteWriter(&bytes).U64(offset);
  std::copy(bytes.begin(), bytes.end(), file.chunks[*trailer].payload.begin());
  JoinOptions options;
  options.fix_trailer = false;
  return JoinChunks(file, options);
}

std::vector<uint8_t> MutateChunkList(ChunkMutation kind, ChunkFile file, std::minstd_rand& rng) {
  const size_t i = PickChunk(file, rng);
  if (kind == ChunkMutation::kDuplicate) {
    file.chunks.insert(file.chunks.begin() + long(i), file.chunks[i]);
  } else if (kind == ChunkMutation::kDrop) {
    file.chunks.erase(file.chunks.begin() + long(i));
  } else {
    std::swap(file.chunks[i], file.chunks[Uniform(rng, file.chunks.size())]);
  }
  return JoinChunks(file);
}

std::vector<uint8_t> StaleCrc(const ChunkFile& file, std::minstd_rand& rng) {
  std::vector<uint8_t> out = JoinChunks(file);
  const size_t i = PickChunk(file, rng);
  if (file.chunks[i].payload.empty()) return {};
  const uint64_t at = ChunkOffsets(file)[i] + format::kChunkHeaderBytes;
  out[at + Uniform(rng, file.chunks[i].payload.size())] ^= uint8_t(1 + Uniform(rng, 255));
  return out;
}

std::vector<uint8_t> RawBytes(std::vector<uint8_t> bytes, size_t max_size, ByteMutator mutate) {
  const size_t size = bytes.size();
  if (max_size == 0) return {};
  bytes.resize(std::max(max_size, size));
  bytes.resize(mutate(bytes.data(), size, bytes.size()));
  return bytes;
}

}  // namespace

ChunkMutation PickMutation(std::minstd_rand& rng) {
  // Weights out of 100: the payload most, the raw bytes now and then.
  const uint32_t r = Uniform(rng, 100);
  if (r < 60) return ChunkMutation::kPayload;
  if (r < 90) return ChunkMutation(1 + (r - 60) / 5);  // kLength .. kStaleCrc, 5 each
  return ChunkMutation::kRawBytes;
}

std::vector<uint8_t> MutateChunks(ChunkMutation kind, const std::vector<uint8_t>& bytes, size_t max_size,
                                  std::minstd_rand& rng, ByteMutator mutate) {
  if (kind == ChunkMutation::kRawBytes) return RawBytes(bytes, max_size, mutate);
  std::optional<ChunkFile> file = SplitChunks(bytes.data(), bytes.size());
  if (!file || file->chunks.empty()) return {};
  std::vector<uint8_t> out;
  switch (kind) {
    case ChunkMutation::kPayload: out = MutatePayload(*file, bytes.size(), max_size, rng, mutate); break;
    case ChunkMutation::kLength: out = MutateLength(*file, max_size, rng); break;
    case ChunkMutation::kTrailerOffset: out = MutateTrailerOffset(*file, rng); break;
    case ChunkMutation::kDuplicate:
    case ChunkMutation::kDrop:
    case ChunkMutation::kSwap: out = MutateChunkList(kind, *file, rng); break;
    case ChunkMutation::kStaleCrc: out = StaleCrc(*file, rng); break;
    case ChunkMutation::kRawBytes: break;
  }
  if (out.size() > max_size) return {};
  return out;
}

std::vector<uint8_t> CrossOverChunks(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b,
                                     size_t max_size, std::minstd_rand& rng) {
  std::optional<ChunkFile> into = SplitChunks(a.data(), a.size());
  std::optional<ChunkFile> from = SplitChunks(b.data(), b.size());
  if (!into || !from || into->chunks.empty() || from->chunks.empty()) return {};
  const Chunk& donor = from->chunks[PickChunk(*from, rng)];
  std::vector<size_t> same_tag;
  for (size_t i = 0; i < into->chunks.size(); ++i)
    if (into->chunks[i].tag == donor.tag) same_tag.push_back(i);
  if (!same_tag.empty() && rng() % 2) {
    into->chunks[same_tag[Uniform(rng, same_tag.size())]] = donor;
  } else {
    const size_t at = same_tag.empty() ? Uniform(rng, into->chunks.size() + 1) : same_tag.back() + 1;
    into->chunks.insert(into->chunks.begin() + long(at), donor);
  }
  std::vector<uint8_t> out = JoinChunks(*into);
  if (out.size() > max_size) return {};
  return out;
}

}  // namespace dynapack::fuzz
