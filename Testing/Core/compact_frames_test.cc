// Format 2.10's compact frames (kFeatureCompactFrames): a frame of fewer
// than format::kSingleStreamValues values is coded on one stream, in the
// order its values have on their usual streams. The decoder runs such a
// frame through the loops of its component count with the one stream as
// each of their coders; every count, every fixed predictor and the
// chooser's rules must decode exactly on one stream and on the usual ones,
// with still blocks and without.
#include <gtest/gtest.h>

#include "attribute_codec.h"
#include "attribute_coding_helpers.h"
#include "coding_order_of.h"
#include "format.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

AttributeCoding Coding(bool still_blocks) {
  AttributeCoding coding{true, true, true, true, true};
  coding.still_blocks = still_blocks;
  coding.compact_frames = true;
  return coding;
}

// Frames of a C-component field that holds still in a third of the
// elements (so that still blocks occur), with residuals past the low model
// and escapes in frame 0.
std::vector<std::vector<int64_t>> Frames(size_t elements, uint32_t C, int frames) {
  return testing::NoisyFrames(elements, C, frames, [](size_t i, uint32_t) { return i % 3 != 0; }, 20000);
}

// Codes `frames` with the fixed rule `rule` and checks that each decodes
// exactly; returns the bytes.
size_t CodedWith(const CodingOrder& order, uint32_t C, const AttributeCoding& coding, const ValueRule& rule,
                 const std::vector<std::vector<int64_t>>& frames) {
  AttributeCodec encoder(&order.records, C, coding, FloatBits::kNone);
  AttributeCodec decoder(&order.records, C, coding, FloatBits::kNone);
  std::vector<int64_t> decoded(frames[0].size());
  size_t bytes = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    const int64_t* prev = f ? frames[f - 1].data() : nullptr;
    const std::vector<std::vector<uint8_t>> streams = encoder.Encode(frames[f].data(), prev, rule);
    std::vector<ByteSpan> spans;
    for (const std::vector<uint8_t>& s : streams) {
      spans.push_back({s.data(), s.size()});
      bytes += s.size();
    }
    const Status s = decoder.Decode(spans.data(), spans.size(), prev, rule, decoded.data());
    EXPECT_TRUE(s.ok()) << s.message() << " (frame " << f << ")";
    EXPECT_EQ(decoded, frames[f]) << "frame " << f;
  }
  return bytes;
}

TEST(CompactFrames, EveryComponentCountDecodesOnOneStreamAndOnItsOwn) {
  // 98 elements: every count here on one stream. 1,538: one stream for 1
  // and 2 components, a stream per chain for 3, 4 and 9.
  for (int size : {4, 16}) {
    const testing::TestMesh m = testing::SphereLike(size);
    const CodingOrder order = testing::CodingOrderOf(m.mesh);
    const size_t n = order.records.size();
    for (uint32_t C : {1u, 2u, 3u, 4u, 9u}) {
      const auto frames = Frames(n, C, 6);
      for (bool still_blocks : {false, true}) {
        const AttributeCoding coding = Coding(still_blocks);
        SCOPED_TRACE(::testing::Message() << n << " elements, " << C << " components"
                                          << (still_blocks ? ", still blocks" : "")
                                          << (OneStream(coding, C, n) ? ", one stream" : ", a stream per chain"));
        std::vector<ValuePredictor> rules = {ValuePredictor::kSpace, ValuePredictor::kTime, ValuePredictor::kElp,
                                             ValuePredictor::kMean, ValuePredictor::kBlend};
        if (C == 3) rules.push_back(ValuePredictor::kReplica);
        for (ValuePredictor p : rules) {
          SCOPED_TRACE(int(p));
          ValueRule rule;
          rule.predictor = p;
          if (p == ValuePredictor::kBlend) rule.change_weight = rule.space_weight = 5;
          rule.rate_cap = 6;
          CodedWith(order, C, coding, rule, frames);
        }
        testing::CodedAttributeBytes(order, C, coding, frames);
      }
    }
  }
}

// The one stream is what makes a small frame small: without 2.10 the same
// frames take more bytes (a stream's state and its last word each).
TEST(CompactFrames, ASmallFrameOnOneStreamIsSmaller) {
  const testing::TestMesh m = testing::SphereLike(4);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const size_t n = order.records.size();
  for (uint32_t C : {1u, 3u, 4u}) {
    SCOPED_TRACE(C);
    const auto frames = Frames(n, C, 6);
    AttributeCoding apart = Coding(true);
    apart.compact_frames = false;
    ASSERT_TRUE(OneStream(Coding(true), C, n));
    const size_t one = testing::CodedAttributeBytes(order, C, Coding(true), frames);
    const size_t many = testing::CodedAttributeBytes(order, C, apart, frames);
    EXPECT_LT(one, many) << one << " bytes on one stream, " << many << " on " << AttributeStreams(C);
  }
}

}  // namespace
}  // namespace dynapack
