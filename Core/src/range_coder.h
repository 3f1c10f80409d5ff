// Adaptive multi-symbol range coding, written for this codec.
//
// - RangeEncoder/RangeDecoder: a 32-bit range coder with carry propagation
//   (Subbotin/LZMA style), 15-bit cumulative frequencies.
// - AdaptiveModel<N>: an N-ary distribution (N <= 16) that learns as it
//   codes: each symbol moves the cumulative table toward itself by a shift,
//   fast at first, finer later. Every symbol keeps at least 1/32768, so no
//   symbol is ever impossible and adaptation needs no rescaling pass.
// - BitWriter/BitReader: a plain bit stream for the raw low bits of large
//   residuals, kept apart from the range coder so that reading them costs a
//   shift, not a division.
#ifndef DYNAPACK_RANGE_CODER_H_
#define DYNAPACK_RANGE_CODER_H_

#include <algorithm>
#include <cstdint>
#include <cstring>
#include <vector>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

namespace dynapack {

constexpr int kProbabilityBits = 15;
constexpr uint32_t kProbabilityOne = 1u << kProbabilityBits;

// Per symbol s, where Update moves lanes 1..N of the cumulative table:
// i > s ? kTop + i : i (mod 2^16), as AdaptiveModel<N>::Update says.
template <int N>
struct ModelTargets {
  alignas(16) int16_t lanes[N][N];
};
template <int N>
constexpr ModelTargets<N> MakeModelTargets() {
  ModelTargets<N> t{};
  for (int s = 0; s < N; ++s)
    for (int i = 1; i <= N; ++i)
      t.lanes[s][i - 1] = int16_t(uint16_t(i > s ? int(kProbabilityOne) - N + i : i));
  return t;
}
template <int N>
inline constexpr ModelTargets<N> kModelTargets = MakeModelTargets<N>();

// 32 bytes (64 for N > 8): an array of models is indexed by a shift, and a
// model's lanes never straddle a cache line.
template <int N>
class alignas(32) AdaptiveModel {
  static_assert(N >= 2 && N <= 16, "alphabet of 2 to 16 symbols");

 public:
  static constexpr int kSymbols = N;
  // Without the floors, cumulative values would range over [0, kTop].
  static constexpr int kTop = int(kProbabilityOne) - N;

  constexpr AdaptiveModel() { Reset(); }
  constexpr void Reset() {
    for (int i = 0; i <= N; ++i) low_[i] = int16_t(uint16_t(kTop * i / N + i));
    count_ = 0;
  }
  // The finest (largest) rate this model goes to: 5, or for the attribute
  // models of format 2.7 the cap their frame names, up to 7. A slower rate
  // estimates a steady distribution with less noise, a faster one follows a
  // changing one. The cap holds the count at the last one whose rate it
  // allows (so the rate is one table lookup, as before 2.7).
  static constexpr int kBaseRate = 5;
  static constexpr int kFinestRate = 7;
  constexpr void SetRateCap(int cap) { SetCountLimit(CountLimitOf(cap)); }
  // The same in two steps, for a caller that sets many models to one cap.
  static constexpr uint16_t CountLimitOf(int cap) {
    return uint16_t(cap <= kBaseRate ? kLastRate5 : cap == kBaseRate + 1 ? kLastRate6 : kRateSteps - 1);
  }
  constexpr void SetCountLimit(uint16_t limit) {
    count_limit_ = limit;
    count_ = std::min(count_, limit);
  }
  // Cumulative frequency of the symbols below s; low_[N] holds 32768, which
  // wraps to -32768 in int16 and unwraps here.
  constexpr uint32_t Low(int s) const { return uint16_t(low_[s]); }

