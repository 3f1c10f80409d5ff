// Format 2.8's velocity rule (kFeatureVelocityRule, Core/src/velocity_rule.h):
// auto positions predicted from the reference frame plus a fitted weight
// times a velocity array's values there. The offsets' rounding and guards,
// the weight's fit, a file where the rule must win (points that swing with
// their own phases, so that neighbours tell little of a point's motion and
// its velocity much), decoding with the velocity not enabled, and a golden
// file that the Python reference decoder reads too.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <cstdlib>
#include <fstream>
#include <iterator>
#include <limits>

#include "codec_helpers.h"
#include "format.h"
#include "velocity_rule.h"

namespace dynapack {
namespace {

using testing::Code32;

TEST(VelocityRule, StepOffsetsRoundHalfUpAndSkipWhatIsNotFinite) {
  const double inf = std::numeric_limits<double>::infinity();
  const std::vector<double> u = {1.0, 1.25, -1.25, 0.75, std::nan(""), inf, 1e300, -2.0};
  const std::vector<int64_t> prev(u.size(), 7);  // offsets on steps do not read them
  std::vector<int64_t> offsets(u.size());
  VelocityOffsets(FloatBits::kNone, prev.data(), u.data(), 2.0, u.size(), offsets.data());
  EXPECT_EQ(offsets, (std::vector<int64_t>{2, 3, -2, 2, 0, 0, 0, -4}));
}

TEST(VelocityRule, FloatOffsetsAddOnTheFloats) {
  const float denormal = std::numeric_limits<float>::denorm_min();
  const std::vector<float> before = {1.5f, -2.0f, 0.0f, 3.0f, denormal, 2e38f, 1.0f};
  const std::vector<double> u = {0.25, 0.5, -1.0, std::nan(""), 1.0, 1e38, 1e-320};
  std::vector<int64_t> prev, offsets(u.size());
  for (float f : before) prev.push_back(Code32(f));
  VelocityOffsets(FloatBits::k32, prev.data(), u.data(), 2.0, u.size(), offsets.data());
  EXPECT_EQ(prev[0] + offsets[0], Code32(2.0f));
  EXPECT_EQ(prev[1] + offsets[1], Code32(-1.0f));
  EXPECT_EQ(prev[2] + offsets[2], Code32(-2.0f));  // from zero
  EXPECT_EQ(offsets[3], 0);  // a NaN velocity
  EXPECT_EQ(offsets[4], 0);  // from a denormal
  EXPECT_EQ(offsets[5], 0);  // past the largest float32
  EXPECT_EQ(offsets[6], 0);  // a denormal step
}

TEST(VelocityRule, FitRecoversTheWeight) {
  const std::vector<double> u = {1, -2, 3.5, 0, std::nan(""), 10};
  std::vector<int64_t> prev = {5, 5, 5, 5, 5, 5}, cur(6);
  for (size_t i = 0; i < u.size(); ++i) cur[i] = prev[i] + (std::isfinite(u[i]) ? int64_t(4 * u[i]) : 99);
  EXPECT_DOUBLE_EQ(FitVelocityWeight(FloatBits::kNone, cur.data(), prev.data(), u.data(), u.size()), 4.0);
  const std::vector<double> zeros(6, 0.0);
  EXPECT_EQ(FitVelocityWeight(FloatBits::kNone, cur.data(), prev.data(), zeros.data(), 6), 0.0);
  // On floats: the change of the values, not of their bits.
  std::vector<int64_t> prev32, cur32;
  for (size_t i = 0; i < 4; ++i) {
    prev32.push_back(Code32(10.0f));
    cur32.push_back(Code32(float(10.0 + 0.5 * u[i])));
  }
  EXPECT_DOUBLE_EQ(FitVelocityWeight(FloatBits::k32, cur32.data(), prev32.data(), u.data(), 4), 0.5);
}

TEST(VelocityRule, NumbersAreWhatTheDecoderGivesBack) {
  ValueMapping quantized;
  quantized.type = ValueType::kFloat32;
  quantized.step = 0.1;
  const int64_t q[] = {3, -7};
  double numbers[2];
  NumbersOf(quantized, false, q, 2, numbers);
  EXPECT_EQ(numbers[0], double(float(3 * 0.1)));
  EXPECT_EQ(numbers[1], double(float(-7 * 0.1)));
  ValueMapping exact;
  exact.type = ValueType::kFloat32;
  const int64_t bits[] = {OrderedFromFloat32Bits(0x3fc00000u), OrderedFromFloat32Bits(0xc0200000u)};  // 1.5, -2.5
  NumbersOf(exact, true, bits, 2, numbers);
  EXPECT_EQ(numbers[0], 1.5);
  EXPECT_EQ(numbers[1], -2.5);
}

// An nx x ny sheet of triangles whose points swing on their own phases,
// with their exact velocities (float32).
struct Sheet {
  Mesh mesh;
  std::vector<std::vector<float>> xyz, velocity;
};

Sheet SwingingSheet(int nx, int ny, int frames, double dt) {
  Sheet s;
  s.mesh.num_vertices = uint32_t(nx * ny);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const uint32_t a = uint32_t(j * nx + i);
      s.mesh.triangles.insert(s.mesh.triangles.end(), {a, a + 1, a + 1 + uint32_t(nx), a, a + 1 + uint32_t(nx),
                                                       a + uint32_t(nx)});
    }
  const double w = 2.0;
  for (int f = 0; f < frames; ++f) {
    const double t = f * dt;
    std::vector<float> xyz, v;
    for (int p = 0; p < nx * ny; ++p) {
      const double phase = std::fmod(p * 2.39996, 6.2832);  // a golden-angle spread: no two neighbours alike
      xyz.insert(xyz.end(), {float(p % nx + 0.3 * std::sin(w * t + phase)),
                             float(p / nx + 0.3 * std::cos(w * t + 2 * phase)), float(0.8 * std::sin(w * t + 3 * phase))});
      v.insert(v.end(), {float(0.3 * w * std::cos(w * t + phase)), float(-0.3 * w * std::sin(w * t + 2 * phase)),
                         float(0.8 * w * std::cos(w * t + 3 * phase))});
    }
    s.xyz.push_back(xyz);
    s.velocity.push_back(v);
  }
  return s;
}

// The sheet with auto positions (or lossless ones); `shuffled`: each point
// is given another point's velocity, which then tells nothing of its motion.
std::vector<uint8_t> EncodeSheet(const Sheet& s, bool shuffled, bool lossless = false) {
  PolyMesh mesh;
  mesh.num_points = s.mesh.num_vertices;
  mesh.cells.polys.offsets.push_back(0);
  for (size_t t = 0; t < s.mesh.triangles.size(); t += 3) {
    mesh.cells.polys.connectivity.insert(mesh.cells.polys.connectivity.end(), s.mesh.triangles.begin() + long(t),
                                         s.mesh.triangles.begin() + long(t) + 3);
    mesh.cells.polys.offsets.push_back(mesh.cells.polys.connectivity.size());
  }
  // At a tolerance, so that the positions are most of the file.
  AttributeSpec velocity = testing::SpecOf("velocity", Association::kPoint, ValueType::kFloat32, 3);
  velocity.tolerance = {Tolerance::Mode::kAbsolute, 1e-3};
  EncoderOptions options;
  options.predictor = Predictor::kAuto;
  options.bits = 10;
  options.lossless = lossless;
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, {velocity}, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  const uint32_t n = s.mesh.num_vertices;
  for (size_t f = 0; f < s.xyz.size(); ++f) {
    std::vector<float> v = s.velocity[f];
    if (shuffled)
      for (uint32_t p = 0; p < n; ++p)
        for (int k = 0; k < 3; ++k) v[3 * p + k] = s.velocity[f][3 * ((p * 7 + 3) % n) + k];
    FrameAttributes a;
    a.values = {{v.data(), n}};
    EXPECT_TRUE(encoder.value()->PushFrame(s.xyz[f].data(), 0.1 * double(f), a).ok());
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

TEST(VelocityRule, AVelocityShrinksAutoPositions) {
  const Sheet s = SwingingSheet(24, 20, 12, 0.1);
  const std::vector<uint8_t> real = EncodeSheet(s, false), shuffled = EncodeSheet(s, true);
  auto d = Decoder::OpenBuffer(real);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_minor, format::kVersionMinor);
  const double bound = d.value()->info().max_error;
  for (uint32_t f = 0; f < s.xyz.size(); ++f) {
    std::vector<float> xyz(s.xyz[f].size()), v(s.velocity[f].size());
    ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
    ASSERT_TRUE(d.value()->DecodeAttribute(f, 0, v.data()).ok());
    for (size_t i = 0; i < xyz.size(); ++i) {
      ASSERT_LE(std::fabs(double(xyz[i]) - s.xyz[f][i]), bound * (1 + 1e-6));
      ASSERT_LE(std::fabs(double(v[i]) - s.velocity[f][i]), 1e-3 * (1 + 1e-6));
    }
  }
  // The velocity array costs about the same either way; the positions less
  // (from 2.11 the shuffled file's positions follow their own swing by the
  // trend rule, which leaves the velocity less to win).
  EXPECT_LT(double(real.size()), 0.95 * double(shuffled.size())) << real.size() << " against " << shuffled.size();
  std::printf("velocity rule: %zu bytes, %zu with the velocities shuffled\n", real.size(), shuffled.size());
}

TEST(VelocityRule, PositionsDecodeWithTheVelocityNotEnabled) {
  const Sheet s = SwingingSheet(12, 10, 9, 0.1);
  const std::vector<uint8_t> bytes = EncodeSheet(s, false);
  auto all = Decoder::OpenBuffer(bytes), some = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(all.ok() && some.ok());
  some.value()->SetAttributeEnabled(0, false);
  for (uint32_t f : {8u, 3u, 4u, 0u, 8u}) {  // seeks back and on
    std::vector<float> a(s.xyz[f].size()), b(a.size());
    ASSERT_TRUE(all.value()->DecodeFrame(f, a.data()).ok());
    Status st = some.value()->DecodeFrame(f, b.data());
    ASSERT_TRUE(st.ok()) << st.message();
    EXPECT_EQ(a, b) << "frame " << f;
  }
  std::vector<float> v(s.velocity[0].size());
  EXPECT_FALSE(some.value()->DecodeAttribute(0, 0, v.data()).ok());  // not given out
  some.value()->SetAttributeEnabled(0, true);
  std::vector<float> w(v.size());
  ASSERT_TRUE(some.value()->DecodeAttribute(5, 0, v.data()).ok());
  ASSERT_TRUE(all.value()->DecodeAttribute(5, 0, w.data()).ok());
  EXPECT_EQ(v, w);
}

TEST(VelocityRule, AVelocityShrinksLosslessPositions) {
  const Sheet s = SwingingSheet(24, 20, 12, 0.1);
  const std::vector<uint8_t> real = EncodeSheet(s, false, true), shuffled = EncodeSheet(s, true, true);
  auto d = Decoder::OpenBuffer(real);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_minor, format::kVersionMinor);
  for (uint32_t f = 0; f < s.xyz.size(); ++f) {
    std::vector<float> xyz(s.xyz[f].size());
    ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
    ASSERT_EQ(std::memcmp(xyz.data(), s.xyz[f].data(), 4 * xyz.size()), 0) << "frame " << f;
  }
  EXPECT_LT(double(real.size()), 0.95 * double(shuffled.size())) << real.size() << " against " << shuffled.size();
  std::printf("velocity rule, lossless: %zu bytes, %zu with the velocities shuffled\n", real.size(), shuffled.size());
}

// The golden files of the rule, on steps and on floats (regenerate with
// DYNAPACK_REGENERATE_GOLDEN=1): their bytes are pinned, and the Python
// reference decoder reads them.
TEST(VelocityRule, GoldenBytesAreUnchanged) {
  for (bool lossless : {false, true}) {
    const std::vector<uint8_t> bytes = EncodeSheet(SwingingSheet(9, 7, 6, 0.1), false, lossless);
    const std::string path = std::string(DYNAPACK_SOURCE_DIR) + "/Testing/Data/golden-fields-velocity" +
                             (lossless ? "-lossless" : "") + ".dpk";
    if (std::getenv("DYNAPACK_REGENERATE_GOLDEN"))
      std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                  std::streamsize(bytes.size()));
    std::ifstream in(path, std::ios::binary);
    const std::vector<uint8_t> golden{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
    ASSERT_FALSE(golden.empty()) << "missing " << path;
    EXPECT_TRUE(bytes == golden) << path << ": the encoder's output changed; if on purpose, regenerate";
  }
}

}  // namespace
}  // namespace dynapack
