// dynapack-bench: Dynapack and its peers on the same frames in one process,
// with size, error and speed per method and setting. See docs/BENCH.md.
#include <unistd.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <sstream>
#include <string>
#include <system_error>
#include <vector>

#include "bench_report.h"
#include "bench_runner.h"
#include "codecs.h"
#include "error_metrics.h"
#include "frame_files.h"
#include "quantization_grid.h"

namespace dynapack::bench {
namespace {

constexpr int kExitUsage = 1;
constexpr int kExitMethodFailed = 2;
constexpr int kExitAcceptanceFailed = 3;

const char kUsage[] =
    "usage: dynapack-bench [options] INPUT...\n"
    "  INPUT            frame files, a directory of them, a .pvd (VTK builds),\n"
    "                   or a .tar.xz of frames (unpacked into --scratch)\n"
    "  --frames A:B     only frames A..B-1 of the input (0-based; 'A:' to the end)\n"
    "  --runs N         encode and decode runs per setting; speeds are medians (3)\n"
    "  --bits LIST      bit depths for Dynapack and the quantizing peers\n"
    "                   (default 7,8,9,10,11,12,13,14,16,18,20)\n"
    "  --windows LIST   Dynapack reference windows, each at every --bits (1,64;\n"
    "                   1 is the paper's scheme, more refers back to older frames)\n"
    "  --fpzip LIST     fpzip precisions in bits, 32 = lossless (16,20,24,28,32)\n"
    "  --pieces LIST    Dynapack piece counts, each at every setting (1); with\n"
    "                   more than one, a table of each setting's bytes by piece\n"
    "                   count and their ratio to one piece follows\n"
    "  --methods LIST   only these methods (see --list-methods)\n"
    "  --scratch DIR    for unpacked archives and file-based methods\n"
    "                   (default: a fresh folder in the system's temp folder)\n"
    "  --json           print the rows as one JSON array instead of the table\n"
    "  --plot DIR       write rate-distortion plots rd_max_error.png and\n"
    "                   rd_kg_error.png (and the rows as bench.json) into DIR\n"
    "  --acceptance     check the acceptance of issue 4 (every lossy peer setting\n"
    "                   beaten); exit status 3 when it fails\n"
    "  --list-methods   print the method names and whether this build has them\n"
    "exit status: 0 ok, 1 bad usage or input, 2 a method failed, 3 acceptance failed\n";

struct Options {
  std::vector<std::string> inputs;
  bool has_slice = false;
  uint32_t slice_begin = 0, slice_end = 0;  // slice_end 0 with has_slice: to the end
  int runs = 3;
  CodecPlan plan;
  std::string scratch_dir;
  bool json = false;
  std::string plot_dir;
  bool acceptance = false;
  bool list_methods = false;
};

bool ParseIntList(const std::string& text, int lo, int hi, std::vector<int>* out) {
  out->clear();
  std::stringstream stream(text);
  std::string item;
  while (std::getline(stream, item, ',')) {
    char* end = nullptr;
    const long value = std::strtol(item.c_str(), &end, 10);
    if (item.empty() || *end != '\0' || value < lo || value > hi) return false;
    out->push_back(int(value));
  }
  return !out->empty();
}

bool ParseSlice(const std::string& text, Options* options) {
  const size_t colon = text.find(':');
  if (colon == std::string::npos) return false;
  const std::string begin = text.substr(0, colon), end = text.substr(colon + 1);
  char* stop = nullptr;
  options->slice_begin = begin.empty() ? 0 : uint32_t(std::strtoul(begin.c_str(), &stop, 10));
  if (!begin.empty() && *stop != '\0') return false;
  options->slice_end = end.empty() ? 0 : uint32_t(std::strtoul(end.c_str(), &stop, 10));
  if (!end.empty() && (*stop != '\0' || options->slice_end <= options->slice_begin)) return false;
  options->has_slice = true;
  return true;
}

// Returns an error message, empty on success.
std::string ParseArguments(int argc, char** argv, Options* options) {
  // Up to 20 bits: every peer's finest setting (zfp's finest tolerance on
  // the chicken lies between the 16- and 18-bit steps) meets a row of ours.
  options->plan.bits = {7, 8, 9, 10, 11, 12, 13, 14, 16, 18, 20};
  options->plan.fpzip_precisions = {16, 20, 24, 28, 32};
  options->plan.reference_windows = {1, 64};
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](std::string* out) {
      if (i + 1 >= argc) return false;
      *out = argv[++i];
      return true;
    };
    std::string text;
    if (arg == "--frames") {
      if (!value(&text) || !ParseSlice(text, options)) return "--frames wants A:B with A < B";
    } else if (arg == "--runs") {
      if (!value(&text) || (options->runs = std::atoi(text.c_str())) < 1)
        return "--runs wants a positive count";
    } else if (arg == "--bits") {
      if (!value(&text) || !ParseIntList(text, 1, kMaxBits, &options->plan.bits))
        return "--bits wants a comma list of 1.." + std::to_string(kMaxBits);
    } else if (arg == "--windows") {
      if (!value(&text) ||
          !ParseIntList(text, 1, int(kMaxReferenceWindow), &options->plan.reference_windows))
        return "--windows wants a comma list of 1.." + std::to_string(kMaxReferenceWindow);
    } else if (arg == "--pieces") {
      if (!value(&text) || !ParseIntList(text, 1, int(kMaxPieces), &options->plan.pieces))
        return "--pieces wants a comma list of 1.." + std::to_string(kMaxPieces);
      if (std::find(options->plan.pieces.begin(), options->plan.pieces.end(), 1) == options->plan.pieces.end())
        options->plan.pieces.insert(options->plan.pieces.begin(), 1);  // what the cost is measured against
    } else if (arg == "--fpzip") {
      if (!value(&text) || !ParseIntList(text, 2, 32, &options->plan.fpzip_precisions))
        return "--fpzip wants a comma list of 2..32";
    } else if (arg == "--methods") {
      if (!value(&text)) return "--methods wants a comma list";
      std::stringstream stream(text);
      std::string name;
      const auto known = AllMethodNames();
      while (std::getline(stream, name, ',')) {
        if (std::find(known.begin(), known.end(), name) == known.end())
          return "unknown method '" + name + "' (see --list-methods)";
        options->plan.methods.push_back(name);
      }
    } else if (arg == "--scratch") {
      if (!value(&options->scratch_dir)) return "--scratch wants a folder";
    } else if (arg == "--json") {
      options->json = true;
    } else if (arg == "--plot") {
      if (!value(&options->plot_dir)) return "--plot wants a folder";
    } else if (arg == "--acceptance") {
      options->acceptance = true;
    } else if (arg == "--list-methods") {
      options->list_methods = true;
    } else if (arg == "-h" || arg == "--help") {
      return "help";
    } else if (!arg.empty() && arg[0] == '-') {
      return "unknown option " + arg;
    } else {
      options->inputs.push_back(arg);
    }
  }
  if (options->inputs.empty() && !options->list_methods) return "no input";
  return "";
}

