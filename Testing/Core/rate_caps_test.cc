// Format 2.7's rate caps (kFeatureRateCaps): a frame names the finest rate
// its attribute models adapt at. A steady field codes smaller at the slow
// cap, one whose spread jumps between frames at the base one, and both come
// back exactly; a codec refuses caps it cannot apply.
#include <gtest/gtest.h>

#include <random>

#include "attribute_codec.h"
#include "attribute_coding_helpers.h"
#include "coding_order_of.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

// Frames of a three-component field in coding order: a drift plus noise
// whose spread is `spread(f)` in frame f.
template <typename Spread>
std::vector<std::vector<int64_t>> NoisyFrames(size_t elements, int frames, Spread spread) {
  std::mt19937 random(7);
  std::vector<std::vector<int64_t>> out;
  for (int f = 0; f < frames; ++f) {
    std::normal_distribution<double> noise(0.0, spread(f));
    std::vector<int64_t> values(3 * elements);
    for (size_t i = 0; i < values.size(); ++i) values[i] = int64_t(i % 7) * 1000 + 5 * f + std::llround(noise(random));
    out.push_back(std::move(values));
  }
  return out;
}

// The bytes of `frames` coded with every frame at `cap`; checks the decode.
size_t CodedBytes(const CodingOrder& order, const std::vector<std::vector<int64_t>>& frames, int cap) {
  SCOPED_TRACE(cap);
  return testing::CodedAttributeBytes(order, 3, AttributeCoding{true, true, true, true}, frames, cap);
}

TEST(RateCaps, SlowRatesCodeASteadyFieldSmallerAndFastOnesAJumpingOne) {
  const testing::TestMesh m = testing::SphereLike(24);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const size_t n = order.records.size();
  const auto steady = NoisyFrames(n, 12, [](int) { return 6.0; });
  const size_t steady_fast = CodedBytes(order, steady, 5), steady_slow = CodedBytes(order, steady, 7);
  EXPECT_LT(steady_slow, steady_fast) << "steady: " << steady_slow << " at cap 7, " << steady_fast << " at 5";
  // The spread jumps by 64x from frame to frame: the slow estimate lags.
  const auto jumping = NoisyFrames(n, 12, [](int f) { return f % 2 ? 200.0 : 3.0; });
  const size_t jumping_fast = CodedBytes(order, jumping, 5), jumping_slow = CodedBytes(order, jumping, 7);
  EXPECT_LT(jumping_fast, jumping_slow) << "jumping: " << jumping_fast << " at cap 5, " << jumping_slow << " at 7";
}

TEST(RateCaps, ACodecRefusesCapsItCannotApply) {
  const testing::TestMesh m = testing::SphereLike(4);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  std::vector<uint8_t> empty;
  ByteSpan spans[3] = {{empty.data(), 0}, {empty.data(), 0}, {empty.data(), 0}};
  std::vector<int64_t> out(3 * order.records.size());
  auto message = [&](const AttributeCoding& coding, int cap) {
    AttributeCodec codec(&order.records, 3, coding, FloatBits::kNone);
    ValueRule rule{ValuePredictor::kTime, 0, 0, uint8_t(cap)};
    return codec.Decode(spans, 3, out.data(), rule, out.data()).message();
  };
  const AttributeCoding before{true, true, true, false}, with{true, true, true, true};
  EXPECT_EQ(message(before, 7), "unknown attribute rate cap");  // a 2.6 file
  EXPECT_EQ(message(with, 4), "unknown attribute rate cap");
  EXPECT_EQ(message(with, 8), "unknown attribute rate cap");
  // Caps it applies get as far as the (empty, so damaged) streams.
  EXPECT_EQ(message(before, 5), "attribute data damaged");
  EXPECT_EQ(message(with, 7), "attribute data damaged");
}

}  // namespace
}  // namespace dynapack
