#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <random>

#include "bench_common.h"
#include "codec_helpers.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::EncodeFrames;
using testing::MaxError;

const Predictor kAllPredictors[] = {Predictor::kSpace, Predictor::kTime, Predictor::kElp,
                                    Predictor::kReplica};

TEST(Codec, SyntheticAnimationsRoundTripWithinHalfAStep) {
  for (const testing::TestMesh& m : testing::AllTestMeshes()) {
    const auto frames = testing::Wobble(m.positions, 9, 3);
    for (Predictor p : kAllPredictors) {
      for (uint32_t keyframes : {0u, 4u}) {
        EncoderOptions options;
        options.predictor = p;
        options.bits = 14;
        options.keyframe_interval = keyframes;
        std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
        Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
        ASSERT_TRUE(d.ok()) << m.name << ": " << d.status().message();
        const FileInfo& info = d.value()->info();
        EXPECT_EQ(info.num_frames, frames.size());
        EXPECT_EQ(d.value()->triangles(), m.mesh.triangles) << m.name;
        std::vector<double> out(3 * m.mesh.num_vertices);
        for (uint32_t f = 0; f < frames.size(); ++f) {
          ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok());
          EXPECT_LE(MaxError(out, frames[f]), info.max_error * (1 + 1e-9))
              << m.name << " " << PredictorName(p) << " frame " << f;
          EXPECT_DOUBLE_EQ(d.value()->times()[f], 0.5 * f);
        }
      }
    }
  }
}

// At 30 bits, vertices thrown from one end of the box to the other and
// back: predictions and residuals leave the int32 range, which the
// modulo-2^32 residuals must carry exactly.
TEST(Codec, ExtremeJumpsAt30BitsRoundTrip) {
  const testing::TestMesh m = testing::SphereLike(4);
  std::mt19937 rng(23);
  std::vector<std::vector<double>> frames(6, m.positions);
  for (size_t f = 0; f < frames.size(); ++f)
    for (double& x : frames[f]) x = (rng() % 2) ? 100.0 : -100.0;
  for (Predictor p : kAllPredictors) {
    EncoderOptions options;
    options.predictor = p;
    options.bits = 30;
    std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
    ASSERT_TRUE(d.ok()) << d.status().message();
    std::vector<double> out(3 * m.mesh.num_vertices);
    for (uint32_t f = 0; f < frames.size(); ++f) {
      ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok()) << PredictorName(p) << " " << f;
      EXPECT_LE(MaxError(out, frames[f]), d.value()->info().max_error * (1 + 1e-9))
          << PredictorName(p) << " frame " << f;
    }
  }
}

TEST(Codec, SameInputGivesSameBytes) {
  const testing::TestMesh m = testing::ManyComponents();
  const auto frames = testing::Wobble(m.positions, 6, 11);
  EncoderOptions options;
  options.predictor = Predictor::kReplica;
  EXPECT_EQ(EncodeFrames(m.mesh, frames, options), EncodeFrames(m.mesh, frames, options));
}

TEST(Codec, AbsoluteStepBoundsTheError) {
  const testing::TestMesh m = testing::Torus(12, 8);
  const auto frames = testing::RigidScale(m.positions, 10);
  EncoderOptions options;
  options.step = 2 * 0.001;
  std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok());
  EXPECT_DOUBLE_EQ(d.value()->info().max_error, 0.001);
  EXPECT_EQ(d.value()->info().bits, 0);
  std::vector<double> out(3 * m.mesh.num_vertices);
  for (uint32_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok());
    EXPECT_LE(MaxError(out, frames[f]), 0.001 * (1 + 1e-9));
  }
}

