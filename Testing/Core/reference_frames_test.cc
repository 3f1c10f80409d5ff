// Frames predicted from an older frame than the one just before (the
// reference window): looped motion, seeking, keyframes and bad files.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <random>

#include "codec_helpers.h"
#include "crc32.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::EncodeFrames;
using testing::MaxError;

// A 12-frame cycle played three times. The replays are near repeats: a few
// vertices land elsewhere each time, so none is an exact copy.
std::vector<std::vector<double>> NearlyLooped(const testing::TestMesh& m) {
  const auto cycle = testing::Wobble(m.positions, 12, 4);
  std::vector<std::vector<double>> frames;
  for (int loop = 0; loop < 3; ++loop)
    for (const auto& frame : cycle) {
      frames.push_back(frame);
      for (size_t v = size_t(loop) * 5; v < m.mesh.num_vertices; v += 23)
        frames.back()[3 * v] += 0.01 * (loop + 1);
    }
  return frames;
}

std::vector<std::vector<int32_t>> DecodeInOrder(const std::vector<uint8_t>& bytes, uint32_t vertices,
                                                uint64_t* decodes) {
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
  EXPECT_TRUE(d.ok());
  std::vector<std::vector<int32_t>> frames;
  if (!d.ok()) return frames;
  for (uint32_t f = 0; f < d.value()->info().num_frames; ++f) {
    frames.emplace_back(3 * vertices);
    EXPECT_TRUE(d.value()->DecodeFrameQuantized(f, frames.back().data()).ok()) << f;
  }
  *decodes = d.value()->frames_decoded();
  return frames;
}

TEST(ReferenceFrames, LoopedMotionIsCodedFromTheLastCycle) {
  const testing::TestMesh m = testing::SphereLike(6);
  const auto frames = NearlyLooped(m);
  EncoderOptions options;
  options.predictor = Predictor::kElp;
  const std::vector<uint8_t> paper = EncodeFrames(m.mesh, frames, options);
  options.reference_window = 16;
  const std::vector<uint8_t> windowed = EncodeFrames(m.mesh, frames, options);
  // Two of the three loops cost next to nothing.
  EXPECT_LT(double(windowed.size()), 0.6 * double(paper.size()));

  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(windowed);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()->info().reference_window, 16u);
  EXPECT_EQ(d.value()->info().version_major, 2);
  std::vector<double> out(3 * m.mesh.num_vertices);
  for (uint32_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok()) << f;
    EXPECT_LE(MaxError(out, frames[f]), d.value()->info().max_error * (1 + 1e-9)) << "frame " << f;
  }
  // Reading in order decodes each frame once: the references are held.
  EXPECT_EQ(d.value()->frames_decoded(), frames.size());

  // The same integers as the paper's scheme: only the coding differs.
  uint64_t decodes = 0;
  EXPECT_EQ(DecodeInOrder(windowed, m.mesh.num_vertices, &decodes),
            DecodeInOrder(paper, m.mesh.num_vertices, &decodes));
}

TEST(ReferenceFrames, AnySeekOrderGivesTheSameFramesAndKeyframesBoundIt) {
  const testing::TestMesh m = testing::SphereLike(4);
  const auto frames = NearlyLooped(m);
  for (uint32_t keyframes : {0u, 10u}) {
    for (uint32_t window : {5u, 16u}) {
      EncoderOptions options;
      options.keyframe_interval = keyframes;
      options.reference_window = window;
      const std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
      uint64_t decodes = 0;
      const auto expected = DecodeInOrder(bytes, m.mesh.num_vertices, &decodes);
      EXPECT_EQ(decodes, frames.size());
      Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
      ASSERT_TRUE(d.ok());
      std::vector<uint32_t> order(frames.size());
      for (uint32_t f = 0; f < order.size(); ++f) order[f] = f;
      std::shuffle(order.begin(), order.end(), std::mt19937(window + keyframes));
      std::vector<int32_t> q(3 * m.mesh.num_vertices);
      for (uint32_t f : order) {
        const uint64_t before = d.value()->frames_decoded();
        ASSERT_TRUE(d.value()->DecodeFrameQuantized(f, q.data()).ok());
        EXPECT_EQ(q, expected[f]) << "frame " << f << ", window " << window;
        // References never reach across a keyframe, so a jump still decodes
        // at most a keyframe interval.
        if (keyframes) { EXPECT_LE(d.value()->frames_decoded() - before, keyframes); }
      }
    }
  }
}

