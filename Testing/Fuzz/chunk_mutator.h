// Structure-aware mutations of a .dpk file for the decoder's fuzzer. A
// random byte change almost always breaks a chunk's CRC and is refused
// there, so most mutations here edit inside one chunk (its payload, its
// length, the trailer's index offset, or which chunks there are) and then
// make the lengths, CRCs, index and trailer agree again. A few leave a CRC
// stale, or change the raw bytes, so that those checks stay exercised.
#ifndef DYNAPACK_TESTING_CHUNK_MUTATOR_H_
#define DYNAPACK_TESTING_CHUNK_MUTATOR_H_

#include <cstddef>
#include <cstdint>
#include <random>
#include <vector>

namespace dynapack::fuzz {

// libFuzzer's LLVMFuzzerMutate, or a stand-in in tests: mutates `size`
// bytes in place, returns the new size (at most max_size).
using ByteMutator = size_t (*)(uint8_t* data, size_t size, size_t max_size);

enum class ChunkMutation {
  kPayload,        // the byte mutator on one chunk's payload, everything repaired
  kLength,         // a chunk claims another length; its CRC made to match the claim
  kTrailerOffset,  // the trailer points somewhere else; its CRC repaired
  kDuplicate,      // a chunk repeated in place
  kDrop,           // a chunk removed
  kSwap,           // two chunks trade places
  kStaleCrc,       // one payload byte changed, its CRC left as it was
  kRawBytes,       // the byte mutator on the whole file, nothing repaired
};
constexpr int kNumChunkMutations = 8;

// The mutation to try next, most often kPayload.
ChunkMutation PickMutation(std::minstd_rand& rng);

// `bytes` mutated by `kind`; empty when it does not apply (no chunks, or
// the result would exceed max_size).
std::vector<uint8_t> MutateChunks(ChunkMutation kind, const std::vector<uint8_t>& bytes, size_t max_size,
                                  std::minstd_rand& rng, ByteMutator mutate);

// The chunks of `a` with one replaced by or joined with a chunk of `b`
// (of the same tag when `b` has one), everything repaired; empty when
// either has no chunks or the result would exceed max_size.
std::vector<uint8_t> CrossOverChunks(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b,
                                     size_t max_size, std::minstd_rand& rng);

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_CHUNK_MUTATOR_H_
