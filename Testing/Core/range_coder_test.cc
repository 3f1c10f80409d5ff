#include "range_coder.h"
#include "rans_coder.h"

#include <gtest/gtest.h>

#include <random>

#include "residual_coder.h"

namespace dynapack {
namespace {

template <int N>
void RoundTripSymbols(uint32_t seed) {
  std::mt19937 rng(seed);
  // Skewed toward small symbols, as residual classes are.
  std::geometric_distribution<int> pick(0.4);
  std::vector<int> symbols(20000);
  for (int& s : symbols) s = std::min(pick(rng), N - 1);
  AdaptiveModel<N> model;
  RangeEncoder enc;
  for (int s : symbols) enc.Encode(model, s);
  const std::vector<uint8_t> bytes = enc.Finish();
  AdaptiveModel<N> model2;
  RangeDecoder dec(bytes.data(), bytes.size());
  for (size_t i = 0; i < symbols.size(); ++i) ASSERT_EQ(dec.Decode(model2), symbols[i]) << i;
  EXPECT_FALSE(dec.overran());
}

TEST(RangeCoder, SymbolsRoundTripForEveryAlphabetSize) {
  RoundTripSymbols<2>(1);
  RoundTripSymbols<3>(2);
  RoundTripSymbols<5>(3);
  RoundTripSymbols<8>(4);
  RoundTripSymbols<9>(5);
  RoundTripSymbols<16>(6);
}

template <typename Encoder>
size_t SkewedSourceBytes() {
  AdaptiveModel<8> model;
  Encoder enc;
  for (int i = 0; i < 80000; ++i) enc.Encode(model, i % 100 == 0 ? 3 : 0);
  return enc.Finish().size();
}

TEST(RangeCoder, BothCodersAdaptToASkewedSource) {
  // Entropy is 0.081 bits a symbol: 810 bytes; allow the adaptation's cost.
  EXPECT_LT(SkewedSourceBytes<RangeEncoder>(), 1400u);
  EXPECT_LT(SkewedSourceBytes<RansEncoder>(), 1400u);
}

TEST(RangeCoder, EveryModelKeepsEverySymbolPossible) {
  AdaptiveModel<16> model;
  for (int i = 0; i < 100000; ++i) model.Update(0);
  for (int s = 0; s < 16; ++s) EXPECT_GE(model.Low(s + 1), model.Low(s) + 1) << s;
  EXPECT_EQ(model.Low(16), kProbabilityOne);
}

TEST(ResidualCoder, AnyMagnitudeRoundTrips) {
  std::vector<int64_t> values = {0, 1, -1, 2, -2, 3, 4, 5, -8, 9, 4097, -8193, 8194, -8195,
                                 1 << 20, -(int64_t(1) << 33), int64_t(1) << 38};
  std::mt19937_64 rng(7);
  for (int i = 0; i < 5000; ++i) values.push_back(int64_t(rng() >> (i % 60 + 4)) * (i % 2 ? 1 : -1));
  ClassModel model;
  RangeEncoder enc;
  BitWriter bits;
  for (int64_t v : values) EncodeSigned(enc, bits, model, v);
  const std::vector<uint8_t> a = enc.Finish(), b = bits.Finish();
  ClassModel model2;
  RangeDecoder dec(a.data(), a.size());
  const std::vector<uint8_t> padded = BitReader::PaddedCopy(b.data(), b.size());
  BitReader br(padded.data(), b.size());
  bool corrupt = false;
  int cls;
  for (size_t i = 0; i < values.size(); ++i)
    ASSERT_EQ(DecodeSigned(dec, br, model2, &cls, &corrupt), values[i]) << i;
  EXPECT_FALSE(corrupt);
  EXPECT_FALSE(dec.overran());
  EXPECT_FALSE(br.overran());
}

TEST(ResidualCoder, ReadingPastTheEndIsNoticed) {
  const uint8_t one = 0xff;
  const std::vector<uint8_t> padded = BitReader::PaddedCopy(&one, 1);
  BitReader br(padded.data(), 1);
  br.Get(8);
  EXPECT_FALSE(br.overran());
  br.Get(3);
  EXPECT_TRUE(br.overran());
}

}  // namespace
}  // namespace dynapack
