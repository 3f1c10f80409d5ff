// The one interface every method of dynapack-bench implements (Dynapack and
// each peer), and the animation they all compress, so that every method sees
// the same frames in the same process.
#ifndef DYNAPACK_TOOLS_BENCH_BENCH_CODEC_H_
#define DYNAPACK_TOOLS_BENCH_BENCH_CODEC_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace dynapack::bench {

// The animation as read, plus the float32 copy that float-based peers take
// (what their users hold in memory).
struct BenchAnimation {
  uint32_t num_vertices = 0;
  uint32_t num_frames = 0;
  std::vector<uint32_t> triangles;
  std::vector<double> times;
  std::vector<std::vector<double>> frames;  // originals, 3 x num_vertices each
  std::vector<float> xyz32;  // all frames, frame-major: 3 x num_vertices each
  Bounds bounds;             // of the whole sequence

  const float* frame32(uint32_t f) const {
    return xyz32.data() + size_t(f) * 3 * num_vertices;
  }
  size_t coordinates() const { return size_t(num_frames) * 3 * num_vertices; }
};

// What a decoder is allowed to know besides the bytes: the sizes, and the
// connectivity (geometry-only peers, like a glTF index buffer, keep it
// elsewhere; their byte counts leave it out, which only favours them).
struct DecodeShape {
  uint32_t num_vertices = 0;
  uint32_t num_frames = 0;
  const std::vector<uint32_t>* triangles = nullptr;
};

// Compressed output: in-memory buffers (one per frame for per-frame codecs)
// and, for codecs that only write files, the files themselves.
struct Encoded {
  std::vector<std::vector<uint8_t>> buffers;
  std::vector<std::string> files;
  uint64_t bytes() const;
};

class Codec {
 public:
  virtual ~Codec() = default;
  virtual std::string method() const = 0;   // the JSON "method" key
  virtual std::string setting() const = 0;  // e.g. "12 bits"
  // Lossless codecs reproduce the float32 input exactly; they are reported but
  // left out of the acceptance check until Dynapack has a lossless mode.
  virtual bool lossy() const = 0;
  // Work a user does once per connectivity, outside the timed runs (e.g. the
  // vertex order a per-frame codec will use).
  virtual Status Prepare(const BenchAnimation& /*animation*/) { return Status::Ok(); }
  // Compresses every frame; `out` is cleared first.
  virtual Status Encode(const BenchAnimation& animation, Encoded* out) = 0;
  // Decodes every frame into shape.num_frames x 3 x num_vertices floats, in
  // the input's vertex order.
  virtual Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) = 0;
};

// A codec's small fixed header (plain struct) as one buffer, and back; the
// read fails on a buffer of another size.
template <typename Header>
std::vector<uint8_t> HeaderBuffer(const Header& header) {
  std::vector<uint8_t> bytes(sizeof header);
  std::memcpy(bytes.data(), &header, sizeof header);
  return bytes;
}
template <typename Header>
bool ReadHeader(const std::vector<uint8_t>& bytes, Header* header) {
  if (bytes.size() != sizeof *header) return false;
  std::memcpy(header, bytes.data(), sizeof *header);
  return true;
}

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_BENCH_CODEC_H_
