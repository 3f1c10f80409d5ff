// zfp (Lindstrom) in fixed-accuracy mode with the tolerance set to Dynapack's
// error bound at a bit depth, so both promise the same worst case. Each
// coordinate is one 2D array, vertices x frames, so zfp's 4x4 blocks span
// four consecutive frames of four consecutive vertices.
#include <zfp.h>

#include <cstdio>

#include "codecs.h"
#include "quantization_grid.h"

namespace dynapack::bench {
namespace {

// One zfp stream per coordinate plane, each with its full header.
Result<std::vector<uint8_t>> CompressPlane(float* plane, uint32_t nx, uint32_t ny,
                                           double tolerance) {
  zfp_field* field = zfp_field_2d(plane, zfp_type_float, nx, ny);
  zfp_stream* zfp = zfp_stream_open(nullptr);
  zfp_stream_set_accuracy(zfp, tolerance);
  std::vector<uint8_t> buffer(zfp_stream_maximum_size(zfp, field));
  bitstream* bits = stream_open(buffer.data(), buffer.size());
  zfp_stream_set_bit_stream(zfp, bits);
  zfp_stream_rewind(zfp);
  size_t written = 0;
  if (zfp_write_header(zfp, field, ZFP_HEADER_FULL)) written = zfp_compress(zfp, field);
  zfp_field_free(field);
  zfp_stream_close(zfp);
  stream_close(bits);
  if (written == 0) return Status(StatusCode::kIoError, "zfp: compression failed");
  buffer.resize(written);
  return buffer;
}

Status DecompressPlane(const std::vector<uint8_t>& in, float* plane, uint32_t nx, uint32_t ny) {
  zfp_field* field = zfp_field_alloc();
  zfp_stream* zfp = zfp_stream_open(nullptr);
  bitstream* bits = stream_open(const_cast<uint8_t*>(in.data()), in.size());
  zfp_stream_set_bit_stream(zfp, bits);
  zfp_stream_rewind(zfp);
  Status status;
  if (!zfp_read_header(zfp, field, ZFP_HEADER_FULL)) {
    status = Status(StatusCode::kCorruptData, "zfp: bad header");
  } else if (field->type != zfp_type_float || field->nx != nx || field->ny != ny ||
             field->nz != 0) {
    status = Status(StatusCode::kCorruptData, "zfp: unexpected array shape");
  } else {
    zfp_field_set_pointer(field, plane);
    if (zfp_decompress(zfp, field) == 0)
      status = Status(StatusCode::kCorruptData, "zfp: decompression failed");
  }
  zfp_field_free(field);
  zfp_stream_close(zfp);
  stream_close(bits);
  return status;
}

class ZfpCodec : public Codec {
 public:
  ZfpCodec(int bits, const Bounds& sequence_bounds)
      : bits_(bits), tolerance_(QuantizationGrid::ForBits(sequence_bounds, bits).max_error()) {}
  std::string method() const override { return "zfp"; }
  std::string setting() const override {
    char text[64];
    std::snprintf(text, sizeof text, "tolerance %.3g (= %d-bit bound)", tolerance_, bits_);
    return text;
  }
  bool lossy() const override { return true; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    const uint32_t n = animation.num_vertices, frames = animation.num_frames;
    std::vector<float> plane(size_t(n) * frames);
    for (int k = 0; k < 3; ++k) {
      for (uint32_t f = 0; f < frames; ++f) {
        const float* xyz = animation.frame32(f);
        for (uint32_t i = 0; i < n; ++i) plane[size_t(f) * n + i] = xyz[3 * i + k];
      }
      auto packed = CompressPlane(plane.data(), n, frames, tolerance_);
      if (!packed.ok()) return packed.status();
      out->buffers.push_back(packed.take());
    }
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.buffers.size() != 3) return Status(StatusCode::kCorruptData, "zfp: 3 planes expected");
    const uint32_t n = shape.num_vertices, frames = shape.num_frames;
    std::vector<float> plane(size_t(n) * frames);
    for (int k = 0; k < 3; ++k) {
      Status status = DecompressPlane(in.buffers[k], plane.data(), n, frames);
      if (!status.ok()) return status;
      for (uint32_t f = 0; f < frames; ++f) {
        float* out = xyz + size_t(f) * 3 * n;
        for (uint32_t i = 0; i < n; ++i) out[3 * i + k] = plane[size_t(f) * n + i];
      }
    }
    return Status::Ok();
  }

 private:
  int bits_;
  double tolerance_;
};

}  // namespace

std::unique_ptr<Codec> MakeZfpCodec(int bits, const Bounds& sequence_bounds) {
  return std::make_unique<ZfpCodec>(bits, sequence_bounds);
}

}  // namespace dynapack::bench
