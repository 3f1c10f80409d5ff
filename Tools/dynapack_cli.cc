// dynapack: encode animations of triangle meshes, decode them, inspect and
// compare files. Run `dynapack help` for the commands.
#include <dynapack/dynapack.h>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <new>
#include <string>
#include <unistd.h>
#include <vector>

#include "error_metrics.h"
#include "frame_files.h"

namespace fs = std::filesystem;
using namespace dynapack;

namespace {

const char kUsage[] =
    "usage:\n"
    "  dynapack encode INPUT... -o OUT.dpk [--bits B | --max-error E | --lossless]\n"
    "                  [--array-tolerance NAME=ABS|NAME=rel:REL|NAME=lossless]...\n"
    "                  [--predictor space|time|elp|replica|auto] [--keyframe-interval K]\n"
    "                  [--reference-window W] [-q]\n"
    "      INPUT: frame files, or one directory of them (ordered by the number in\n"
    "      the name). Defaults: --bits 12 over the whole sequence's bounding box,\n"
    "      --predictor elp, --keyframe-interval 0 (only the first frame),\n"
    "      --reference-window 1 (each frame predicted from the one before; up to\n"
    "      255 lets looped motion refer to its last cycle, holding W + 1 frames).\n"
    "      --lossless keeps the points bit-exact. Point and cell arrays of VTK\n"
    "      inputs are kept losslessly unless --array-tolerance (repeatable; NAME *\n"
    "      for every array not named) bounds their error; field data and string\n"
    "      arrays are kept as they are.\n"
    "  dynapack decode IN.dpk -o OUTDIR [--format obj|vtp] [--frames A:B] [--salvage] [-q]\n"
    "      A finished file that is damaged is an error naming the first damaged\n"
    "      frame; --salvage writes the frames that are intact and says what is lost.\n"
    "  dynapack info IN.dpk [--json] [--verify]\n"
    "      --verify reads every frame and checks its CRC.\n"
    "  dynapack compare ORIGINAL... DECODED.dpk [--json]\n";

int Fail(const std::string& message) {
  std::fprintf(stderr, "dynapack: %s\n", message.c_str());
  return 1;
}
int Fail(const Status& s) { return Fail(s.message()); }

// Arguments after the command: flags with values, switches, positionals.
struct Args {
  std::vector<std::string> positional;
  std::vector<std::pair<std::string, std::string>> options;
  std::vector<std::string> switches;

  const std::string* Get(const std::string& name) const {
    for (const auto& [k, v] : options)
      if (k == name) return &v;
    return nullptr;
  }
  std::vector<std::string> GetAll(const std::string& name) const {
    std::vector<std::string> all;
    for (const auto& [k, v] : options)
      if (k == name) all.push_back(v);
    return all;
  }
  bool Has(const std::string& name) const {
    for (const auto& s : switches)
      if (s == name) return true;
    return false;
  }
};

// `valued` lists the options that take a value; anything else starting with
// '-' must be in `flags`.
bool Parse(int argc, char** argv, const std::vector<std::string>& valued,
           const std::vector<std::string>& flags, Args* args, std::string* error) {
  for (int i = 0; i < argc; ++i) {
    std::string a = argv[i];
    if (a.size() > 1 && a[0] == '-') {
      std::string value;
      const size_t eq = a.find('=');
      bool inline_value = a.rfind("--", 0) == 0 && eq != std::string::npos;
      if (inline_value) {
        value = a.substr(eq + 1);
        a = a.substr(0, eq);
      }
      if (std::find(valued.begin(), valued.end(), a) != valued.end()) {
        if (!inline_value) {
          if (i + 1 >= argc) {
            *error = "option " + a + " needs a value";
            return false;
          }
          value = argv[++i];
        }
        args->options.emplace_back(a, value);
      } else if (std::find(flags.begin(), flags.end(), a) != flags.end()) {
        args->switches.push_back(a);
      } else {
        *error = "unknown option " + a;
        return false;
      }
    } else {
      args->positional.push_back(a);
    }
  }
  return true;
}

bool ParseNumber(const std::string& s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(*out);
}

// Progress on stderr: a line rewritten in place on a terminal, a line every
// tenth of the work otherwise.
class Progress {
 public:
  Progress(const char* what, size_t total, bool quiet)
      : what_(what), total_(total), quiet_(quiet), tty_(isatty(2)),
        start_(std::chrono::steady_clock::now()) {}
  void Update(size_t done) {
    if (quiet_ || total_ < 2) return;
    const auto now = std::chrono::steady_clock::now();
    const double seconds = std::chrono::duration<double>(now - start_).count();
    const bool step = tty_ ? std::chrono::duration<double>(now - last_).count() > 0.2
                           : done * 10 / total_ != (done - 1) * 10 / total_;
    if (!step && done != total_) return;
    last_ = now;
    std::fprintf(stderr, "%s%s: %zu/%zu frames, %.1f frames/s%s", tty_ ? "\r" : "", what_, done,
                 total_, seconds > 0 ? done / seconds : 0.0, tty_ ? "" : "\n");
    if (tty_ && done == total_) std::fputc('\n', stderr);
  }

