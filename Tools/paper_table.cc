// Reproduces the Dynapack paper's Chicken Crossing table: every predictor at
// 7, 9, 11 and 13 bits (the paper's B: step = largest extent of the whole
// sequence's box / (2^B - 1); only frame 0 is a keyframe), in bits per
// coordinate per frame counting the whole file. Prints ours beside the
// paper's, checks each decode against step/2, and exits non-zero if any cell
// is above the paper's or any error above the bound.
//
//   dynapack-paper FRAMES...|ARCHIVE.tar.xz [--scratch DIR]
#include <CLI/CLI.hpp>
#include <cmath>
#include <cstdio>

#include "bench_common.h"
#include "error_metrics.h"
#include "tool_options.h"

using namespace dynapack;

int main(int argc, char** argv) {
  CLI::App app("The Dynapack paper's Chicken Crossing table: every predictor at 7, 9, 11 and 13 "
               "bits, ours beside the paper's; exits 1 if a cell is above the paper's or a decode "
               "above its bound.",
               "dynapack-paper");
  app.formatter(std::make_shared<tools::WrappingFormatter>());
  std::vector<std::string> inputs;
  std::string scratch;
  app.add_option("INPUT", inputs,
                 "the chicken's frame files, their directory, or chicken-crossing-obj.tar.xz")
      ->required();
  tools::AddScratchOption(&app, &scratch);
  CLI11_PARSE(app, argc, argv);

  Result<io::Animation> loaded = bench::LoadAnimation(inputs, scratch);
  if (!loaded.ok()) {
    std::fprintf(stderr, "dynapack-paper: %s\n", loaded.status().message().c_str());
    return 1;
  }
  const io::Animation& a = loaded.value();
  const Predictor predictors[4] = {Predictor::kSpace, Predictor::kTime, Predictor::kElp,
                                   Predictor::kReplica};
  const char* names[4] = {"Space only", "Time only", "ELP", "Replica"};
  const int bits[4] = {7, 9, 11, 13};
  const double paper[4][4] = {{1.90, 3.37, 5.20, 7.19},
                              {1.78, 3.29, 5.03, 6.91},
                              {1.37, 1.79, 2.28, 3.01},
                              {1.37, 1.83, 2.35, 2.91}};
  std::printf("Chicken Crossing: %zu frames, %u vertices, %zu triangles\n", a.frames.size(),
              a.num_vertices, a.triangles.size() / 3);
  std::printf("bits per coordinate per frame (whole file), ours / paper, max error / bound\n\n");
  std::printf("| predictor  |");
  for (int b : bits) std::printf("       %2d bit        |", b);
  std::printf("\n|------------|");
  for (int b = 0; b < 4; ++b) std::printf("---------------------|");
  std::printf("\n");
  bool all_below = true, all_within = true;
  std::vector<double> decoded(3ull * a.num_vertices);
  for (int p = 0; p < 4; ++p) {
    std::printf("| %-10s |", names[p]);
    for (int b = 0; b < 4; ++b) {
      EncoderOptions options;
      options.predictor = predictors[p];
      options.bits = bits[b];
      options.bounds = bench::SequenceBounds(a);
      options.point_type = PointType::kFloat64;
      Result<std::vector<uint8_t>> bytes = bench::EncodeInMemory(a, options);
      if (!bytes.ok()) {
        std::fprintf(stderr, "\nencode failed: %s\n", bytes.status().message().c_str());
        return 1;
      }
      const double bpc = 8.0 * double(bytes.value().size()) / (3.0 * a.num_vertices * a.frames.size());
      Result<std::unique_ptr<Decoder>> decoder = Decoder::OpenBuffer(bytes.take());
      if (!decoder.ok()) {
        std::fprintf(stderr, "\ndecode failed: %s\n", decoder.status().message().c_str());
        return 1;
      }
      io::ErrorAccumulator errors;
      for (uint32_t f = 0; f < a.frames.size(); ++f) {
        Status s = decoder.value()->DecodeFrame(f, decoded.data());
        if (!s.ok()) {
          std::fprintf(stderr, "\ndecode failed: %s\n", s.message().c_str());
          return 1;
        }
        errors.AddFrame(a.frames[f].data(), decoded.data(), a.num_vertices);
      }
      const double bound = decoder.value()->info().max_error;
      const bool below = bpc <= paper[p][b], within = errors.max_abs_error() <= bound * (1 + 1e-9);
      all_below &= below;
      all_within &= within;
      std::printf(" %4.2f / %4.2f%s %s |", bpc, paper[p][b], below ? " " : "!", within ? "ok " : "ERR");
    }
    std::printf("\n");
  }
  std::printf("\n%s; %s\n", all_below ? "every cell at or below the paper" : "SOME CELLS ABOVE THE PAPER (!)",
              all_within ? "every decode within step/2" : "SOME DECODES EXCEED step/2");
  return all_below && all_within ? 0 : 1;
}