TEST(Codec, SeekOrderDoesNotChangeTheFrames) {
  const testing::TestMesh m = testing::SphereLike(4);
  const auto frames = testing::Wobble(m.positions, 40, 5);
  EncoderOptions options;
  options.keyframe_interval = 8;
  std::vector<uint8_t> bytes = EncodeFrames(m.mesh, frames, options);
  Result<std::unique_ptr<Decoder>> in_order = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(in_order.ok());
  std::vector<std::vector<int32_t>> expected(frames.size(), std::vector<int32_t>(3 * m.mesh.num_vertices));
  for (uint32_t f = 0; f < frames.size(); ++f)
    ASSERT_TRUE(in_order.value()->DecodeFrameQuantized(f, expected[f].data()).ok());
  // In order, each frame is decoded once.
  EXPECT_EQ(in_order.value()->frames_decoded(), frames.size());
  for (uint32_t f = 0; f < frames.size(); ++f) EXPECT_EQ(in_order.value()->DecodeStart(f), f - f % 8);

  std::vector<uint32_t> order(frames.size());
  for (uint32_t f = 0; f < order.size(); ++f) order[f] = f;
  std::shuffle(order.begin(), order.end(), std::mt19937(3));
  Result<std::unique_ptr<Decoder>> shuffled = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(shuffled.ok());
  std::vector<int32_t> q(3 * m.mesh.num_vertices);
  for (uint32_t f : order) {
    const uint64_t before = shuffled.value()->frames_decoded();
    ASSERT_TRUE(shuffled.value()->DecodeFrameQuantized(f, q.data()).ok());
    EXPECT_EQ(q, expected[f]) << "frame " << f;
    // A jump decodes at most a keyframe interval.
    EXPECT_LE(shuffled.value()->frames_decoded() - before, 8u);
  }
}

TEST(Codec, ExactRepeatsAreStoredAsCopiesAndDecodeInAnyOrder) {
  const testing::TestMesh m = testing::SphereLike(5);
  // A 12-frame cycle played three times, then a new frame: a looped clip.
  const auto cycle = testing::Wobble(m.positions, 12, 4);
  std::vector<std::vector<double>> frames;
  for (int loop = 0; loop < 3; ++loop) frames.insert(frames.end(), cycle.begin(), cycle.end());
  frames.push_back(testing::Wobble(m.positions, 13, 4).back());
  for (uint32_t keyframes : {0u, 5u}) {
    EncoderOptions options;
    options.keyframe_interval = keyframes;
    const std::vector<uint8_t> looped = EncodeFrames(m.mesh, frames, options);
    const std::vector<uint8_t> once =
        EncodeFrames(m.mesh, std::vector<std::vector<double>>(frames.begin(), frames.begin() + 12), options);
    // Without keyframes the replays cost some 40 bytes a frame (the new last
    // frame starts with fresh models). With keyframes, replays are coded
    // where a copy would cost a player reading in order more than two
    // decodes, so only the decoding is checked.
    if (!keyframes) {
      EXPECT_LT(looped.size(), once.size() * 1.4);
    }
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(looped);
    ASSERT_TRUE(d.ok());
    std::vector<double> out(3 * m.mesh.num_vertices);
    {
      // Playing the loop in order decodes each source again once, no more.
      Result<std::unique_ptr<Decoder>> player = Decoder::OpenBuffer(looped);
      ASSERT_TRUE(player.ok());
      for (uint32_t f = 0; f < frames.size(); ++f) ASSERT_TRUE(player.value()->DecodeFrame(f, out.data()).ok());
      EXPECT_LE(player.value()->frames_decoded(), 2 * frames.size());
    }
    // Reading in order from where the decoder says decoding a frame starts
    // costs what one jump to the frame does; within a run of coded frames,
    // from one frame earlier costs more (a copy is its own start).
    auto in_order_cost = [&](uint32_t from, uint32_t to) {
      Result<std::unique_ptr<Decoder>> reader = Decoder::OpenBuffer(looped);
      for (uint32_t g = from; g <= to; ++g) EXPECT_TRUE(reader.value()->DecodeFrame(g, out.data()).ok());
      return reader.value()->frames_decoded();
    };
    for (uint32_t f = 0; f < frames.size(); ++f) {
      const uint32_t start = d.value()->DecodeStart(f);
      ASSERT_LE(start, f);
      const uint64_t jump = in_order_cost(f, f);
      EXPECT_EQ(in_order_cost(start, f), jump) << "frame " << f << " from " << start;
      EXPECT_LE(MaxError(out, frames[f]), d.value()->info().max_error * (1 + 1e-9)) << "frame " << f;
      if (start > 0 && start < f) {
        EXPECT_GT(in_order_cost(start - 1, f), jump) << "frame " << f << " from " << start - 1;
      }
    }
    std::vector<uint32_t> order(frames.size());
    for (uint32_t f = 0; f < order.size(); ++f) order[f] = f;
    std::shuffle(order.begin(), order.end(), std::mt19937(keyframes + 1));
    for (int pass = 0; pass < 2; ++pass) {
      for (uint32_t f : order) {
        ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok()) << f;
        EXPECT_LE(MaxError(out, frames[f]), d.value()->info().max_error * (1 + 1e-9)) << "frame " << f;
      }
      std::sort(order.begin(), order.end());  // then in order
    }
  }
}