  // The symbol s with Low(s) <= target < Low(s + 1).
  __attribute__((always_inline)) int Find(uint32_t target) const {
#if defined(__SSE2__)
    if constexpr (N % 8 == 0) {
      // Lanes 1..N; lane N (-32768 signed) is never above the target. The
      // lanes above it are a suffix (bit j: lane j + 1) and the first one
      // is the symbol; bit N-1 stands in when none is (s = N - 1).
      const __m128i t = _mm_set1_epi16(int16_t(target));
      const __m128i a = _mm_cmpgt_epi16(Lanes(0), t);
      const __m128i b = N == 16 ? _mm_cmpgt_epi16(Lanes(1), t) : _mm_setzero_si128();
      const unsigned above = unsigned(_mm_movemask_epi8(_mm_packs_epi16(a, b)));
      return __builtin_ctz(above | (1u << (N - 1)));
    }
#endif
    int s = 0;
    while (s < N - 1 && Low(s + 1) <= target) ++s;
    return s;
  }

  // Moves the distribution toward s: c += (target - c) >> rate on the
  // unfloored values, written on low_ directly (the floor i cancels). Lane N
  // wraps to itself. Branch-free so it compiles to a few SIMD operations.
  // Forced inline, as the rANS decoder's steps that call it.
  __attribute__((always_inline)) constexpr void Update(int s) {
    const int rate = kRates[count_];
#if defined(__SSE2__)
    if constexpr (N % 8 == 0) {
      // The same arithmetic, 8 lanes a register, the targets from a table;
      // whole-register stores also let the next Find's loads forward from them.
      const __m128i shift = _mm_cvtsi32_si128(rate);
      for (int h = 0; h < N / 8; ++h) {
        const __m128i low = Lanes(h);
        const __m128i target =
            _mm_load_si128(reinterpret_cast<const __m128i*>(kModelTargets<N>.lanes[s] + 8 * h));
        const __m128i step = _mm_sra_epi16(_mm_sub_epi16(target, low), shift);
        _mm_storeu_si128(reinterpret_cast<__m128i*>(low_ + 1 + 8 * h), _mm_add_epi16(low, step));
      }
    } else
#endif
    {
      // Lane N's target is itself (2^15), so it is left alone.
      for (int i = 1; i < N; ++i) {
        const int16_t target = int16_t(uint16_t(i > s ? kTop + i : i));
        low_[i] = int16_t(low_[i] + int16_t(int16_t(target - low_[i]) >> rate));
      }
    }
    // Last: a store that may alias the lanes would make them load again.
    count_ += count_ < count_limit_;
  }

 private:
#if defined(__SSE2__)
  __m128i Lanes(int h) const {
    return _mm_loadu_si128(reinterpret_cast<const __m128i*>(low_ + 1 + 8 * h));
  }
#endif
  static constexpr int kRateSteps = 256;
  static constexpr uint16_t kLastRate5 = 63, kLastRate6 = kRateSteps - 2;
  // Fast adaptation for the first symbols a context sees, then finer: rate 5
  // from the 17th symbol, 6 from the 65th, 7 from the 256th (as far as the
  // cap lets the count go).
  struct RateTable {
    uint8_t rates[kRateSteps];
  };
  static constexpr RateTable MakeRates() {
    RateTable t{};
    for (int i = 0; i < kRateSteps; ++i)
      t.rates[i] = uint8_t(i < 1 ? 2 : i < 4 ? 3 : i < 16 ? 4 : i < 64 ? 5 : i < kRateSteps - 1 ? 6 : 7);
    return t;
  }
  static constexpr RateTable kRateTable = MakeRates();
  static constexpr const uint8_t* kRates = kRateTable.rates;
  int16_t low_[N + 1] = {};
  uint16_t count_ = 0;  // not a character type: its stores alias no lanes, no coder state
  uint16_t count_limit_ = kLastRate5;  // of the cap: 63, 254 or 255
};

class RangeEncoder {
 public:
  template <int N>
  void Encode(AdaptiveModel<N>& model, int symbol) {
    const uint32_t lo = model.Low(symbol), hi = model.Low(symbol + 1);
    const uint32_t r = range_ >> kProbabilityBits;
    low_ += uint64_t(r) * lo;
    range_ = r * (hi - lo);
    while (range_ < (1u << 24)) {
      range_ <<= 8;
      ShiftLow();
    }
    model.Update(symbol);
  }
  // Flushes and returns the bytes; the encoder is then spent.
  std::vector<uint8_t> Finish();

