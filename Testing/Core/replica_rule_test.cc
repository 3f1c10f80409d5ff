#include "replica_rule.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <random>

#if defined(__SSE2__)
#include <xmmintrin.h>
#endif

#include "attribute_codec.h"
#include "codec_helpers.h"
#include "coding_order_of.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

using testing::Code32;
using testing::Code64;

double Value(FloatBits type, int64_t code) {
  double out = 0;
  EXPECT_TRUE(ReplicaInput(type, code, &out));
  return out;
}

// Frames of a rigid motion as codes of `type`, in coding order.
std::vector<std::vector<int64_t>> RigidCodes(const testing::TestMesh& m, const CodingOrder& order, FloatBits type,
                                             int frames) {
  std::vector<std::vector<int64_t>> out;
  for (const std::vector<double>& xyz : testing::RigidScale(m.positions, frames)) {
    std::vector<int64_t> codes(3 * order.input_vertex.size());
    for (size_t i = 0; i < order.input_vertex.size(); ++i)
      for (int k = 0; k < 3; ++k) {
        const double v = xyz[3 * order.input_vertex[i] + k];
        codes[3 * i + k] = type == FloatBits::k32   ? Code32(float(v))
                           : type == FloatBits::k64 ? Code64(v)
                                                    : int64_t(std::llround(v * 1e6));
      }
    out.push_back(std::move(codes));
  }
  return out;
}

TEST(ReplicaRule, IsExactToRoundingOnRigidMotionInFloatsAndIntegers) {
  const testing::TestMesh m = testing::SphereLike(6);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  for (FloatBits type : {FloatBits::k32, FloatBits::k64, FloatBits::kNone}) {
    SCOPED_TRACE(int(type));
    const std::vector<std::vector<int64_t>> frames = RigidCodes(m, order, type, 8);
    // The floats' own rounding, a little amplified: float32 carries 2^-24 of
    // a coordinate near 1, float64 2^-53, the integers half a step of 1e-6.
    const double bound = type == FloatBits::k32 ? 2e-6 : type == FloatBits::k64 ? 1e-12 : 4e-6;
    int checked = 0;
    for (size_t f = 1; f < frames.size(); ++f)
      for (uint32_t i = 0; i < order.records.size(); ++i) {
        const VertexRecord& r = order.records[i];
        if (r.level != Neighbourhood::kTriangle) continue;
        int64_t p[3];
        ASSERT_TRUE(ReplicaRule(type, frames[f].data(), frames[f - 1].data(), r.a, r.b, r.o, i, p));
        const double unit = type == FloatBits::kNone ? 1e-6 : 1.0;
        for (int k = 0; k < 3; ++k)
          EXPECT_NEAR(Value(type, p[k]) * unit, Value(type, frames[f][3 * i + k]) * unit, bound) << "vertex " << i;
        ++checked;
      }
    EXPECT_GT(checked, 1000);
  }
}

