// Format 2.14's kinematic rule (kFeatureKinematicRule): predictor 7 reading
// its source in the frame being coded too, v ~ v' + W u' + W_now u. The fit
// and the numbers, and positions predicted by the velocity a solver wrote
// at both ends of each frame interval: on the shared stream (a small mesh)
// and on streams of their own decoded in a second round of parts (a large
// one, on threads), with the velocity given out or not.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "array_chunks.h"
#include "attribute_codec.h"
#include "chunk_file.h"
#include "codec_helpers.h"
#include "container.h"
#include "format.h"
#include "velocity_rule.h"

namespace dynapack {
namespace {

TEST(KinematicRule, FitRecoversBothWeights) {
  std::vector<int64_t> cur, prev;
  std::vector<double> before, now;
  for (int i = 0; i < 200; ++i) {
    const double b = std::sin(0.3 * i) * 40, n = std::cos(0.7 * i) * 30;
    before.push_back(b);
    now.push_back(n);
    prev.push_back(1000 + i);
    cur.push_back(prev.back() + int64_t(std::llround(0.25 * b + 0.75 * n)));
  }
  double w = 0, w_now = 0;
  ASSERT_TRUE(FitKinematicWeights(FloatBits::kNone, cur.data(), prev.data(), before.data(), now.data(), cur.size(),
                                  &w, &w_now));
  EXPECT_NEAR(w, 0.25, 0.01);
  EXPECT_NEAR(w_now, 0.75, 0.01);
  // The same source at both ends is no system of two.
  EXPECT_FALSE(FitKinematicWeights(FloatBits::kNone, cur.data(), prev.data(), before.data(), before.data(),
                                   cur.size(), &w, &w_now));
}

TEST(KinematicRule, ProductsThatAreNotPlainAreZero) {
  const double nan = std::numeric_limits<double>::quiet_NaN(), denormal = std::numeric_limits<double>::denorm_min();
  const double before[] = {2, nan, denormal, 1e300, 3};
  const double now[] = {4, 1, 1, 1, -0.0};
  double numbers[5];
  KinematicNumbers(before, now, 0.5, 0.25, 5, numbers);
  EXPECT_EQ(numbers[0], 2.0);   // 1 + 1
  EXPECT_EQ(numbers[1], 0.25);  // NaN's product is 0
  EXPECT_EQ(numbers[2], 0.25);  // so is a denormal's
  EXPECT_EQ(numbers[3], 0.5e300 + 0.25);
  EXPECT_EQ(numbers[4], 1.5);
}

// A sheet whose points move by the mean of their velocity at the two ends
// of each interval (the trapezoid rule), which the rule of 2.8, reading the
// velocity at the start only, leaves a step's error.
struct Sheet {
  int nx, ny;
  std::vector<std::vector<float>> xyz, velocity;
};

Sheet TrapezoidSheet(int nx, int ny, int frames) {
  Sheet s{nx, ny, {}, {}};
  const double dt = 0.1;
  std::vector<double> x(3 * size_t(nx) * ny), v(x.size());
  for (int p = 0; p < nx * ny; ++p) {
    x[3 * p] = p % nx;
    x[3 * p + 1] = p / nx;
  }
  auto velocity_at = [&](int f) {
    for (int p = 0; p < nx * ny; ++p)
      for (int k = 0; k < 3; ++k) v[3 * p + k] = std::sin(0.9 * f * dt + 0.37 * p * (k + 1)) * (k + 1);
  };
  velocity_at(0);
  for (int f = 0; f < frames; ++f) {
    if (f > 0) {
      const std::vector<double> start = v;
      velocity_at(f);
      for (size_t i = 0; i < x.size(); ++i) x[i] += dt * 0.5 * (start[i] + v[i]);
    }
    s.xyz.emplace_back(x.begin(), x.end());
    s.velocity.emplace_back(v.begin(), v.end());
  }
  return s;
}

std::vector<uint8_t> Encode(const Sheet& s) {
  AttributeSpec velocity = testing::SpecOf("velocity", Association::kPoint, ValueType::kFloat32, 3);
  velocity.tolerance = {Tolerance::Mode::kAbsolute, 1e-4};
  EncoderOptions options;
  options.predictor = Predictor::kAuto;
  options.bits = 12;
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, testing::QuadGrid(s.nx, s.ny), {velocity}, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  const uint32_t n = uint32_t(s.nx * s.ny);
  for (size_t f = 0; f < s.xyz.size(); ++f) {
    FrameAttributes a;
    a.values = {{s.velocity[f].data(), n}};
    EXPECT_TRUE(encoder.value()->PushFrame(s.xyz[f].data(), 0.1 * double(f), a).ok());
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

// The frames whose positions (attribute 0) the kinematic rule predicts,
// from the velocity (attribute 1); `refused`: the sections the parser
// refuses with `features`.
int KinematicFrames(const std::vector<uint8_t>& file, uint32_t features, int* refused) {
  *refused = 0;
  const std::optional<fuzz::ChunkFile> chunks = fuzz::SplitChunks(file.data(), file.size());
  EXPECT_TRUE(chunks.has_value());
  int count = 0;
  for (size_t k = 0; chunks && k < chunks->chunks.size(); ++k) {
    const fuzz::Chunk& c = chunks->chunks[k];
    if (c.tag != format::kTagFrame) continue;
    Result<FrameChunk> f = FrameChunk::Parse(c.payload, true, true);
    EXPECT_TRUE(f.ok());
    if (!f.ok()) continue;
    Result<AttributeSection> s = ParseAttributeSection(f.value().attributes, f.value().index, features);
    if (!s.ok()) ++*refused;
    if (!s.ok() || s.value().coded.size() != 2) continue;
    const CodedAttribute& points = s.value().coded[0];
    if (points.storage != AttributeStorage::kSameAsReference && points.now) {
      EXPECT_EQ(points.source, 1u);
      EXPECT_EQ(points.predictor, uint8_t(ValuePredictor::kVelocity));
      ++count;
    }
  }
  return count;
}

void ExpectKinematicPositions(int nx, int ny) {
  const Sheet s = TrapezoidSheet(nx, ny, 8);
  const std::vector<uint8_t> file = Encode(s);
  auto one = Decoder::OpenBuffer(file, DecoderOptions{1, false});
  auto threads = Decoder::OpenBuffer(file, DecoderOptions{2, false});
  auto points_only = Decoder::OpenBuffer(file);
  ASSERT_TRUE(one.ok() && threads.ok() && points_only.ok()) << one.status().message();
  EXPECT_EQ(one.value()->info().version_minor, format::kVersionMinorKinematicRule);
  const uint32_t features = format::kFeatureRateCaps | format::kFeatureCompactFrames | format::kFeatureTrendRule |
                            format::kFeatureValueTables | format::kFeatureLeanFrames |
                            format::kFeatureVelocityRule | format::kFeatureKinematicRule;
  int refused = 0;
  const int kinematic = KinematicFrames(file, features, &refused);
  EXPECT_GE(kinematic, 5);  // of the 7 after the keyframe
  EXPECT_EQ(refused, 0);
  // A file of 2.13 has no head bit 7: the parser refuses those frames there.
  EXPECT_EQ(KinematicFrames(file, features & ~format::kFeatureKinematicRule, &refused), 0);
  EXPECT_EQ(refused, kinematic);
  points_only.value()->SetAttributeEnabled(0, false);
  const double bound = one.value()->info().max_error;
  for (uint32_t f : {0u, 7u, 2u, 3u, 7u}) {  // seeks back and on
    SCOPED_TRACE(f);
    std::vector<float> a(s.xyz[f].size()), b(a.size()), c(a.size()), v(a.size()), w(a.size());
    ASSERT_TRUE(one.value()->DecodeFrame(f, a.data()).ok());
    ASSERT_TRUE(threads.value()->DecodeFrame(f, b.data()).ok());
    Status st = points_only.value()->DecodeFrame(f, c.data());
    ASSERT_TRUE(st.ok()) << st.message();
    ASSERT_TRUE(one.value()->DecodeAttribute(f, 0, v.data()).ok());
    ASSERT_TRUE(threads.value()->DecodeAttribute(f, 0, w.data()).ok());
    EXPECT_EQ(a, b);
    EXPECT_EQ(a, c);
    EXPECT_EQ(v, w);
    for (size_t i = 0; i < a.size(); ++i) {
      // (The decoded float32 rounds within half its spacing.)
      ASSERT_LE(std::fabs(double(a[i]) - s.xyz[f][i]), bound * (1 + 1e-6) + std::fabs(s.xyz[f][i]) * 0x1p-24) << i;
      ASSERT_LE(std::fabs(double(v[i]) - s.velocity[f][i]), 1e-4 * (1 + 1e-6)) << i;
    }
  }
}

// 120 points: positions and velocity on the frame's shared stream, the
// positions after the velocity.
TEST(KinematicRule, PositionsOnTheSharedStreamReadTheirVelocity) { ExpectKinematicPositions(12, 10); }

// 5,600 points: each on streams of its own, a frame of 33,600 values
// decoded on threads, the positions in the second round.
TEST(KinematicRule, PositionsOnTheirOwnStreamsReadTheirVelocity) { ExpectKinematicPositions(80, 70); }

}  // namespace
}  // namespace dynapack
