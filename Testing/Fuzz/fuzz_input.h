// Reads values off a fuzz input from the front; once the bytes run out
// every value is 0, so that any input, even an empty one, describes a case.
#ifndef DYNAPACK_TESTING_FUZZ_INPUT_H_
#define DYNAPACK_TESTING_FUZZ_INPUT_H_

#include <cstddef>
#include <cstdint>
#include <cstring>
#include <vector>

namespace dynapack::fuzz {

class FuzzInput {
 public:
  FuzzInput(const uint8_t* data, size_t size) : data_(data), size_(size) {}

  uint8_t Byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  bool Bit() { return Byte() & 1; }
  uint32_t U32() {
    uint32_t v = 0;
    for (int i = 0; i < 4; ++i) v |= uint32_t(Byte()) << (8 * i);
    return v;
  }
  uint64_t U64() { return uint64_t(U32()) | uint64_t(U32()) << 32; }
  // 0..n-1 (n > 0); one byte while n fits one, so small choices stay cheap
  // for the mutator to change.
  uint32_t Below(uint32_t n) { return n <= 256 ? Byte() % n : U32() % n; }
  double Double() {
    const uint64_t bits = U64();
    double v;
    std::memcpy(&v, &bits, 8);
    return v;
  }
  // Up to n bytes, fewer at the end of the input.
  std::vector<uint8_t> Bytes(size_t n) {
    const size_t k = n < remaining() ? n : remaining();
    std::vector<uint8_t> out(data_ + pos_, data_ + pos_ + k);
    pos_ += k;
    return out;
  }
  std::vector<uint8_t> Rest() { return Bytes(remaining()); }
  size_t remaining() const { return size_ - pos_; }

 private:
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
};

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_FUZZ_INPUT_H_
