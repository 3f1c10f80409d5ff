// Damage in a finished file is an error naming the first damaged frame,
// or, when salvaging, ends the frames there; and no header claim makes the
// decoder size anything before the bytes present are shown to hold it.
#include <gtest/gtest.h>

#include <cmath>

#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <optional>

#include "chunk_file.h"
#include "codec_helpers.h"
#include "format.h"
#include "test_meshes.h"

// A memory limit set on a child process: not under ASan, which reserves
// its shadow memory from the same limit.
#if defined(__SANITIZE_ADDRESS__)
#define DYNAPACK_MEMORY_LIMITS_WORK 0
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
#define DYNAPACK_MEMORY_LIMITS_WORK 0
#endif
#endif
#ifndef DYNAPACK_MEMORY_LIMITS_WORK
#define DYNAPACK_MEMORY_LIMITS_WORK 1
#endif

namespace dynapack {
namespace {

// Where each frame chunk of `file` starts, and its payload length.
struct ChunkAt {
  uint64_t offset;
  size_t size;
};
std::vector<ChunkAt> Frames(const std::vector<uint8_t>& file) {
  const std::optional<fuzz::ChunkFile> chunks = fuzz::SplitChunks(file.data(), file.size());
  const std::vector<uint64_t> offsets = fuzz::ChunkOffsets(*chunks);
  std::vector<ChunkAt> frames;
  for (size_t i = 0; i < chunks->chunks.size(); ++i)
    if (chunks->chunks[i].tag == format::kTagFrame) frames.push_back({offsets[i], chunks->chunks[i].payload.size()});
  return frames;
}

void Store32(uint8_t* p, uint32_t v) {
  for (int i = 0; i < 4; ++i) p[i] = uint8_t(v >> (8 * i));
}

// The file with a chunk's payload edited, every length, CRC, the index and
// the trailer made to agree again.
template <typename Edit>
std::vector<uint8_t> Edited(const std::vector<uint8_t>& file, uint32_t tag, Edit edit) {
  std::optional<fuzz::ChunkFile> chunks = fuzz::SplitChunks(file.data(), file.size());
  for (fuzz::Chunk& c : chunks->chunks)
    if (c.tag == tag) edit(&c.payload);
  return fuzz::JoinChunks(*chunks);
}

std::vector<uint8_t> EightFrames() {
  const testing::TestMesh m = testing::SphereLike(3);
  EncoderOptions options;
  options.keyframe_interval = 4;
  return testing::EncodeFrames(m.mesh, testing::Wobble(m.positions, 8, 2), options);
}

Result<std::unique_ptr<Decoder>> Open(const std::vector<uint8_t>& file, bool salvage = false) {
  DecoderOptions options;
  options.salvage = salvage;
  return Decoder::OpenBuffer(file, options);
}

TEST(Damage, AFlippedFrameLengthInAFinishedFileIsAnErrorNamingTheFrame) {
  std::vector<uint8_t> file = EightFrames();
  file[Frames(file)[3].offset + 5] ^= 0x01;  // frame 3's length field
  Result<std::unique_ptr<Decoder>> d = Open(file);
  ASSERT_FALSE(d.ok());
  EXPECT_EQ(d.status().code(), StatusCode::kCorruptData);
  EXPECT_NE(d.status().message().find("frame 3 of 8 is damaged"), std::string::npos) << d.status().message();

  Result<std::unique_ptr<Decoder>> salvaged = Open(file, true);
  ASSERT_TRUE(salvaged.ok()) << salvaged.status().message();
  EXPECT_EQ(salvaged.value()->info().num_frames, 3u);
  EXPECT_TRUE(salvaged.value()->info().complete);
  EXPECT_NE(salvaged.value()->info().damage.find("frames 3..7 are lost"), std::string::npos)
      << salvaged.value()->info().damage;
  std::vector<float> xyz(3ull * salvaged.value()->info().num_vertices);
  for (uint32_t f = 0; f < 3; ++f) EXPECT_TRUE(salvaged.value()->DecodeFrame(f, xyz.data()).ok());
}

TEST(Damage, AFramePayloadFailingItsCrcIsFoundByVerifyAndEndsASalvage) {
  std::vector<uint8_t> file = EightFrames();
  const ChunkAt frame5 = Frames(file)[5];
  file[frame5.offset + 12 + frame5.size / 2] ^= 0x10;
  Result<std::unique_ptr<Decoder>> d = Open(file);
  ASSERT_TRUE(d.ok());  // opening reads no frame payload: seeks stay cheap
  EXPECT_TRUE(d.value()->info().damage.empty());
  Status verified = d.value()->Verify();
  ASSERT_FALSE(verified.ok());
  EXPECT_NE(verified.message().find("frame 5 of 8 is damaged"), std::string::npos) << verified.message();
  std::vector<float> xyz(3ull * d.value()->info().num_vertices);
  EXPECT_TRUE(d.value()->DecodeFrame(4, xyz.data()).ok());
  Status s = d.value()->DecodeFrame(5, xyz.data());
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 5"), std::string::npos) << s.message();

  Result<std::unique_ptr<Decoder>> salvaged = Open(file, true);
  ASSERT_TRUE(salvaged.ok());
  EXPECT_EQ(salvaged.value()->info().num_frames, 5u);
  EXPECT_NE(salvaged.value()->info().damage.find("frames 5..7 are lost"), std::string::npos)
      << salvaged.value()->info().damage;
}

TEST(Damage, ADamagedTrailerIsAnErrorAndASalvageKeepsEveryFrame) {
  std::vector<uint8_t> file = EightFrames();
  file[file.size() - 10] ^= 0x04;  // inside the trailer's marker
  Result<std::unique_ptr<Decoder>> d = Open(file);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("trailer is damaged"), std::string::npos) << d.status().message();
  Result<std::unique_ptr<Decoder>> salvaged = Open(file, true);
  ASSERT_TRUE(salvaged.ok());
  EXPECT_EQ(salvaged.value()->info().num_frames, 8u);
  EXPECT_NE(salvaged.value()->info().damage.find("every frame is whole"), std::string::npos);
}

TEST(Damage, AFileWithoutItsTrailerIsRecoveredNotAnError) {
  std::vector<uint8_t> file = EightFrames();
  file.resize(Frames(file)[6].offset + 20);  // the writer died inside frame 6
  Result<std::unique_ptr<Decoder>> d = Open(file);
  ASSERT_TRUE(d.ok());
  EXPECT_FALSE(d.value()->info().complete);
  EXPECT_EQ(d.value()->info().num_frames, 6u);
  EXPECT_TRUE(d.value()->info().damage.empty());
}

// Opens `file` in a child whose data segment may grow by at most `budget`
// bytes: exits 0 when the decoder refuses the file as corrupt, 1 when it
// opens it, 2 when it runs out of memory first.
int OpenWithMemoryBudget(const std::vector<uint8_t>& file, rlim_t budget) {
  const pid_t child = fork();
  if (child == 0) {
    struct rusage usage;
    getrusage(RUSAGE_SELF, &usage);
    const rlim_t in_use = rlim_t(usage.ru_maxrss) * 1024;
    struct rlimit limit = {in_use + budget, in_use + budget};
    setrlimit(RLIMIT_DATA, &limit);
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(file);
    if (d.ok()) _exit(1);
    _exit(d.status().message().find("memory") != std::string::npos ? 2 : 0);
  }
  int status = 0;
  waitpid(child, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 3;
}

// The file with HEAD's triangle count raised and CONN replaced by `conn`.
std::vector<uint8_t> WithConnectivity(const std::vector<uint8_t>& file, uint32_t triangles,
                                      const std::vector<uint8_t>& conn) {
  const std::vector<uint8_t> claiming =
      Edited(file, format::kTagHeader, [&](std::vector<uint8_t>* head) { Store32(head->data() + 4, triangles); });
  return Edited(claiming, format::kTagConnectivity, [&](std::vector<uint8_t>* payload) { *payload = conn; });
}

std::vector<uint8_t> Varint(uint64_t v) {
  std::vector<uint8_t> out;
  for (; v >= 0x80; v >>= 7) out.push_back(uint8_t(v | 0x80));
  out.push_back(uint8_t(v));
  return out;
}

TEST(Damage, HugeTriangleClaimsOverANearlyEmptyConnectivityCostNoMemory) {
  if (!DYNAPACK_MEMORY_LIMITS_WORK) GTEST_SKIP() << "ASan reserves its shadow memory from the same limit";
  const std::vector<uint8_t> file = EightFrames();
  for (uint64_t per_byte : {12000u, 5000u, 100u}) {
    const uint64_t bytes = 2000, faces = bytes * per_byte;
    // Header varints as CONN has them, then zeros: the cheapest symbols.
    std::vector<uint8_t> conn;
    for (uint64_t v : {faces, faces / 2, faces - 1, uint64_t(0), bytes - 32}) {
      const std::vector<uint8_t> b = Varint(v);
      conn.insert(conn.end(), b.begin(), b.end());
    }
    conn.resize(bytes, 0);
    EXPECT_EQ(OpenWithMemoryBudget(WithConnectivity(file, uint32_t(faces), conn), 64u << 20), 0)
        << per_byte << " faces per byte";
  }
}

// One triangle and `points` vertices no face uses, scattered, over two
// frames: most of the file is vertices the connectivity does not vouch for.
std::vector<uint8_t> ScatteredPoints(uint32_t points, bool lossless) {
  Mesh mesh;
  mesh.num_vertices = points + 3;
  mesh.triangles = {0, 1, 2};
  std::vector<std::vector<double>> frames(2, std::vector<double>(3ull * mesh.num_vertices));
  uint32_t state = 12345;
  for (auto& frame : frames)
    for (double& x : frame) x = double((state = state * 1664525u + 1013904223u) >> 8) / double(1 << 24);
  EncoderOptions options;
  options.lossless = lossless;
  return testing::EncodeFrames(mesh, frames, options);
}

// The file with HEAD's vertex count raised to the most that frame 0's
// smallest position stream could be taken to hold (lossless files: all of
// frame 0, their points being in the attribute section).
std::vector<uint8_t> ClaimingVertices(const std::vector<uint8_t>& file, bool lossless) {
  uint64_t bytes = Frames(file)[0].size / 3;
  if (!lossless) {
    // index, time, flags, then the application's bytes, the stream count
    // and the three streams (FORMAT.md, FRAM).
    std::optional<fuzz::ChunkFile> chunks = fuzz::SplitChunks(file.data(), file.size());
    for (const fuzz::Chunk& c : chunks->chunks) {
      if (c.tag != format::kTagFrame) continue;
      const uint8_t* p = c.payload.data() + 13;
      p += 4 + (p[0] | p[1] << 8);
      ++p;
      for (int k = 0; k < 3; ++k) {
        const uint32_t size = uint32_t(p[0] | p[1] << 8 | p[2] << 16 | uint32_t(p[3]) << 24);
        bytes = std::min<uint64_t>(bytes, size);
        p += 4 + size;
      }
      break;
    }
  }
  const uint64_t most = (bytes + 9) * 5679 - 1;
  return Edited(file, format::kTagHeader, [&](std::vector<uint8_t>* head) {
    Store32(head->data(), uint32_t(std::min<uint64_t>(most, format::kMaxVertices)));
  });
}

TEST(Damage, VerticesNoFaceUsesAreShownByTheFirstFrameBeforeAnythingIsSized) {
  for (bool lossless : {false, true}) {
    const std::vector<uint8_t> file = ScatteredPoints(100000, lossless);
    // Genuine: more unused vertices than are taken on trust, all decoded.
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(file);
    ASSERT_TRUE(d.ok()) << d.status().message();
    std::vector<double> xyz(3ull * d.value()->info().num_vertices);
    EXPECT_TRUE(d.value()->DecodeFrame(1, xyz.data()).ok());
    // Claimed: refused within the memory a small file deserves.
    const std::vector<uint8_t> claiming = ClaimingVertices(file, lossless);
    Result<std::unique_ptr<Decoder>> refused = Decoder::OpenBuffer(claiming);
    EXPECT_FALSE(refused.ok());
    if (DYNAPACK_MEMORY_LIMITS_WORK) {
      EXPECT_EQ(OpenWithMemoryBudget(claiming, 64u << 20), 0) << (lossless ? "lossless" : "quantized");
    }
  }
}

// Lossless positions whose first frame the ratio rule codes (they grow
// geometrically over a grid), beside more unused vertices than are taken on
// trust: frame 0 shows them with the rule it was coded by.
TEST(Damage, UnusedVerticesAreShownThroughTheRatioRule) {
  constexpr uint32_t n = 24, unused = 100000;
  Mesh mesh;
  mesh.num_vertices = n * n + unused;
  for (uint32_t j = 0; j + 1 < n; ++j)
    for (uint32_t i = 0; i + 1 < n; ++i) {
      const uint32_t a = j * n + i;
      mesh.triangles.insert(mesh.triangles.end(), {a, a + 1, a + 1 + n, a, a + 1 + n, a + n});
    }
  std::vector<std::vector<double>> frames(2, std::vector<double>(3ull * mesh.num_vertices, 1.0));
  for (size_t f = 0; f < frames.size(); ++f)
    for (uint32_t v = 0; v < n * n; ++v) {
      const double x = v % n, y = v / n;
      frames[f][3 * v] = std::exp(0.3 * x + 0.1 * y), frames[f][3 * v + 1] = std::exp(0.05 * x + 0.2 * y);
      frames[f][3 * v + 2] = std::exp(0.1 * (x + y) + 0.05 * double(f));
    }
  EncoderOptions options;
  options.lossless = true;  // point_type left float32: the doubles pushed set it
  const std::vector<uint8_t> file = testing::EncodeFrames(mesh, frames, options);
  // The positions are coded by the type pushed, whatever the options said.
  options.point_type = PointType::kFloat64;
  EXPECT_TRUE(testing::EncodeFrames(mesh, frames, options) == file);
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(file);
  ASSERT_TRUE(d.ok()) << d.status().message();
  std::vector<double> xyz(3ull * mesh.num_vertices);
  for (uint32_t f = 0; f < 2; ++f) {
    ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
    EXPECT_EQ(xyz, frames[f]) << "frame " << f;
  }
}

}  // namespace
}  // namespace dynapack
