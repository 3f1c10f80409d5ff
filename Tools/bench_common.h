// Shared by the benchmark programs: loading an animation given as frame
// files, a directory or a .tar.xz archive, and coding it in memory.
#ifndef DYNAPACK_TOOLS_BENCH_COMMON_H_
#define DYNAPACK_TOOLS_BENCH_COMMON_H_

#include <dynapack/dynapack.h>

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

#include "frame_files.h"

namespace dynapack::bench {

// inputs: frame files, a directory, or one .tar.xz (unpacked under scratch).
inline Result<io::Animation> LoadAnimation(const std::vector<std::string>& inputs,
                                           const std::string& scratch) {
  Result<std::vector<io::FrameSource>> frames =
      inputs.size() == 1 && inputs[0].size() > 7 &&
              inputs[0].compare(inputs[0].size() - 7, 7, ".tar.xz") == 0
          ? io::UnpackFrameArchive(inputs[0], scratch)
          : io::ListFrames(inputs);
  if (!frames.ok()) return frames.status();
  return io::ReadAnimation(frames.value());
}

inline Bounds SequenceBounds(const io::Animation& a) {
  Bounds b;
  bool first = true;
  for (const auto& frame : a.frames)
    for (size_t i = 0; i < frame.size(); ++i) {
      const int k = int(i % 3);
      if (first || frame[i] < b.min[k]) b.min[k] = frame[i];
      if (first || frame[i] > b.max[k]) b.max[k] = frame[i];
      if (k == 2) first = false;
    }
  return b;
}

// Encodes the whole animation into memory.
inline Result<std::vector<uint8_t>> EncodeInMemory(const io::Animation& a,
                                                   const EncoderOptions& options) {
  MemorySink sink;
  Mesh mesh{a.num_vertices, a.triangles};
  Result<std::unique_ptr<Encoder>> encoder = Encoder::Open(&sink, mesh, options);
  if (!encoder.ok()) return encoder.status();
  for (size_t f = 0; f < a.frames.size(); ++f) {
    Status s = encoder.value()->PushFrame(a.frames[f].data(), a.times[f]);
    if (!s.ok()) return s;
  }
  Status s = encoder.value()->Finish();
  if (!s.ok()) return s;
  return sink.TakeBytes();
}

inline double Median(std::vector<double> v) {
  std::sort(v.begin(), v.end());
  return v.empty() ? 0 : v[v.size() / 2];
}

inline double SecondsSince(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_COMMON_H_
