// The decoder fuzzer's file surgery: splitting and joining keeps a file as
// it is, and the mutations that say they repair the file leave every CRC,
// the index and the trailer consistent, so the decoder gets past them.
#include <gtest/gtest.h>

#include <dynapack/dynapack.h>

#include <fstream>
#include <iterator>
#include <string>

#include "chunk_file.h"
#include "chunk_mutator.h"
#include "container.h"
#include "format.h"

namespace dynapack::fuzz {
namespace {

std::vector<uint8_t> Golden(const std::string& name) {
  std::ifstream in(std::string(DYNAPACK_SOURCE_DIR) + "/Testing/Data/" + name, std::ios::binary);
  return std::vector<uint8_t>((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

// A stand-in for LLVMFuzzerMutate: flips a byte and grows by one.
size_t FlipAndGrow(uint8_t* data, size_t size, size_t max_size) {
  if (size) data[size / 2] ^= 0x5a;
  if (size < max_size) data[size++] = 0x42;
  return size;
}

const char* const kGoldenFiles[] = {"golden-elp.dpk", "golden-elp-w4.dpk", "golden-fields.dpk",
                                    "golden-fields-lossless.dpk", "golden-replica-k4.dpk",
                                    "golden-space.dpk", "golden-time.dpk", "v1.0/golden-elp.dpk",
                                    "v2.0/golden-replica-k4.dpk"};

TEST(ChunkFile, SplitAndJoinGiveTheFileBack) {
  for (const char* name : kGoldenFiles) {
    const std::vector<uint8_t> bytes = Golden(name);
    ASSERT_FALSE(bytes.empty()) << name;
    std::optional<ChunkFile> file = SplitChunks(bytes.data(), bytes.size());
    ASSERT_TRUE(file) << name;
    EXPECT_TRUE(file->rest.empty()) << name;
    EXPECT_EQ(file->chunks.back().tag, format::kTagTrailer) << name;
    EXPECT_EQ(JoinChunks(*file), bytes) << name;
    EXPECT_TRUE(AllCrcsValid(bytes.data(), bytes.size())) << name;
  }
}

// Frame 1 with 300 more application bytes.
std::vector<uint8_t> WithLongerExtra(const std::vector<uint8_t>& payload) {
  Result<FrameChunk> f = FrameChunk::Parse(payload);
  EXPECT_TRUE(f.ok()) << f.status().message();
  if (!f.ok()) return payload;
  const FrameChunk& c = f.value();
  std::vector<uint8_t> extra(c.extra.data, c.extra.data + c.extra.size);
  extra.resize(extra.size() + 300, 7);
  std::vector<std::vector<uint8_t>> streams;
  for (const ByteSpan& s : c.streams) streams.emplace_back(s.data, s.data + s.size);
  return FrameChunk::Serialize(c.index, c.time, c.flags, c.reference, extra, streams);
}

// A frame that grows, and a chunk before the frames, move the frames: the
// joined index follows, and the reader still takes the index (a complete
// file); unfixed, the reader does not.
TEST(ChunkFile, JoinFixesTheIndexAndTrailer) {
  const std::vector<uint8_t> bytes = Golden("golden-replica-k4.dpk");
  std::optional<ChunkFile> file = SplitChunks(bytes.data(), bytes.size());
  ASSERT_TRUE(file);
  size_t frames = 0;
  for (Chunk& c : file->chunks)
    if (c.tag == format::kTagFrame && frames++ == 1) c.payload = WithLongerExtra(c.payload);
  ASSERT_GT(frames, 2u);
  file->chunks.insert(file->chunks.begin() + 2, Chunk{ChunkTag("XTRA"), {1, 2, 3}});  // moves the frames too
  const std::vector<uint8_t> fixed = JoinChunks(*file);
  EXPECT_TRUE(AllCrcsValid(fixed.data(), fixed.size()));
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(fixed);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_TRUE(d.value()->info().complete);
  EXPECT_EQ(d.value()->info().num_frames, frames);

  JoinOptions unfixed;
  unfixed.fix_index = false;
  d = Decoder::OpenBuffer(JoinChunks(*file, unfixed));
  EXPECT_TRUE(!d.ok() || !d.value()->info().complete);
}

TEST(ChunkMutator, RepairingMutationsLeaveEveryCrcValid) {
  const std::vector<uint8_t> bytes = Golden("golden-fields.dpk");
  std::minstd_rand rng(3);
  for (ChunkMutation kind : {ChunkMutation::kPayload, ChunkMutation::kTrailerOffset, ChunkMutation::kDuplicate,
                             ChunkMutation::kDrop, ChunkMutation::kSwap}) {
    int changed = 0;
    for (int t = 0; t < 50; ++t) {
      const std::vector<uint8_t> out = MutateChunks(kind, bytes, bytes.size() + 4096, rng, FlipAndGrow);
      ASSERT_FALSE(out.empty()) << int(kind);
      EXPECT_TRUE(AllCrcsValid(out.data(), out.size())) << int(kind) << " try " << t;
      changed += out != bytes;
    }
    EXPECT_GT(changed, 40) << int(kind);  // a swap of a chunk with itself changes nothing
  }
}

TEST(ChunkMutator, StaleCrcAndRawBytesAreNotRepaired) {
  const std::vector<uint8_t> bytes = Golden("golden-fields.dpk");
  std::minstd_rand rng(4);
  for (int t = 0; t < 50; ++t) {
    const std::vector<uint8_t> stale = MutateChunks(ChunkMutation::kStaleCrc, bytes, bytes.size(), rng, FlipAndGrow);
    EXPECT_FALSE(AllCrcsValid(stale.data(), stale.size())) << t;
  }
  const std::vector<uint8_t> raw = MutateChunks(ChunkMutation::kRawBytes, bytes, bytes.size() + 1, rng, FlipAndGrow);
  EXPECT_EQ(raw.size(), bytes.size() + 1);
  EXPECT_FALSE(AllCrcsValid(raw.data(), raw.size()));
}

TEST(ChunkMutator, NothingLongerThanAllowed) {
  const std::vector<uint8_t> bytes = Golden("golden-elp.dpk");
  std::minstd_rand rng(5);
  for (int t = 0; t < 200; ++t) {
    const std::vector<uint8_t> out = MutateChunks(PickMutation(rng), bytes, bytes.size(), rng, FlipAndGrow);
    EXPECT_LE(out.size(), bytes.size());
  }
  EXPECT_TRUE(MutateChunks(ChunkMutation::kPayload, {1, 2, 3}, 100, rng, FlipAndGrow).empty());  // no chunks
}

TEST(ChunkMutator, MostMutationsEditAPayload) {
  std::minstd_rand rng(6);
  int counts[kNumChunkMutations] = {};
  for (int t = 0; t < 10000; ++t) ++counts[int(PickMutation(rng))];
  EXPECT_GT(counts[int(ChunkMutation::kPayload)], 5500);
  EXPECT_LT(counts[int(ChunkMutation::kPayload)], 6500);
  for (int kind = 0; kind < kNumChunkMutations; ++kind) EXPECT_GT(counts[kind], 300) << kind;
}

TEST(ChunkMutator, CrossOverTakesAChunkOfTheOther) {
  const std::vector<uint8_t> a = Golden("golden-elp.dpk"), b = Golden("golden-fields.dpk");
  std::minstd_rand rng(7);
  for (int t = 0; t < 50; ++t) {
    const std::vector<uint8_t> out = CrossOverChunks(a, b, a.size() + b.size(), rng);
    ASSERT_FALSE(out.empty());
    EXPECT_TRUE(AllCrcsValid(out.data(), out.size()));
  }
  EXPECT_TRUE(CrossOverChunks(a, b, 10, rng).empty());  // no room
}

}  // namespace
}  // namespace dynapack::fuzz
