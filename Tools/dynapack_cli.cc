// dynapack: encode animations of triangle meshes, decode them, inspect and
// compare files. Run `dynapack help` for the commands.
#include <dynapack/dynapack.h>

#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <iostream>
#include <map>
#include <new>
#include <optional>
#include <string>
#include <vector>

#include "error_metrics.h"
#include "frame_files.h"
#include "progress.h"
#include "synthetic_surface.h"
#include "tool_options.h"

namespace fs = std::filesystem;
using namespace dynapack;
using tools::Progress;

namespace {

int Fail(const std::string& message) {
  Progress::BreakLine();
  std::fprintf(stderr, "dynapack: %s\n", message.c_str());
  return 1;
}
int Fail(const Status& s) { return Fail(s.message()); }

bool ParseNumber(const std::string& s, double* out) {
  char* end = nullptr;
  *out = std::strtod(s.c_str(), &end);
  return !s.empty() && end && *end == '\0' && std::isfinite(*out);
}

// What each command is given, filled in by CLI11 (AddEncode and the others
// below).
// How to code, for encode and synth alike.
struct CodingArgs {
  std::string output;
  // --bits, --predictor, --lossless, --keyframe-interval, --reference-window, --pieces, --threads
  EncoderOptions options;
  double max_error = 0;  // > 0 when given
  std::vector<std::string> array_tolerances;
  bool quiet = false;
};
struct EncodeArgs : CodingArgs {
  std::vector<std::string> inputs;
};
struct SynthArgs : CodingArgs {
  uint64_t vertices = 100000;
  uint32_t frames = 100;
  bool positions_only = false;
};
struct DecodeArgs {
  std::string input, output, format = "obj", frames;
  uint32_t threads = 0;
  bool salvage = false, quiet = false;
};
struct InfoArgs {
  std::string input;
  bool json = false, verify = false;
};
struct CompareArgs {
  std::vector<std::string> files;  // the originals, then the .dpk
  bool json = false, quiet = false;
};

// The encoder options the coding arguments give, and each --array-tolerance
// by array name ("*": every array not named).
Result<EncoderOptions> CodingOptions(const CodingArgs& args, std::map<std::string, Tolerance>* tolerances) {
  EncoderOptions options = args.options;
  if (args.max_error > 0) options.step = 2 * args.max_error;
  for (const std::string& entry : args.array_tolerances) {
    const size_t equals = entry.rfind('=');
    const std::optional<Tolerance> t =
        equals == std::string::npos || equals == 0 ? std::nullopt : ParseTolerance(entry.substr(equals + 1));
    if (!t)
      return Status(StatusCode::kInvalidArgument,
                    "--array-tolerance '" + entry + "': expected NAME=ABS, NAME=rel:REL or NAME=lossless");
    (*tolerances)[entry.substr(0, equals)] = *t;
  }
  return options;
}

// Gives each spec the tolerance named for it (or "*"'s); a name that is no
// array of `where` is an error.
Status ApplyTolerances(const std::map<std::string, Tolerance>& tolerances, const std::string& where,
                       std::vector<AttributeSpec>* specs) {
  const auto every = tolerances.find("*");
  for (AttributeSpec& spec : *specs) {
    const auto named = tolerances.find(spec.name);
    if (named != tolerances.end()) spec.tolerance = named->second;
    else if (every != tolerances.end()) spec.tolerance = every->second;
  }
  for (const auto& [name, t] : tolerances) {
    if (name == "*") continue;
    bool found = false;
    for (const AttributeSpec& spec : *specs) found = found || spec.name == name;
    if (!found)
      return Status(StatusCode::kInvalidArgument,
                    "--array-tolerance names '" + name + "', which is no point or cell array of " + where);
  }
  return Status::Ok();
}

// Widens a box or a range by one finite value (non-finite ones are the
// encoder's to refuse or keep).
void Widen(double v, std::optional<std::array<double, 2>>* range) {
  if (!std::isfinite(v)) return;
  if (!*range) *range = std::array<double, 2>{v, v};
  (**range)[0] = std::min((**range)[0], v);
  (**range)[1] = std::max((**range)[1], v);
}
Bounds BoxOf(const std::array<std::optional<std::array<double, 2>>, 3>& axes) {
  Bounds box;
  for (int k = 0; k < 3; ++k)
    if (axes[k]) box.min[k] = (*axes[k])[0], box.max[k] = (*axes[k])[1];
  return box;
}

bool NeedsRanges(const std::vector<AttributeSpec>& specs) {
  for (const AttributeSpec& spec : specs)
    if (spec.tolerance.mode != Tolerance::Mode::kLossless && IsFloatType(spec.type)) return true;
  return false;
}

// The line encode and synth end with.
void PrintSummary(const std::string& output, size_t frames, uint32_t vertices, uint32_t triangles,
                  size_t arrays, const EncoderOptions& options, const Encoder& encoder, double seconds) {
  const uint64_t bytes = encoder.bytes_written();
  const double bpc = 8.0 * double(bytes) / (3.0 * vertices * frames);
  std::printf("%s: %zu frames, %u vertices, %u triangles, %zu arrays, %s, %s, "
              "%" PRIu64 " bytes, %.3f bpc, %.3f bpvf, %.2fs\n",
              output.c_str(), frames, vertices, triangles, arrays,
              PredictorName(encoder.predictor()),
              options.lossless ? "lossless points"
                               : ("step " + NumberText(encoder.step()) + " (max error " +
                                  NumberText(encoder.step() / 2) + ")").c_str(),
              bytes, bpc, 3 * bpc, seconds);
}

int Encode(const EncodeArgs& args) {
  std::map<std::string, Tolerance> tolerances;
  Result<EncoderOptions> coding = CodingOptions(args, &tolerances);
  if (!coding.ok()) return Fail(coding.status());
  EncoderOptions options = coding.value();

  Result<std::vector<io::FrameSource>> listed = io::ListFrames(args.inputs);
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
      specs.push_back(spec);
    }
  }
  Status applied = ApplyTolerances(tolerances, "'" + frames[0].path + "'", &specs);
  if (!applied.ok()) return Fail(applied);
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
  const bool need_ranges = NeedsRanges(specs);
  const bool need_box = options.step <= 0 && !options.lossless;
  if (need_box || need_ranges) {
    std::array<std::optional<std::array<double, 2>>, 3> axes;
    Progress scan("scan", frames.size(), args.quiet);
    for (size_t f = 0; f < frames.size(); ++f) {
      Result<io::MeshFrame> frame = read_frame(f);
      if (!frame.ok()) return Fail(frame.status());
      const std::vector<double>& xyz = frame.value().xyz;
      // The encoder refuses a non-finite coordinate naming its frame and
      // vertex, as with --max-error: the box is of the finite ones.
      for (size_t i = 0; need_box && i < xyz.size(); ++i) Widen(xyz[i], &axes[i % 3]);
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
          if (!std::isfinite(v)) spec.has_non_finite = true;
          Widen(v, &spec.range);
        }
      }
      scan.Update(f + 1);
    }
    if (need_box) options.bounds = BoxOf(axes);
  }

  Result<std::unique_ptr<FileSink>> sink = FileSink::Open(args.output, /*atomic=*/true);
  if (!sink.ok()) return Fail(sink.status());
  Result<std::unique_ptr<Encoder>> encoder = with_arrays
                                                 ? Encoder::Open(sink.value().get(), poly, specs, options)
                                                 : Encoder::Open(sink.value().get(), mesh, options);
  if (!encoder.ok()) return Fail("'" + frames[0].path + "': " + encoder.status().message());
  Progress progress("encode", frames.size(), args.quiet);
  // Points a file stored as float32 are pushed as floats (exactly the read
  // values): lossless positions keep the first frame's type, and float32
  // is half the bytes of float64. A later frame of doubles goes as doubles,
  // which the encoder refuses unless each is a float32 value.
  std::vector<float> narrowed;
  auto push = [&](const io::MeshFrame& frame, double time, const FrameAttributes* attributes) {
    auto push_points = [&](const auto* xyz) {
      return attributes ? encoder.value()->PushFrame(xyz, time, *attributes) : encoder.value()->PushFrame(xyz, time);
    };
    if (options.point_type == PointType::kFloat64 || frame.is_double) return push_points(frame.xyz.data());
    narrowed.assign(frame.xyz.begin(), frame.xyz.end());
    return push_points(narrowed.data());
  };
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
      s = push(frame.value(), frames[f].time, &attributes);
    } else {
      s = push(frame.value(), frames[f].time, nullptr);
    }
    if (!s.ok()) return Fail("'" + frames[f].path + "': " + s.message());
    progress.Update(f + 1);
  }
  Status s = encoder.value()->Finish();
  if (!s.ok()) return Fail(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet)
    PrintSummary(args.output, frames.size(), mesh.num_vertices, mesh.num_triangles(), specs.size(), options,
                 *encoder.value(), seconds);
  return 0;
}

