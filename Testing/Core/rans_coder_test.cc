#include "rans_coder.h"

#include <gtest/gtest.h>

#include <random>

#include "residual_coder.h"

namespace dynapack {
namespace {

// A mix of symbols (skewed toward small ones, as residual classes are),
// symbols with raw bits in their step, and steps of raw bits alone.
struct Step {
  int symbol;  // -1: raw bits alone
  uint32_t raw;
  int raw_bits;
};

template <int N>
std::vector<Step> RandomSteps(uint32_t seed, int count) {
  std::mt19937 rng(seed);
  std::geometric_distribution<int> pick(0.4);
  std::vector<Step> steps(count);
  for (Step& s : steps) {
    s.symbol = rng() % 5 == 0 ? -1 : std::min(pick(rng), N - 1);
    s.raw_bits = rng() % 3 == 0 ? int(rng() % (kRansMaxRawBits + 1)) : 0;
    s.raw = uint32_t(rng()) & ((1u << s.raw_bits) - 1);
  }
  return steps;
}

template <int N>
std::vector<uint8_t> EncodeSteps(const std::vector<Step>& steps) {
  AdaptiveModel<N> model;
  RansEncoder enc;
  for (const Step& s : steps) {
    if (s.symbol < 0) enc.Put(s.raw, s.raw_bits);
    else enc.Encode(model, s.symbol, s.raw, s.raw_bits);
  }
  return enc.Finish();
}

// Decodes `steps` with `dec`; false at the first step that differs.
template <int N>
bool DecodeSteps(const std::vector<Step>& steps, RansDecoder* dec) {
  AdaptiveModel<N> model;
  for (const Step& s : steps) {
    if (s.symbol >= 0 && dec->DecodeSymbol(model) != s.symbol) return false;
    if (dec->EndStep(s.raw_bits) != s.raw) return false;
  }
  return true;
}

template <int N>
void RoundTrip(uint32_t seed) {
  const std::vector<Step> steps = RandomSteps<N>(seed, 20000);
  const std::vector<uint8_t> bytes = EncodeSteps<N>(steps);
  RansDecoder dec(bytes.data(), bytes.size());
  EXPECT_TRUE(DecodeSteps<N>(steps, &dec));
  EXPECT_TRUE(dec.Finished());
}

TEST(RansCoder, StepsRoundTripForEveryAlphabetSize) {
  RoundTrip<2>(1);
  RoundTrip<5>(2);
  RoundTrip<8>(3);
  RoundTrip<16>(4);
}

TEST(RansCoder, AnEmptyStreamIsTheStateAlone) {
  RansEncoder enc;
  const std::vector<uint8_t> bytes = enc.Finish();
  EXPECT_EQ(bytes.size(), kRansStateBytes);
  RansDecoder dec(bytes.data(), bytes.size());
  EXPECT_TRUE(dec.Finished());
}

TEST(RansCoder, DamageIsNoticed) {
  const std::vector<Step> steps = RandomSteps<8>(5, 300);
  const std::vector<uint8_t> bytes = EncodeSteps<8>(steps);
  // Truncated, padded, or any byte changed: the decoder does not end where
  // the encoder began (it never reads outside the buffer it was given).
  for (size_t size : {size_t(0), size_t(5), bytes.size() - 4, bytes.size() - 1, bytes.size() + 4}) {
    std::vector<uint8_t> cut = bytes;
    cut.resize(size);
    RansDecoder dec(cut.data(), cut.size());
    const bool same = DecodeSteps<8>(steps, &dec);
    EXPECT_FALSE(same && dec.Finished()) << size;
  }
  for (size_t i = 0; i < bytes.size(); ++i) {
    std::vector<uint8_t> bad = bytes;
    bad[i] ^= 0x10;
    RansDecoder dec(bad.data(), bad.size());
    DecodeSteps<8>(steps, &dec);
    EXPECT_FALSE(dec.Finished()) << i;
  }
}

TEST(ResidualCoder, AnyResidualRoundTripsOnRans) {
  std::vector<int64_t> values = {0, 1, -1, 2, -2, 3, -3, 4, -4, 5, -8, 9, 4097, -8192, 8193,
                                 -8194, 1 << 20, -(int64_t(1) << 33), int64_t(1) << 40};
  std::mt19937_64 rng(7);
  for (int i = 0; i < 5000; ++i) values.push_back(int64_t(rng() >> (i % 40 + 24)) * (i % 2 ? 1 : -1));
  ResidualLowModel low;
  ResidualHighModel high;
  RansEncoder enc;
  std::vector<uint8_t> memory;
  for (int64_t v : values) memory.push_back(EncodeResidual(enc, low, high, v));
  const std::vector<uint8_t> bytes = enc.Finish();
  ResidualLowModel low2;
  ResidualHighModel high2;
  RansDecoder dec(bytes.data(), bytes.size());
  bool corrupt = false;
  for (size_t i = 0; i < values.size(); ++i) {
    uint8_t class_and_sign;
    ASSERT_EQ(DecodeResidual(dec, low2, high2, &class_and_sign, &corrupt), values[i]) << i;
    ASSERT_EQ(class_and_sign, memory[i]) << i;
  }
  EXPECT_FALSE(corrupt);
  EXPECT_TRUE(dec.Finished());
}

}  // namespace
}  // namespace dynapack
