#include "range_coder.h"

namespace dynapack {

void RangeEncoder::ShiftLow() {
  // A byte is final once no carry can reach it; runs of 0xff wait in
  // cache_size_ until the carry is known.
  if (low_ < 0xff000000u || low_ >= (uint64_t(1) << 32)) {
    const uint8_t carry = uint8_t(low_ >> 32);
    uint8_t byte = cache_;
    do {
      out_.push_back(uint8_t(byte + carry));
      byte = 0xff;
    } while (--cache_size_ != 0);
    cache_ = uint8_t(low_ >> 24);
  }
  ++cache_size_;
  low_ = (low_ & 0x00ffffffu) << 8;
}

std::vector<uint8_t> RangeEncoder::Finish() {
  for (int i = 0; i < 5; ++i) ShiftLow();
  return std::move(out_);
}

}  // namespace dynapack
