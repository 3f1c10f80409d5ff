// Little-endian serialization with bounds checks on every read.
#ifndef DYNAPACK_BYTES_H_
#define DYNAPACK_BYTES_H_

#include <cstdint>
#include <cstring>
#include <vector>

namespace dynapack {

class ByteWriter {
 public:
  explicit ByteWriter(std::vector<uint8_t>* out) : out_(out) {}
  void U8(uint8_t v) { out_->push_back(v); }
  void U16(uint16_t v) { Le(v, 2); }
  void U32(uint32_t v) { Le(v, 4); }
  void U64(uint64_t v) { Le(v, 8); }
  void F32(float v) {
    uint32_t bits;
    std::memcpy(&bits, &v, 4);
    U32(bits);
  }
  void F64(double v) {
    uint64_t bits;
    std::memcpy(&bits, &v, 8);
    U64(bits);
  }
  void Bytes(const void* data, size_t size) {
    const uint8_t* p = static_cast<const uint8_t*>(data);
    out_->insert(out_->end(), p, p + size);
  }
  // Variable-length unsigned integer, 7 bits a byte.
  void VarU64(uint64_t v) {
    while (v >= 0x80) {
      U8(uint8_t(v) | 0x80);
      v >>= 7;
    }
    U8(uint8_t(v));
  }
  // The bytes VarU64 writes for v.
  static size_t VarU64Bytes(uint64_t v) {
    size_t n = 1;
    for (; v >= 0x80; v >>= 7) ++n;
    return n;
  }
  // A u32, or as a varint (format 2.10's compact frames).
  void U32OrVarint(bool varint, uint32_t v) { varint ? VarU64(v) : U32(v); }
  size_t size() const { return out_->size(); }

 private:
  void Le(uint64_t v, int n) {
    for (int i = 0; i < n; ++i) out_->push_back(uint8_t(v >> (8 * i)));
  }
  std::vector<uint8_t>* out_;
};

// Every read returns false (and leaves the output alone) past the end; the
// reader then stays failed, so a sequence of reads can be checked once.
class ByteReader {
 public:
  ByteReader(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  bool U8(uint8_t* v) { return Le(v, 1); }
  bool U16(uint16_t* v) { return Le(v, 2); }
  bool U32(uint32_t* v) { return Le(v, 4); }
  bool U64(uint64_t* v) { return Le(v, 8); }
  bool F32(float* v) {
    uint32_t bits;
    if (!U32(&bits)) return false;
    std::memcpy(v, &bits, 4);
    return true;
  }
  bool F64(double* v) {
    uint64_t bits;
    if (!U64(&bits)) return false;
    std::memcpy(v, &bits, 8);
    return true;
  }
  bool VarU64(uint64_t* v) {
    uint64_t result = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      uint8_t byte;
      if (!U8(&byte)) return false;
      result |= uint64_t(byte & 0x7f) << shift;
      if (!(byte & 0x80)) {
        *v = result;
        return true;
      }
    }
    failed_ = true;
    return false;
  }
  // A varint below 2^32.
  bool VarU32(uint32_t* v) {
    uint64_t wide;
    if (!VarU64(&wide) || wide >> 32) return Fail();
    *v = uint32_t(wide);
    return true;
  }
  // What ByteWriter::U32OrVarint wrote.
  bool U32OrVarint(bool varint, uint32_t* v) { return varint ? VarU32(v) : U32(v); }
  // Points at the next `size` bytes and skips them.
  bool Span(size_t size, const uint8_t** out) {
    if (failed_ || size > size_ - pos_) return Fail();
    *out = data_ + pos_;
    pos_ += size;
    return true;
  }
  size_t remaining() const { return failed_ ? 0 : size_ - pos_; }
  size_t position() const { return pos_; }
  bool failed() const { return failed_; }

 private:
  bool Fail() {
    failed_ = true;
    return false;
  }
  template <typename T>
  bool Le(T* v, size_t n) {
    if (failed_ || n > size_ - pos_) return Fail();
    uint64_t r = 0;
    for (size_t i = 0; i < n; ++i) r |= uint64_t(data_[pos_ + i]) << (8 * i);
    pos_ += n;
    *v = T(r);
    return true;
  }
  const uint8_t* data_;
  size_t size_;
  size_t pos_ = 0;
  bool failed_ = false;
};

}  // namespace dynapack

#endif  // DYNAPACK_BYTES_H_
