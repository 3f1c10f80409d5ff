// Attribute codec round trips for the tests of its coding features.
#ifndef DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_
#define DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_

#include <gtest/gtest.h>

#include <random>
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

// Frames of a C-component field as quantized codes: noise of up to
// `first` at frame 0, then each frame adds noise of up to 40 to the values
// `moves(i, k)` names and leaves the others as they were (a field that
// changes in one region only, or everywhere).
template <typename Moves>
std::vector<std::vector<int64_t>> NoisyFrames(size_t elements, uint32_t C, int frames, Moves moves, int first = 40) {
  std::mt19937 random(11);
  std::uniform_int_distribution<int> noise(-40, 40), start(-first, first);
  std::vector<std::vector<int64_t>> out(1, std::vector<int64_t>(C * elements));
  for (int64_t& v : out[0]) v = start(random);
  for (int f = 1; f < frames; ++f) {
    out.push_back(out.back());
    for (size_t i = 0; i < elements; ++i)
      for (uint32_t k = 0; k < C; ++k)
        if (moves(i, k)) out.back()[i * C + k] += noise(random);
  }
  return out;
}

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_ATTRIBUTE_CODING_HELPERS_H_
