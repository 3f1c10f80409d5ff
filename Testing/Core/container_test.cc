#include <gtest/gtest.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <random>
#include <thread>

#include "codec_helpers.h"
#include "container.h"
#include "crc32.h"
#include "format.h"

#include <cstring>
#include "test_meshes.h"

namespace dynapack {
namespace {

std::vector<uint8_t> SampleFile(uint32_t frames = 12) {
  const testing::TestMesh m = testing::ManyComponents();
  EncoderOptions options;
  options.keyframe_interval = 5;
  return testing::EncodeFrames(m.mesh, testing::Wobble(m.positions, int(frames), 2), options);
}

// Opens and decodes everything it can; must never crash or hang.
Status DecodeAll(std::vector<uint8_t> bytes, uint32_t* frames_ok) {
  *frames_ok = 0;
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(std::move(bytes));
  if (!d.ok()) return d.status();
  std::vector<float> out(3ull * d.value()->info().num_vertices);
  for (uint32_t f = 0; f < d.value()->info().num_frames; ++f) {
    Status s = d.value()->DecodeFrame(f, out.data());
    if (!s.ok()) return s;
    ++*frames_ok;
  }
  return Status::Ok();
}

TEST(Container, TruncatedFileIsReadableUpToItsLastCompleteFrame) {
  const std::vector<uint8_t> full = SampleFile();
  Result<std::unique_ptr<Decoder>> whole = Decoder::OpenBuffer(full);
  ASSERT_TRUE(whole.ok());
  ASSERT_TRUE(whole.value()->info().complete);
  uint32_t last_frames = 0;
  // Every prefix: either a clear error (too short for the header) or the
  // complete frames it holds, never more, never a crash.
  for (size_t n = 0; n < full.size(); n += 7) {
    std::vector<uint8_t> prefix(full.begin(), full.begin() + n);
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(prefix);
    if (!d.ok()) {
      EXPECT_EQ(d.status().code(), StatusCode::kCorruptData) << n;
      continue;
    }
    EXPECT_FALSE(d.value()->info().complete);
    const uint32_t frames = d.value()->info().num_frames;
    EXPECT_GE(frames, last_frames) << "prefix " << n;
    last_frames = frames;
    uint32_t decoded;
    EXPECT_TRUE(DecodeAll(prefix, &decoded).ok()) << n;
    EXPECT_EQ(decoded, frames);
  }
  EXPECT_EQ(last_frames, 12u);  // just before the index: every frame
}

TEST(Container, CorruptedBytesGiveAnErrorNotACrash) {
  const std::vector<uint8_t> full = SampleFile();
  std::mt19937 rng(5);
  int errors = 0;
  for (size_t i = 0; i < full.size(); i += 3) {
    std::vector<uint8_t> bad = full;
    bad[i] ^= uint8_t(1 + rng() % 255);
    uint32_t frames;
    Status s = DecodeAll(bad, &frames);
    // A flipped byte is always caught by a CRC or a check; the only damage
    // that may pass is in the trailer or index, which the reader then
    // replaces by scanning the frames.
    if (!s.ok()) ++errors;
  }
  EXPECT_GT(errors, int(full.size() / 3) * 9 / 10);
}

// Damage that a CRC cannot see (the CRC recomputed, as a buggy writer might
// have done): the decoder's own checks must turn it into an error or into
// frames, never a crash, a hang or a read out of bounds. Covers a file with
// reference frames and input-order maps, and every chunk: HEAD, CONN, FRAM.
TEST(Container, DamageBehindValidCrcsIsAnErrorNotACrash) {
  const testing::TestMesh m = testing::ManyComponents();
  auto frames = testing::Wobble(m.positions, 6, 2);
  for (int f = 0; f < 6; ++f) frames.push_back(frames[size_t(f)]);  // a replayed loop
  EncoderOptions options;
  options.reference_window = 8;
  options.keyframe_interval = 7;
  const std::vector<uint8_t> full = testing::EncodeFrames(m.mesh, frames, options);
  int tries = 0;
  const int errors = testing::CountDamageBehindCrcs(
      full, 24, 11,
      [](const std::vector<uint8_t>& bad) {
        uint32_t decoded;
        return DecodeAll(bad, &decoded).ok();
      },
      &tries);
  // Most damage is noticed; the rest decodes to some frames, which is fine.
  EXPECT_GT(errors, tries / 4);
}

TEST(Container, DamagedFrameStreamsBehindAValidCrcGiveAnError) {
  const std::vector<uint8_t> full = SampleFile(6);
  int damaged = 0, noticed = 0;
  size_t offset = format::kPreambleBytes;
  while (offset + format::kChunkOverheadBytes <= full.size()) {
    uint32_t tag, length;
    std::memcpy(&tag, &full[offset], 4);
    std::memcpy(&length, &full[offset + 4], 4);
    const size_t payload = offset + format::kChunkHeaderBytes;
    if (tag == format::kTagFrame) {
      const std::vector<uint8_t> bytes(full.begin() + payload, full.begin() + payload + length);
      Result<FrameChunk> f = FrameChunk::Parse(bytes);
      ASSERT_TRUE(f.ok());
      // Every byte of every stream, the CRC made to match: the frame
      // decoder runs on the damage. It must not crash or read outside the
      // buffers (the sanitizer builds watch), and it notices most: a stream
      // must end where the encoder began, but a change that only lands in
      // raw bits can decode to other values of the same length.
      for (const ByteSpan& stream : f.value().streams) {
        const size_t start = payload + size_t(stream.data - bytes.data());
        for (size_t i = start; i < start + stream.size; ++i) {
          std::vector<uint8_t> bad = full;
          bad[i] ^= 0x21;
          const uint32_t crc = Crc32(&bad[offset], format::kChunkHeaderBytes + length);
          std::memcpy(&bad[payload + length], &crc, 4);
          uint32_t frames;
          noticed += !DecodeAll(bad, &frames).ok();
          ++damaged;
        }
      }
    }
    offset = payload + length + 4;
  }
  EXPECT_GT(damaged, 1000);
  EXPECT_GT(noticed, damaged * 3 / 4);
}

TEST(Container, GarbageIsRefused) {
  std::mt19937 rng(9);
  for (int t = 0; t < 200; ++t) {
    std::vector<uint8_t> junk(rng() % 400);
    for (uint8_t& b : junk) b = uint8_t(rng());
    if (t % 2 && junk.size() > 16) {  // a valid preamble and garbage after it
      const std::vector<uint8_t> good = SampleFile(1);
      std::copy(good.begin(), good.begin() + 16, junk.begin());
    }
    uint32_t frames;
    EXPECT_FALSE(DecodeAll(junk, &frames).ok());
  }
}

TEST(Container, AbsurdCountsWithAValidCrcAreRefused) {
  std::vector<uint8_t> bytes = SampleFile(2);
  // HEAD's payload starts after the 16-byte preamble and the 8-byte chunk
  // header; its first field is the vertex count.
  const size_t head = 16, payload = head + 8;
  uint32_t length = 0;
  std::memcpy(&length, &bytes[head + 4], 4);
  for (uint32_t claim : {1u << 28, 0xffffffffu, 0u}) {
    std::vector<uint8_t> bad = bytes;
    std::memcpy(&bad[payload], &claim, 4);
    const uint32_t crc = Crc32(&bad[head], 8 + length);
    std::memcpy(&bad[payload + length], &crc, 4);
    uint32_t frames;
    EXPECT_FALSE(DecodeAll(bad, &frames).ok()) << claim;
  }
}

TEST(Container, UnknownChunksAreSkippedAndKept) {
  const testing::TestMesh m = testing::Grid(3, 3);
  MemorySink sink;
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, {});
  ASSERT_TRUE(e.ok());
  ASSERT_TRUE(e.value()->AddChunk(ChunkTag("APPX"), {1, 2, 3}).ok());
  EXPECT_FALSE(e.value()->AddChunk(ChunkTag("FRAM"), {}).ok());
  ASSERT_TRUE(e.value()->PushFrame(m.positions.data(), 0, {9, 8}).ok());
  EXPECT_FALSE(e.value()->AddChunk(ChunkTag("LATE"), {}).ok());
  ASSERT_TRUE(e.value()->Finish().ok());
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(sink.TakeBytes());
  ASSERT_TRUE(d.ok());
  ASSERT_NE(d.value()->Chunk(ChunkTag("APPX")), nullptr);
  EXPECT_EQ(*d.value()->Chunk(ChunkTag("APPX")), (std::vector<uint8_t>{1, 2, 3}));
  EXPECT_EQ(d.value()->Chunk(ChunkTag("NONE")), nullptr);
  Result<std::vector<uint8_t>> extra = d.value()->FrameExtra(0);
  ASSERT_TRUE(extra.ok());
  EXPECT_EQ(extra.value(), (std::vector<uint8_t>{9, 8}));
}

TEST(Container, AtomicFileSinkLeavesNothingBehindUnlessCommitted) {
  const std::string path = ::testing::TempDir() + "/atomic.dpk";
  std::remove(path.c_str());
  {
    Result<std::unique_ptr<FileSink>> sink = FileSink::Open(path, true);
    ASSERT_TRUE(sink.ok());
    ASSERT_TRUE(sink.value()->Write("abc", 3).ok());
  }  // abandoned
  EXPECT_EQ(std::fopen(path.c_str(), "rb"), nullptr);
  const testing::TestMesh m = testing::Grid(2, 2);
  {
    Result<std::unique_ptr<FileSink>> sink = FileSink::Open(path, true);
    ASSERT_TRUE(sink.ok());
    Result<std::unique_ptr<Encoder>> e = Encoder::Open(sink.value().get(), m.mesh, {});
    ASSERT_TRUE(e.ok());
    ASSERT_TRUE(e.value()->PushFrame(m.positions.data(), 0).ok());
    ASSERT_TRUE(e.value()->Finish().ok());
  }
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenFile(path);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().num_frames, 1u);
  std::remove(path.c_str());
}

