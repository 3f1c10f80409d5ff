#include "predictors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <random>

#include "attribute_codec.h"
#include "blend_rule.h"
#include "codec_helpers.h"
#include "connectivity_codec.h"
#include "mean_rule.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::Code32;

// Quantizes frames into coding order with a fine step.
std::vector<int32_t> Quantize(const std::vector<double>& xyz, const CodingOrder& order, double step) {
  std::vector<int32_t> q(3 * order.input_vertex.size());
  for (size_t i = 0; i < order.input_vertex.size(); ++i)
    for (int k = 0; k < 3; ++k)
      q[3 * i + k] = int32_t(std::llround(xyz[3 * order.input_vertex[i] + k] / step));
  return q;
}

CodingOrder OrderOf(const Mesh& mesh) {
  std::vector<uint8_t> payload;
  Result<Connectivity> c = EncodeConnectivity(mesh, &payload);
  EXPECT_TRUE(c.ok());
  return c.value().order;
}

TEST(Predictors, ElpIsExactOnPureTranslations) {
  const testing::TestMesh m = testing::SphereLike(5);
  const CodingOrder order = OrderOf(m.mesh);
  // Translations by whole steps keep the quantized shape exactly.
  const double step = 1.0 / 1024;
  std::vector<double> moved = m.positions;
  for (size_t i = 0; i < moved.size(); ++i) moved[i] += (i % 3 + 1) * 37 * step;
  const std::vector<int32_t> prev = Quantize(m.positions, order, step);
  const std::vector<int32_t> cur = Quantize(moved, order, step);
  int full = 0;
  for (uint32_t i = 0; i < order.records.size(); ++i) {
    // Seed vertices have no neighbour to see the motion with.
    if (order.records[i].level == Neighbourhood::kNone) continue;
    int64_t p[3];
    PredictElp(order.records[i], cur.data(), prev.data(), i, p);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(p[k], cur[3 * i + k]) << "vertex " << i;
    full += order.records[i].level == Neighbourhood::kTriangle;
  }
  EXPECT_GT(full, int(order.records.size()) / 2);
}

TEST(Predictors, ReplicaIsExactToRoundingOnRigidMotionWithUniformScaling) {
  const testing::TestMesh m = testing::SphereLike(6);
  const CodingOrder order = OrderOf(m.mesh);
  const auto frames = testing::RigidScale(m.positions, 12);
  const double step = 1e-6;  // fine: rounding of the inputs stays tiny
  int checked = 0;
  for (size_t f = 1; f < frames.size(); ++f) {
    const std::vector<int32_t> prev = Quantize(frames[f - 1], order, step);
    const std::vector<int32_t> cur = Quantize(frames[f], order, step);
    for (uint32_t i = 0; i < order.records.size(); ++i) {
      if (order.records[i].level != Neighbourhood::kTriangle) continue;
      int64_t p[3];
      PredictReplica(order.records[i], cur.data(), prev.data(), i, p);
      // Inputs carry +-0.5 step of rounding each, amplified a little by the
      // local frame: a few steps out of a sphere of a million steps.
      for (int k = 0; k < 3; ++k) EXPECT_LE(std::llabs(p[k] - cur[3 * i + k]), 4) << "vertex " << i;
      ++checked;
    }
  }
  EXPECT_GT(checked, 1000);
  // ELP on the same motion is far off: the test does tell them apart.
  const std::vector<int32_t> prev = Quantize(frames[5], order, step);
  const std::vector<int32_t> cur = Quantize(frames[6], order, step);
  int64_t worst = 0;
  for (uint32_t i = 0; i < order.records.size(); ++i) {
    int64_t p[3];
    PredictElp(order.records[i], cur.data(), prev.data(), i, p);
    for (int k = 0; k < 3; ++k) worst = std::max<int64_t>(worst, std::llabs(p[k] - cur[3 * i + k]));
  }
  EXPECT_GT(worst, 100);
}

TEST(Predictors, ReplicaFallsBackOnDegenerateTriangles) {
  VertexRecord r{0, 1, 2, Neighbourhood::kTriangle};
  // a, b, o collinear in both frames.
  const int32_t prev[12] = {0, 0, 0, 1, 0, 0, 2, 0, 0, 5, 5, 5};
  const int32_t cur[12] = {1, 0, 0, 2, 0, 0, 3, 0, 0, 0, 0, 0};
  int64_t replica[3], elp[3];
  PredictReplica(r, cur, prev, 3, replica);
  PredictElp(r, cur, prev, 3, elp);
  for (int k = 0; k < 3; ++k) EXPECT_EQ(replica[k], elp[k]);
}