 private:
  const char* what_;
  size_t total_;
  bool quiet_, tty_;
  std::chrono::steady_clock::time_point start_, last_;
};

int Encode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!Parse(argc, argv, {"-o", "--output", "--bits", "--max-error", "--predictor",
                          "--keyframe-interval", "--reference-window", "--array-tolerance"},
             {"-q", "--quiet", "--lossless"}, &args, &error))
    return Fail(error);
  const std::string* out = args.Get("-o");
  if (!out) out = args.Get("--output");
  if (!out) return Fail("encode needs -o OUT.dpk");
  if (args.positional.empty()) return Fail("encode needs input frames");
  const bool quiet = args.Has("-q") || args.Has("--quiet");

  EncoderOptions options;
  double value;
  if (const std::string* p = args.Get("--predictor")) {
    std::optional<Predictor> predictor = ParsePredictor(*p);
    if (!predictor) return Fail("unknown predictor '" + *p + "' (space, time, elp, replica, auto)");
    options.predictor = *predictor;
  }
  if (args.Get("--bits") && args.Get("--max-error")) return Fail("give --bits or --max-error, not both");
  options.lossless = args.Has("--lossless");
  if (options.lossless && (args.Get("--bits") || args.Get("--max-error")))
    return Fail("--lossless keeps the points exact: give no --bits or --max-error");
  std::map<std::string, Tolerance> tolerances;
  for (const std::string& entry : args.GetAll("--array-tolerance")) {
    const size_t equals = entry.rfind('=');
    const std::optional<Tolerance> t =
        equals == std::string::npos || equals == 0 ? std::nullopt : ParseTolerance(entry.substr(equals + 1));
    if (!t) return Fail("--array-tolerance '" + entry + "': expected NAME=ABS, NAME=rel:REL or NAME=lossless");
    tolerances[entry.substr(0, equals)] = *t;
  }
  if (const std::string* b = args.Get("--bits")) {
    if (!ParseNumber(*b, &value) || value != std::floor(value) || value < 1 || value > 30)
      return Fail("--bits must be an integer from 1 to 30");
    options.bits = int(value);
  }
  if (const std::string* e = args.Get("--max-error")) {
    if (!ParseNumber(*e, &value) || !(value > 0)) return Fail("--max-error must be a positive number");
    options.step = 2 * value;
  }
  if (const std::string* k = args.Get("--keyframe-interval")) {
    if (!ParseNumber(*k, &value) || value != std::floor(value) || value < 0 || value > 1e9)
      return Fail("--keyframe-interval must be a non-negative integer");
    options.keyframe_interval = uint32_t(value);
  }
  if (const std::string* w = args.Get("--reference-window")) {
    if (!ParseNumber(*w, &value) || value != std::floor(value) || value < 1 ||
        value > kMaxReferenceWindow)
      return Fail("--reference-window must be an integer from 1 to " +
                  std::to_string(kMaxReferenceWindow));
    options.reference_window = uint32_t(value);
  }

  Result<std::vector<io::FrameSource>> listed = io::ListFrames(args.positional);
  if (!listed.ok()) return Fail(listed.status());
  const std::vector<io::FrameSource>& frames = listed.value();

  // The paper's B bits are over the whole sequence's box: a first pass finds
  // it, streaming, so memory stays that of one frame.
  Result<io::MeshFrame> first = io::ReadFrame(frames[0].path, true);
  if (!first.ok()) return Fail(first.status());
  Mesh mesh;
  mesh.num_vertices = first.value().num_vertices();
  mesh.triangles = first.value().triangles;
  options.point_type = first.value().is_double ? PointType::kFloat64 : PointType::kFloat32;

  // VTK inputs: every numeric point and cell array of the first frame is
  // coded; everything else goes as it is.
  const bool with_arrays = first.value().cells.has_value();
  PolyMesh poly;
  std::vector<AttributeSpec> specs;
  if (with_arrays) {
    poly.num_points = mesh.num_vertices;
    poly.cells = *first.value().cells;
    for (const LooseArray& a : first.value().arrays) {
      const uint64_t tuples = a.association == Association::kPoint ? poly.num_points : poly.cells.num_cells();
      if (a.association == Association::kField || a.type == ValueType::kString || a.tuples != tuples) continue;
      AttributeSpec spec;
      static_cast<ArrayDescription&>(spec) = a;
      auto named = tolerances.find(a.name);
      if (named != tolerances.end()) spec.tolerance = named->second;
      else if (tolerances.count("*")) spec.tolerance = tolerances["*"];
      specs.push_back(spec);
    }
  }
  for (const auto& [name, t] : tolerances) {
    if (name == "*") continue;
    bool found = false;
    for (const AttributeSpec& spec : specs) found = found || spec.name == name;
    if (!found)
      return Fail("--array-tolerance names '" + name + "', which is no point or cell array of '" +
                  frames[0].path + "'");
  }
  // Frame f of either pass: later frames must keep the first's faces and
  // vertex count, for the file codes one connectivity.
  auto read_frame = [&](size_t f) -> Result<io::MeshFrame> {
    if (f == 0) return first;
    Result<io::MeshFrame> frame = io::ReadLaterFrame(frames[f].path, mesh.triangles);
    if (frame.ok() && frame.value().num_vertices() != mesh.num_vertices)
      return Status(StatusCode::kInvalidArgument,
                    "'" + frames[f].path + "' has " + std::to_string(frame.value().num_vertices()) +
                        " vertices, the first frame " + std::to_string(mesh.num_vertices));
    return frame;
  };
  auto find = [](const std::vector<LooseArray>& arrays, const AttributeSpec& spec) -> const LooseArray* {
    for (const LooseArray& a : arrays)
      if (a.name == spec.name && a.association == spec.association) return &a;
    return nullptr;
  };

  // The paper's B bits are over the whole sequence's box, and a tolerance
  // needs each array's range: a first pass finds them, streaming, so memory
  // stays that of one frame.
  bool need_ranges = false;
  for (const AttributeSpec& spec : specs) need_ranges = need_ranges || spec.tolerance.mode != Tolerance::Mode::kLossless;
  const bool need_box = options.step <= 0 && !options.lossless;
  if (need_box || need_ranges) {
    Bounds box;
    std::array<bool, 3> box_started{};
    Progress scan("scan", frames.size(), quiet);
    for (size_t f = 0; f < frames.size(); ++f) {
      Result<io::MeshFrame> frame = read_frame(f);
      if (!frame.ok()) return Fail(frame.status());
      const std::vector<double>& xyz = frame.value().xyz;
      for (size_t i = 0; need_box && i < xyz.size(); ++i) {
        // The encoder refuses a non-finite coordinate naming its frame and
        // vertex, as with --max-error: the box is of the finite ones.
        if (!std::isfinite(xyz[i])) continue;
        const int k = int(i % 3);
        if (!box_started[k] || xyz[i] < box.min[k]) box.min[k] = xyz[i];
        if (!box_started[k] || xyz[i] > box.max[k]) box.max[k] = xyz[i];
        box_started[k] = true;
      }
      for (AttributeSpec& spec : specs) {
        const LooseArray* a = find(frame.value().arrays, spec);
        if (!a || !IsFloatType(spec.type) || spec.tolerance.mode == Tolerance::Mode::kLossless) continue;
        const size_t n = a->values.size() / ValueTypeSize(a->type);
        for (size_t i = 0; i < n; ++i) {
          double v;
          if (a->type == ValueType::kFloat32) {
            float x;
            std::memcpy(&x, a->values.data() + 4 * i, 4);
            v = x;
          } else {
            std::memcpy(&v, a->values.data() + 8 * i, 8);
          }
          if (!std::isfinite(v)) {
            spec.has_non_finite = true;
            continue;
          }
          if (!spec.range) spec.range = std::array<double, 2>{v, v};
          (*spec.range)[0] = std::min((*spec.range)[0], v);
          (*spec.range)[1] = std::max((*spec.range)[1], v);
        }
      }
      scan.Update(f + 1);
    }
    if (need_box) options.bounds = box;
  }

  Result<std::unique_ptr<FileSink>> sink = FileSink::Open(*out, /*atomic=*/true);
  if (!sink.ok()) return Fail(sink.status());
  Result<std::unique_ptr<Encoder>> encoder = with_arrays
                                                 ? Encoder::Open(sink.value().get(), poly, specs, options)
                                                 : Encoder::Open(sink.value().get(), mesh, options);
  if (!encoder.ok()) return Fail("'" + frames[0].path + "': " + encoder.status().message());
  Progress progress("encode", frames.size(), quiet);
  const auto start = std::chrono::steady_clock::now();
  for (size_t f = 0; f < frames.size(); ++f) {
    Result<io::MeshFrame> frame = read_frame(f);
    if (!frame.ok()) return Fail(frame.status());
    Status s;
    if (with_arrays) {
      FrameAttributes attributes;
      std::vector<bool> coded(frame.value().arrays.size(), false);
      for (const AttributeSpec& spec : specs) {
        const LooseArray* a = find(frame.value().arrays, spec);
        if (!a || a->type != spec.type || a->components != spec.components)
          return Fail("'" + frames[f].path + "': " + AssociationName(spec.association) + " array '" + spec.name +
                      "' of the first frame is missing or changed its type");
        attributes.values.push_back({a->values.data(), a->tuples});
        coded[size_t(a - frame.value().arrays.data())] = true;
      }
      for (size_t i = 0; i < coded.size(); ++i)
        if (!coded[i]) attributes.loose.push_back(frame.value().arrays[i]);
      s = encoder.value()->PushFrame(frame.value().xyz.data(), frames[f].time, attributes);
    } else {
      s = encoder.value()->PushFrame(frame.value().xyz.data(), frames[f].time);
    }
    if (!s.ok()) return Fail("'" + frames[f].path + "': " + s.message());
    progress.Update(f + 1);
  }
  Status s = encoder.value()->Finish();
  if (!s.ok()) return Fail(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!quiet) {
    const uint64_t bytes = encoder.value()->bytes_written();
    const double bpc = 8.0 * double(bytes) / (3.0 * mesh.num_vertices * frames.size());
    std::printf("%s: %zu frames, %u vertices, %u triangles, %zu arrays, %s, %s, "
                "%" PRIu64 " bytes, %.3f bpc, %.3f bpvf, %.2fs\n",
                out->c_str(), frames.size(), mesh.num_vertices, mesh.num_triangles(), specs.size(),
                PredictorName(options.predictor),
                options.lossless ? "lossless points"
                                 : ("step " + NumberText(encoder.value()->step()) + " (max error " +
                                    NumberText(encoder.value()->step() / 2) + ")").c_str(),
                bytes, bpc, 3 * bpc, seconds);
  }
  return 0;
}