// A generated animation (synthetic_surface.h) streamed into the encoder
// frame by frame: memory holds one frame of it, whatever the frame count.
int Synth(const SynthArgs& args) {
  std::map<std::string, Tolerance> tolerances;
  Result<EncoderOptions> coding = CodingOptions(args, &tolerances);
  if (!coding.ok()) return Fail(coding.status());
  EncoderOptions options = coding.value();
  Result<tools::SyntheticSurface> made = tools::SyntheticSurface::Create(args.vertices);
  if (!made.ok()) return Fail(made.status());
  tools::SyntheticSurface& surface = made.value();
  const uint32_t n = surface.num_vertices();

  // VTK's codes, so that a VTK reader shows them as the scalars (float)
  // and the vectors.
  constexpr uint32_t kVtkFloat = 10;
  constexpr int32_t kVtkScalars = 0, kVtkVectors = 1;
  std::vector<AttributeSpec> specs;
  if (!args.positions_only) {
    AttributeSpec temperature;
    temperature.name = "temperature";
    temperature.role = kVtkScalars;
    temperature.app_type = kVtkFloat;
    AttributeSpec velocity = temperature;
    velocity.name = "velocity";
    velocity.components = 3;
    velocity.role = kVtkVectors;
    specs = {temperature, velocity};
  }
  Status applied = ApplyTolerances(tolerances, "the synthetic surface (temperature, velocity)", &specs);
  if (!applied.ok()) return Fail(applied);
  std::vector<float> xyz(3ull * n), temperature(specs.empty() ? 0 : n), velocity(specs.empty() ? 0 : 3ull * n);
  float* const temperature_out = specs.empty() ? nullptr : temperature.data();
  float* const velocity_out = specs.empty() ? nullptr : velocity.data();

  // The whole animation's box and the arrays' ranges, as encode finds them:
  // a first pass that generates every frame again and keeps none.
  const bool need_box = options.step <= 0 && !options.lossless;
  if (need_box || NeedsRanges(specs)) {
    std::array<std::optional<std::array<double, 2>>, 3> axes;
    Progress scan("scan", args.frames, args.quiet);
    for (uint32_t f = 0; f < args.frames; ++f) {
      surface.Frame(f, xyz.data(), temperature_out, velocity_out);
      for (size_t i = 0; i < xyz.size(); ++i) Widen(xyz[i], &axes[i % 3]);
      if (!specs.empty()) {
        for (float v : temperature) Widen(v, &specs[0].range);
        for (float v : velocity) Widen(v, &specs[1].range);
      }
      scan.Update(f + 1);
    }
    if (need_box) options.bounds = BoxOf(axes);
  }

  Result<std::unique_ptr<FileSink>> sink = FileSink::Open(args.output, /*atomic=*/true);
  if (!sink.ok()) return Fail(sink.status());
  Result<std::unique_ptr<Encoder>> encoder = Status(StatusCode::kInvalidArgument, "no encoder");
  {
    // The cells only while the encoder codes them.
    std::vector<uint32_t> triangles = surface.Triangles();
    if (specs.empty()) {
      Mesh mesh{n, std::move(triangles)};
      encoder = Encoder::Open(sink.value().get(), mesh, options);
    } else {
      PolyMesh poly;
      poly.num_points = n;
      poly.cells.polys.offsets.resize(triangles.size() / 3 + 1);
      for (size_t c = 0; c < poly.cells.polys.offsets.size(); ++c) poly.cells.polys.offsets[c] = 3 * c;
      poly.cells.polys.connectivity = std::move(triangles);
      encoder = Encoder::Open(sink.value().get(), poly, specs, options);
    }
  }
  if (!encoder.ok()) return Fail(encoder.status());
  Progress progress("synth", args.frames, args.quiet);
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t f = 0; f < args.frames; ++f) {
    surface.Frame(f, xyz.data(), temperature_out, velocity_out);
    Status s;
    if (specs.empty()) {
      s = encoder.value()->PushFrame(xyz.data(), tools::SyntheticSurface::Time(f));
    } else {
      FrameAttributes attributes;
      attributes.values = {{temperature.data(), n}, {velocity.data(), n}};
      s = encoder.value()->PushFrame(xyz.data(), tools::SyntheticSurface::Time(f), attributes);
    }
    if (!s.ok()) return Fail("frame " + std::to_string(f) + ": " + s.message());
    progress.Update(f + 1);
  }
  Status s = encoder.value()->Finish();
  if (!s.ok()) return Fail(s);
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet)
    PrintSummary(args.output, args.frames, n, surface.num_triangles(), specs.size(), options, *encoder.value(),
                 seconds);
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
template <typename T>
bool Allocate(std::vector<T>* values, uint64_t n) {
  try {
    values->assign(size_t(n), T());
    return true;
  } catch (const std::bad_alloc&) {
    return false;
  }
}