TEST(ReplicaRule, DoesNotApplyWhereItCannotBeExactlyDefined) {
  // Triangle a, b, o and the element i, in both frames (float32 codes).
  auto run = [](float bad, int where) {
    float prev[12] = {1, 0, 0, 0, 1, 0, 0, 0, 0, 0.3f, 0.3f, 0.5f};
    float cur[12] = {1.1f, 0, 0, 0.1f, 1, 0, 0.1f, 0, 0, 0, 0, 0};
    if (where < 12) prev[where] = bad;
    else cur[where - 12] = bad;
    int64_t p[12], c[12], out[3];
    for (int k = 0; k < 12; ++k) p[k] = Code32(prev[k]), c[k] = Code32(cur[k]);
    return ReplicaRule(FloatBits::k32, c, p, 0, 1, 2, 3, out);
  };
  EXPECT_TRUE(run(0.0f, 12 + 9));  // the element's own slot now is not read
  EXPECT_FALSE(run(std::numeric_limits<float>::quiet_NaN(), 9));
  EXPECT_FALSE(run(std::numeric_limits<float>::infinity(), 0));
  EXPECT_FALSE(run(-std::numeric_limits<float>::infinity(), 12 + 4));
  EXPECT_FALSE(run(3e38f, 1));  // a difference above 2^100
  EXPECT_FALSE(run(0.0f, 4));  // b = o: a degenerate triangle
  // A denormal reads as zero, so o at (denormal, 0, 0) is o at the origin.
  int64_t with_denormal[3], with_zero[3];
  {
    float prev[12] = {1, 0, 0, 0, 1, 0, 1e-40f, 0, 0, 0.3f, 0.3f, 0.5f};
    float prev0[12] = {1, 0, 0, 0, 1, 0, 0, 0, 0, 0.3f, 0.3f, 0.5f};
    const float cur[12] = {1.1f, 0, 0, 0.1f, 1, 0, 0.1f, 0, 0, 0, 0, 0};
    int64_t p[12], q[12], c[12];
    for (int k = 0; k < 12; ++k) p[k] = Code32(prev[k]), q[k] = Code32(prev0[k]), c[k] = Code32(cur[k]);
    ASSERT_TRUE(ReplicaRule(FloatBits::k32, c, p, 0, 1, 2, 3, with_denormal));
    ASSERT_TRUE(ReplicaRule(FloatBits::k32, c, q, 0, 1, 2, 3, with_zero));
  }
  for (int k = 0; k < 3; ++k) EXPECT_EQ(with_denormal[k], with_zero[k]);
}

#if defined(__SSE2__)
// The rule gives the same codes with flush-to-zero and denormals-are-zero
// set, as a host built with -ffast-math may leave them, on coordinates whose
// differences span the whole exponent range the rule takes and more.
TEST(ReplicaRule, GivesTheSameCodesInFlushToZeroMode) {
  std::mt19937_64 random(11);
  std::uniform_real_distribution<double> unit(-1, 1);
  std::uniform_int_distribution<int> exponent(-330, 40);
  for (FloatBits type : {FloatBits::k64, FloatBits::k32}) {
    std::vector<int64_t> prev(12 * 4000), cur(12 * 4000), plain(3 * 4000), flushed(3 * 4000);
    for (size_t t = 0; t < 4000; ++t) {
      // Four points about a random place, at a random scale and spread.
      const double scale = std::ldexp(1.0, exponent(random) / (type == FloatBits::k32 ? 3 : 1));
      const double spread = std::ldexp(1.0, -int(random() % 60));
      double base[3];
      for (double& x : base) x = unit(random) * scale;
      for (int j = 0; j < 12; ++j) {
        const double a = base[j % 3] + unit(random) * scale * spread;
        const double b = a + unit(random) * scale * spread * 1e-3;
        prev[12 * t + j] = type == FloatBits::k32 ? Code32(float(a)) : Code64(a);
        cur[12 * t + j] = type == FloatBits::k32 ? Code32(float(b)) : Code64(b);
      }
    }
    int applied = 0;
    const unsigned saved = _mm_getcsr();
    for (int pass = 0; pass < 2; ++pass) {
      if (pass == 1) _mm_setcsr(saved | 0x8040);  // FTZ and DAZ
      for (size_t t = 0; t < 4000; ++t) {
        int64_t* out = (pass ? flushed.data() : plain.data()) + 3 * t;
        const bool ok = ReplicaRule(type, cur.data() + 12 * t, prev.data() + 12 * t, 0, 1, 2, 3, out);
        if (!ok) out[0] = out[1] = out[2] = -1;
        applied += pass == 0 && ok;
      }
    }
    _mm_setcsr(saved);
    EXPECT_EQ(plain, flushed);
    EXPECT_GT(applied, 1000);
  }
}
#endif