bool ParseRange(const std::string& s, uint32_t count, uint32_t* a, uint32_t* b) {
  const size_t colon = s.find(':');
  if (colon == std::string::npos) return false;
  double x = 0, y = count;
  const std::string left = s.substr(0, colon), right = s.substr(colon + 1);
  if (!left.empty() && !ParseNumber(left, &x)) return false;
  if (!right.empty() && !ParseNumber(right, &y)) return false;
  if (x < 0 || y > count || x >= y || x != std::floor(x) || y != std::floor(y)) return false;
  *a = uint32_t(x);
  *b = uint32_t(y);
  return true;
}

// A frame-sized buffer: a file may hold more vertices than memory does,
// which is the user's error to hear about, not an abort.
bool Allocate(std::vector<double>* values, uint64_t n) {
  try {
    values->assign(size_t(n), 0.0);
    return true;
  } catch (const std::bad_alloc&) {
    return false;
  }
}

int Decode(int argc, char** argv) {
  Args args;
  std::string error;
  if (!Parse(argc, argv, {"-o", "--output", "--format", "--frames"}, {"-q", "--quiet", "--salvage"}, &args,
             &error))
    return Fail(error);
  if (args.positional.size() != 1) return Fail("decode needs one IN.dpk");
  const std::string* out = args.Get("-o");
  if (!out) out = args.Get("--output");
  if (!out) return Fail("decode needs -o OUTDIR");
  const std::string format = args.Get("--format") ? *args.Get("--format") : "obj";
  if (format != "obj" && format != "vtp") return Fail("--format must be obj or vtp");
#ifndef DYNAPACK_HAVE_VTK_IO
  if (format == "vtp") return Fail("--format vtp needs a build with VTK");
#endif
  DecoderOptions options;
  options.salvage = args.Has("--salvage");
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(args.positional[0], options);
  if (!opened.ok()) {
    if (opened.status().code() != StatusCode::kCorruptData || options.salvage) return Fail(opened.status());
    return Fail(opened.status().message() + " (decode --salvage keeps what is intact)");
  }
  Decoder& decoder = *opened.value();
  const FileInfo& info = decoder.info();
  // Said even with -q: the user asked to salvage and must know what is lost.
  if (!info.damage.empty())
    std::fprintf(stderr, "dynapack: warning: '%s' salvaged: %s\n", args.positional[0].c_str(), info.damage.c_str());
  uint32_t a = 0, b = info.num_frames;
  if (const std::string* r = args.Get("--frames"))
    if (!ParseRange(*r, info.num_frames, &a, &b))
      return Fail("--frames must be A:B with 0 <= A < B <= " + std::to_string(info.num_frames));
  std::error_code ec;
  fs::create_directories(*out, ec);
  if (ec) return Fail("cannot create '" + *out + "': " + ec.message());
  const bool quiet = args.Has("-q") || args.Has("--quiet");
  if (!info.complete && !quiet)
    std::fprintf(stderr, "dynapack: warning: '%s' has no index (its writer stopped early); "
                 "%u complete frames recovered\n", args.positional[0].c_str(), info.num_frames);
  std::vector<double> xyz;
  if (!Allocate(&xyz, 3ull * info.num_vertices)) return Fail("not enough memory for a frame of " + args.positional[0]);
  const int width = std::max<int>(4, int(std::to_string(info.num_frames).size()));
  Progress progress("decode", b - a, quiet);
  for (uint32_t f = a; f < b; ++f) {
    Status s = decoder.DecodeFrame(f, xyz.data());
    if (!s.ok() && options.salvage) {
      std::fprintf(stderr, "dynapack: warning: '%s' salvaged: %s; frames %u..%u are lost\n",
                   args.positional[0].c_str(), s.message().c_str(), f, b - 1);
      b = f;
      break;
    }
    if (!s.ok()) return Fail(args.positional[0] + ": " + s.message());
    char name[64];
    std::snprintf(name, sizeof name, "frame_%0*u.%s", width, f, format.c_str());
    const std::string path = (fs::path(*out) / name).string();
#ifdef DYNAPACK_HAVE_VTK_IO
    if (format == "vtp") {
      // The coded arrays, then the loose ones, as VTK arrays.
      std::vector<LooseArray> arrays;
      for (size_t i = 0; i < decoder.attributes().size(); ++i) {
        const AttributeSpec& spec = decoder.attributes()[i].spec;
        LooseArray a;
        static_cast<ArrayDescription&>(a) = spec;
        a.tuples = spec.association == Association::kPoint ? info.num_vertices : info.num_cells;
        a.values.resize(size_t(a.tuples) * a.components * ValueTypeSize(a.type));
        if (!(s = decoder.DecodeAttribute(f, i, a.values.data())).ok())
          return Fail(args.positional[0] + ": " + s.message());
        arrays.push_back(std::move(a));
      }
      Result<std::vector<LooseArray>> loose = decoder.DecodeLooseArrays(f);
      if (!loose.ok()) return Fail(args.positional[0] + ": " + loose.status().message());
      for (LooseArray& a : loose.value()) arrays.push_back(std::move(a));
      s = io::WriteVtp(path, xyz.data(), info.num_vertices, decoder.cells(), arrays,
                       info.point_type == PointType::kFloat64);
    } else
#endif
      s = io::WriteObj(path, xyz.data(), info.num_vertices, decoder.triangles());
    if (!s.ok()) return Fail(s);
    progress.Update(f - a + 1);
  }
  if (!quiet) std::printf("%s: wrote %u frames to %s\n", args.positional[0].c_str(), b - a, out->c_str());
  return 0;
}