TEST(Predictors, FloorToInt64IsExact) {
  for (double x : {-2.5, -2.0, -1.5, -0.5, -0.0, 0.0, 0.49999999999999994, 0.5, 1.0, 2.5, 1e15 + 0.5})
    EXPECT_EQ(FloorToInt64(x), int64_t(std::floor(x))) << x;
}

// The frame loop's 32-bit-lane parallelogram rules equal the exact ones
// modulo 2^32, even where the exact sums leave the int32 range.
TEST(Predictors, WrappedParallelogramsEqualTheExactOnesModulo2To32) {
  std::mt19937 rng(17);
  std::vector<int32_t> cur(3 * 64 + 1), prev(3 * 64 + 1);  // one spare value
  for (int32_t* v : {cur.data(), prev.data()})
    for (size_t j = 0; j < cur.size(); ++j)
      v[j] = int32_t(rng() % (1u << 31)) - (1 << 30);  // |q| < 2^30, as quantized
  for (int t = 0; t < 2000; ++t) {
    const uint32_t i = 1 + rng() % 63, a = rng() % i, b = rng() % i, o = rng() % i;
    alignas(16) int32_t wrapped[4];
    int64_t exact[3];
    PredictParallelogramWrapped<false>(a, b, o, cur.data(), prev.data(), i, wrapped);
    PredictSpaceParallelogram(a, b, o, cur.data(), exact);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(wrapped[k], Wrap32(exact[k]));
    PredictParallelogramWrapped<true>(a, b, o, cur.data(), prev.data(), i, wrapped);
    PredictElpParallelogram(a, b, o, cur.data(), prev.data(), i, exact);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(wrapped[k], Wrap32(exact[k]));
  }
}


// A lossless field whose noise level moves over the surface: format 2.5's
// length contexts (the neighbours' lengths beside the element's own last
// one) follow it, and both codings decode exactly.
// The blend rule's 64-bit path gives what exact arithmetic gives, at the
// edges of its range and past them (where the 128-bit path takes over), for
// every pair of weights.
TEST(Predictors, BlendRuleIsExactEverywhere) {
  auto exact = [](int64_t before, int64_t space, int64_t space_before, int a, int b) {
    const __int128 sum = __int128(a) * (__int128(space) - space_before) + __int128(b) * (__int128(space) - before);
    return int64_t(uint64_t(before) + uint64_t(int64_t(sum >> 4)));
  };
  const int64_t edge = int64_t(1) << 56;
  std::vector<int64_t> values = {0, 1, -1, 15, -17, edge - 1, -edge, edge, -edge - 1, edge / 2 + 3, -(edge / 2),
                                 std::numeric_limits<int64_t>::max(), std::numeric_limits<int64_t>::min()};
  std::mt19937_64 random(5);
  for (int i = 0; i < 40; ++i) values.push_back(int64_t(random()) >> (random() % 16));
  for (int64_t before : values)
    for (int64_t space : values)
      for (int64_t space_before : values)
        for (int a : {0, 1, 7, 16, 31, 32})
          for (int b : {0, 3, 16, 32})
            ASSERT_EQ(BlendRule(before, space, space_before, a, b), exact(before, space, space_before, a, b))
                << before << " " << space << " " << space_before << " " << a << " " << b;
}