bool EndsWith(const std::string& text, const std::string& suffix) {
  return text.size() >= suffix.size() &&
         text.compare(text.size() - suffix.size(), suffix.size(), suffix) == 0;
}

Result<std::vector<io::FrameSource>> ListInputFrames(const Options& options) {
  if (options.inputs.size() == 1 && EndsWith(options.inputs[0], ".tar.xz"))
    return io::UnpackFrameArchive(options.inputs[0], options.scratch_dir + "/frames");
  return io::ListFrames(options.inputs);
}

void ShowProgress(size_t done, size_t total) {
  if (done == total || done % 50 == 0)
    std::fprintf(stderr, "\rreading frames: %zu/%zu%s", done, total, done == total ? "\n" : "");
}

// The plots are drawn by plot_rd.py from the JSON rows (python3-matplotlib).
int WritePlots(const std::vector<BenchRow>& rows, const std::string& title,
               const std::string& plot_dir) {
#if defined(DYNAPACK_BENCH_PYTHON) && defined(DYNAPACK_BENCH_PLOT_SCRIPT)
  std::error_code error;
  std::filesystem::create_directories(plot_dir, error);
  const std::string json_path = plot_dir + "/bench.json";
  std::FILE* file = std::fopen(json_path.c_str(), "w");
  if (!file) {
    std::fprintf(stderr, "dynapack-bench: cannot write %s\n", json_path.c_str());
    return kExitUsage;
  }
  PrintJson(rows, file);
  std::fclose(file);
  auto quote = [](const std::string& text) {
    std::string out = "'";
    for (char c : text) out += c == '\'' ? std::string("'\\''") : std::string(1, c);
    return out + "'";
  };
  const std::string command = quote(DYNAPACK_BENCH_PYTHON) + " " +
                              quote(DYNAPACK_BENCH_PLOT_SCRIPT) + " " + quote(json_path) + " " +
                              quote(plot_dir) + " --title " + quote(title);
  if (std::system(command.c_str()) != 0) {
    std::fprintf(stderr, "dynapack-bench: plotting failed: %s\n", command.c_str());
    return kExitUsage;
  }
  std::fprintf(stderr, "plots written to %s\n", plot_dir.c_str());
  return 0;
#else
  (void)rows;
  (void)title;
  std::fprintf(stderr,
               "dynapack-bench: built without a python3 that has matplotlib "
               "(python3-matplotlib); cannot write plots to %s\n",
               plot_dir.c_str());
  return kExitUsage;
#endif
}

