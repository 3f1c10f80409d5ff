// Raw float32 frames: the reference every ratio is read against.
#include <cstring>

#include "codecs.h"

namespace dynapack::bench {
namespace {

class RawFloat32Codec : public Codec {
 public:
  std::string method() const override { return "raw"; }
  std::string setting() const override { return "float32"; }
  bool lossy() const override { return false; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->files.clear();
    out->buffers.assign(1, std::vector<uint8_t>(animation.coordinates() * sizeof(float)));
    std::memcpy(out->buffers[0].data(), animation.xyz32.data(), out->buffers[0].size());
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    const size_t size = size_t(shape.num_frames) * 3 * shape.num_vertices * sizeof(float);
    if (in.buffers.size() != 1 || in.buffers[0].size() != size)
      return Status(StatusCode::kCorruptData, "raw: wrong size");
    std::memcpy(xyz, in.buffers[0].data(), size);
    return Status::Ok();
  }
};

}  // namespace

std::unique_ptr<Codec> MakeRawCodec() { return std::make_unique<RawFloat32Codec>(); }

}  // namespace dynapack::bench