// decode --format null: frames a to b - 1 decoded, points (in the file's
// point type) and every coded array, and dropped, for timing the decoder.
int DecodeToNothing(const DecodeArgs& args, Decoder* decoder, uint32_t a, uint32_t b) {
  const FileInfo& info = decoder->info();
  const bool doubles = info.point_type == PointType::kFloat64;
  std::vector<float> floats;
  std::vector<double> xyz;
  const uint64_t coordinates = 3ull * info.num_vertices;
  if (!(doubles ? Allocate(&xyz, coordinates) : Allocate(&floats, coordinates)))
    return Fail("not enough memory for a frame of " + args.input);
  std::vector<std::vector<uint8_t>> arrays;
  for (const AttributeInfo& attribute : decoder->attributes()) {
    const AttributeSpec& spec = attribute.spec;
    const uint64_t tuples = info.TuplesOf(spec.association);
    arrays.emplace_back();
    if (!Allocate(&arrays.back(), tuples * spec.components * ValueTypeSize(spec.type)))
      return Fail("not enough memory for array '" + spec.name + "' of " + args.input);
  }
  Progress progress("decode", b - a, args.quiet);
  const auto start = std::chrono::steady_clock::now();
  for (uint32_t f = a; f < b; ++f) {
    Status s = doubles ? decoder->DecodeFrame(f, xyz.data()) : decoder->DecodeFrame(f, floats.data());
    for (size_t i = 0; s.ok() && i < arrays.size(); ++i) s = decoder->DecodeAttribute(f, i, arrays[i].data());
    if (!s.ok()) return Fail(args.input + ": " + s.message());
    progress.Update(f - a + 1);
  }
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  if (!args.quiet) {
    const double vertices = double(b - a) * info.num_vertices;
    Progress::BreakLine();
    std::fprintf(stderr, "%s: decoded %u frames of %u vertices and %zu arrays in %.3fs: %.2f M vertices/s\n",
                 args.input.c_str(), b - a, info.num_vertices, arrays.size(), seconds,
                 seconds > 0 ? vertices / seconds / 1e6 : 0.0);
  }
  return 0;
}