TEST(AttributeCodec, NeighbourLengthsFollowANoiseLevelThatMoves) {
  const testing::TestMesh m = testing::SphereLike(40);
  const CodingOrder order = OrderOf(m.mesh);
  const size_t n = order.records.size();
  std::mt19937_64 random(7);
  std::vector<std::vector<int64_t>> frames(6, std::vector<int64_t>(n));
  for (size_t f = 0; f < frames.size(); ++f)
    for (size_t i = 0; i < n; ++i) {
      const double* p = &m.positions[3 * order.input_vertex[i]];
      // 10 to 40 noisy bits, in bands that sweep across the surface.
      const int bits = 10 + int(15 * (1 + std::sin(6 * p[0] + 4 * p[1] - 0.9 * double(f))));
      frames[f][i] = int64_t(random() >> (64 - bits)) - (int64_t(1) << (bits - 1));
    }
  size_t bytes[2] = {0, 0};
  for (bool neighbour_lengths : {false, true}) {
    const AttributeCoding coding{neighbour_lengths, false, false};
    AttributeCodec encoder(&order.records, 1, coding, FloatBits::kNone),
        decoder(&order.records, 1, coding, FloatBits::kNone);
    std::vector<int64_t> decoded(n), before(n);
    for (size_t f = 0; f < frames.size(); ++f) {
      const int64_t* prev = f ? frames[f - 1].data() : nullptr;
      const ValueRule rule{f ? ValuePredictor::kTime : ValuePredictor::kSpace, 0, 0};
      const std::vector<std::vector<uint8_t>> streams = encoder.Encode(frames[f].data(), prev, rule);
      std::vector<ByteSpan> spans;
      for (const std::vector<uint8_t>& s : streams) {
        spans.push_back({s.data(), s.size()});
        bytes[neighbour_lengths] += s.size();
      }
      ASSERT_TRUE(decoder.Decode(spans.data(), spans.size(), f ? before.data() : nullptr, rule, decoded.data()).ok());
      ASSERT_EQ(decoded, frames[f]) << "frame " << f;
      before = decoded;
    }
  }
  EXPECT_LT(double(bytes[1]), 0.99 * double(bytes[0])) << bytes[1] << " against " << bytes[0];
}


TEST(RatioRule, PredictsInTheLogarithmAndFallsBackWhereThatIsNotExact) {
  const int64_t fallback = -12345;
  // 3 * 8 / 2, exactly.
  EXPECT_EQ(RatioRule(FloatBits::k32, Code32(3), Code32(8), Code32(2), fallback), Code32(12));
  EXPECT_EQ(RatioRule(FloatBits::k32, Code32(-3), Code32(-8), Code32(-2), fallback), Code32(-12));
  const double x = 1e-200, y = 3e-100, z = 2e-150;
  uint64_t bits[3];
  std::memcpy(&bits[0], &x, 8), std::memcpy(&bits[1], &y, 8), std::memcpy(&bits[2], &z, 8);
  const double expected = x * y / z;
  uint64_t expected_bits;
  std::memcpy(&expected_bits, &expected, 8);
  EXPECT_EQ(RatioRule(FloatBits::k64, OrderedFromFloat64Bits(bits[0]), OrderedFromFloat64Bits(bits[1]),
                      OrderedFromFloat64Bits(bits[2]), fallback),
            OrderedFromFloat64Bits(expected_bits));
  const float inf = std::numeric_limits<float>::infinity(), nan = std::numeric_limits<float>::quiet_NaN();
  const float denormal = std::numeric_limits<float>::denorm_min();
  for (float bad : {0.0f, -0.0f, inf, -inf, nan, denormal}) {
    EXPECT_EQ(RatioRule(FloatBits::k32, Code32(bad), Code32(8), Code32(2), fallback), fallback) << bad;
    EXPECT_EQ(RatioRule(FloatBits::k32, Code32(3), Code32(8), Code32(bad), fallback), fallback) << bad;
  }
  // A sign change, a result past float's range, a result below its normal range.
  EXPECT_EQ(RatioRule(FloatBits::k32, Code32(3), Code32(-8), Code32(2), fallback), fallback);
  EXPECT_EQ(RatioRule(FloatBits::k32, Code32(3e38f), Code32(3e38f), Code32(1), fallback), fallback);
  EXPECT_EQ(RatioRule(FloatBits::k32, Code32(1e-30f), Code32(1e-30f), Code32(1), fallback), fallback);
}

