// Attribute codec round trips for the tests of its coding features.
#ifndef DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_
#define DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_

#include <gtest/gtest.h>

#include <vector>

#include "attribute_codec.h"
#include "traversal.h"

namespace dynapack::testing {

// The bytes of `frames` (C components per element, in coding order) coded
// frame by frame with the encoder's rule, at rate cap `cap` when it is not
// 0; checks that every frame decodes exactly.
inline size_t CodedAttributeBytes(const CodingOrder& order, uint32_t C, const AttributeCoding& coding,
                                  const std::vector<std::vector<int64_t>>& frames, int cap = 0) {
  AttributeCodec encoder(&order.records, C, coding, FloatBits::kNone);
  AttributeCodec decoder(&order.records, C, coding, FloatBits::kNone);
  std::vector<int64_t> decoded(frames[0].size()), before;
  size_t bytes = 0;
  for (size_t f = 0; f < frames.size(); ++f) {
    const int64_t* prev = f ? frames[f - 1].data() : nullptr;
    ValueRule rule = encoder.Choose(frames[f].data(), prev);
    if (cap) rule.rate_cap = uint8_t(cap);
    const std::vector<std::vector<uint8_t>> streams = encoder.Encode(frames[f].data(), prev, rule);
    std::vector<ByteSpan> spans;
    for (const std::vector<uint8_t>& s : streams) {
      spans.push_back({s.data(), s.size()});
      bytes += s.size();
    }
    EXPECT_TRUE(decoder.Decode(spans.data(), spans.size(), f ? before.data() : nullptr, rule, decoded.data()).ok());
    EXPECT_EQ(decoded, frames[f]) << "frame " << f;
    before = decoded;
  }
  return bytes;
}

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_
