#include "rans_coder.h"
#include "release.h"

namespace dynapack {

std::vector<uint8_t> RansEncoder::Finish() {
  // Backwards, so that the decoder meets the steps in their order. Words
  // come out in the reverse of the order the decoder reads them.
  std::vector<uint32_t> words;
  words.reserve(steps_.size() / 8 + 1);
  uint64_t x = kRansLowerBound;
  for (size_t i = steps_.size(); i-- > 0;) {
    const uint64_t step = steps_[i];
    const uint32_t start = uint32_t(step & 0xffff), freq = uint32_t(step >> 16 & 0xffff);
    const uint32_t raw = uint32_t(step >> 32 & 0xffff);
    const int n = int(step >> 48);
    // The step must land below 2^63: (x * 2^n + raw) * 2^15 / freq < 2^63.
    if (x >= uint64_t(freq) << (48 - n)) {
      words.push_back(uint32_t(x));
      x >>= 32;
    }
    x = x << n | raw;
    x = (x / freq << kProbabilityBits) + x % freq + start;
  }
  // Freed, not kept for the next stream: the coders of a frame's positions
  // and attributes run one after another, and 8 bytes a step in each of
  // them would add up to several frames of memory.
  Release(steps_);
  std::vector<uint8_t> out;
  out.reserve(kRansStateBytes + 4 * words.size());
  for (size_t i = 0; i < kRansStateBytes; ++i) out.push_back(uint8_t(x >> (8 * i)));
  for (size_t i = words.size(); i-- > 0;)
    for (int j = 0; j < 4; ++j) out.push_back(uint8_t(words[i] >> (8 * j)));
  return out;
}

}  // namespace dynapack
