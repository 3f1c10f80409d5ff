// meshoptimizer's vertex codec on the same quantized frames as Dynapack,
// followed by zstd -19: what glTF EXT_meshopt_compression users get. Vertices
// are first put in the order gltfpack gives them (vertex cache, then fetch
// order), which is what the codec's byte-wise deltas are designed for.
#include <meshoptimizer.h>

#include <cstring>

#include "byte_compressors.h"
#include "codecs.h"
#include "quantization_grid.h"

namespace dynapack::bench {
namespace {

// KHR_mesh_quantization stores positions as 3 x uint16 padded to 8 bytes.
struct QuantizedVertex {
  uint16_t x, y, z, pad;
};
static_assert(sizeof(QuantizedVertex) == 8, "glTF vertex stride");

struct GridHeader {
  double origin[3];
  double step;
};

class MeshoptZstdCodec : public Codec {
 public:
  MeshoptZstdCodec(int bits, const Bounds& sequence_bounds)
      : bits_(bits), grid_(QuantizationGrid::ForBits(sequence_bounds, bits)) {}
  std::string method() const override { return "meshopt-zstd"; }
  std::string setting() const override { return std::to_string(bits_) + " bits"; }
  bool lossy() const override { return true; }

  // The vertex order depends on connectivity only; a glTF writer computes it
  // once, and the reader never needs the original order (we undo it only to
  // measure the error).
  Status Prepare(const BenchAnimation& animation) override {
    if (bits_ > 16) return Status(StatusCode::kUnsupported, "meshopt-zstd: at most 16 bits");
    const size_t index_count = animation.triangles.size();
    std::vector<unsigned int> optimized(index_count);
    meshopt_optimizeVertexCache(optimized.data(), animation.triangles.data(), index_count,
                                animation.num_vertices);
    new_index_.assign(animation.num_vertices, 0);
    meshopt_optimizeVertexFetchRemap(new_index_.data(), optimized.data(), index_count,
                                     animation.num_vertices);
    // Vertices no triangle uses come back as ~0u: put them at the end.
    uint32_t next = 0;
    for (unsigned int v : new_index_) if (v != ~0u) next = std::max<uint32_t>(next, v + 1);
    for (unsigned int& v : new_index_) if (v == ~0u) v = next++;
    return Status::Ok();
  }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    const uint32_t n = animation.num_vertices, frames = animation.num_frames;
    std::vector<QuantizedVertex> vertices(n);
    std::vector<uint8_t> frame_bytes(meshopt_encodeVertexBufferBound(n, sizeof(QuantizedVertex)));
    // The stream zstd sees: a table of frame sizes, then the encoded frames.
    std::vector<uint8_t> stream(sizeof(uint32_t) * frames);
    for (uint32_t f = 0; f < frames; ++f) {
      const double* xyz = animation.frames[f].data();
      for (uint32_t i = 0; i < n; ++i) {
        QuantizedVertex& q = vertices[new_index_[i]];
        q.x = uint16_t(grid_.Quantize(xyz[3 * i + 0], 0));
        q.y = uint16_t(grid_.Quantize(xyz[3 * i + 1], 1));
        q.z = uint16_t(grid_.Quantize(xyz[3 * i + 2], 2));
        q.pad = 0;
      }
      const uint32_t size = uint32_t(meshopt_encodeVertexBuffer(
          frame_bytes.data(), frame_bytes.size(), vertices.data(), n, sizeof(QuantizedVertex)));
      if (size == 0) return Status(StatusCode::kIoError, "meshopt: encode failed");
      std::memcpy(&stream[sizeof(uint32_t) * f], &size, sizeof size);
      stream.insert(stream.end(), frame_bytes.begin(), frame_bytes.begin() + size);
    }
    GridHeader header{};
    for (int k = 0; k < 3; ++k) header.origin[k] = grid_.origin[k];
    header.step = grid_.step;
    auto packed = ZstdCompress(stream.data(), stream.size(), 19, /*long_mode=*/false);
    if (!packed.ok()) return packed.status();
    out->buffers.push_back(HeaderBuffer(header));
    out->buffers.push_back(packed.take());
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    GridHeader header;
    if (in.buffers.size() != 2 || !ReadHeader(in.buffers[0], &header))
      return Status(StatusCode::kCorruptData, "meshopt-zstd: header missing");
    QuantizationGrid grid;
    for (int k = 0; k < 3; ++k) grid.origin[k] = header.origin[k];
    grid.step = header.step;
    auto stream_size = ZstdDecompressedSize(in.buffers[1]);
    if (!stream_size.ok()) return stream_size.status();
    if (stream_size.value() < sizeof(uint32_t) * shape.num_frames)
      return Status(StatusCode::kCorruptData, "meshopt-zstd: stream too short");
    std::vector<uint8_t> stream(stream_size.value());
    Status status = ZstdDecompress(in.buffers[1], stream.data(), stream.size());
    if (!status.ok()) return status;

    const uint32_t n = shape.num_vertices;
    std::vector<QuantizedVertex> vertices(n);
    size_t offset = sizeof(uint32_t) * shape.num_frames;
    for (uint32_t f = 0; f < shape.num_frames; ++f) {
      uint32_t size;
      std::memcpy(&size, &stream[sizeof(uint32_t) * f], sizeof size);
      if (size > stream.size() - offset)
        return Status(StatusCode::kCorruptData, "meshopt-zstd: frame past the end");
      if (meshopt_decodeVertexBuffer(vertices.data(), n, sizeof(QuantizedVertex),
                                     &stream[offset], size) != 0)
        return Status(StatusCode::kCorruptData, "meshopt: decode failed");
      offset += size;
      float* out = xyz + size_t(f) * 3 * n;
      for (uint32_t i = 0; i < n; ++i) {
        const QuantizedVertex& q = vertices[new_index_[i]];
        out[3 * i + 0] = grid.Dequantize(q.x, 0);
        out[3 * i + 1] = grid.Dequantize(q.y, 1);
        out[3 * i + 2] = grid.Dequantize(q.z, 2);
      }
    }
    return Status::Ok();
  }

 private:
  int bits_;
  QuantizationGrid grid_;
  std::vector<unsigned int> new_index_;  // original vertex -> stored position
};

}  // namespace

std::unique_ptr<Codec> MakeMeshoptZstdCodec(int bits, const Bounds& sequence_bounds) {
  return std::make_unique<MeshoptZstdCodec>(bits, sequence_bounds);
}

}  // namespace dynapack::bench