// The names in `directory`, sorted.
std::vector<std::string> NamesIn(const std::string& directory) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(directory))
    names.push_back(entry.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

std::string MakeFile(const std::string& path, const char* text) {
  std::FILE* f = std::fopen(path.c_str(), "wb");
  if (f) std::fputs(text, f), std::fclose(f);
  return path;
}

TEST(Container, AtomicCommitRemovesTheStalePartialsOfItsTargetOnly) {
  const std::string directory = ::testing::TempDir() + "/stale_partials";
  std::filesystem::remove_all(directory);
  std::filesystem::create_directories(directory);
  const std::string path = directory + "/out.dpk";
  // Left by killed writers (last written an hour ago), and names that only
  // look like a partial of out.dpk.
  const auto an_hour_ago = std::filesystem::file_time_type::clock::now() - std::chrono::hours(1);
  for (const char* name : {"out.dpk.0badf00d.partial", "out.dpk.DEADBEEF.partial", "out.dpk.0badf00d.partial.keep",
                           "out.dpk.0badf00.partial", "out.dpk.0badf00g.partial", "other.dpk.0badf00d.partial"})
    std::filesystem::last_write_time(MakeFile(directory + "/" + name, "old"), an_hour_ago);
  // A writer still running, begun before the one that commits: its lock keeps it.
  Result<std::unique_ptr<FileSink>> running = FileSink::Open(path, true);
  ASSERT_TRUE(running.ok());
  ASSERT_TRUE(running.value()->Write("running", 7).ok());
  std::vector<std::string> before = NamesIn(directory);
  // Past the file clock's tick: the running writer's file is older, so only
  // its lock keeps it.
  std::this_thread::sleep_for(std::chrono::milliseconds(30));
  Result<std::unique_ptr<FileSink>> sink = FileSink::Open(path, true);
  ASSERT_TRUE(sink.ok());
  // Unlocked but written after this writer began: kept too.
  MakeFile(directory + "/out.dpk.fa11ed00.partial", "newer");
  ASSERT_TRUE(sink.value()->Write("new", 3).ok());
  ASSERT_TRUE(sink.value()->Commit().ok());
  before.push_back("out.dpk");
  before.push_back("out.dpk.fa11ed00.partial");
  before.erase(std::find(before.begin(), before.end(), "out.dpk.0badf00d.partial"));
  before.erase(std::find(before.begin(), before.end(), "out.dpk.DEADBEEF.partial"));
  std::sort(before.begin(), before.end());
  EXPECT_EQ(NamesIn(directory), before);
  // The running writer still commits, and its file replaces the other.
  ASSERT_TRUE(running.value()->Commit().ok());
  std::FILE* f = std::fopen(path.c_str(), "rb");
  ASSERT_NE(f, nullptr);
  char text[8] = {};
  EXPECT_EQ(std::fread(text, 1, sizeof text, f), 7u);
  std::fclose(f);
  EXPECT_STREQ(text, "running");
  std::filesystem::remove_all(directory);
}

}  // namespace
}  // namespace dynapack