TEST(ReferenceFrames, ExactRepeatsOutOfReachStayCopies) {
  const testing::TestMesh m = testing::SphereLike(4);
  const auto cycle = testing::Wobble(m.positions, 12, 4);
  std::vector<std::vector<double>> frames;
  for (int loop = 0; loop < 3; ++loop) frames.insert(frames.end(), cycle.begin(), cycle.end());
  EncoderOptions options;
  options.reference_window = 4;  // shorter than the cycle
  const std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok());
  std::vector<double> out(3 * m.mesh.num_vertices);
  for (int pass = 0; pass < 2; ++pass)
    for (uint32_t f = 0; f < frames.size(); ++f) {
      const uint32_t g = pass ? uint32_t(frames.size()) - 1 - f : f;  // then backwards
      ASSERT_TRUE(d.value()->DecodeFrame(g, out.data()).ok()) << g;
      EXPECT_LE(MaxError(out, frames[g]), d.value()->info().max_error * (1 + 1e-9)) << "frame " << g;
    }
  // Copies make the replays nearly free even so.
  options.reference_window = 1;
  EXPECT_LT(double(bytes.size()), 1.1 * double(EncodeFrames(m.mesh, frames, options).size()));
}

TEST(ReferenceFrames, WindowOneIsTheDefaultAndBadWindowsAreRefused) {
  const testing::TestMesh m = testing::SphereLike(3);
  const auto frames = testing::Wobble(m.positions, 6, 2);
  EncoderOptions options;
  EXPECT_EQ(options.reference_window, 1u);
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(EncodeFrames(m.mesh, frames, options));
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()->info().reference_window, 1u);
  // The space predictor uses no earlier frame: its files hold two frames
  // whatever window was asked for.
  options.predictor = Predictor::kSpace;
  options.reference_window = 16;
  Result<std::unique_ptr<Decoder>> space = Decoder::OpenBuffer(EncodeFrames(m.mesh, frames, options));
  ASSERT_TRUE(space.ok());
  EXPECT_EQ(space.value()->info().reference_window, 1u);
  options.predictor = Predictor::kElp;
  for (uint32_t bad : {0u, 256u}) {
    options.reference_window = bad;
    MemorySink sink;
    Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, options);
    ASSERT_FALSE(e.ok()) << bad;
    EXPECT_NE(e.status().message().find("reference window"), std::string::npos);
  }
}

// HEAD's reference window rewritten with a valid CRC: frames that reach
// further back than the header allows, or a window of 0, are errors.
TEST(ReferenceFrames, AWindowTheFramesDoNotKeepIsAnError) {
  const testing::TestMesh m = testing::SphereLike(4);
  EncoderOptions options;
  options.reference_window = 16;
  const std::vector<uint8_t> bytes = EncodeFrames(m.mesh, NearlyLooped(m), options);
  // HEAD's payload follows the 16-byte preamble and an 8-byte chunk header;
  // the window is its field at byte 56.
  const size_t head = 16, payload = head + 8, window_at = payload + 56;
  uint32_t length = 0;
  std::memcpy(&length, &bytes[head + 4], 4);
  ASSERT_EQ(length, 60u);
  for (uint32_t claim : {0u, 2u, 300u}) {
    std::vector<uint8_t> bad = bytes;
    std::memcpy(&bad[window_at], &claim, 4);
    const uint32_t crc = Crc32(&bad[head], 8 + length);
    std::memcpy(&bad[payload + length], &crc, 4);
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bad);
    if (!d.ok()) {
      EXPECT_NE(claim, 2u);
      continue;
    }
    EXPECT_EQ(claim, 2u);
    std::vector<float> out(3 * m.mesh.num_vertices);
    Status s;
    for (uint32_t f = 0; f < d.value()->info().num_frames && s.ok(); ++f)
      s = d.value()->DecodeFrame(f, out.data());
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("out of reach"), std::string::npos) << s.message();
  }
}

}  // namespace
}  // namespace dynapack