 private:
  void ShiftLow();
  uint64_t low_ = 0;
  uint32_t range_ = 0xffffffffu;
  uint8_t cache_ = 0;
  uint64_t cache_size_ = 1;
  std::vector<uint8_t> out_;
};

class RangeDecoder {
 public:
  RangeDecoder(const uint8_t* data, size_t size) : data_(data), end_(data + size) {
    uint32_t code = 0;
    for (int i = 0; i < 5; ++i) code = (code << 8) | NextByte();
    code_ = code;
  }

  template <int N>
  int Decode(AdaptiveModel<N>& model) {
    uint32_t code = uint32_t(code_), range = uint32_t(range_);
    const uint32_t r = range >> kProbabilityBits;
    int s;
    if constexpr (N == 2) {
      // One comparison with the split point: no division.
      s = code >= r * model.Low(1);
    } else {
      // One division, then a branch-free search: cheaper than mispredicted
      // comparisons. Only corrupt data gets past the last symbol.
      const uint32_t target = std::min(code / r, kProbabilityOne - 1);
      s = model.Find(target);
    }
    const uint32_t lo = model.Low(s), hi = model.Low(s + 1);
    code -= r * lo;
    range = r * (hi - lo);
    while (range < (1u << 24)) {
      range <<= 8;
      code = (code << 8) | NextByte();
    }
    code_ = code;
    range_ = range;
    model.Update(s);
    return s;
  }
  // True when the decoder read well past its input: the data was corrupt.
  bool overran() const { return overrun_ > 4; }

 private:
  uint32_t NextByte() {
    if (data_ < end_) return *data_++;
    ++overrun_;
    return 0;
  }
  const uint8_t* data_;
  const uint8_t* end_;
  // 32-bit values kept in 64-bit fields: stores of decoded int32 positions
  // may not alias them, so the compiler can keep them in registers.
  uint64_t code_ = 0, range_ = 0xffffffffu;
  uint64_t overrun_ = 0;
};

class BitWriter {
 public:
  // Appends the low `n` bits of `value` (n <= 57).
  void Put(uint64_t value, int n) {
    acc_ |= (value & ((uint64_t(1) << n) - 1)) << fill_;
    fill_ += n;
    while (fill_ >= 8) {
      out_.push_back(uint8_t(acc_));
      acc_ >>= 8;
      fill_ -= 8;
    }
  }
  std::vector<uint8_t> Finish() {
    if (fill_ > 0) out_.push_back(uint8_t(acc_));
    acc_ = 0;
    fill_ = 0;
    return std::move(out_);
  }

 private:
  uint64_t acc_ = 0;
  int fill_ = 0;
  std::vector<uint8_t> out_;
};

// Reads a bit stream through a 64-bit accumulator refilled 32 bits at a
// time by one unaligned load. The caller's buffer must have 8 readable bytes
// past `size` (PaddedCopy makes them); the load address stops at the end, so
// corrupt data reads zeros and is noticed afterwards (overran()). Trivially
// copyable, so a hot loop can keep it in registers.
class BitReader {
 public:
  static std::vector<uint8_t> PaddedCopy(const uint8_t* data, size_t size) {
    std::vector<uint8_t> padded(size + 8, 0);
    if (size) std::memcpy(padded.data(), data, size);
    return padded;
  }
  BitReader(const uint8_t* padded, size_t size) : data_(padded), size_(size) {}
  // Reads `n` bits, n <= 32.
  uint64_t Get(int n) {
    if (fill_ < 32) {
      uint32_t word;
      std::memcpy(&word, data_ + std::min(next_, size_), 4);
      acc_ |= uint64_t(word) << fill_;
      fill_ += 32;
      next_ += 4;
    }
    const uint64_t v = acc_ & ((uint64_t(1) << n) - 1);
    acc_ >>= n;
    fill_ -= n;
    consumed_ += unsigned(n);
    return v;
  }
  bool overran() const { return consumed_ > 8 * size_; }

 private:
  const uint8_t* data_;
  uint64_t size_;
  uint64_t acc_ = 0, next_ = 0, consumed_ = 0;
  int fill_ = 0;
};

}  // namespace dynapack

#endif  // DYNAPACK_RANGE_CODER_H_