TEST(Codec, OpeningReadsMetadataWithoutDecodingFrames) {
  const testing::TestMesh m = testing::Grid(6, 6);
  std::vector<uint8_t> bytes = EncodeFrames(m.mesh, testing::Translate(m.positions, 20), {});
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()->frames_decoded(), 0u);
  EXPECT_EQ(d.value()->info().num_frames, 20u);
  EXPECT_TRUE(d.value()->info().complete);
  EXPECT_EQ(d.value()->times().size(), 20u);
}

TEST(Codec, FloatInputAndOutput) {
  const testing::TestMesh m = testing::Torus(10, 6);
  const auto frames = testing::Wobble(m.positions, 5, 1);
  MemorySink sink;
  EncoderOptions options;
  options.bits = 16;
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, options);
  ASSERT_TRUE(e.ok());
  std::vector<std::vector<float>> as_float;
  for (const auto& f : frames) as_float.emplace_back(f.begin(), f.end());
  for (size_t f = 0; f < frames.size(); ++f) ASSERT_TRUE(e.value()->PushFrame(as_float[f].data(), f).ok());
  ASSERT_TRUE(e.value()->Finish().ok());
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(sink.TakeBytes());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()->info().point_type, PointType::kFloat32);
  std::vector<float> out(3 * m.mesh.num_vertices);
  for (uint32_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok());
    for (size_t i = 0; i < out.size(); ++i)
      EXPECT_LE(std::fabs(double(out[i]) - double(as_float[f][i])),
                d.value()->info().max_error + 1e-6);
  }
}

TEST(Codec, BadInputIsRefusedWithAMessage) {
  const testing::TestMesh m = testing::Grid(2, 2);
  MemorySink sink;
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, {});
  ASSERT_TRUE(e.ok());
  std::vector<double> frame = m.positions;
  ASSERT_TRUE(e.value()->PushFrame(frame.data(), 1.0).ok());
  Status s = e.value()->PushFrame(frame.data(), 1.0);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("does not increase"), std::string::npos);
  frame[4] = std::nan("");
  s = e.value()->PushFrame(frame.data(), 2.0);
  EXPECT_FALSE(s.ok());
  EXPECT_NE(s.message().find("frame 1, vertex 1"), std::string::npos) << s.message();
  // The refused frames left the stream valid.
  frame[4] = 0.5;
  ASSERT_TRUE(e.value()->PushFrame(frame.data(), 2.0).ok());
  ASSERT_TRUE(e.value()->Finish().ok());
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(sink.TakeBytes());
  ASSERT_TRUE(d.ok());
  EXPECT_EQ(d.value()->info().num_frames, 2u);
  std::vector<double> out(frame.size());
  EXPECT_TRUE(d.value()->DecodeFrame(1, out.data()).ok());
  EXPECT_EQ(d.value()->DecodeFrame(2, out.data()).code(), StatusCode::kOutOfRange);
}

// The first frame pushed to a fresh encoder with `options`.
Status PushFirstFrame(const testing::TestMesh& m, const std::vector<double>& frame,
                      const EncoderOptions& options) {
  MemorySink sink;
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, options);
  if (!e.ok()) return e.status();
  return e.value()->PushFrame(frame.data(), 0.0);
}

