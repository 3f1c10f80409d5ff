// Encoder then decoder on a small animation the input describes: any
// triangles over the vertices (or, with attributes, any cells), every
// option, frames that move, repeat or hold arbitrary bits. The encoder
// takes every valid mesh and, when lossless, every frame; the decoder
// gives back the same triangles and cells, every coordinate within step/2
// of its input (bit for bit when lossless), every attribute within its
// bound, each frame's application bytes and loose arrays.
#include <dynapack/dynapack.h>

#include <algorithm>
#include <cfloat>
#include <cmath>
#include <cstring>
#include <vector>

#include "cell_structure.h"
#include "fuzz_cells.h"
#include "fuzz_check.h"
#include "fuzz_input.h"

namespace dynapack::fuzz {
namespace {

constexpr uint32_t kMaxVertices = 48, kMaxTriangles = 64, kMaxFrames = 6;

struct Animation {
  EncoderOptions options;
  bool doubles = false;          // pushed as double, else as float
  bool with_attributes = false;  // a PolyMesh with a point and a cell attribute, and loose arrays
  uint32_t num_vertices = 0;
  std::vector<uint32_t> triangles;  // without attributes: the mesh
  Cells cells;                      // with attributes: the mesh
  // 3 per vertex; float values when !doubles (a float NaN's payload kept,
  // the signalling bit not: converted once to double it is quiet).
  std::vector<std::vector<double>> frames;
  std::vector<std::vector<uint8_t>> extras;  // without attributes
  std::vector<AttributeSpec> specs;          // with attributes: point float32, cell int32
  std::vector<std::vector<float>> point_values;
  std::vector<std::vector<int32_t>> cell_values;
  std::vector<std::vector<LooseArray>> loose;
};

void ReadOptions(FuzzInput& in, Animation* a) {
  const uint8_t flags = in.Byte();
  EncoderOptions& o = a->options;
  o.lossless = flags & 1;
  a->doubles = flags & 2;
  a->with_attributes = flags & 4;
  o.point_type = a->doubles ? PointType::kFloat64 : PointType::kFloat32;
  o.predictor = Predictor(in.Below(5));
  o.bits = int(1 + in.Below(30));
  if (flags & 8) o.step = std::ldexp(1 + in.Byte() / 256.0, int(in.Below(48)) - 32);
  if (flags & 16) {
    Bounds b;
    for (int k = 0; k < 3; ++k) {
      b.min[k] = int16_t(in.Byte() | in.Byte() << 8) / 256.0;
      b.max[k] = b.min[k] + in.Byte() / 16.0;
    }
    o.bounds = b;
  }
  o.keyframe_interval = in.Below(6);
  o.reference_window = 1 + in.Below(8);
  // Pieces (2.2) go with cells: ReadAnimation keeps at most one a cell.
  if (flags & 32) o.pieces = 2 + in.Below(3);
  o.threads = 1;
}

double ReadCoordinate(FuzzInput& in, uint8_t kind, double previous, bool doubles) {
  double x;
  if (kind == 3) {  // any bits: NaN, infinities, huge values
    if (doubles) {
      x = in.Double();
    } else {
      const uint32_t bits = in.U32();
      float f;
      std::memcpy(&f, &bits, 4);
      x = f;
    }
  } else if (kind == 2) {  // a small motion from the previous frame
    x = previous + int8_t(in.Byte()) / 256.0;
  } else {
    x = int16_t(in.Byte() | in.Byte() << 8) / 256.0;
  }
  return doubles ? x : double(float(x));
}

void ReadFrames(FuzzInput& in, Animation* a) {
  const uint32_t count = 1 + in.Below(kMaxFrames);
  for (uint32_t f = 0; f < count; ++f) {
    const uint8_t kind = in.Below(4);
    if (kind == 1 && f > 0) {  // an exact repeat: copies and references
      a->frames.push_back(a->frames[in.Below(f)]);
    } else {
      std::vector<double> xyz(3ull * a->num_vertices);
      for (size_t i = 0; i < xyz.size(); ++i)
        xyz[i] = ReadCoordinate(in, kind, f ? a->frames.back()[i] : 0, a->doubles);
      a->frames.push_back(xyz);
    }
    a->extras.push_back(in.Bytes(in.Below(4)));
  }
}

void ReadAttributes(FuzzInput& in, Animation* a) {
  AttributeSpec point;
  point.name = "p";
  point.components = 1 + in.Below(3);
  const bool lossless = in.Bit();
  if (!lossless) point.tolerance = {Tolerance::Mode::kAbsolute, std::ldexp(1.0, -int(in.Below(20)))};
  AttributeSpec cell;
  cell.name = "c";
  cell.association = Association::kCell;
  cell.type = ValueType::kInt32;
  a->specs = {point, cell};
  const size_t num_cells = size_t(a->cells.num_cells());
  for (size_t f = 0; f < a->frames.size(); ++f) {
    std::vector<float> p(size_t(a->num_vertices) * point.components);
    for (float& v : p) {
      if (lossless) {
        const uint32_t bits = in.U32();
        std::memcpy(&v, &bits, 4);
      } else {
        v = float(int16_t(in.Byte() | in.Byte() << 8) / 64.0);
      }
    }
    std::vector<int32_t> c(num_cells);
    for (int32_t& v : c) v = int32_t(in.U32());
    a->point_values.push_back(p);
    a->cell_values.push_back(c);
    std::vector<LooseArray> loose;
    if (in.Bit()) {
      LooseArray l;
      l.name = "l";
      l.association = Association::kField;
      l.type = ValueType::kUInt8;
      l.tuples = in.Below(4);
      l.values = in.Bytes(l.tuples);
      l.values.resize(l.tuples);
      loose.push_back(l);
    }
    a->loose.push_back(loose);
  }
}

Animation ReadAnimation(FuzzInput& in) {
  Animation a;
  ReadOptions(in, &a);
  a.num_vertices = in.Below(kMaxVertices + 1);
  if (a.num_vertices && a.with_attributes) {
    a.cells = ReadCells(in, a.num_vertices);
  } else if (a.num_vertices) {
    const uint32_t triangles = in.Below(kMaxTriangles + 1);
    for (uint32_t i = 0; i < 3 * triangles; ++i) a.triangles.push_back(ReadPointId(in, a.num_vertices));
  }
  if (!a.with_attributes || a.cells.num_cells() < a.options.pieces) a.options.pieces = 1;
  ReadFrames(in, &a);
  if (a.with_attributes) ReadAttributes(in, &a);
  return a;
}

// The encoder's file; empty when the frames are out of the lossy range
// (a non-finite or too distant coordinate), the one refusal allowed.
std::vector<uint8_t> Encode(const Animation& a) {
  MemorySink sink;
  PolyMesh poly;
  poly.num_points = a.num_vertices;
  poly.cells = a.cells;
  Mesh mesh;
  mesh.num_vertices = a.num_vertices;
  mesh.triangles = a.triangles;
  Result<std::unique_ptr<Encoder>> opened = a.with_attributes ? Encoder::Open(&sink, poly, a.specs, a.options)
                                                              : Encoder::Open(&sink, mesh, a.options);
  FUZZ_CHECK(opened.ok(), "a valid mesh refused: %s", opened.status().message().c_str());
  Encoder& encoder = *opened.value();
  for (size_t f = 0; f < a.frames.size(); ++f) {
    const std::vector<double>& xyz = a.frames[f];
    const std::vector<float> floats(xyz.begin(), xyz.end());
    const double time = 0.5 * double(f);
    Status s;
    if (a.with_attributes) {
      FrameAttributes attributes;
      attributes.values = {{a.point_values[f].data(), a.num_vertices}, {a.cell_values[f].data(), a.cells.num_cells()}};
      attributes.loose = a.loose[f];
      s = a.doubles ? encoder.PushFrame(xyz.data(), time, attributes)
                    : encoder.PushFrame(floats.data(), time, attributes);
    } else {
      s = a.doubles ? encoder.PushFrame(xyz.data(), time, a.extras[f])
                    : encoder.PushFrame(floats.data(), time, a.extras[f]);
    }
    if (!s.ok()) {
      FUZZ_CHECK(!a.options.lossless && s.code() == StatusCode::kInvalidArgument, "frame %zu refused: %s", f,
                 s.message().c_str());
      return {};
    }
  }
  Status s = encoder.Finish();
  FUZZ_CHECK(s.ok(), "%s", s.message().c_str());
  return sink.TakeBytes();
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, 8) == 0; }
bool SameBits(float a, float b) { return std::memcmp(&a, &b, 4) == 0; }

// Rounding slack of quantizing and dequantizing in double: a few ulps of
// the numbers involved, and of |q| < 2^30 steps.
double RoundingSlack(double x, double decoded, const FileInfo& info) {
  const double origin = std::max({std::fabs(info.origin[0]), std::fabs(info.origin[1]), std::fabs(info.origin[2])});
  return info.step * 1e-6 + 16 * DBL_EPSILON * (std::fabs(x) + std::fabs(decoded) + origin);
}

void CheckFrame(Decoder& d, const Animation& a, uint32_t f) {
  const FileInfo& info = d.info();
  const std::vector<double>& input = a.frames[f];
  std::vector<double> xyz(input.size());
  Status s = d.DecodeFrame(f, xyz.data());
  FUZZ_CHECK(s.ok(), "frame %u: %s", f, s.message().c_str());
  for (size_t i = 0; i < xyz.size(); ++i) {
    if (a.options.lossless) {
      FUZZ_CHECK(SameBits(xyz[i], input[i]), "frame %u coordinate %zu: %a for %a", f, i, xyz[i], input[i]);
    } else {
      FUZZ_CHECK(std::fabs(xyz[i] - input[i]) <= info.max_error + RoundingSlack(input[i], xyz[i], info),
                 "frame %u coordinate %zu: %.17g for %.17g, bound %g", f, i, xyz[i], input[i], info.max_error);
    }
  }
  if (!a.doubles && a.options.lossless) {
    std::vector<float> floats(xyz.size());
    FUZZ_CHECK(d.DecodeFrame(f, floats.data()).ok());
    for (size_t i = 0; i < floats.size(); ++i)
      FUZZ_CHECK(SameBits(floats[i], float(input[i])), "frame %u float %zu: %a for %a", f, i, double(floats[i]),
                 input[i]);
  }
  if (!a.with_attributes) {
    Result<std::vector<uint8_t>> extra = d.FrameExtra(f);
    FUZZ_CHECK(extra.ok() && extra.value() == a.extras[f], "frame %u: application bytes differ", f);
  }
}

void CheckAttributes(Decoder& d, const Animation& a, uint32_t f) {
  FUZZ_CHECK(d.attributes().size() == 2);
  const AttributeInfo& point = d.attributes()[0];
  std::vector<float> p(a.point_values[f].size());
  Status s = d.DecodeAttribute(f, 0, p.data());
  FUZZ_CHECK(s.ok(), "frame %u: %s", f, s.message().c_str());
  for (size_t i = 0; i < p.size(); ++i) {
    const float given = a.point_values[f][i];
    if (point.spec.tolerance.mode == Tolerance::Mode::kLossless)
      FUZZ_CHECK(SameBits(p[i], given), "frame %u value %zu: %a for %a", f, i, double(p[i]), double(given));
    else
      FUZZ_CHECK(std::fabs(double(p[i]) - double(given)) <= point.max_error * (1 + 1e-9),
                 "frame %u value %zu: %.9g for %.9g, bound %g", f, i, double(p[i]), double(given), point.max_error);
  }
  std::vector<int32_t> c(a.cell_values[f].size());
  s = d.DecodeAttribute(f, 1, c.data());
  FUZZ_CHECK(s.ok() && c == a.cell_values[f], "frame %u: cell values differ", f);
  Result<std::vector<LooseArray>> loose = d.DecodeLooseArrays(f);
  FUZZ_CHECK(loose.ok() && loose.value() == a.loose[f], "frame %u: loose arrays differ", f);
}

void Check(const std::vector<uint8_t>& bytes, const Animation& a) {
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenBuffer(bytes);
  FUZZ_CHECK(opened.ok(), "the encoder's file does not open: %s", opened.status().message().c_str());
  Decoder& d = *opened.value();
  const FileInfo& info = d.info();
  FUZZ_CHECK(info.complete && info.num_frames == a.frames.size() && info.num_vertices == a.num_vertices);
  FUZZ_CHECK(info.lossless == a.options.lossless);
  if (!a.options.lossless && a.options.step > 0) FUZZ_CHECK(info.step == a.options.step);
  if (a.with_attributes) {
    FUZZ_CHECK(SameCells(d.cells(), a.cells), "the cells differ");
    FUZZ_CHECK(d.triangles() == TriangulateCells(a.cells, a.num_vertices).value().triangles, "the triangles differ");
  } else {
    FUZZ_CHECK(d.triangles() == a.triangles, "the triangles differ");
  }
  for (uint32_t f = 0; f < info.num_frames; ++f) FUZZ_CHECK(d.times()[f] == 0.5 * f);
  // In order, then backwards: the same values either way.
  for (uint32_t k = 0; k < 2 * info.num_frames; ++k) {
    const uint32_t f = k < info.num_frames ? k : 2 * info.num_frames - 1 - k;
    CheckFrame(d, a, f);
    if (a.with_attributes) CheckAttributes(d, a, f);
  }
}

}  // namespace
}  // namespace dynapack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dynapack::fuzz::FuzzInput in(data, size);
  const dynapack::fuzz::Animation animation = dynapack::fuzz::ReadAnimation(in);
  const std::vector<uint8_t> bytes = dynapack::fuzz::Encode(animation);
  if (!bytes.empty()) dynapack::fuzz::Check(bytes, animation);
  return 0;
}