// What follows a Dynapack setting's bits (", window 64"): rows of one method
// and variant form one series.
std::string Variant(const BenchRow& row) {
  const size_t bits = row.setting.find(" bits");
  return bits == std::string::npos ? row.setting : row.setting.substr(bits + 5);
}

// Keeps the table grouped by series and ordered by depth within each.
void InsertInSeries(BenchRow row, int bits, std::vector<BenchRow>* rows) {
  auto same_series = [&](const BenchRow& r) {
    return r.method == row.method && Variant(r) == Variant(row);
  };
  auto after = std::find_if(rows->begin(), rows->end(), [&](const BenchRow& r) {
    return same_series(r) && std::atoi(r.setting.c_str()) > bits;
  });
  if (after == rows->end()) after = std::find_if(rows->rbegin(), rows->rend(), same_series).base();
  rows->insert(after, std::move(row));
}

// The acceptance asks, for each peer setting, for some Dynapack setting at
// least as accurate and smaller. A peer setting that --bits does not match
// (more accurate than the deepest depth, or far coarser than the shallowest)
// gets Dynapack at the coarsest depth whose bound, step / 2, is within the
// peer's max error, for every wanted predictor.
void AddDynapackDepthsForAcceptance(const BenchAnimation& animation, const Options& options,
                                    std::vector<BenchRow>* rows) {
  auto is_dynapack = [](const BenchRow& row) { return row.method.rfind("dynapack-", 0) == 0; };
  std::vector<int> depths;
  for (const BenchRow& peer : *rows) {
    if (is_dynapack(peer) || peer.method.rfind("delta-", 0) == 0 || !peer.lossy ||
        !peer.failure.empty())
      continue;
    bool beaten = false;
    for (const BenchRow& ours : *rows)
      beaten = beaten || (is_dynapack(ours) && ours.failure.empty() &&
                          ours.max_error <= peer.max_error && ours.bytes < peer.bytes);
    if (beaten) continue;
    int bits = 1;
    while (bits < kMaxBits &&
           QuantizationGrid::ForBits(animation.bounds, bits).max_error() > peer.max_error)
      ++bits;
    const auto& planned = options.plan.bits;
    if (std::find(planned.begin(), planned.end(), bits) == planned.end() &&
        std::find(depths.begin(), depths.end(), bits) == depths.end())
      depths.push_back(bits);
  }
  std::sort(depths.begin(), depths.end());
  for (int bits : depths) {
    std::fprintf(stderr, "acceptance: adding dynapack at %d bits to match a peer's max error\n",
                 bits);
    for (const auto& codec : MakeDynapackCodecs(options.plan, {bits}, animation.bounds))
      InsertInSeries(RunCodec(*codec, animation, options.runs), bits, rows);
  }
}

