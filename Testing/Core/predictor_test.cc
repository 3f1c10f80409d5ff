#include "predictors.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdlib>
#include <random>

#include "connectivity_codec.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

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

}  // namespace
}  // namespace dynapack