std::string JsonString(const std::string& s) {
  std::string out = "\"";
  for (char c : s) {
    if (c == '"' || c == '\\') out += '\\';
    if (static_cast<unsigned char>(c) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
      continue;
    }
    out += c;
  }
  return out + "\"";
}

int Info(int argc, char** argv) {
  Args args;
  std::string error;
  if (!Parse(argc, argv, {}, {"--json", "--verify"}, &args, &error)) return Fail(error);
  if (args.positional.size() != 1) return Fail("info needs one IN.dpk");
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(args.positional[0]);
  if (!opened.ok()) return Fail(opened.status());
  Decoder& decoder = *opened.value();
  if (args.Has("--verify")) {
    Status verified = decoder.Verify();
    if (!verified.ok()) return Fail(args.positional[0] + ": " + verified.message());
  }
  const FileInfo& i = decoder.info();
  const std::vector<double>& times = decoder.times();
  const double bpc = i.BitsPerCoordinate();
  const std::vector<AttributeInfo>& attributes = decoder.attributes();
  Result<std::vector<uint64_t>> shares = decoder.MeasureAttributeBytes();
  if (!shares.ok()) return Fail(args.positional[0] + ": " + shares.status().message());
  auto share = [&](size_t k) { return i.file_bytes ? 100.0 * double(shares.value()[k]) / double(i.file_bytes) : 0.0; };
  if (args.Has("--json")) {
    std::string arrays = "[";
    for (size_t k = 0; k < attributes.size(); ++k) {
      const AttributeInfo& a = attributes[k];
      char line[512];
      std::snprintf(line, sizeof line,
                    "%s{\"name\": %s, \"association\": \"%s\", \"type\": \"%s\", \"components\": %u, "
                    "\"tolerance\": \"%s\", \"max_error\": %.17g, \"bytes\": %" PRIu64 ", \"percent\": %.3f}",
                    k ? ", " : "", JsonString(a.spec.name).c_str(), AssociationName(a.spec.association),
                    ValueTypeName(a.spec.type), a.spec.components, ToleranceText(a.spec.tolerance).c_str(),
                    a.max_error, shares.value()[k], share(k));
      arrays += line;
    }
    arrays += "]";
    std::printf("{\"file\": %s, \"version\": \"%u.%u\", \"frames\": %u, \"vertices\": %u, "
                "\"triangles\": %u, \"components\": %u, \"predictor\": \"%s\", \"bits\": %d, "
                "\"step\": %.17g, \"max_error\": %.17g, \"keyframe_interval\": %u, "
                "\"reference_window\": %u, "
                "\"point_type\": \"%s\", \"file_bytes\": %" PRIu64 ", \"connectivity_bytes\": %" PRIu64
                ", \"complete\": %s, \"first_time\": %.17g, \"last_time\": %.17g, "
                "\"bpc\": %.6f, \"bpvf\": %.6f, \"lossless\": %s, \"cells\": %" PRIu64
                ", \"arrays\": %s, \"loose_array_bytes\": %" PRIu64 "}\n",
                JsonString(args.positional[0]).c_str(), i.version_major, i.version_minor,
                i.num_frames, i.num_vertices, i.num_triangles, i.num_components,
                PredictorName(i.predictor), i.bits, i.step, i.max_error, i.keyframe_interval,
                i.reference_window,
                i.point_type == PointType::kFloat64 ? "float64" : "float32", i.file_bytes,
                i.connectivity_bytes, i.complete ? "true" : "false",
                times.empty() ? 0.0 : times.front(), times.empty() ? 0.0 : times.back(), bpc, 3 * bpc,
                i.lossless ? "true" : "false", i.num_cells, arrays.c_str(), shares.value().back());
    return 0;
  }
  std::printf("file:               %s\n", args.positional[0].c_str());
  std::printf("format version:     %u.%u%s\n", i.version_major, i.version_minor,
              i.complete ? "" : " (no index: writer stopped early, frames recovered)");
  std::printf("frames:             %u (time %.6g .. %.6g)\n", i.num_frames,
              times.empty() ? 0.0 : times.front(), times.empty() ? 0.0 : times.back());
  std::printf("vertices:           %u\n", i.num_vertices);
  std::printf("triangles:          %u\n", i.num_triangles);
  std::printf("components:         %u\n", i.num_components);
  std::printf("predictor:          %s\n", PredictorName(i.predictor));
  if (i.lossless) std::printf("quantization:       none: points bit-exact\n");
  else if (i.bits) std::printf("quantization:       %d bits, step %.6g\n", i.bits, i.step);
  else std::printf("quantization:       step %.6g\n", i.step);
  std::printf("error bound:        %.6g per coordinate\n", i.max_error);
  std::printf("cells:              %" PRIu64 "\n", i.num_cells);
  std::printf("keyframe interval:  %u%s\n", i.keyframe_interval, i.keyframe_interval ? "" : " (first frame only)");
  std::printf("reference window:   %u%s\n", i.reference_window,
              i.reference_window > 1 ? " frames back" : " (the frame before)");
  std::printf("points:             %s\n", i.point_type == PointType::kFloat64 ? "float64" : "float32");
  std::printf("file bytes:         %" PRIu64 " (connectivity %" PRIu64 ")\n", i.file_bytes, i.connectivity_bytes);
  std::printf("bpc:                %.4f\n", bpc);
  std::printf("bpvf:               %.4f\n", 3 * bpc);
  if (!attributes.empty()) {
    std::printf("arrays:             %zu coded\n", attributes.size());
    std::printf("  %-24s %-6s %-8s %5s  %-14s %-12s %12s %7s\n", "name", "assoc", "type", "comps",
                "tolerance", "max error", "bytes", "share");
    for (size_t k = 0; k < attributes.size(); ++k) {
      const AttributeInfo& a = attributes[k];
      std::printf("  %-24s %-6s %-8s %5u  %-14s %-12.6g %12" PRIu64 " %6.2f%%\n", a.spec.name.c_str(),
                  AssociationName(a.spec.association), ValueTypeName(a.spec.type), a.spec.components,
                  ToleranceText(a.spec.tolerance).c_str(), a.max_error, shares.value()[k], share(k));
    }
  }
  if (shares.value().back())
    std::printf("loose arrays:       %" PRIu64 " bytes (%.2f%%): field data, strings, kept as they are\n",
                shares.value().back(), share(attributes.size()));
  return 0;
}

