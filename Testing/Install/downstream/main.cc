// Encodes a few frames of a tetrahedron in memory with the installed codec,
// decodes them and checks every coordinate against the bound.
#include <dynapack/dynapack.h>

#include <cmath>
#include <cstdio>
#include <vector>

int main() {
  dynapack::Mesh mesh;
  mesh.num_vertices = 4;
  mesh.triangles = {0, 1, 2, 0, 3, 1, 1, 3, 2, 2, 3, 0};
  std::vector<std::vector<double>> frames;
  for (int f = 0; f < 5; ++f)
    frames.push_back({0, 0, 0, 1 + 0.1 * f, 0, 0, 0, 1, 0, 0, 0, 1 - 0.05 * f});
  dynapack::MemorySink sink;
  dynapack::EncoderOptions options;
  options.bits = 12;
  auto encoder = dynapack::Encoder::Open(&sink, mesh, options);
  if (!encoder.ok()) return std::fprintf(stderr, "%s\n", encoder.status().message().c_str()), 1;
  for (size_t f = 0; f < frames.size(); ++f)
    if (!encoder.value()->PushFrame(frames[f].data(), double(f)).ok()) return 1;
  if (!encoder.value()->Finish().ok()) return 1;
  const std::vector<uint8_t> bytes = sink.TakeBytes();
  auto decoder = dynapack::Decoder::OpenBuffer(bytes);
  if (!decoder.ok()) return std::fprintf(stderr, "%s\n", decoder.status().message().c_str()), 1;
  const dynapack::FileInfo& info = decoder.value()->info();
  double worst = 0;
  std::vector<double> xyz(3 * info.num_vertices);
  for (uint32_t f = 0; f < info.num_frames; ++f) {
    if (!decoder.value()->DecodeFrame(f, xyz.data()).ok()) return 1;
    for (size_t i = 0; i < xyz.size(); ++i) worst = std::fmax(worst, std::fabs(xyz[i] - frames[f][i]));
  }
  std::printf("dynapack %s (%d.%d): %zu bytes, %u frames, max error %g (bound %g)\n", dynapack::Version(),
              DYNAPACK_VERSION_MAJOR, DYNAPACK_VERSION_MINOR, bytes.size(), info.num_frames, worst, info.max_error);
  return info.num_frames == frames.size() && worst <= info.max_error ? 0 : 1;
}
