// dynapack-fields-bench: point and cell fields over time, Dynapack against
// the generic baseline, fpzip, zfp and the zlib and lzma .vtp series, per
// array and for the whole file, lossless and at relative tolerances. Every
// Dynapack decode is checked: bit-exact when lossless, every value within
// its bound otherwise. See docs/BENCH.md.
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench_common.h"
#include "byte_compressors.h"
#include "field_cases.h"
#include "frame_files.h"

#ifdef DYNAPACK_BENCH_HAVE_FPZIP
#include <fpzip.h>
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZFP
#include <zfp.h>
#endif

namespace dynapack::bench {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

const char kUsage[] =
    "usage: dynapack-fields-bench [options] [INPUT.pvd...]\n"
    "  --cases LIST    generated cases: heat, cloth (default both; 'none' for only INPUTs)\n"
    "  --small         small generated cases (CI): a level-5 sphere, a 40 x 40 cloth\n"
    "  --tiny          cases the size of the issue's solver results (231 to 6,000 points):\n"
    "                  a level-3 sphere (642 points), a 16 x 16 cloth\n"
    "  --modes LIST    lossless and/or rel:R tolerances (default lossless,rel:1e-3,rel:1e-4)\n"
    "  --scratch DIR   for the .vtp series (default: a fresh temp folder, removed)\n"
    "  --targets       check the targets of issue 10; exit status 3 when one fails\n"
    "  --write-pvd DIR write each generated case as a .pvd series of .vtp into DIR\n"
    "  --predictor P   the positions' predictor at a tolerance (default: the encoder's, auto\n"
    "                  for a file with arrays; elp, auto, ...)\n"
    "  --runs N        decode timings: the median of N runs each, taken in turns (3)\n"
    "  --pieces LIST   also code each case and mode in these piece counts, and give\n"
    "                  their bytes and ratio to one piece (e.g. 2,4,16,64)\n";

// One array over all frames, as every peer sees it.
struct Stack : ArrayDescription {
  uint64_t tuples = 0;
  size_t frames = 0;
  std::vector<uint8_t> bytes;  // frames x tuples x components values
  bool is_points = false;
  size_t values() const { return size_t(tuples) * components * frames; }
  double Value(size_t i) const {
    double v = 0;
    switch (type) {
      case ValueType::kFloat32: { float f; std::memcpy(&f, &bytes[4 * i], 4); v = f; break; }
      case ValueType::kFloat64: std::memcpy(&v, &bytes[8 * i], 8); break;
      case ValueType::kInt32: { int32_t x; std::memcpy(&x, &bytes[4 * i], 4); v = x; break; }
      default: v = 0;
    }
    return v;
  }
};

std::vector<Stack> StacksOf(const FieldAnimation& a) {
  std::vector<Stack> stacks;
  auto add = [&](const LooseArray& first, bool points, size_t index) {
    Stack s;
    static_cast<ArrayDescription&>(s) = first;
    s.tuples = first.tuples;
    s.frames = a.num_frames();
    s.is_points = points;
    for (size_t f = 0; f < a.num_frames(); ++f) {
      const LooseArray& x = points ? a.points[f] : a.arrays[f][index];
      s.bytes.insert(s.bytes.end(), x.values.begin(), x.values.end());
    }
    stacks.push_back(std::move(s));
  };
  add(a.points[0], true, 0);
  for (size_t i = 0; i < a.arrays[0].size(); ++i)
    if (a.arrays[0][i].association != Association::kField && a.arrays[0][i].type != ValueType::kString)
      add(a.arrays[0][i], false, i);
  return stacks;
}

double RangeOf(const Stack& s) {
  double lo = INFINITY, hi = -INFINITY;
  for (size_t i = 0; i < s.values(); ++i) {
    const double v = s.Value(i);
    if (std::isfinite(v)) lo = std::min(lo, v), hi = std::max(hi, v);
  }
  return hi > lo ? hi - lo : 0;
}

// The tolerance of an array in a mode (0: lossless); integers are lossless.
double ToleranceOf(const Stack& s, double relative) {
  if (relative <= 0 || !IsFloatType(s.type)) return 0;
  return relative * RangeOf(s);
}

// ---- The generic baseline: xz -9e of each stack, raw or time differences
// of the order-preserving integers (lossless), or of the values quantized
// with step 2 x tolerance and differenced (at a tolerance).
int64_t Ordered(const Stack& s, size_t i) {
  if (s.type == ValueType::kFloat32) {
    int32_t b;
    std::memcpy(&b, &s.bytes[4 * i], 4);
    return b >= 0 ? b : int32_t(uint32_t(b) ^ 0x7fffffffu);
  }
  if (s.type == ValueType::kFloat64) {
    int64_t b;
    std::memcpy(&b, &s.bytes[8 * i], 8);
    return b >= 0 ? b : int64_t(uint64_t(b) ^ 0x7fffffffffffffffull);
  }
  int32_t x;
  std::memcpy(&x, &s.bytes[4 * i], 4);
  return x;
}

uint64_t Xz(const void* data, size_t size) {
#ifdef DYNAPACK_BENCH_HAVE_LZMA
  Result<std::vector<uint8_t>> packed = XzCompress(data, size);
  return packed.ok() ? packed.value().size() : 0;
#else
  (void)data;
  return size;
#endif
}

uint64_t Baseline(const Stack& s, double tolerance) {
  const size_t per_frame = size_t(s.tuples) * s.components, n = s.values();
  const size_t width = ValueTypeSize(s.type);
  if (tolerance > 0) {
    std::vector<int64_t> q(n);
    for (size_t i = 0; i < n; ++i) q[i] = int64_t(std::llround(s.Value(i) / (2 * tolerance)));
    for (size_t i = n; i-- > per_frame;) q[i] -= q[i - per_frame];
    // As narrow as the differences allow: xz sees fewer zero bytes otherwise.
    int64_t largest = 0;
    for (int64_t v : q) largest = std::max<int64_t>(largest, v < 0 ? -v : v);
    if (largest < (int64_t(1) << 31)) {
      std::vector<int32_t> narrow(q.begin(), q.end());
      return Xz(narrow.data(), 4 * n);
    }
    return Xz(q.data(), 8 * n);
  }
  const uint64_t raw = Xz(s.bytes.data(), s.bytes.size());
  std::vector<uint8_t> differences(s.bytes.size());
  for (size_t i = 0; i < n; ++i) {
    const int64_t d = Ordered(s, i) - (i >= per_frame ? Ordered(s, i - per_frame) : 0);
    std::memcpy(&differences[width * i], &d, width);  // little-endian: the low bytes
  }
  return std::min(raw, Xz(differences.data(), differences.size()));
}

// ---- fpzip (float and double): lossless, or the fewest bits of precision
// that keep every value within the tolerance. Layout: components x tuples x
// frames, so its Lorenzo predictor runs across components, tuples and time.
struct PeerResult {
  uint64_t bytes = 0;
  double max_error = 0;
  std::string setting;
  bool ok = false;
};

double MaxError(const Stack& s, const std::vector<uint8_t>& decoded) {
  Stack d = s;
  d.bytes = decoded;
  double worst = 0;
  for (size_t i = 0; i < s.values(); ++i) {
    const double a = s.Value(i), b = d.Value(i);
    if (std::isnan(a) && std::isnan(b)) continue;
    worst = std::max(worst, std::fabs(a - b));
  }
  return worst;
}

#ifdef DYNAPACK_BENCH_HAVE_FPZIP
PeerResult FpzipAt(const Stack& s, int precision) {
  PeerResult r;
  std::vector<uint8_t> buffer(s.bytes.size() * 2 + 1024);
  FPZ* fpz = fpzip_write_to_buffer(buffer.data(), buffer.size());
  fpz->type = s.type == ValueType::kFloat32 ? FPZIP_TYPE_FLOAT : FPZIP_TYPE_DOUBLE;
  fpz->prec = precision;
  fpz->nx = int(s.components);
  fpz->ny = int(s.tuples);
  fpz->nz = int(s.frames);
  fpz->nf = 1;
  size_t written = 0;
  if (fpzip_write_header(fpz)) written = fpzip_write(fpz, s.bytes.data());
  fpzip_write_close(fpz);
  if (!written) return r;
  std::vector<uint8_t> decoded(s.bytes.size());
  FPZ* in = fpzip_read_from_buffer(buffer.data());
  const bool read = fpzip_read_header(in) && fpzip_read(in, decoded.data());
  fpzip_read_close(in);
  if (!read) return r;
  r.bytes = written;
  r.max_error = MaxError(s, decoded);
  r.ok = precision == 0 ? decoded == s.bytes : true;
  r.setting = precision == 0 ? "lossless" : std::to_string(precision) + " bits";
  return r;
}

PeerResult Fpzip(const Stack& s, double tolerance) {
  if (!IsFloatType(s.type)) return {};
  if (tolerance <= 0) return FpzipAt(s, 0);
  // Error falls as precision rises: the lowest precision within the tolerance.
  int lo = 2, hi = s.type == ValueType::kFloat32 ? 32 : 64;
  PeerResult best = FpzipAt(s, hi);
  while (lo < hi) {
    const int mid = (lo + hi) / 2;
    PeerResult r = FpzipAt(s, mid);
    if (r.bytes && r.max_error <= tolerance) {
      best = r;
      hi = mid;
    } else {
      lo = mid + 1;
    }
  }
  best.ok = best.max_error <= tolerance;
  return best;
}
#endif

#ifdef DYNAPACK_BENCH_HAVE_ZFP
// zfp: fixed accuracy at the tolerance, reversible when lossless; 2D
// (tuples x frames) for scalars, 3D with the components first otherwise.
PeerResult Zfp(const Stack& s, double tolerance) {
  PeerResult r;
  zfp_type type = s.type == ValueType::kFloat32 ? zfp_type_float
                  : s.type == ValueType::kFloat64 ? zfp_type_double
                  : s.type == ValueType::kInt32   ? zfp_type_int32
                                                  : zfp_type_none;
  if (type == zfp_type_none || (type == zfp_type_int32 && tolerance > 0)) return r;
  std::vector<uint8_t> input = s.bytes;
  auto field_of = [&](void* data) {
    return s.components == 1 ? zfp_field_2d(data, type, size_t(s.tuples), s.frames)
                             : zfp_field_3d(data, type, s.components, size_t(s.tuples), s.frames);
  };
  zfp_field* field = field_of(input.data());
  zfp_stream* zfp = zfp_stream_open(nullptr);
  if (tolerance > 0) zfp_stream_set_accuracy(zfp, tolerance);
  else zfp_stream_set_reversible(zfp);
  std::vector<uint8_t> buffer(zfp_stream_maximum_size(zfp, field));
  bitstream* bits = stream_open(buffer.data(), buffer.size());
  zfp_stream_set_bit_stream(zfp, bits);
  zfp_stream_rewind(zfp);
  const size_t written = zfp_compress(zfp, field);
  std::vector<uint8_t> decoded(s.bytes.size());
  zfp_field* out = field_of(decoded.data());
  zfp_stream_rewind(zfp);
  const size_t read = written ? zfp_decompress(zfp, out) : 0;
  zfp_field_free(field);
  zfp_field_free(out);
  zfp_stream_close(zfp);
  stream_close(bits);
  if (!written || !read) return r;
  r.bytes = written;
  r.max_error = MaxError(s, decoded);
  r.ok = tolerance > 0 ? r.max_error <= tolerance : decoded == s.bytes;
  r.setting = tolerance > 0 ? "accuracy " + std::to_string(tolerance) : "reversible";
  return r;
}
#endif

// ---- Dynapack on the whole animation.
struct DynapackResult {
  uint64_t bytes = 0;
  std::vector<uint64_t> array_bytes;  // per coded array, then the loose arrays
  std::vector<double> max_error;      // per coded array
  double point_error = 0;
  double point_bound = 0;  // what the file guarantees on every coordinate
  bool exact = true;                  // every lossless value bit-exact
  bool within = true;                 // every value within its bound
  // Decode times on one thread: each part's cost, comparable between parts.
  double encode_seconds = 0, decode_seconds = 0, positions_seconds = 0;
  // The whole decode with the machine's cores, which a frame's parts share.
  double threaded_encode_seconds = 0, threaded_decode_seconds = 0;
  unsigned threads = 1;
  std::vector<double> array_seconds;  // per coded array: its decode time over the positions'
  // Per coded array: decoded with the positions even when left out (their
  // rule reads it, or it shares their frames' stream), so that its time is
  // in the positions' and array_seconds says nothing of it.
  std::vector<bool> with_points;
  // Per coded array: the arrays decoded with it alone enabled (itself, and
  // those that share its frames' stream), not counting those with_points.
  // array_seconds is theirs together.
  std::vector<std::vector<size_t>> decoded_with;
  std::vector<double> bounds;
};

// decode_runs: the runs of each decode timing, whose median it takes.
Status RunDynapack(const FieldAnimation& a, const std::vector<Stack>& stacks, double relative,
                   Predictor predictor, uint32_t pieces, int decode_runs, DynapackResult* out) {
  std::vector<AttributeSpec> specs;
  std::vector<size_t> coded_index;  // per spec: the frame array it is
  for (size_t i = 0; i < a.arrays[0].size(); ++i) {
    const LooseArray& x = a.arrays[0][i];
    if (x.association == Association::kField || x.type == ValueType::kString) continue;
    AttributeSpec spec;
    static_cast<ArrayDescription&>(spec) = x;
    if (relative > 0) {
      spec.tolerance = {Tolerance::Mode::kRelative, relative};
      for (const Stack& s : stacks)
        if (!s.is_points && s.name == x.name && s.association == x.association) {
          double lo = INFINITY, hi = -INFINITY;
          for (size_t k = 0; k < s.values(); ++k) lo = std::min(lo, s.Value(k)), hi = std::max(hi, s.Value(k));
          spec.range = std::array<double, 2>{lo, hi};
        }
    }
    specs.push_back(spec);
    coded_index.push_back(i);
  }
  EncoderOptions options;
  options.predictor = predictor;
  options.pieces = pieces;
  const bool points_double = a.points[0].type == ValueType::kFloat64;
  options.point_type = points_double ? PointType::kFloat64 : PointType::kFloat32;
  if (relative > 0) {
    Bounds box;
    for (int k = 0; k < 3; ++k) box.min[k] = INFINITY, box.max[k] = -INFINITY;
    for (size_t i = 0; i < stacks[0].values(); ++i) {
      const int k = int(i % 3);
      box.min[k] = std::min(box.min[k], stacks[0].Value(i));
      box.max[k] = std::max(box.max[k], stacks[0].Value(i));
    }
    options.step = 2 * relative * box.LargestExtent();
  } else {
    options.lossless = true;
  }
  PolyMesh mesh;
  mesh.num_points = a.num_points;
  mesh.cells = a.cells;
  // Encodes the animation into *sink on `threads` threads (0: the
  // machine's cores); *seconds: the time it took.
  auto encode = [&](uint32_t threads, MemorySink* sink, double* seconds) -> Status {
    options.threads = threads;
    const auto start = Clock::now();
    Result<std::unique_ptr<Encoder>> encoder = Encoder::Open(sink, mesh, specs, options);
    if (!encoder.ok()) return encoder.status();
    for (size_t f = 0; f < a.num_frames(); ++f) {
      FrameAttributes attributes;
      for (size_t i : coded_index) attributes.values.push_back({a.arrays[f][i].values.data(), a.arrays[f][i].tuples});
      for (const LooseArray& x : a.arrays[f])
        if (x.association == Association::kField || x.type == ValueType::kString) attributes.loose.push_back(x);
      Status s = points_double
                     ? encoder.value()->PushFrame(reinterpret_cast<const double*>(a.points[f].values.data()),
                                                  a.times[f], attributes)
                     : encoder.value()->PushFrame(reinterpret_cast<const float*>(a.points[f].values.data()),
                                                  a.times[f], attributes);
      if (!s.ok()) return Status(s.code(), "frame " + std::to_string(f) + ": " + s.message());
    }
    Status s = encoder.value()->Finish();
    *seconds = std::chrono::duration<double>(Clock::now() - start).count();
    return s;
  };
  // On one thread, then on the machine's cores, which must give the same
  // bytes.
  MemorySink sink, threaded;
  Status s = encode(1, &sink, &out->encode_seconds);
  if (s.ok()) s = encode(0, &threaded, &out->threaded_encode_seconds);
  if (!s.ok()) return s;
  if (threaded.bytes() != sink.bytes())
    return Status(StatusCode::kCorruptData, "the encoder's threads changed the file's bytes");
  out->bytes = sink.bytes().size();

  // Decodes every frame: the positions, and the arrays `only` names (-1
  // none, -2 all) on `threads` threads (0: the machine's cores);
  // on_frame(decoder, frame, points, values) after each frame, outside the
  // time; *seconds: the frames' decoding time. Gives the decoder back.
  auto decode_all = [&](int only, uint32_t threads, auto&& on_frame,
                        double* seconds) -> Result<std::unique_ptr<Decoder>> {
    DecoderOptions options;
    options.threads = threads;
    Result<std::unique_ptr<Decoder>> decoder = Decoder::OpenBuffer(sink.bytes(), options);
    if (!decoder.ok()) return decoder;
    Decoder& d = *decoder.value();
    auto selected = [&](size_t i) { return only == -2 || only == int(i); };
    for (size_t i = 0; i < specs.size(); ++i) d.SetAttributeEnabled(i, selected(i));
    std::vector<uint8_t> points(a.points[0].values.size());
    std::vector<std::vector<uint8_t>> values(specs.size());
    for (size_t i = 0; i < specs.size(); ++i) values[i].resize(a.arrays[0][coded_index[i]].values.size());
    *seconds = 0;
    for (uint32_t f = 0; f < a.num_frames(); ++f) {
      const auto begin = Clock::now();
      Status st = points_double ? d.DecodeFrame(f, reinterpret_cast<double*>(points.data()))
                                : d.DecodeFrame(f, reinterpret_cast<float*>(points.data()));
      if (!st.ok()) return st;
      for (size_t i = 0; i < specs.size(); ++i)
        if (selected(i) && !(st = d.DecodeAttribute(f, i, values[i].data())).ok()) return st;
      *seconds += std::chrono::duration<double>(Clock::now() - begin).count();
      on_frame(d, f, points, values);
    }
    return decoder;
  };
  // Decode times on one thread: the positions alone, the positions with
  // each array in turn (that array's time is the difference), and
  // everything; then everything on the machine's cores. Each is the median
  // of decode_runs runs, taken in turns after one untimed round, so that
  // a warm-up or a change in the machine's load falls on every setting
  // alike (this machine is shared), not on whichever is timed first.
  struct Setting {
    int only;
    uint32_t threads;
    std::vector<double> runs;
  };
  std::vector<Setting> settings = {{-1, 1, {}}, {-2, 1, {}}};
  for (size_t i = 0; i < specs.size(); ++i) settings.push_back({int(i), 1, {}});
  settings.push_back({-2, 0, {}});
  for (int round = 0; round <= decode_runs; ++round)
    for (Setting& setting : settings) {
      double seconds;
      Result<std::unique_ptr<Decoder>> decoded = decode_all(
          setting.only, setting.threads,
          [](const Decoder&, uint32_t, const std::vector<uint8_t>&, const std::vector<std::vector<uint8_t>>&) {},
          &seconds);
      if (!decoded.ok()) return decoded.status();
      if (round > 0) {
        setting.runs.push_back(seconds);
        continue;
      }
      // The untimed round tells which arrays each setting decodes; the
      // settings run in order, the positions alone first.
      const Decoder& used = *decoded.value();
      if (setting.only == -1)
        for (size_t i = 0; i < specs.size(); ++i) out->with_points.push_back(used.AttributeDecoded(i));
      if (setting.only >= 0 && setting.threads == 1) {
        std::vector<size_t> together;
        for (size_t j = 0; j < specs.size(); ++j)
          if (used.AttributeDecoded(j) && !out->with_points[j]) together.push_back(j);
        out->decoded_with.push_back(together);
      }
    }
  out->positions_seconds = Median(settings[0].runs);
  out->decode_seconds = Median(settings[1].runs);
  out->array_seconds.clear();
  for (size_t i = 0; i < specs.size(); ++i)
    out->array_seconds.push_back(std::max(0.0, Median(settings[2 + i].runs) - out->positions_seconds));
  out->threaded_decode_seconds = Median(settings.back().runs);
  out->threads = std::max(1u, std::thread::hardware_concurrency());

  // Then a pass that checks every value.
  out->max_error.assign(specs.size(), 0);
  auto check = [&](const Decoder& d, uint32_t f, const std::vector<uint8_t>& points,
                   const std::vector<std::vector<uint8_t>>& values) {
    Stack original = stacks[0];
    original.bytes = a.points[f].values;
    original.frames = 1;
    if (relative <= 0) out->exact = out->exact && points == a.points[f].values;
    out->point_error = std::max(out->point_error, MaxError(original, points));
    for (size_t i = 0; i < specs.size(); ++i) {
      const LooseArray& x = a.arrays[f][coded_index[i]];
      Stack one;
      one.type = x.type;
      one.components = x.components;
      one.tuples = x.tuples;
      one.frames = 1;
      one.bytes = x.values;
      const double e = MaxError(one, values[i]);
      out->max_error[i] = std::max(out->max_error[i], e);
      if (d.attributes()[i].spec.tolerance.mode == Tolerance::Mode::kLossless)
        out->exact = out->exact && values[i] == x.values;
      else
        out->within = out->within && e <= d.attributes()[i].max_error;
    }
  };
  double seconds;
  Result<std::unique_ptr<Decoder>> checked = decode_all(-2, 0, check, &seconds);
  if (!checked.ok()) return checked.status();
  Decoder& d = *checked.value();
  out->point_bound = d.info().max_error;
  Result<std::vector<uint64_t>> bytes = d.MeasureAttributeBytes();
  if (!bytes.ok()) return bytes.status();
  out->array_bytes = bytes.value();
  out->bounds.clear();
  for (const AttributeInfo& info : d.attributes()) out->bounds.push_back(info.max_error);
  // Float points add their own rounding (half an ulp) to the bound.
  double largest = 0;
  for (size_t i = 0; i < stacks[0].values(); ++i) largest = std::max(largest, std::fabs(stacks[0].Value(i)));
  const double rounding = points_double ? 0 : largest * 0x1p-24;
  out->within = out->within && (relative <= 0 || out->point_error <= d.info().max_error * (1 + 1e-12) + rounding);
  return Status::Ok();
}

#ifdef DYNAPACK_HAVE_VTK_IO
// The animation as a .vtp series, every array with it, as ParaView writes.
uint64_t VtpSeries(const FieldAnimation& a, const std::string& dir, io::VtpCompressor compressor,
                   bool keep, const std::string& pvd_name = "") {
  fs::create_directories(dir);
  uint64_t bytes = 0;
  std::string pvd = "<?xml version=\"1.0\"?>\n<VTKFile type=\"Collection\" version=\"0.1\">\n<Collection>\n";
  for (size_t f = 0; f < a.num_frames(); ++f) {
    const LooseArray& p = a.points[f];
    std::vector<double> xyz(3 * size_t(a.num_points));
    for (size_t i = 0; i < xyz.size(); ++i) {
      if (p.type == ValueType::kFloat32) {
        float v;
        std::memcpy(&v, &p.values[4 * i], 4);
        xyz[i] = v;
      } else {
        std::memcpy(&xyz[i], &p.values[8 * i], 8);
      }
    }
    char name[64];
    std::snprintf(name, sizeof name, "frame_%04zu.vtp", f);
    const std::string path = (fs::path(dir) / name).string();
    if (!io::WriteVtp(path, xyz.data(), a.num_points, a.cells, a.arrays[f], p.type == ValueType::kFloat64,
                      compressor).ok())
      return 0;
    bytes += fs::file_size(path);
    char entry[160];
    std::snprintf(entry, sizeof entry, "<DataSet timestep=\"%.17g\" file=\"%s\"/>\n", a.times[f], name);
    pvd += entry;
    if (!keep) fs::remove(path);
  }
  if (keep && !pvd_name.empty()) {
    pvd += "</Collection>\n</VTKFile>\n";
    FILE* file = std::fopen((fs::path(dir) / pvd_name).string().c_str(), "w");
    if (file) {
      std::fputs(pvd.c_str(), file);
      std::fclose(file);
    }
  }
  return bytes;
}
#endif

std::string Bytes(uint64_t b) {
  char text[32];
  std::snprintf(text, sizeof text, "%llu", static_cast<unsigned long long>(b));
  return text;
}
std::string Ratio(double a, double b) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2fx", b > 0 ? a / b : 0.0);
  return text;
}
std::string Num(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

struct Verdict {
  std::string what;
  bool pass;
};

int Run(int argc, char** argv) {
  std::vector<std::string> cases = {"heat", "cloth"}, inputs, modes = {"lossless", "rel:1e-3", "rel:1e-4"};
  std::vector<uint32_t> piece_counts;
  bool small = false, tiny = false, targets = false;
  Predictor predictor = Predictor::kDefault;
  int decode_runs = 3;
  std::string scratch, write_pvd;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto value = [&]() -> std::string { return i + 1 < argc ? argv[++i] : ""; };
    auto list = [](const std::string& text) {
      std::vector<std::string> out;
      std::stringstream stream(text);
      std::string item;
      while (std::getline(stream, item, ',')) out.push_back(item);
      return out;
    };
    if (a == "--cases") cases = list(value());
    else if (a == "--modes") modes = list(value());
    else if (a == "--small") small = true;
    else if (a == "--tiny") tiny = true;
    else if (a == "--targets") targets = true;
    else if (a == "--scratch") scratch = value();
    else if (a == "--write-pvd") write_pvd = value();
    else if (a == "--pieces") {
      for (const std::string& item : list(value())) {
        const long p = std::atol(item.c_str());
        if (p < 1 || p > long(kMaxPieces)) { std::fprintf(stderr, "--pieces wants 1..%u\n%s", kMaxPieces, kUsage); return 1; }
        piece_counts.push_back(uint32_t(p));
      }
    }
    else if (a == "--runs") {
      decode_runs = std::atoi(value().c_str());
      if (decode_runs < 1 || decode_runs > 1000) { std::fprintf(stderr, "--runs wants 1..1000\n%s", kUsage); return 1; }
    }
    else if (a == "--predictor") {
      const std::optional<Predictor> p = ParsePredictor(value());
      if (!p) { std::fprintf(stderr, "unknown predictor\n%s", kUsage); return 1; }
      predictor = *p;
    }
    else if (a == "--help" || a == "-h") { std::fputs(kUsage, stdout); return 0; }
    else if (!a.empty() && a[0] == '-') { std::fprintf(stderr, "unknown option %s\n%s", a.c_str(), kUsage); return 1; }
    else inputs.push_back(a);
  }
  const bool own_scratch = scratch.empty();
  if (own_scratch) scratch = (fs::temp_directory_path() / ("dynapack-fields-" + std::to_string(getpid()))).string();
  fs::create_directories(scratch);

  std::vector<FieldAnimation> animations;
  for (const std::string& c : cases) {
    if (c == "heat") animations.push_back(tiny ? HeatOnSphere(3, 12, 10) : small ? HeatOnSphere(5, 12, 10) : HeatOnSphere(7, 24, 10));
    else if (c == "cloth") animations.push_back(tiny ? ClothOnSphere(16, 40, 8) : small ? ClothOnSphere(40, 30, 8) : ClothOnSphere(100, 120, 8));
    else if (c != "none") { std::fprintf(stderr, "unknown case %s\n", c.c_str()); return 1; }
  }
#ifdef DYNAPACK_HAVE_VTK_IO
  for (const std::string& input : inputs) {
    Result<FieldAnimation> read = ReadFieldAnimation(input);
    if (!read.ok()) { std::fprintf(stderr, "%s\n", read.status().message().c_str()); return 1; }
    animations.push_back(read.take());
  }
  if (!write_pvd.empty())
    for (const FieldAnimation& a : animations)
      VtpSeries(a, (fs::path(write_pvd) / a.name).string(), io::VtpCompressor::kZlib, true, a.name + ".pvd");
#else
  if (!inputs.empty()) { std::fprintf(stderr, "reading .pvd inputs needs a build with VTK\n"); return 1; }
#endif

  std::vector<Verdict> verdicts;
  bool checks_ok = true;
  for (const FieldAnimation& a : animations) {
    const std::vector<Stack> stacks = StacksOf(a);
    size_t values_per_frame = 0;
    for (const Stack& s : stacks) values_per_frame += s.is_points ? 0 : size_t(s.tuples) * s.components;
    std::printf("\n## %s: %u points, %llu cells, %zu frames, %zu arrays; positions at a tolerance: %s\n",
                a.name.c_str(), a.num_points, static_cast<unsigned long long>(a.cells.num_cells()), a.num_frames(),
                stacks.size() - 1, predictor == Predictor::kDefault ? "default (auto: the file has arrays)" : PredictorName(predictor));
    uint64_t vtp_zlib = 0, vtp_lzma = 0;
#ifdef DYNAPACK_HAVE_VTK_IO
    vtp_zlib = VtpSeries(a, (fs::path(scratch) / "zlib").string(), io::VtpCompressor::kZlib, false);
    vtp_lzma = VtpSeries(a, (fs::path(scratch) / "lzma").string(), io::VtpCompressor::kLzma, false);
#endif
    for (const std::string& mode : modes) {
      const double relative = mode == "lossless" ? 0 : std::atof(mode.c_str() + 4);
      DynapackResult d;
      Status s = RunDynapack(a, stacks, relative, predictor, 1, decode_runs, &d);
      if (!s.ok()) { std::fprintf(stderr, "%s %s: %s\n", a.name.c_str(), mode.c_str(), s.message().c_str()); return 2; }
      std::string piece_cost;
      for (uint32_t pieces : piece_counts) {
        DynapackResult p;
        if (!(s = RunDynapack(a, stacks, relative, predictor, pieces, decode_runs, &p)).ok()) {
          std::fprintf(stderr, "%s %s, %u pieces: %s\n", a.name.c_str(), mode.c_str(), pieces, s.message().c_str());
          return 2;
        }
        checks_ok = checks_ok && p.exact && p.within;
        piece_cost += " | " + std::to_string(pieces) + " pieces " + Bytes(p.bytes) + " (" +
                      Ratio(double(p.bytes), double(d.bytes)) + ")";
      }
      checks_ok = checks_ok && d.exact && d.within;
      std::printf("\n### %s, %s\n\n", a.name.c_str(), mode.c_str());
      // Decode cost per value beside the bits a value takes, since a
      // value's cost grows with what it carries. An array's time is that
      // of the positions with it less that of the positions alone, which
      // already decode any array the velocity rule has them read.
      std::printf("| array | values | tolerance | dynapack | bits per value | max error | decode ns per value | baseline (xz) | fpzip | zfp |\n");
      std::printf("|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n");
      uint64_t all_arrays = 0;
      for (uint64_t b : d.array_bytes) all_arrays += b;  // the loose arrays' too
      uint64_t baseline_total = 0, fpzip_total = 0, zfp_total = 0, arrays_dpk = 0;
      std::string with_points;     // the arrays decoded with the positions
      double separate_values = 0;  // and the values of the others, over all frames
      for (size_t k = 0; k < stacks.size(); ++k) {
        const Stack& st = stacks[k];
        const double tolerance = st.is_points ? d.point_bound : ToleranceOf(st, relative);
        const uint64_t base = Baseline(st, tolerance);
        baseline_total += base;
        std::string fp = "n/a", zf = "n/a";
        uint64_t fp_bytes = base, zf_bytes = base;  // integer arrays: the baseline stands in
#ifdef DYNAPACK_BENCH_HAVE_FPZIP
        PeerResult f = Fpzip(st, tolerance);
        if (f.bytes) { fp = Bytes(f.bytes) + " (" + f.setting + ")"; fp_bytes = f.bytes; }
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZFP
        PeerResult z = Zfp(st, tolerance);
        if (z.bytes) { zf = Bytes(z.bytes) + (z.ok ? "" : " (bound missed)"); zf_bytes = z.bytes; }
#endif
        fpzip_total += fp_bytes;
        zfp_total += zf_bytes;
        std::string ours = "", error = "", time = "";
        double seconds = 0, bits = 0, group_values = 0;
        if (st.is_points) {
          ours = "(rest of file)";
          error = Num(d.point_error);
          seconds = d.positions_seconds;
          // Arrays decoded along are in this time (named below the table).
          if (std::find(d.with_points.begin(), d.with_points.end(), true) != d.with_points.end())
            time = " with arrays";
          bits = 8.0 * double(d.bytes - all_arrays) / double(st.values());
        } else {
          const size_t i = k - 1;
          ours = Bytes(d.array_bytes[i]);
          arrays_dpk += d.array_bytes[i];
          error = Num(d.max_error[i]);
          seconds = d.array_seconds[i];
          bits = 8.0 * double(d.array_bytes[i]) / double(st.values());
          if (d.with_points[i]) {
            time = "with points";
            with_points += (with_points.empty() ? "" : ", ") + st.name;
          } else {
            separate_values += double(st.values());
            // Arrays on one stream decode together: their time is per value
            // of them all, named after the number.
            group_values = 0;
            for (size_t j : d.decoded_with[i]) {
              group_values += double(stacks[j + 1].values());
              if (j != i) time += (time.empty() ? " with " : ", ") + stacks[j + 1].name;
            }
          }
        }
        char number[32];
        const double timed_values = group_values > 0 ? group_values : double(st.values());
        std::snprintf(number, sizeof number, "%.1f", 1e9 * seconds / timed_values);
        const std::string ns = number;
        std::printf("| %s%s | %zu | %s | %s | %.2f | %s | %s | %s | %s | %s |\n", st.name.c_str(),
                    st.association == Association::kCell ? " (cell)" : "", st.values(),
                    tolerance > 0 ? Num(tolerance).c_str() : "lossless", ours.c_str(), bits, error.c_str(),
                    (time == "with points" ? time : ns + time).c_str(), Bytes(base).c_str(),
                    fp.c_str(), zf.c_str());
      }
      const double values = double(values_per_frame) * double(a.num_frames());
      const double array_seconds = std::max(0.0, d.decode_seconds - d.positions_seconds);
      std::printf("\nwhole file: dynapack %s bytes (arrays %s, loose %s) | baseline %s (%s) | fpzip %s | zfp %s",
                  Bytes(d.bytes).c_str(), Bytes(arrays_dpk).c_str(), Bytes(d.array_bytes.back()).c_str(),
                  Bytes(baseline_total).c_str(), Ratio(double(d.bytes), double(baseline_total)).c_str(),
                  Bytes(fpzip_total).c_str(), Bytes(zfp_total).c_str());
      if (vtp_zlib) std::printf(" | vtp zlib %s (%s smaller) | vtp lzma %s", Bytes(vtp_zlib).c_str(),
                                Ratio(double(vtp_zlib), double(d.bytes)).c_str(), Bytes(vtp_lzma).c_str());
      if (!piece_cost.empty()) std::printf("\npieces: 1 piece %s bytes%s", Bytes(d.bytes).c_str(), piece_cost.c_str());
      // The arrays the positions decode along (their rule reads them, or
      // they share a stream) are in the positions' time; the split is of
      // the others. The whole frame's cost per value is exact.
      const double coordinates = 3.0 * a.num_points * a.num_frames();
      char per_array[32] = "n/a";
      if (separate_values > 0)
        std::snprintf(per_array, sizeof per_array, "%.1f", 1e9 * array_seconds / separate_values);
      const std::string along = with_points.empty() ? "" : " with " + with_points + " decoded along";
      std::printf("\ndecode checked: %s; encode %.2fs; decode %.3fs (%s ns per array value, %.1f ns per position "
                  "coordinate%s; %.1f ns per value of the whole frame); on %u threads: encode %.2fs, decode %.3fs "
                  "(%.2fx one thread's)\n",
                  d.exact && d.within ? "exact / within every bound" : "FAILED", d.encode_seconds, d.decode_seconds,
                  per_array, 1e9 * d.positions_seconds / coordinates, along.c_str(),
                  1e9 * d.decode_seconds / (values + coordinates), d.threads, d.threaded_encode_seconds,
                  d.threaded_decode_seconds,
                  d.decode_seconds / std::max(1e-9, d.threaded_decode_seconds));
      const double to_baseline = double(d.bytes) / double(baseline_total);
      if (relative <= 0)
        verdicts.push_back({a.name + " lossless: .dpk / baseline = " + Ratio(double(d.bytes), double(baseline_total)) + " (target <= 0.90x)",
                            to_baseline <= 0.90});
      else
        verdicts.push_back({a.name + " " + mode + ": .dpk / baseline = " + Ratio(double(d.bytes), double(baseline_total)) + " (target <= 0.80x)",
                            to_baseline <= 0.80});
      if (mode == "rel:1e-3" && vtp_zlib)
        verdicts.push_back({a.name + " rel:1e-3: zlib .vtp series / .dpk = " + Ratio(double(vtp_zlib), double(d.bytes)) + " (target >= 10x)",
                            double(vtp_zlib) >= 10 * double(d.bytes)});
    }
  }
  std::printf("\n## Targets\n\n");
  bool all = true;
  for (const Verdict& v : verdicts) {
    std::printf("- %s: %s\n", v.what.c_str(), v.pass ? "PASS" : "FAIL");
    all = all && v.pass;
  }
  if (own_scratch) fs::remove_all(scratch);
  if (!checks_ok) {
    std::printf("a decode was not exact or left its bound\n");
    return 2;
  }
  return targets && !all ? 3 : 0;
}

}  // namespace
}  // namespace dynapack::bench

int main(int argc, char** argv) { return dynapack::bench::Run(argc, argv); }
