#include "bench_runner.h"

#include <algorithm>
#include <chrono>

#include "bench_common.h"
#include "error_metrics.h"

namespace dynapack::bench {

BenchAnimation MakeBenchAnimation(io::Animation animation) {
  BenchAnimation out;
  out.num_vertices = animation.num_vertices;
  out.num_frames = uint32_t(animation.frames.size());
  out.triangles = std::move(animation.triangles);
  out.times = std::move(animation.times);
  out.frames = std::move(animation.frames);
  out.xyz32.reserve(out.coordinates());
  for (int k = 0; k < 3; ++k) {
    out.bounds.min[k] = 1e300;
    out.bounds.max[k] = -1e300;
  }
  for (const auto& frame : out.frames) {
    for (size_t j = 0; j < frame.size(); ++j) {
      out.xyz32.push_back(float(frame[j]));
      const int k = int(j % 3);
      out.bounds.min[k] = std::min(out.bounds.min[k], frame[j]);
      out.bounds.max[k] = std::max(out.bounds.max[k], frame[j]);
    }
  }
  if (out.frames.empty()) out.bounds = Bounds();
  return out;
}

BenchRow RunCodec(Codec& codec, const BenchAnimation& animation, int runs) {
  BenchRow row;
  row.method = codec.method();
  row.setting = codec.setting();
  row.lossy = codec.lossy();
  Status status = codec.Prepare(animation);
  if (!status.ok()) {
    row.failure = status.message();
    return row;
  }

  Encoded encoded;
  std::vector<double> encode_seconds, decode_seconds;
  for (int run = 0; run < runs && status.ok(); ++run) {
    const auto start = std::chrono::steady_clock::now();
    status = codec.Encode(animation, &encoded);
    encode_seconds.push_back(SecondsSince(start));
  }
  const DecodeShape shape{animation.num_vertices, animation.num_frames, &animation.triangles};
  std::vector<float> decoded(animation.coordinates());
  for (int run = 0; run < runs && status.ok(); ++run) {
    // Fresh garbage each run, so a decoder that skips a frame cannot pass on
    // the previous run's output.
    std::fill(decoded.begin(), decoded.end(), float(1e30));
    const auto start = std::chrono::steady_clock::now();
    status = codec.Decode(shape, encoded, decoded.data());
    decode_seconds.push_back(SecondsSince(start));
  }
  if (!status.ok()) {
    row.failure = status.message();
    return row;
  }

  io::ErrorAccumulator errors;
  const size_t frame_size = size_t(3) * animation.num_vertices;
  for (uint32_t f = 0; f < animation.num_frames; ++f)
    errors.AddFrame(animation.frames[f].data(), decoded.data() + f * frame_size,
                    animation.num_vertices);
  const double vertex_frames = double(animation.num_vertices) * animation.num_frames;
  row.bytes = encoded.bytes();
  row.bpc = 8.0 * double(row.bytes) / (3.0 * vertex_frames);
  row.bpvf = 3.0 * row.bpc;
  row.max_error = errors.max_abs_error();
  const double diagonal = errors.bbox_diagonal();
  row.max_error_percent_of_diagonal = diagonal > 0 ? 100.0 * row.max_error / diagonal : 0;
  row.rms_error = errors.rms_error();
  row.kg_error = errors.kg_error();
  row.encode_mvps = vertex_frames / Median(encode_seconds) / 1e6;
  row.decode_mvps = vertex_frames / Median(decode_seconds) / 1e6;
  return row;
}

}  // namespace dynapack::bench