int Decode(const DecodeArgs& args) {
#ifndef DYNAPACK_HAVE_VTK_IO
  if (args.format == "vtp") return Fail("--format vtp needs a build with VTK");
#endif
  const bool null_format = args.format == "null";
  if (args.output.empty() && !null_format) return Fail("decode: -o OUTDIR is needed (unless --format null)");
  DecoderOptions options;
  options.salvage = args.salvage;
  options.threads = args.threads;
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(args.input, options);
  if (!opened.ok()) {
    if (opened.status().code() != StatusCode::kCorruptData || options.salvage) return Fail(opened.status());
    return Fail(opened.status().message() + " (decode --salvage keeps what is intact)");
  }
  Decoder& decoder = *opened.value();
  const FileInfo& info = decoder.info();
  // Said even with -q: the user asked to salvage and must know what is lost.
  if (!info.damage.empty())
    std::fprintf(stderr, "dynapack: warning: '%s' salvaged: %s\n", args.input.c_str(), info.damage.c_str());
  uint32_t a = 0, b = info.num_frames;
  if (!args.frames.empty() && !ParseRange(args.frames, info.num_frames, &a, &b))
    return Fail("--frames must be A:B with 0 <= A < B <= " + std::to_string(info.num_frames));
  if (!info.complete && !args.quiet)
    std::fprintf(stderr, "dynapack: warning: '%s' has no index (its writer stopped early); "
                 "%u complete frames recovered\n", args.input.c_str(), info.num_frames);
  if (null_format) return DecodeToNothing(args, &decoder, a, b);
  std::error_code ec;
  fs::create_directories(args.output, ec);
  if (ec) return Fail("cannot create '" + args.output + "': " + ec.message());
  std::vector<double> xyz;
  if (!Allocate(&xyz, 3ull * info.num_vertices)) return Fail("not enough memory for a frame of " + args.input);
  const int width = std::max<int>(4, int(std::to_string(info.num_frames).size()));
  Progress progress("decode", b - a, args.quiet);
  for (uint32_t f = a; f < b; ++f) {
    Status s = decoder.DecodeFrame(f, xyz.data());
    if (!s.ok() && options.salvage) {
      Progress::BreakLine();
      std::fprintf(stderr, "dynapack: warning: '%s' salvaged: %s; frames %u..%u are lost\n",
                   args.input.c_str(), s.message().c_str(), f, b - 1);
      b = f;
      break;
    }
    if (!s.ok()) return Fail(args.input + ": " + s.message());
    char name[64];
    std::snprintf(name, sizeof name, "frame_%0*u.%s", width, f, args.format.c_str());
    const std::string path = (fs::path(args.output) / name).string();
#ifdef DYNAPACK_HAVE_VTK_IO
    if (args.format == "vtp") {
      // The coded arrays, then the loose ones, as VTK arrays.
      std::vector<LooseArray> arrays;
      for (size_t i = 0; i < decoder.attributes().size(); ++i) {
        const AttributeSpec& spec = decoder.attributes()[i].spec;
        LooseArray a;
        static_cast<ArrayDescription&>(a) = spec;
        a.tuples = info.TuplesOf(spec.association);
        a.values.resize(size_t(a.tuples) * a.components * ValueTypeSize(a.type));
        if (!(s = decoder.DecodeAttribute(f, i, a.values.data())).ok())
          return Fail(args.input + ": " + s.message());
        arrays.push_back(std::move(a));
      }
      Result<std::vector<LooseArray>> loose = decoder.DecodeLooseArrays(f);
      if (!loose.ok()) return Fail(args.input + ": " + loose.status().message());
      for (LooseArray& a : loose.value()) arrays.push_back(std::move(a));
      s = io::WriteVtp(path, xyz.data(), info.num_vertices, decoder.cells(), arrays,
                       info.point_type == PointType::kFloat64);
    } else
#endif
      s = io::WriteObj(path, xyz.data(), info.num_vertices, decoder.triangles());
    if (!s.ok()) return Fail(s);
    progress.Update(f - a + 1);
  }
  if (!args.quiet) std::printf("%s: wrote %u frames to %s\n", args.input.c_str(), b - a, args.output.c_str());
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

int Info(const InfoArgs& args) {
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenFile(args.input);
  if (!opened.ok()) return Fail(opened.status());
  Decoder& decoder = *opened.value();
  if (args.verify) {
    Status verified = decoder.Verify();
    if (!verified.ok()) return Fail(args.input + ": " + verified.message());
  }
  const FileInfo& i = decoder.info();
  const std::vector<double>& times = decoder.times();
  const double bpc = i.BitsPerCoordinate();
  const std::vector<AttributeInfo>& attributes = decoder.attributes();
  Result<std::vector<uint64_t>> shares = decoder.MeasureAttributeBytes();
  if (!shares.ok()) return Fail(args.input + ": " + shares.status().message());
  auto share = [&](size_t k) { return i.file_bytes ? 100.0 * double(shares.value()[k]) / double(i.file_bytes) : 0.0; };
  if (args.json) {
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
                ", \"pieces\": %u, \"shared_points\": %" PRIu64
                ", \"arrays\": %s, \"loose_array_bytes\": %" PRIu64 "}\n",
                JsonString(args.input).c_str(), i.version_major, i.version_minor,
                i.num_frames, i.num_vertices, i.num_triangles, i.num_components,
                PredictorName(i.predictor), i.bits, i.step, i.max_error, i.keyframe_interval,
                i.reference_window,
                i.point_type == PointType::kFloat64 ? "float64" : "float32", i.file_bytes,
                i.connectivity_bytes, i.complete ? "true" : "false",
                times.empty() ? 0.0 : times.front(), times.empty() ? 0.0 : times.back(), bpc, 3 * bpc,
                i.lossless ? "true" : "false", i.num_cells, i.num_pieces, i.shared_points, arrays.c_str(),
                shares.value().back());
    return 0;
  }
  std::printf("file:               %s\n", args.input.c_str());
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
  if (i.num_pieces > 1)
    std::printf("pieces:             %u (%" PRIu64 " points in more than one, %.2f%%)\n", i.num_pieces,
                i.shared_points, i.num_vertices ? 100.0 * double(i.shared_points) / i.num_vertices : 0.0);
  else
    std::printf("pieces:             1\n");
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

int Compare(const CompareArgs& args) {
  const std::string& dpk = args.files.back();
  Result<std::vector<io::FrameSource>> listed =
      io::ListFrames(std::vector<std::string>(args.files.begin(), args.files.end() - 1));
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
  Progress progress("compare", frames.size(), args.quiet || args.json);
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
  if (args.json) {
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

// The commands and their options, each with the explanation that
// `dynapack COMMAND --help` shows.
// The options encode and synth share: where to, quantization, tolerances,
// predictor, keyframes, references, pieces and threads.
void AddCodingOptions(CLI::App* command, CodingArgs& args) {
  command->add_option("-o,--output", args.output, "the file to write")->type_name("OUT.dpk")->required();
  CLI::Option* bits = tools::AddBitsOption(command, &args.options.bits);
  CLI::Option* max_error = command
                               ->add_option("--max-error", args.max_error,
                                            "set the step to 2E instead of by --bits: every "
                                            "coordinate within E")
                               ->type_name("E")
                               ->check(tools::kPositive)
                               ->excludes(bits);
  command->add_flag("--lossless", args.options.lossless, "keep the points bit-exact")
      ->excludes(bits)
      ->excludes(max_error);
  command
      ->add_option("--array-tolerance", args.array_tolerances,
                   "bound the error of a point or cell array, absolutely or relative to its "
                   "range over all frames (repeatable; NAME * for every array not named)")
      ->type_name("NAME=ABS|NAME=rel:REL|NAME=lossless")
      ->allow_extra_args(false);  // one value each time, so that INPUTs after it stay inputs
  tools::AddPredictorOption(command, &args.options.predictor);
  command
      ->add_option("--keyframe-interval", args.options.keyframe_interval,
                   "make every K-th frame independent, so that a seek decodes at most K frames "
                   "(0: only the first frame)")
      ->type_name("K")
      ->capture_default_str();
  tools::AddReferenceWindowOption(command, &args.options.reference_window);
  tools::AddPiecesOption(command, &args.options.pieces);
  tools::AddThreadsOption(command, &args.options.threads);
  command->add_flag("-q,--quiet", args.quiet, "no progress and no summary");
}

CLI::App* AddEncode(CLI::App& app, EncodeArgs& args) {
  CLI::App* encode = app.add_subcommand("encode", "encode frame files into one .dpk file");
  encode
      ->add_option("INPUT", args.inputs,
                   "frame files, or one directory of them, ordered by the number in the name "
                   "(10.obj after 9.obj)")
      ->required();
  AddCodingOptions(encode, args);
  encode->footer(
      "INPUT: OBJ frames, and in a build with VTK every mesh format VTK reads (vtp, vtu, ply, "
      "stl, and a .pvd with its times). Every decoded coordinate is within step/2 of the input. "
      "Point and cell arrays of VTK inputs are kept losslessly unless --array-tolerance bounds "
      "their error; field data and string arrays are kept as they are.");
  return encode;
}

CLI::App* AddSynth(CLI::App& app, SynthArgs& args) {
  CLI::App* synth = app.add_subcommand(
      "synth", "generate a deforming surface of any size and encode it as it is generated");
  synth->add_option("--vertices", args.vertices, "about this many vertices (the nearest grid on a torus)")
      ->type_name("N")
      ->check(CLI::Range(uint64_t{tools::SyntheticSurface::kMinVertices}, uint64_t{tools::SyntheticSurface::kMaxVertices}))
      ->capture_default_str();
  synth->add_option("--frames", args.frames, "this many frames, 30 a second")
      ->type_name("F")
      ->check(CLI::Range(uint32_t{1}, uint32_t{1} << 30))
      ->capture_default_str();
  synth->add_flag("--positions-only", args.positions_only, "no temperature and no velocity arrays");
  AddCodingOptions(synth, args);
  synth->footer(
      "A torus whose tube swells under two travelling waves while the ring sways, with a "
      "float32 point scalar 'temperature' (a heat wave, warmer where the tube swells) and the "
      "exact float32 point vectors 'velocity'. The same arguments give the same file. Frames "
      "are generated one at a time (twice when --bits or a relative tolerance needs the whole "
      "animation's box or range): memory holds one frame, whatever --frames.");
  return synth;
}

CLI::App* AddDecode(CLI::App& app, DecodeArgs& args) {
  CLI::App* decode = app.add_subcommand("decode", "decode a .dpk file into one file per frame");
  decode->add_option("IN.dpk", args.input, "the file to decode")->required();
  decode->add_option("-o,--output", args.output, "the folder to write frame_NNNN files into")
      ->type_name("OUTDIR");
  decode
      ->add_option("--format", args.format,
                   "the frame files' format (vtp: with the arrays; null: decode every frame, "
                   "points and arrays, write nothing and report the rate)")
      ->check(CLI::IsMember({"obj", "vtp", "null"}))
      ->capture_default_str();
  tools::AddThreadsOption(decode, &args.threads);
  decode
      ->add_option("--frames", args.frames,
                   "only frames A to B - 1 (A or B left out: from the first, to the last)")
      ->type_name("A:B");
  decode->add_flag("--salvage", args.salvage,
                   "on a damaged finished file (an error naming the first damaged frame "
                   "without it), write the frames that are intact and say what is lost");
  decode->add_flag("-q,--quiet", args.quiet, "no progress and no summary");
  return decode;
}

CLI::App* AddInfo(CLI::App& app, InfoArgs& args) {
  CLI::App* info = app.add_subcommand("info", "show what a .dpk file holds");
  info->add_option("IN.dpk", args.input, "the file to show")->required();
  info->add_flag("--json", args.json, "as one JSON object");
  info->add_flag("--verify", args.verify, "read every frame and check its CRC");
  return info;
}

CLI::App* AddCompare(CLI::App& app, CompareArgs& args) {
  CLI::App* compare = app.add_subcommand("compare", "measure a .dpk file's error against its frames");
  // One list, the .dpk its last: CLI11 2.1 gives a list positional the
  // argument meant for a single one after it when options follow.
  compare
      ->add_option("FILES", args.files,
                   "ORIGINAL... DECODED.dpk: the original frame files or their directory, then "
                   "the .dpk file")
      ->expected(-2)
      ->required();
  compare->add_flag("--json", args.json, "as one JSON object");
  compare->add_flag("-q,--quiet", args.quiet, "no progress");
  compare->footer(
      "Reports max abs, RMS and KG error and bpc; exit status 2 when the error is above the "
      "file's bound or the connectivity did not come back identical.");
  return compare;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Encodes animations of triangle meshes into .dpk files, decodes, inspects and "
               "compares them.",
               "dynapack");
  app.formatter(std::make_shared<tools::WrappingFormatter>());  // before the commands, which share it
  app.set_version_flag("--version", std::string("dynapack ") + Version());
  // At most one command; none is the usage, below (CLI11 would say "A
  // subcommand is required" even to a misspelled one).
  app.require_subcommand(0, 1);
  EncodeArgs encode_args;
  SynthArgs synth_args;
  DecodeArgs decode_args;
  InfoArgs info_args;
  CompareArgs compare_args;
  CLI::App* encode = AddEncode(app, encode_args);
  CLI::App* synth = AddSynth(app, synth_args);
  CLI::App* decode = AddDecode(app, decode_args);
  CLI::App* info = AddInfo(app, info_args);
  CLI::App* compare = AddCompare(app, compare_args);
  std::vector<std::string> command_names;
  for (const CLI::App* command : {encode, synth, decode, info, compare})
    command_names.push_back(command->get_name());
  std::string help_topic;
  CLI::App* help = app.add_subcommand("help", "show this text, or a command's");
  help->add_option("COMMAND", help_topic)->check(CLI::IsMember(command_names));
  app.footer("Run 'dynapack COMMAND --help' for a command's options.");  // after the commands, not theirs

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);  // --help, --version, or the error in CLI11's words
  }
  if (app.get_subcommands().empty()) {  // the usage, as an error: there is nothing to do
    std::cerr << app.help();
    return 1;
  }
  if (help->parsed()) {
    // The formatter, for app.help() would show the help command's own help.
    std::cout << (help_topic.empty()
                      ? app.get_formatter()->make_help(&app, app.get_name(),
                                                       CLI::AppFormatMode::Normal)
                      : app.get_subcommand(help_topic)->help(app.get_name()));
    return 0;
  }
  // Whatever the commands do not turn into a Status (a container out of
  // memory) is still one line and exit 1, not an abort.
  try {
    if (encode->parsed()) return Encode(encode_args);
    if (synth->parsed()) return Synth(synth_args);
    if (decode->parsed()) return Decode(decode_args);
    if (info->parsed()) return Info(info_args);
    return Compare(compare_args);
  } catch (const std::exception& e) {
    return Fail(e.what());
  }
}
