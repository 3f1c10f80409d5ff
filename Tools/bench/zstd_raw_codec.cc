// zstd on the raw float32 frames, one stream for the whole animation: the
// general-purpose compressor a user reaches for first.
#include "byte_compressors.h"
#include "codecs.h"

namespace dynapack::bench {
namespace {

class ZstdRawCodec : public Codec {
 public:
  explicit ZstdRawCodec(int level) : level_(level) {}
  std::string method() const override { return "zstd-raw"; }
  std::string setting() const override { return "level " + std::to_string(level_); }
  bool lossy() const override { return false; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    auto packed = ZstdCompress(animation.xyz32.data(), animation.coordinates() * sizeof(float),
                               level_, /*long_mode=*/false);
    if (!packed.ok()) return packed.status();
    out->buffers.push_back(packed.take());
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.buffers.size() != 1) return Status(StatusCode::kCorruptData, "one buffer expected");
    return ZstdDecompress(in.buffers[0], xyz,
                          size_t(shape.num_frames) * 3 * shape.num_vertices * sizeof(float));
  }

 private:
  int level_;
};

}  // namespace

std::unique_ptr<Codec> MakeZstdRawCodec(int level) {
  return std::make_unique<ZstdRawCodec>(level);
}

}  // namespace dynapack::bench