int Compare(int argc, char** argv) {
  Args args;
  std::string error;
  if (!Parse(argc, argv, {}, {"--json", "-q", "--quiet"}, &args, &error)) return Fail(error);
  if (args.positional.size() < 2) return Fail("compare needs ORIGINAL... and DECODED.dpk");
  const std::string dpk = args.positional.back();
  args.positional.pop_back();
  Result<std::vector<io::FrameSource>> listed = io::ListFrames(args.positional);
  if (!listed.ok()) return Fail(listed.status());
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(dpk);
  if (!opened.ok()) return Fail(opened.status());
  Decoder& decoder = *opened.value();
  const FileInfo& info = decoder.info();
  const auto& frames = listed.value();
  if (frames.size() != info.num_frames)
    return Fail(std::to_string(frames.size()) + " original frames but '" + dpk + "' holds " +
                std::to_string(info.num_frames));
  io::ErrorAccumulator errors;
  std::vector<double> decoded;
  if (!Allocate(&decoded, 3ull * info.num_vertices)) return Fail("not enough memory for a frame of " + dpk);
  bool same_connectivity = true;
  Progress progress("compare", frames.size(), args.Has("-q") || args.Has("--quiet") || args.Has("--json"));
  std::vector<uint32_t> first_triangles;  // the originals' faces, which every frame must repeat
  for (uint32_t f = 0; f < info.num_frames; ++f) {
    Result<io::MeshFrame> original =
        f == 0 ? io::ReadFrame(frames[f].path, true) : io::ReadLaterFrame(frames[f].path, first_triangles);
    if (!original.ok()) return Fail(original.status());
    if (f == 0) first_triangles = original.value().triangles;
    if (original.value().num_vertices() != info.num_vertices)
      return Fail("'" + frames[f].path + "' has " + std::to_string(original.value().num_vertices()) +
                  " vertices, '" + dpk + "' " + std::to_string(info.num_vertices));
    if (f == 0) same_connectivity = original.value().triangles == decoder.triangles();
    Status s = decoder.DecodeFrame(f, decoded.data());
    if (!s.ok()) return Fail(dpk + ": " + s.message());
    errors.AddFrame(original.value().xyz.data(), decoded.data(), info.num_vertices);
    progress.Update(f + 1);
  }
  const double bpc = info.BitsPerCoordinate();
  const double diagonal = errors.bbox_diagonal();
  const double percent = diagonal > 0 ? 100.0 * errors.max_abs_error() / diagonal : 0.0;
  const bool within = errors.max_abs_error() <= info.max_error * (1 + 1e-9) + 1e-300;
  if (args.Has("--json")) {
    std::printf("{\"frames\": %u, \"vertices\": %u, \"max_error\": %.17g, \"max_error_percent_diagonal\": %.9g, "
                "\"rms_error\": %.17g, \"kg_error\": %.9g, \"error_bound\": %.17g, \"within_bound\": %s, "
                "\"connectivity_identical\": %s, \"bytes\": %" PRIu64 ", \"bpc\": %.6f, \"bpvf\": %.6f}\n",
                info.num_frames, info.num_vertices, errors.max_abs_error(), percent, errors.rms_error(),
                errors.kg_error(), info.max_error, within ? "true" : "false",
                same_connectivity ? "true" : "false", info.file_bytes, bpc, 3 * bpc);
  } else {
    std::printf("max abs error:  %.6g (%.5f%% of the bbox diagonal; bound %.6g: %s)\n",
                errors.max_abs_error(), percent, info.max_error, within ? "within" : "EXCEEDED");
    std::printf("rms error:      %.6g\n", errors.rms_error());
    std::printf("KG error:       %.6g\n", errors.kg_error());
    std::printf("connectivity:   %s\n", same_connectivity ? "identical" : "DIFFERENT");
    std::printf("bpc:            %.4f (bpvf %.4f, %" PRIu64 " bytes)\n", bpc, 3 * bpc, info.file_bytes);
  }
  return within && same_connectivity ? 0 : 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 2) {
    std::fputs(kUsage, stderr);
    return 1;
  }
  const std::string command = argv[1];
  if (command == "encode") return Encode(argc - 2, argv + 2);
  if (command == "decode") return Decode(argc - 2, argv + 2);
  if (command == "info") return Info(argc - 2, argv + 2);
  if (command == "compare") return Compare(argc - 2, argv + 2);
  if (command == "help" || command == "--help" || command == "-h") {
    std::fputs(kUsage, stdout);
    return 0;
  }
  if (command == "--version") {
    std::printf("dynapack %s\n", Version());
    return 0;
  }
  std::fprintf(stderr, "dynapack: unknown command '%s'\n%s", command.c_str(), kUsage);
  return 1;
}
