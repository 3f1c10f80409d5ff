// Dynapack itself, through the public Core API only: what a user of the
// library gets, container and connectivity included in the byte count.
#include "codecs.h"

#include <string>

namespace dynapack::bench {
namespace {

class DynapackCodec : public Codec {
 public:
  DynapackCodec(Predictor predictor, int bits, int reference_window, const Bounds& sequence_bounds,
                int pieces, bool lossless = false) {
    options_.lossless = lossless;
    options_.pieces = uint32_t(pieces);
    options_.predictor = predictor;
    options_.bits = bits;
    options_.reference_window = uint32_t(reference_window);
    // The whole sequence's box, so that `bits` means what it means in the paper.
    options_.bounds = sequence_bounds;
  }
  std::string method() const override {
    return options_.lossless ? "dynapack-lossless" : std::string("dynapack-") + PredictorName(options_.predictor);
  }
  std::string setting() const override {
    const std::string pieces = PiecesSuffix(int(options_.pieces));
    if (options_.lossless)
      return (options_.reference_window > 1 ? "bit-exact, window " + std::to_string(options_.reference_window)
                                            : "float32 bit-exact") +
             pieces;
    const uint32_t window = options_.reference_window;
    return std::to_string(options_.bits) + " bits" + (window > 1 ? ", window " + std::to_string(window) : "") +
           pieces;
  }
  bool lossy() const override { return !options_.lossless; }

  Status Encode(const BenchAnimation& animation, Encoded* out) override {
    out->buffers.clear();
    out->files.clear();
    Mesh mesh;
    mesh.num_vertices = animation.num_vertices;
    mesh.triangles = animation.triangles;
    MemorySink sink;
    auto encoder = Encoder::Open(&sink, mesh, options_);
    if (!encoder.ok()) return encoder.status();
    for (uint32_t f = 0; f < animation.num_frames; ++f) {
      // Lossless: the float32 frames the other lossless peers take.
      Status status = options_.lossless
                          ? encoder.value()->PushFrame(animation.frame32(f), animation.times[f])
                          : encoder.value()->PushFrame(animation.frames[f].data(), animation.times[f]);
      if (!status.ok()) return status;
    }
    Status status = encoder.value()->Finish();
    if (!status.ok()) return status;
    out->buffers.push_back(sink.TakeBytes());
    return Status::Ok();
  }

  Status Decode(const DecodeShape& shape, const Encoded& in, float* xyz) override {
    if (in.buffers.size() != 1) return Status(StatusCode::kInvalidArgument, "one buffer expected");
    auto decoder = Decoder::OpenBuffer(in.buffers[0]);
    if (!decoder.ok()) return decoder.status();
    const FileInfo& info = decoder.value()->info();
    if (info.num_vertices != shape.num_vertices || info.num_frames != shape.num_frames)
      return Status(StatusCode::kCorruptData, "decoded stream has " +
                                                  std::to_string(info.num_vertices) + " vertices, " +
                                                  std::to_string(info.num_frames) + " frames");
    const size_t frame_size = size_t(3) * shape.num_vertices;
    for (uint32_t f = 0; f < shape.num_frames; ++f) {
      Status status = decoder.value()->DecodeFrame(f, xyz + f * frame_size);
      if (!status.ok()) return status;
    }
    return Status::Ok();
  }

 private:
  EncoderOptions options_;
};

}  // namespace

std::string PiecesSuffix(int pieces) { return pieces > 1 ? ", " + std::to_string(pieces) + " pieces" : ""; }

std::unique_ptr<Codec> MakeDynapackCodec(Predictor predictor, int bits, int reference_window,
                                         const Bounds& sequence_bounds, int pieces) {
  return std::make_unique<DynapackCodec>(predictor, bits, reference_window, sequence_bounds, pieces);
}

std::unique_ptr<Codec> MakeDynapackLosslessCodec(int reference_window, int pieces) {
  return std::make_unique<DynapackCodec>(Predictor::kElp, 12, reference_window, Bounds{}, pieces,
                                         /*lossless=*/true);
}

}  // namespace dynapack::bench
