// Format 2.11's trend rule (kFeatureTrendRule): an attribute predicted by
// its value in the reference frame plus a fitted weight times its own
// change into the reference (velocity_rule.h's TrendNumbers). The source's
// guards, a field that only the rule predicts (values that drift at their
// own steady rates, so that neither the neighbours nor the previous value
// tell the next), lossless floats bit for bit with NaN, Inf, -0 and
// denormals among them, and seeking across keyframes and copies, where a
// run's first frames have no frame before their reference.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>

#include "codec_helpers.h"
#include "format.h"
#include "velocity_rule.h"

namespace dynapack {
namespace {

using testing::Code32;
using testing::Code64;

TEST(TrendRule, NumbersAreTheChangeIntoTheReference) {
  const int64_t before[] = {5, -3, std::numeric_limits<int64_t>::min()}, earlier[] = {2, 4, 1};
  double numbers[3];
  TrendNumbers(FloatBits::kNone, before, earlier, 3, numbers);
  EXPECT_EQ(numbers[0], 3.0);
  EXPECT_EQ(numbers[1], -7.0);
  EXPECT_EQ(numbers[2], double(std::numeric_limits<int64_t>::max()));  // modulo 2^64, as the codes
  const float nan = std::numeric_limits<float>::quiet_NaN(), inf = std::numeric_limits<float>::infinity();
  const float denormal = std::numeric_limits<float>::denorm_min();
  const std::vector<float> b32 = {1.5f, 2.0f, nan, 3.0f, inf, -0.0f}, e32 = {1.0f, 2.5f, 1.0f, denormal, 1.0f, 1.0f};
  std::vector<int64_t> bc, ec;
  for (size_t i = 0; i < b32.size(); ++i) bc.push_back(Code32(b32[i])), ec.push_back(Code32(e32[i]));
  std::vector<double> n32(b32.size());
  TrendNumbers(FloatBits::k32, bc.data(), ec.data(), b32.size(), n32.data());
  EXPECT_EQ(n32, (std::vector<double>{0.5, -0.5, 0, 0, 0, -1.0}));  // a denormal float32 counts as none
  // float64: a difference that would be a denormal is none either.
  const double tiny = std::numeric_limits<double>::min();
  const int64_t b64[] = {Code64(1.5 * tiny), Code64(4.0)}, e64[] = {Code64(tiny), Code64(1.0)};
  double n64[2];
  TrendNumbers(FloatBits::k64, b64, e64, 2, n64);
  EXPECT_EQ(n64[0], 0.0);
  EXPECT_EQ(n64[1], 3.0);
}

// An nx x ny sheet of triangles, still: the frames differ in their arrays.
PolyMesh Sheet(int nx, int ny, std::vector<float>* xyz) {
  PolyMesh mesh;
  mesh.num_points = uint32_t(nx * ny);
  mesh.cells.polys.offsets.push_back(0);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const uint32_t a = uint32_t(j * nx + i), c = a + 1 + uint32_t(nx);
      const uint32_t triangles[2][3] = {{a, a + 1, c}, {a, c, a + uint32_t(nx)}};
      for (const auto& t : triangles) {
        mesh.cells.polys.connectivity.insert(mesh.cells.polys.connectivity.end(), t, t + 3);
        mesh.cells.polys.offsets.push_back(mesh.cells.polys.connectivity.size());
      }
    }
  for (int p = 0; p < nx * ny; ++p) xyz->insert(xyz->end(), {float(p % nx), float(p / nx), 0.0f});
  return mesh;
}

// Point p's hash, 32 bits: no rule of space (no neighbours) tells one
// point's level or rate from another's.
uint32_t Hash(uint32_t p) {
  uint32_t h = (p + 1) * 2654435761u;
  h ^= h >> 15;
  h *= 2246822519u;
  return h ^ (h >> 13);
}

// Point p's value at time t: its own level plus its own rate times t.
double Drift(int p, double t) {
  const uint32_t h = Hash(uint32_t(p));
  return 10 * double(h & 0xffff) / 65536.0 + (double(h >> 16) / 65536.0 - 0.5) * 6 * t;
}

constexpr uint32_t kPoints = 20 * 16;

// `frames` steps of a 20 x 16 sheet's drift, in steps of 0.05: steady, or
// each point's step forwards or backwards by the hash of the point and the
// frame (the same changes' sizes, which no trend predicts).
std::vector<std::vector<float>> DriftFrames(int frames, bool steady) {
  std::vector<std::vector<float>> out;
  std::vector<double> t(kPoints, 0.0);
  for (int f = 0; f < frames; ++f) {
    std::vector<float> v(kPoints);
    for (uint32_t p = 0; p < kPoints; ++p) {
      if (f > 0) t[p] += steady || (Hash(p * 131 + uint32_t(f)) & 1) ? 0.05 : -0.05;
      v[p] = float(Drift(int(p), t[p]));
    }
    out.push_back(v);
  }
  return out;
}

// The sheet with its drift as a float32 point array (lossless or within
// `tolerance`), with the options given.
std::vector<uint8_t> EncodeDrift(const std::vector<std::vector<float>>& frames, double tolerance,
                                 EncoderOptions options = {}) {
  std::vector<float> xyz;
  const PolyMesh mesh = Sheet(20, 16, &xyz);
  AttributeSpec spec = testing::SpecOf("drift", Association::kPoint, ValueType::kFloat32, 1);
  if (tolerance > 0) spec.tolerance = {Tolerance::Mode::kAbsolute, tolerance};
  options.bits = 12;
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, {spec}, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (size_t f = 0; f < frames.size(); ++f) {
    FrameAttributes a;
    a.values = {{frames[f].data(), kPoints}};
    Status s = encoder.value()->PushFrame(xyz.data(), 0.1 * double(f), a);
    EXPECT_TRUE(s.ok()) << s.message();
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

// Decodes every frame's drift and checks it against `frames`.
void ExpectDrift(const std::vector<uint8_t>& file, const std::vector<std::vector<float>>& frames, double tolerance) {
  auto d = Decoder::OpenBuffer(file);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_minor, format::kVersionMinorLeanFrames);  // no velocity pair: no 2.14
  std::vector<float> v(kPoints);
  for (uint32_t f = 0; f < frames.size(); ++f) {
    ASSERT_TRUE(d.value()->DecodeAttribute(f, 0, v.data()).ok()) << "frame " << f;
    for (size_t p = 0; p < v.size(); ++p) {
      if (tolerance > 0) ASSERT_LE(std::fabs(double(v[p]) - double(frames[f][p])), tolerance * (1 + 1e-6));
      else ASSERT_EQ(std::memcmp(&v[p], &frames[f][p], 4), 0) << "frame " << f << ", point " << p;
    }
  }
}

TEST(TrendRule, ASteadyDriftCostsFarLessThanAWalk) {
  const std::vector<std::vector<float>> steady = DriftFrames(16, true), walk = DriftFrames(16, false);
  for (double tolerance : {0.0, 1e-3}) {
    SCOPED_TRACE(tolerance);
    const std::vector<uint8_t> a = EncodeDrift(steady, tolerance), b = EncodeDrift(walk, tolerance);
    ExpectDrift(a, steady, tolerance);
    ExpectDrift(b, walk, tolerance);
    EXPECT_LT(double(a.size()), 0.7 * double(b.size())) << a.size() << " against " << b.size();
    std::printf("trend rule at %g: %zu bytes steady, %zu a walk\n", tolerance, a.size(), b.size());
  }
}

TEST(TrendRule, SeeksAcrossKeyframesAndCopies) {
  // Keyframes every 5 frames, and frames 9 and 10 repeat frames 1 and 2
  // (copies, after which a run starts afresh).
  std::vector<std::vector<float>> frames = DriftFrames(16, true);
  frames[9] = frames[1];
  frames[10] = frames[2];
  EncoderOptions options;
  options.keyframe_interval = 5;
  for (double tolerance : {0.0, 1e-3}) {
    SCOPED_TRACE(tolerance);
    const std::vector<uint8_t> file = EncodeDrift(frames, tolerance, options);
    ExpectDrift(file, frames, tolerance);
    auto in_order = Decoder::OpenBuffer(file), seeking = Decoder::OpenBuffer(file);
    ASSERT_TRUE(in_order.ok() && seeking.ok());
    std::vector<std::vector<float>> want(frames.size(), std::vector<float>(kPoints));
    for (uint32_t f = 0; f < frames.size(); ++f)
      ASSERT_TRUE(in_order.value()->DecodeAttribute(f, 0, want[f].data()).ok());
    for (uint32_t f : {13u, 2u, 7u, 12u, 11u, 3u, 0u, 15u, 10u, 6u, 8u, 14u}) {
      std::vector<float> v(kPoints);
      Status s = seeking.value()->DecodeAttribute(f, 0, v.data());
      ASSERT_TRUE(s.ok()) << s.message();
      EXPECT_EQ(std::memcmp(v.data(), want[f].data(), 4 * v.size()), 0) << "frame " << f;
    }
  }
}

TEST(TrendRule, LosslessFloatsWithSpecialValuesComeBackBitForBit) {
  std::vector<float> xyz;
  const PolyMesh mesh = Sheet(12, 10, &xyz);
  const uint32_t n = mesh.num_points;
  const AttributeSpec f64 = testing::SpecOf("f64", Association::kPoint, ValueType::kFloat64, 1);
  const AttributeSpec f32 = testing::SpecOf("f32", Association::kCell, ValueType::kFloat32, 3);
  const uint32_t cells = uint32_t(mesh.cells.polys.offsets.size() - 1);
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, {f64, f32}, EncoderOptions{});
  ASSERT_TRUE(encoder.ok()) << encoder.status().message();
  std::vector<std::vector<double>> doubles;
  std::vector<std::vector<float>> floats;
  uint64_t nan_bits = 0x7ff0000000000abcull;  // a signalling NaN's payload
  double payload_nan;
  std::memcpy(&payload_nan, &nan_bits, 8);
  for (int f = 0; f < 12; ++f) {
    const double t = 0.05 * f;
    std::vector<double> d(n);
    for (uint32_t p = 0; p < n; ++p) d[p] = Drift(int(p), t);
    d[3] = payload_nan;
    d[5] = f % 2 ? std::numeric_limits<double>::infinity() : -0.0;
    d[7] = std::numeric_limits<double>::denorm_min() * (f + 1);
    d[9] = std::numeric_limits<double>::min() * (1 + 0.25 * f);  // differences that are denormals
    std::vector<float> c(3 * cells);
    for (uint32_t q = 0; q < 3 * cells; ++q) c[q] = float(Drift(int(q), t * (1 + q % 3)));
    c[4] = std::numeric_limits<float>::denorm_min() * float(f + 1);
    c[8] = f == 6 ? std::numeric_limits<float>::quiet_NaN() : float(t);
    c[10] = -std::numeric_limits<float>::infinity();
    FrameAttributes a;
    a.values = {{d.data(), n}, {c.data(), cells}};
    ASSERT_TRUE(encoder.value()->PushFrame(xyz.data(), t, a).ok());
    doubles.push_back(d);
    floats.push_back(c);
  }
  ASSERT_TRUE(encoder.value()->Finish().ok());
  auto d = Decoder::OpenBuffer(sink.TakeBytes());
  ASSERT_TRUE(d.ok()) << d.status().message();
  for (uint32_t f = 0; f < doubles.size(); ++f) {
    std::vector<double> dv(n);
    std::vector<float> cv(3 * cells);
    ASSERT_TRUE(d.value()->DecodeAttribute(f, 0, dv.data()).ok());
    ASSERT_TRUE(d.value()->DecodeAttribute(f, 1, cv.data()).ok());
    EXPECT_EQ(std::memcmp(dv.data(), doubles[f].data(), 8 * n), 0) << "frame " << f;
    EXPECT_EQ(std::memcmp(cv.data(), floats[f].data(), 4 * cv.size()), 0) << "frame " << f;
  }
}

}  // namespace
}  // namespace dynapack