// A lossless float field that falls off geometrically (a Gaussian source's
// power, over many powers of two): the chooser takes the ratio rule, which
// leaves smaller residuals than the parallelogram on the integers, and
// the values come back bit for bit, zeros and special values included.
TEST(RatioRule, CodesAGeometricFieldSmallerAndExactly) {
  const testing::TestMesh m = testing::SphereLike(24);
  const CodingOrder order = OrderOf(m.mesh);
  const size_t n = order.records.size();
  std::vector<int64_t> field(n);
  for (size_t i = 0; i < n; ++i) {
    const double* p = &m.positions[3 * order.input_vertex[i]];
    const double d2 = (p[0] - 0.3) * (p[0] - 0.3) + p[1] * p[1] + (p[2] - 0.2) * (p[2] - 0.2);
    float v = float(4 * std::exp(-d2 / 0.3));
    if (i % 97 == 5) v = std::numeric_limits<float>::quiet_NaN();
    if (i % 89 == 7) v = -0.0f;
    if (i % 83 == 3) v = std::numeric_limits<float>::denorm_min();
    field[i] = Code32(v);
  }
  size_t bytes[2] = {0, 0};
  for (FloatBits floats : {FloatBits::kNone, FloatBits::k32}) {
    const AttributeCoding coding{true, true, false};
    AttributeCodec encoder(&order.records, 1, coding, floats), decoder(&order.records, 1, coding, floats);
    const ValueRule rule = encoder.Choose(field.data(), nullptr);
    EXPECT_EQ(rule.predictor, floats == FloatBits::k32 ? ValuePredictor::kRatio : ValuePredictor::kSpace);
    const std::vector<std::vector<uint8_t>> streams = encoder.Encode(field.data(), nullptr, rule);
    std::vector<ByteSpan> spans;
    for (const std::vector<uint8_t>& s : streams) {
      spans.push_back({s.data(), s.size()});
      bytes[floats == FloatBits::k32] += s.size();
    }
    std::vector<int64_t> decoded(n);
    ASSERT_TRUE(decoder.Decode(spans.data(), spans.size(), nullptr, rule, decoded.data()).ok());
    EXPECT_EQ(decoded, field);
  }
  EXPECT_LT(double(bytes[1]), 0.97 * double(bytes[0])) << bytes[1] << " against " << bytes[0];
  // A codec without the ratio rule (a file without bit 11) refuses it.
  AttributeCodec plain(&order.records, 1, AttributeCoding{true, false, false}, FloatBits::k32);
  std::vector<uint8_t> empty;
  ByteSpan spans[2] = {{empty.data(), 0}, {empty.data(), 0}};
  std::vector<int64_t> out(n);
  EXPECT_FALSE(plain.Decode(spans, 2, nullptr, ValueRule{ValuePredictor::kRatio, 0, 0}, out.data()).ok());
}

// The mean rule's three predictions at once (SSE2 for two of them) are
// MeanRule's for each component, at every neighbourhood, on values whose
// changes wrap modulo 2^64 and whose means are odd and negative.
TEST(MeanRule, ThreeAtOnceEqualOneByOne) {
  std::mt19937_64 random(5);
  const int64_t extremes[] = {INT64_MIN, INT64_MIN + 1, -3, -1, 0, 1, 2, INT64_MAX - 1, INT64_MAX};
  auto draw = [&]() -> int64_t {
    switch (random() % 4) {
      case 0: return extremes[random() % 9];
      case 1: return int64_t(random() % 2001) - 1000;
      default: return int64_t(random());
    }
  };
  for (int trial = 0; trial < 20000; ++trial) {
    int64_t cur[9], prev[9];  // elements a = 0, b = 1, i = 2
    for (int j = 0; j < 9; ++j) cur[j] = draw(), prev[j] = draw();
    const Neighbourhood level = Neighbourhood(trial % 4);
    const uint32_t b = level == Neighbourhood::kOne ? 0 : 1;
    int64_t three[3];
    MeanRule3(level, 0, b, cur, prev, 2, three);
    for (uint32_t k = 0; k < 3; ++k)
      ASSERT_EQ(three[k], MeanRule(level, cur, prev, k, 3 * b + k, 6 + k)) << "trial " << trial << ", component " << k;
  }
  // And the formula: floor of the mean change, exact where nothing wraps.
  const int64_t cur[3] = {7, -4, 100}, prev[3] = {2, 1, 40};  // changes 5 and -5 around 60
  EXPECT_EQ(MeanRule(Neighbourhood::kEdge, cur, prev, 0, 1, 2), 40);
  const int64_t odd[3] = {8, -4, 100};  // changes 6 and -5: floor(1 / 2) = 0
  EXPECT_EQ(MeanRule(Neighbourhood::kEdge, odd, prev, 0, 1, 2), 40);
  const int64_t down[3] = {6, -5, 100};  // changes 4 and -6: floor(-2 / 2) = -1
  EXPECT_EQ(MeanRule(Neighbourhood::kEdge, down, prev, 0, 1, 2), 39);
  EXPECT_EQ(MeanRule(Neighbourhood::kNone, down, prev, 0, 1, 2), 40);
}

}  // namespace
}  // namespace dynapack
