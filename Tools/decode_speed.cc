// Decoding speed of .dpk files, single thread, caches warm: the time to
// decode frames 1 to the last (the positions and every array, as a reader
// asks for them), after frame 0, median of --runs; the files in turns, so
// that a shared machine's noise falls on each alike. A turn is one decode:
// a file decoded straight after itself runs faster than after another file
// (cloth-1600's positions by 11-16 %: the core learns the stream it has
// just seen), and a larger file gains less, so longer turns would favour
// the smaller files (docs/BENCH.md, stop 31).
//
//   dynapack-decode-speed FILE.dpk... [--runs N]
#include <CLI/CLI.hpp>
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <memory>
#include <string>
#include <vector>

#include "bench_common.h"
#include "tool_options.h"

using namespace dynapack;

namespace {

struct Timed {
  std::string path;
  std::unique_ptr<Decoder> decoder;
  std::vector<double> seconds;
  uint64_t coordinates = 0, array_values = 0;  // over frames 1 to the last
};

// Frame 0, then the timed frames 1 to the last.
Status DecodeOnce(Timed* t, std::vector<float>* xyz, std::vector<uint8_t>* values, bool timed) {
  Decoder& d = *t->decoder;
  auto frame = [&](uint32_t f) {
    Status s = d.DecodeFrame(f, xyz->data());
    for (size_t a = 0; s.ok() && a < d.attributes().size(); ++a) s = d.DecodeAttribute(f, a, values->data());
    return s;
  };
  Status s = frame(0);
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t f = 1; s.ok() && f < d.info().num_frames; ++f) s = frame(f);
  if (s.ok() && timed) t->seconds.push_back(bench::SecondsSince(start));
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Decoding speed of .dpk files, one thread, caches warm: frames 1 to the last (positions and "
               "every array) after frame 0, median of the runs, the files in turns.",
               "dynapack-decode-speed");
  app.formatter(std::make_shared<tools::WrappingFormatter>());
  std::vector<std::string> paths;
  int runs = 101;
  app.add_option("FILE", paths, ".dpk files")->required()->check(CLI::ExistingFile);
  app.add_option("--runs", runs, "timed decodes of each file (after one untimed)")
      ->type_name("N")
      ->check(tools::kPositive)
      ->capture_default_str();
  CLI11_PARSE(app, argc, argv);

  std::vector<Timed> files(paths.size());
  size_t xyz_size = 0, values_size = 0;
  for (size_t i = 0; i < paths.size(); ++i) {
    DecoderOptions options;
    options.threads = 1;
    Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(paths[i], options);
    if (!opened.ok()) {
      std::fprintf(stderr, "dynapack-decode-speed: %s: %s\n", paths[i].c_str(), opened.status().message().c_str());
      return 1;
    }
    Timed& t = files[i];
    t.path = paths[i];
    t.decoder = opened.take();
    const FileInfo& info = t.decoder->info();
    const uint64_t frames = info.num_frames > 0 ? info.num_frames - 1 : 0;
    t.coordinates = 3ull * info.num_vertices * frames;
    xyz_size = std::max<size_t>(xyz_size, 3ull * info.num_vertices);
    for (const AttributeInfo& a : t.decoder->attributes()) {
      const uint64_t elements = info.TuplesOf(a.spec.association);
      t.array_values += uint64_t(a.spec.components) * elements * frames;
      values_size = std::max<size_t>(values_size, size_t(a.spec.components) * elements * ValueTypeSize(a.spec.type));
    }
  }
  std::vector<float> xyz(xyz_size);
  std::vector<uint8_t> values(values_size);
  for (int r = 0; r <= runs; ++r)
    for (Timed& t : files)
      if (Status s = DecodeOnce(&t, &xyz, &values, r > 0); !s.ok()) {
        std::fprintf(stderr, "dynapack-decode-speed: %s: %s\n", t.path.c_str(), s.message().c_str());
        return 1;
      }
  std::printf("| file | coordinates | array values | median us | ns per coordinate and value |\n");
  std::printf("|---|---:|---:|---:|---:|\n");
  for (const Timed& t : files) {
    const double median = bench::Median(t.seconds);
    std::printf("| %s | %llu | %llu | %.1f | %.3f |\n", t.path.c_str(), (unsigned long long)t.coordinates,
                (unsigned long long)t.array_values, median * 1e6,
                median * 1e9 / double(t.coordinates + t.array_values));
  }
  return 0;
}
