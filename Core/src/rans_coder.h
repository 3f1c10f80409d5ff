// rANS (asymmetric numeral systems, range variant) for the frame coder: a
// 64-bit state, 32-bit words, the 15-bit adaptive models of range_coder.h.
// Decoding a symbol takes a multiply and a few additions where the range
// coder needs a division, and a stream is one state and one pointer, few
// enough that the three axes' decoders all stay in registers.
//
// A coding step is an optional symbol and then 0..16 raw bits (the low bits
// of a residual) as the state's low bits, so a step renormalizes once. With
// the state x in [2^31, 2^63), the decoder's step is
//   slot = x mod 2^15; the symbol s with start(s) <= slot < start(s) + freq(s)
//   x = freq(s) * floor(x / 2^15) + slot - start(s)        (a symbol)
//   raw = x mod 2^n; x = floor(x / 2^n)                    (n raw bits)
//   if x < 2^31: x = x * 2^32 + the next word
// A step without a symbol uses the identity (start 0, freq 2^15).
//
// rANS decodes last in, first out, so the encoder records its steps (with
// the model's frequencies at the time) and codes them backwards in Finish.
// It starts from x = 2^31: a decoder that ends elsewhere, or before or after
// the stream's last byte, read corrupt data.
#ifndef DYNAPACK_RANS_CODER_H_
#define DYNAPACK_RANS_CODER_H_

#include <cstdint>
#include <vector>

#include "range_coder.h"

namespace dynapack {

constexpr uint64_t kRansLowerBound = uint64_t(1) << 31;  // also the initial state
constexpr int kRansMaxRawBits = 16;
constexpr size_t kRansStateBytes = 8;

class RansEncoder {
 public:
  // A step: symbol s of `model`, then the low `raw_bits` bits of `raw`.
  template <int N>
  void Encode(AdaptiveModel<N>& model, int s, uint32_t raw = 0, int raw_bits = 0) {
    const uint32_t start = model.Low(s);
    Record(start, model.Low(s + 1) - start, raw, raw_bits);
    model.Update(s);
  }
  // A step of raw bits alone (n <= 16).
  void Put(uint32_t raw, int n) { Record(0, kProbabilityOne, raw, n); }

  // Codes the recorded steps and returns the stream; the encoder is then
  // empty, ready for the next one.
  std::vector<uint8_t> Finish();
  // Room for `steps` steps, so that a long stream is not grown by copies.
  void Reserve(size_t steps) { steps_.reserve(steps); }
  // The steps recorded since the last Finish, and steps of another encoder
  // recorded after them (2.13: attributes that share a frame's stream).
  const std::vector<uint64_t>& steps() const { return steps_; }
  void Append(const std::vector<uint64_t>& steps) { steps_.insert(steps_.end(), steps.begin(), steps.end()); }

 private:
  void Record(uint32_t start, uint32_t freq, uint32_t raw, int n) {
    steps_.push_back(uint64_t(start) | uint64_t(freq) << 16 |
                     uint64_t(raw & ((1u << n) - 1)) << 32 | uint64_t(n) << 48);
  }
  std::vector<uint64_t> steps_;  // start | freq << 16 | raw << 32 | n << 48
};

// Reads only inside its stream. Trivially copyable, so a hot loop can keep
// it in registers.
class RansDecoder {
 public:
  RansDecoder(const uint8_t* data, size_t size) : data_(data), size_(size) {
    if (size < kRansStateBytes) {
      next_ = size + 1;  // broken from the start
      return;
    }
    uint64_t x = 0;
    for (size_t i = 0; i < kRansStateBytes; ++i) x |= uint64_t(data[i]) << (8 * i);
    next_ = kRansStateBytes;
    if (x < kRansLowerBound || x >> 63) next_ = size + 1;  // no encoder ends there
    else x_ = x;
  }

  // The first half of a step: its symbol. EndStep must follow.
  // Forced inline, as are the steps below: in the attribute codec's long
  // loops the compiler otherwise calls them, a call per value.
  template <int N>
  __attribute__((always_inline)) int DecodeSymbol(AdaptiveModel<N>& model) {
    const uint32_t slot = uint32_t(x_) & (kProbabilityOne - 1);
    unsigned s;
    uint32_t start, freq;
    if constexpr (N == 2) {
      // The same step with the one split read once: the attribute codec's
      // still, sign and top-bit symbols are binary.
      const uint32_t split = model.Low(1);
      s = slot >= split;
      start = s ? split : 0;
      freq = s ? kProbabilityOne - split : split;
    } else {
      s = unsigned(model.Find(slot));
      start = model.Low(s);
      freq = model.Low(s + 1) - start;
    }
    x_ = freq * (x_ >> kProbabilityBits) + slot - start;
    model.Update(int(s));
    return int(s);
  }
  // The step's n <= 16 raw bits (a step of raw bits alone is just this).
  __attribute__((always_inline)) uint32_t EndStep(int n) {
    const uint64_t x = x_ >> n;
    const uint32_t raw = uint32_t(x_ - (x << n));
    x_ = x < kRansLowerBound ? x << 32 | NextWord() : x;
    return raw;
  }
  // EndStep for a step of at most one raw bit (has_bit 0 or 1), whose mask
  // is has_bit itself.
  __attribute__((always_inline)) uint32_t EndStepWithBit(uint32_t has_bit) {
    const uint32_t raw = uint32_t(x_) & has_bit;
    const uint64_t x = x_ >> has_bit;
    x_ = x < kRansLowerBound ? x << 32 | NextWord() : x;
    return raw;
  }
  template <int N>
  __attribute__((always_inline)) int Decode(AdaptiveModel<N>& model) {
    const int s = DecodeSymbol(model);
    EndStep(0);
    return s;
  }

  // True when the stream was whole: every byte read, the encoder's initial
  // state reached.
  bool Finished() const { return x_ == kRansLowerBound && next_ == size_; }
  // True once a read went past the stream's end: the data was corrupt.
  bool overran() const { return next_ > size_; }
  // The bytes read so far (the state, then whole words).
  uint64_t consumed() const { return next_; }

 private:
  uint32_t NextWord() {
    if (next_ + 4 > size_) {
      next_ = size_ + 1;  // stays past the end
      return 0;
    }
    const uint8_t* p = data_ + next_;
    next_ += 4;
    return uint32_t(p[0]) | uint32_t(p[1]) << 8 | uint32_t(p[2]) << 16 | uint32_t(p[3]) << 24;
  }
  const uint8_t* data_;
  uint64_t size_;
  uint64_t x_ = kRansLowerBound;
  uint64_t next_ = 0;
};

}  // namespace dynapack

#endif  // DYNAPACK_RANS_CODER_H_