int Main(int argc, char** argv) {
  Options options;
  const std::string usage_error = ParseArguments(argc, argv, &options);
  if (!usage_error.empty()) {
    if (usage_error != "help") std::fprintf(stderr, "dynapack-bench: %s\n", usage_error.c_str());
    std::fputs(kUsage, usage_error == "help" ? stdout : stderr);
    return usage_error == "help" ? 0 : kExitUsage;
  }

  bool own_scratch = false;
  if (options.scratch_dir.empty()) {
    options.scratch_dir = (std::filesystem::temp_directory_path() /
                           ("dynapack-bench-" + std::to_string(getpid())))
                              .string();
    own_scratch = true;
  }
  options.plan.scratch_dir = options.scratch_dir;

  if (options.list_methods) {
    BenchAnimation empty;
    const CodecList built = MakeCodecs(empty, options.plan);
    for (const std::string& name : AllMethodNames()) {
      bool present = false;
      for (const auto& codec : built.codecs) present = present || codec->method() == name;
      std::printf("%-18s %s\n", name.c_str(), present ? "built in" : "not built");
    }
    return 0;
  }

  auto frames = ListInputFrames(options);
  if (!frames.ok()) {
    std::fprintf(stderr, "dynapack-bench: %s\n", frames.status().message().c_str());
    return kExitUsage;
  }
  std::vector<io::FrameSource> sources = frames.take();
  if (options.has_slice) {
    const uint32_t end = options.slice_end ? options.slice_end : uint32_t(sources.size());
    if (options.slice_begin >= sources.size() || end > sources.size()) {
      std::fprintf(stderr, "dynapack-bench: --frames %u:%u outside the %zu frames\n",
                   options.slice_begin, end, sources.size());
      return kExitUsage;
    }
    sources = std::vector<io::FrameSource>(sources.begin() + options.slice_begin,
                                           sources.begin() + end);
  }
  auto read = io::ReadAnimation(sources, ShowProgress);
  if (!read.ok()) {
    std::fprintf(stderr, "dynapack-bench: %s\n", read.status().message().c_str());
    return kExitUsage;
  }
  const BenchAnimation animation = MakeBenchAnimation(read.take());
  if (animation.num_frames == 0 || animation.num_vertices == 0) {
    std::fprintf(stderr, "dynapack-bench: no frames or no vertices\n");
    return kExitUsage;
  }

  CodecList codecs = MakeCodecs(animation, options.plan);
  for (const std::string& skipped : codecs.skipped)
    std::fprintf(stderr, "skipped: %s\n", skipped.c_str());
  std::vector<BenchRow> rows;
  for (size_t i = 0; i < codecs.codecs.size(); ++i) {
    Codec& codec = *codecs.codecs[i];
    std::fprintf(stderr, "[%zu/%zu] %s %s\n", i + 1, codecs.codecs.size(),
                 codec.method().c_str(), codec.setting().c_str());
    rows.push_back(RunCodec(codec, animation, options.runs));
    if (!rows.back().failure.empty())
      std::fprintf(stderr, "  FAILED: %s\n", rows.back().failure.c_str());
  }
  if (options.acceptance) AddDynapackDepthsForAcceptance(animation, options, &rows);
  const bool any_failed = std::any_of(rows.begin(), rows.end(),
                                      [](const BenchRow& row) { return !row.failure.empty(); });

  BenchSummary summary;
  summary.input = options.inputs.size() == 1 ? options.inputs[0]
                                             : options.inputs[0] + " (+ more)";
  summary.num_vertices = animation.num_vertices;
  summary.num_triangles = uint32_t(animation.triangles.size() / 3);
  summary.num_frames = animation.num_frames;
  summary.first_frame = options.slice_begin;
  {
    io::ErrorAccumulator box;  // the diagonal, measured the same way as the errors
    for (const auto& frame : animation.frames)
      box.AddFrame(frame.data(), frame.data(), animation.num_vertices);
    summary.bbox_diagonal = box.bbox_diagonal();
  }
  summary.runs = options.runs;
  summary.skipped = codecs.skipped;

  if (options.json) {
    PrintJson(rows, stdout);
  } else {
    PrintTable(summary, rows, stdout);
    if (options.plan.pieces.size() > 1) PrintPieceCost(rows, options.plan.pieces, stdout);
  }
  int status = any_failed ? kExitMethodFailed : 0;
  if (!options.plot_dir.empty()) {
    const std::string title = std::filesystem::path(summary.input).filename().string() + ", " +
                              std::to_string(animation.num_frames) + " frames";
    if (int plot_status = WritePlots(rows, title, options.plot_dir)) status = plot_status;
  }
  if (options.acceptance) {
    // With --json, stdout carries only the JSON.
    if (!CheckAcceptance(rows, options.json ? stderr : stdout) && status == 0)
      status = kExitAcceptanceFailed;
  }
  if (own_scratch) {
    std::error_code ignored;
    std::filesystem::remove_all(options.scratch_dir, ignored);
  }
  return status;
}

}  // namespace
}  // namespace dynapack::bench

int main(int argc, char** argv) { return dynapack::bench::Main(argc, argv); }
