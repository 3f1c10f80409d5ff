// fpzip (Lindstrom and Isenburg): predictive coding of floating-point arrays,
// lossless at full precision, lossy when told to keep fewer bits. Each
// coordinate is one field of vertices x frames, so its Lorenzo predictor sees
// the previous frame as well as the previous vertex (on the chicken this
// layout is 10-30% smaller than interleaved x, y, z).
#include <fpzip.h>

#include "codecs.h"

namespace dynapack::bench {
namespace {

class FpzipCodec : public Codec {
 public:
  // precision: bits kept per float, 32 (or 0) for lossless.
  explicit FpzipCodec(int precision) : precision_(precision == 32 ? 0 : precision) {}
  std::string method() const override { return "fpzip"; }
  std::string setting() const override {
    return precision_ == 0 ? "lossless" : std::to_string(precision_) + " bits kept";
  }
  bool lossy() const override { return precision_ != 0; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    const size_t raw_bytes = animation.coordinates() * sizeof(float);
    // fpzip has no bound function; incompressible data grows by a few bytes.
    std::vector<uint8_t> buffer(raw_bytes + raw_bytes / 8 + 1024);
    const uint32_t n = animation.num_vertices, frames = animation.num_frames;
    std::vector<float> planes(animation.coordinates());
    for (uint32_t f = 0; f < frames; ++f) {
      const float* xyz = animation.frame32(f);
      for (uint32_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) planes[(size_t(k) * frames + f) * n + i] = xyz[3 * i + k];
    }
    FPZ* fpz = fpzip_write_to_buffer(buffer.data(), buffer.size());
    if (!fpz) return Status(StatusCode::kIoError, "fpzip: cannot open stream");
    fpz->type = FPZIP_TYPE_FLOAT;
    fpz->prec = precision_;
    fpz->nx = int(n);
    fpz->ny = int(frames);
    fpz->nz = 1;
    fpz->nf = 3;
    size_t written = 0;
    if (fpzip_write_header(fpz)) written = fpzip_write(fpz, planes.data());
    fpzip_write_close(fpz);
    if (written == 0)
      return Status(StatusCode::kIoError, std::string("fpzip: ") + fpzip_errstr[fpzip_errno]);
    buffer.resize(written);
    out->buffers.push_back(std::move(buffer));
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.buffers.size() != 1) return Status(StatusCode::kCorruptData, "one buffer expected");
    FPZ* fpz = fpzip_read_from_buffer(in.buffers[0].data());
    if (!fpz) return Status(StatusCode::kCorruptData, "fpzip: cannot open stream");
    const uint32_t n = shape.num_vertices, frames = shape.num_frames;
    std::vector<float> planes(size_t(3) * n * frames);
    Status status;
    if (!fpzip_read_header(fpz)) {
      status = Status(StatusCode::kCorruptData, "fpzip: bad header");
    } else if (fpz->type != FPZIP_TYPE_FLOAT || fpz->nx != int(n) || fpz->ny != int(frames) ||
               fpz->nz != 1 || fpz->nf != 3) {
      status = Status(StatusCode::kCorruptData, "fpzip: unexpected array shape");
    } else if (fpzip_read(fpz, planes.data()) == 0) {
      status = Status(StatusCode::kCorruptData, std::string("fpzip: ") + fpzip_errstr[fpzip_errno]);
    }
    fpzip_read_close(fpz);
    if (!status.ok()) return status;
    for (uint32_t f = 0; f < frames; ++f) {
      float* out = xyz + size_t(f) * 3 * n;
      for (uint32_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) out[3 * i + k] = planes[(size_t(k) * frames + f) * n + i];
    }
    return Status::Ok();
  }

 private:
  int precision_;
};

}  // namespace

std::unique_ptr<Codec> MakeFpzipCodec(int precision) {
  return std::make_unique<FpzipCodec>(precision);
}

}  // namespace dynapack::bench
