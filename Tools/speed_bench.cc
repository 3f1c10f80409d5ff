// Codec speed, single thread: encode (quantize + code) and decode (decode +
// dequantize to float32) in million vertices per second, median of --runs.
//
//   dynapack-speed FRAMES...|ARCHIVE.tar.xz [--bits B] [--predictor P]
//                  [--reference-window W] [--runs N] [--scratch DIR]
#include <CLI/CLI.hpp>
#include <cstdio>

#include "bench_common.h"
#include "tool_options.h"

using namespace dynapack;

int main(int argc, char** argv) {
  CLI::App app("Codec speed, single thread: encode (quantize and code) and decode (decode and "
               "dequantize to float32) in million vertices per second, median and best of the runs.",
               "dynapack-speed");
  app.formatter(std::make_shared<tools::WrappingFormatter>());
  std::vector<std::string> inputs;
  std::string scratch;
  EncoderOptions options;
  int runs = 7;
  app.add_option("INPUT", inputs, "frame files, a directory of them, or one .tar.xz")->required();
  tools::AddBitsOption(&app, &options.bits);
  tools::AddPredictorOption(&app, &options.predictor);
  tools::AddReferenceWindowOption(&app, &options.reference_window);
  app.add_option("--runs", runs, "how many times to encode and decode")
      ->type_name("N")
      ->check(tools::kPositive)
      ->capture_default_str();
  tools::AddScratchOption(&app, &scratch);
  CLI11_PARSE(app, argc, argv);

  Result<io::Animation> loaded = bench::LoadAnimation(inputs, scratch);
  if (!loaded.ok()) {
    std::fprintf(stderr, "dynapack-speed: %s\n", loaded.status().message().c_str());
    return 1;
  }
  const io::Animation& a = loaded.value();
  options.bounds = bench::SequenceBounds(a);
  // The codec's input is float32 (what VTK pipelines mostly carry).
  std::vector<std::vector<float>> frames(a.frames.size());
  for (size_t f = 0; f < a.frames.size(); ++f) frames[f].assign(a.frames[f].begin(), a.frames[f].end());
  const double vertices = double(a.num_vertices) * a.frames.size();
  std::vector<double> encode_seconds, decode_seconds;
  std::vector<uint8_t> bytes;
  std::vector<float> out(3ull * a.num_vertices);
  for (int r = 0; r < runs; ++r) {
    MemorySink sink;
    auto start = std::chrono::steady_clock::now();
    Result<std::unique_ptr<Encoder>> encoder = Encoder::Open(&sink, Mesh{a.num_vertices, a.triangles}, options);
    if (!encoder.ok()) return std::fprintf(stderr, "%s\n", encoder.status().message().c_str()), 1;
    for (size_t f = 0; f < frames.size(); ++f)
      if (!encoder.value()->PushFrame(frames[f].data(), a.times[f]).ok()) return 1;
    if (!encoder.value()->Finish().ok()) return 1;
    encode_seconds.push_back(bench::SecondsSince(start));
    bytes = sink.TakeBytes();

    start = std::chrono::steady_clock::now();
    Result<std::unique_ptr<Decoder>> decoder = Decoder::OpenBuffer(bytes);
    if (!decoder.ok()) return std::fprintf(stderr, "%s\n", decoder.status().message().c_str()), 1;
    for (uint32_t f = 0; f < frames.size(); ++f)
      if (!decoder.value()->DecodeFrame(f, out.data()).ok()) return 1;
    decode_seconds.push_back(bench::SecondsSince(start));
  }
  const double enc = bench::Median(encode_seconds), dec = bench::Median(decode_seconds);
  std::printf("%zu frames x %u vertices, %d bits, %s, %zu bytes (%.3f bpc), median of %d runs\n",
              a.frames.size(), a.num_vertices, options.bits, PredictorName(options.predictor),
              bytes.size(), 8.0 * bytes.size() / (3 * vertices), runs);
  // The best run shows the codec with the least interference from a shared
  // machine; the median is what to expect.
  const double enc_best = *std::min_element(encode_seconds.begin(), encode_seconds.end());
  const double dec_best = *std::min_element(decode_seconds.begin(), decode_seconds.end());
  std::printf("encode: %.1f M vertices/s median (%.1f ms), %.1f best\n", vertices / enc / 1e6,
              enc * 1e3, vertices / enc_best / 1e6);
  std::printf("decode: %.1f M vertices/s median (%.1f ms), %.1f best\n", vertices / dec / 1e6,
              dec * 1e3, vertices / dec_best / 1e6);
  return 0;
}