// The attribute codec with the rule: a turning sphere's lossless positions
// choose it, code smaller than without it, and come back exactly; a codec
// without the rule (a file without bit 12, or not three components) refuses
// predictor 6.
TEST(ReplicaRule, CodesTurningPositionsSmallerAndExactly) {
  const testing::TestMesh m = testing::SphereLike(16);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const std::vector<std::vector<int64_t>> frames = RigidCodes(m, order, FloatBits::k32, 5);
  size_t bytes[2] = {0, 0};
  for (bool replica : {false, true}) {
    const AttributeCoding coding{true, true, replica};
    AttributeCodec encoder(&order.records, 3, coding, FloatBits::k32), decoder(&order.records, 3, coding, FloatBits::k32);
    std::vector<int64_t> decoded(frames[0].size()), before;
    for (size_t f = 0; f < frames.size(); ++f) {
      const int64_t* prev = f ? frames[f - 1].data() : nullptr;
      const ValueRule rule = encoder.Choose(frames[f].data(), prev);
      if (f && replica) { EXPECT_EQ(rule.predictor, ValuePredictor::kReplica) << "frame " << f; }
      const std::vector<std::vector<uint8_t>> streams = encoder.Encode(frames[f].data(), prev, rule);
      std::vector<ByteSpan> spans;
      for (const std::vector<uint8_t>& s : streams) {
        spans.push_back({s.data(), s.size()});
        bytes[replica] += s.size();
      }
      ASSERT_TRUE(decoder.Decode(spans.data(), spans.size(), f ? before.data() : nullptr, rule, decoded.data()).ok());
      EXPECT_EQ(decoded, frames[f]) << "frame " << f;
      before = decoded;
    }
  }
  EXPECT_LT(double(bytes[1]), 0.9 * double(bytes[0])) << bytes[1] << " against " << bytes[0];
  std::vector<uint8_t> empty;
  ByteSpan spans[3] = {{empty.data(), 0}, {empty.data(), 0}, {empty.data(), 0}};
  std::vector<int64_t> out(frames[0].size());
  AttributeCodec without(&order.records, 3, AttributeCoding{true, true, false}, FloatBits::k32);
  EXPECT_FALSE(without.Decode(spans, 3, frames[0].data(), ValueRule{ValuePredictor::kReplica, 0, 0}, out.data()).ok());
  AttributeCodec scalar(&order.records, 1, AttributeCoding{true, true, true}, FloatBits::k32);
  EXPECT_FALSE(scalar.Decode(spans, 2, frames[0].data(), ValueRule{ValuePredictor::kReplica, 0, 0}, out.data()).ok());
}

// A rule slower to decode than the fixed ones is taken on integer codes only
// where the estimate puts it ahead by the margin; on lossless floats, and
// against the best so far, wherever it is strictly smaller.
TEST(ReplicaRule, SlowRulesNeedAMarginOnIntegerCodes) {
  EXPECT_TRUE(SlowRuleTaken(900, 1000, 1000, kReplicaMargin, true));    // 10 % ahead
  EXPECT_FALSE(SlowRuleTaken(950, 1000, 1000, kReplicaMargin, true));   // 5 %: within the estimate's error
  EXPECT_TRUE(SlowRuleTaken(950, 1000, 1000, kReplicaMargin, false));   // lossless floats
  EXPECT_FALSE(SlowRuleTaken(1000, 1000, 1000, kReplicaMargin, false)); // a tie goes to the fixed rule
  EXPECT_FALSE(SlowRuleTaken(900, 880, 1000, kReplicaMargin, true));    // the blend is smaller still
  EXPECT_TRUE(SlowRuleTaken(980, 1000, 1000, kBlendMargin, true));      // the blend's margin is smaller
  EXPECT_FALSE(SlowRuleTaken(990, 1000, 1000, kBlendMargin, true));
  EXPECT_FALSE(SlowRuleTaken(~uint64_t(0), ~uint64_t(0), 5, kBlendMargin, false));  // no blend
}

// On integer codes (a tolerance's quantized values) a turning, scaling
// sphere, which Replica follows exactly, still chooses it in every frame.
TEST(ReplicaRule, IsChosenOnTurningIntegerCodes) {
  const testing::TestMesh m = testing::SphereLike(16);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const std::vector<std::vector<int64_t>> frames = RigidCodes(m, order, FloatBits::kNone, 5);
  AttributeCodec encoder(&order.records, 3, AttributeCoding{true, true, true}, FloatBits::kNone);
  for (size_t f = 1; f < frames.size(); ++f)
    EXPECT_EQ(encoder.Choose(frames[f].data(), frames[f - 1].data()).predictor, ValuePredictor::kReplica)
        << "frame " << f;
}

}  // namespace
}  // namespace dynapack