TEST(Codec, AStepBeyondTheQuantizationRangeNamesTheStepThatWouldDo) {
  const testing::TestMesh m = testing::Grid(2, 2);
  std::vector<double> huge = m.positions;
  huge[3] = 1e30;
  // A unit grid with a step of 2e-12, and 1e+30 with a step of 0.002.
  for (const auto& [frame, step] : {std::make_pair(m.positions, 2e-12), std::make_pair(huge, 0.002)}) {
    EncoderOptions options;
    options.step = step;
    const Status s = PushFirstFrame(m, frame, options);
    ASSERT_FALSE(s.ok());
    EXPECT_NE(s.message().find("quantization range of 2^30 steps"), std::string::npos) << s.message();
    EXPECT_EQ(s.message().find("000000"), std::string::npos) << "a number in thirty digits: " << s.message();
    if (frame[3] == 1e30) {
      EXPECT_NE(s.message().find("coordinate 1e+30"), std::string::npos) << s.message();
    }
    // The step it names works, as printed.
    const std::string named = "a step of at least ";
    const size_t at = s.message().find(named);
    ASSERT_NE(at, std::string::npos) << s.message();
    options.step = std::stod(s.message().substr(at + named.size()));
    EXPECT_TRUE(PushFirstFrame(m, frame, options).ok()) << "step " << options.step;
  }
}

TEST(Codec, NonFiniteCoordinatesAreNamedByFrameAndVertexFromZero) {
  const testing::TestMesh m = testing::Grid(2, 2);
  std::vector<double> frame = m.positions;
  frame[0] = std::nan("");
  // Bits over the first frame's box, or a step: the same words.
  EncoderOptions by_step;
  by_step.step = 0.01;
  for (const EncoderOptions& options : {EncoderOptions{}, by_step}) {
    const Status s = PushFirstFrame(m, frame, options);
    EXPECT_NE(s.message().find("frame 0, vertex 0: coordinate nan is not finite"), std::string::npos)
        << s.message();
  }
  // Lossless float32 points: a later frame's value float32 cannot hold.
  EncoderOptions lossless;
  lossless.lossless = true;
  lossless.point_type = PointType::kFloat32;
  MemorySink sink;
  Result<std::unique_ptr<Encoder>> e = Encoder::Open(&sink, m.mesh, lossless);
  ASSERT_TRUE(e.ok());
  const std::vector<float> first(m.positions.begin(), m.positions.end());
  ASSERT_TRUE(e.value()->PushFrame(first.data(), 0.0).ok());
  std::vector<double> second(first.begin(), first.end());
  second[3 * 2 + 1] = 0.1;
  const Status s = e.value()->PushFrame(second.data(), 1.0);
  EXPECT_NE(s.message().find("frame 1, vertex 2: coordinate 0.1 is not a float32 value"), std::string::npos)
      << s.message();
}

TEST(Codec, ChickenRoundTripsWithinHalfAStep) {
  const std::string archive = std::string(DYNAPACK_SHARED_DATA_DIR) + "/chicken-crossing-obj.tar.xz";
  if (!std::filesystem::exists(archive)) GTEST_SKIP() << "no " << archive;
  Result<io::Animation> a = bench::LoadAnimation({archive});
  ASSERT_TRUE(a.ok()) << a.status().message();
  const io::Animation& anim = a.value();
  ASSERT_EQ(anim.frames.size(), 400u);
  for (Predictor p : {Predictor::kElp, Predictor::kReplica}) {
    EncoderOptions options;
    options.predictor = p;
    options.bits = 12;
    options.bounds = bench::SequenceBounds(anim);
    Result<std::vector<uint8_t>> bytes = bench::EncodeInMemory(anim, options);
    ASSERT_TRUE(bytes.ok());
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(bytes.take());
    ASSERT_TRUE(d.ok());
    EXPECT_EQ(d.value()->triangles(), anim.triangles);
    EXPECT_EQ(d.value()->info().num_components, 41u);
    std::vector<double> out(3 * anim.num_vertices);
    double worst = 0;
    for (uint32_t f = 0; f < anim.frames.size(); ++f) {
      ASSERT_TRUE(d.value()->DecodeFrame(f, out.data()).ok());
      worst = std::max(worst, MaxError(out, anim.frames[f]));
    }
    EXPECT_LE(worst, d.value()->info().max_error * (1 + 1e-9));
    EXPECT_GT(worst, 0.4 * d.value()->info().max_error);  // the bound is tight
  }
}

}  // namespace
}  // namespace dynapack
