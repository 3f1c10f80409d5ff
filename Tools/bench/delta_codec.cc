// The generic baselines a careful user gets with no mesh codec at all: the
// same quantized integers as Dynapack, differenced in time (first or second
// order), laid out as x, y, z planes per frame, then handed to xz -9e or to
// zstd -19 --long. They are the target of the beyond-the-paper issue.
#include <cstdlib>
#include <cstring>
#include <limits>

#include "byte_compressors.h"
#include "codecs.h"
#include "quantization_grid.h"

namespace dynapack::bench {
namespace {

// Stored in front of the compressed planes so the decoder needs nothing else.
struct DeltaHeader {
  double origin[3];
  double step;
  uint8_t order;
  uint8_t value_bytes;  // 2 when every residual fits int16, else 4
};

class DeltaCodec : public Codec {
 public:
  DeltaCodec(DeltaBackend backend, int order, int bits, const Bounds& sequence_bounds)
      : backend_(backend), order_(order), bits_(bits),
        grid_(QuantizationGrid::ForBits(sequence_bounds, bits)) {}

  std::string method() const override {
    return backend_ == DeltaBackend::kXz ? "delta-xz" : "delta-zstd";
  }
  std::string setting() const override {
    return std::to_string(bits_) + " bits, order " + std::to_string(order_);
  }
  bool lossy() const override { return true; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    const size_t plane_set = size_t(3) * animation.num_vertices;
    std::vector<int32_t> residuals(animation.coordinates());
    std::vector<int32_t> current(plane_set), previous(plane_set), before_previous(plane_set);
    int64_t largest = 0;
    for (uint32_t f = 0; f < animation.num_frames; ++f) {
      const double* xyz = animation.frames[f].data();
      for (uint32_t i = 0; i < animation.num_vertices; ++i)
        for (int k = 0; k < 3; ++k)
          current[k * animation.num_vertices + i] = grid_.Quantize(xyz[3 * i + k], k);
      int32_t* r = residuals.data() + f * plane_set;
      // The first frames have no history to difference against: order drops.
      const int order = std::min<int>(order_, int(f));
      for (size_t j = 0; j < plane_set; ++j) {
        int32_t value = current[j];
        if (order == 1) value -= previous[j];
        if (order == 2) value -= 2 * previous[j] - before_previous[j];
        r[j] = value;
        largest = std::max<int64_t>(largest, std::llabs(value));
      }
      before_previous.swap(previous);
      previous.swap(current);
    }
    DeltaHeader header{};
    for (int k = 0; k < 3; ++k) header.origin[k] = grid_.origin[k];
    header.step = grid_.step;
    header.order = uint8_t(order_);
    header.value_bytes = largest <= std::numeric_limits<int16_t>::max() ? 2 : 4;

    std::vector<uint8_t> planes(residuals.size() * header.value_bytes);
    if (header.value_bytes == 2) {
      for (size_t j = 0; j < residuals.size(); ++j) {
        const int16_t v = int16_t(residuals[j]);
        std::memcpy(&planes[2 * j], &v, 2);
      }
    } else {
      std::memcpy(planes.data(), residuals.data(), planes.size());
    }
    auto packed = Compress(planes);
    if (!packed.ok()) return packed.status();
    out->buffers.push_back(HeaderBuffer(header));
    out->buffers.push_back(packed.take());
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    DeltaHeader header;
    if (in.buffers.size() != 2 || !ReadHeader(in.buffers[0], &header))
      return Status(StatusCode::kCorruptData, "delta: header missing");
    if (header.value_bytes != 2 && header.value_bytes != 4)
      return Status(StatusCode::kCorruptData, "delta: bad value width");
    const uint32_t n = shape.num_vertices;
    const size_t plane_set = size_t(3) * n;
    std::vector<uint8_t> planes(size_t(shape.num_frames) * plane_set * header.value_bytes);
    Status status = Decompress(in.buffers[1], &planes);
    if (!status.ok()) return status;

    QuantizationGrid grid;
    for (int k = 0; k < 3; ++k) grid.origin[k] = header.origin[k];
    grid.step = header.step;
    std::vector<int32_t> current(plane_set), previous(plane_set), before_previous(plane_set);
    for (uint32_t f = 0; f < shape.num_frames; ++f) {
      const uint8_t* r = planes.data() + f * plane_set * header.value_bytes;
      const int order = std::min<int>(header.order, int(f));
      for (size_t j = 0; j < plane_set; ++j) {
        int32_t value;
        if (header.value_bytes == 2) {
          int16_t v;
          std::memcpy(&v, r + 2 * j, 2);
          value = v;
        } else {
          std::memcpy(&value, r + 4 * j, 4);
        }
        if (order == 1) value += previous[j];
        if (order == 2) value += 2 * previous[j] - before_previous[j];
        current[j] = value;
      }
      float* out = xyz + f * plane_set;
      for (uint32_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) out[3 * i + k] = grid.Dequantize(current[k * n + i], k);
      before_previous.swap(previous);
      previous.swap(current);
    }
    return Status::Ok();
  }

 private:
  Result<std::vector<uint8_t>> Compress(const std::vector<uint8_t>& planes) const {
#ifdef DYNAPACK_BENCH_HAVE_LZMA
    if (backend_ == DeltaBackend::kXz) return XzCompress(planes.data(), planes.size());
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZSTD
    if (backend_ == DeltaBackend::kZstdLong)
      return ZstdCompress(planes.data(), planes.size(), 19, /*long_mode=*/true);
#endif
    return Status(StatusCode::kUnsupported, method() + ": library not built in");
  }
  Status Decompress(const std::vector<uint8_t>& packed, std::vector<uint8_t>* planes) const {
#ifdef DYNAPACK_BENCH_HAVE_LZMA
    if (backend_ == DeltaBackend::kXz) return XzDecompress(packed, planes->data(), planes->size());
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZSTD
    if (backend_ == DeltaBackend::kZstdLong)
      return ZstdDecompress(packed, planes->data(), planes->size());
#endif
    return Status(StatusCode::kUnsupported, method() + ": library not built in");
  }

  DeltaBackend backend_;
  int order_;
  int bits_;
  QuantizationGrid grid_;
};

}  // namespace

std::unique_ptr<Codec> MakeDeltaCodec(DeltaBackend backend, int order, int bits,
                                      const Bounds& sequence_bounds) {
  return std::make_unique<DeltaCodec>(backend, order, bits, sequence_bounds);
}

}  // namespace dynapack::bench
