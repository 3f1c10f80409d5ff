// Point and cell attributes, cells of every kind, loose arrays and lossless
// positions through the encoder and the decoder.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <optional>
#include <random>

#include "cell_structure.h"
#include "chunk_file.h"
#include "codec_helpers.h"
#include "crc32.h"
#include "format.h"
#include "field_case.h"
#include "value_mapping.h"

namespace dynapack {
namespace {

using testing::AttributesOf;
using testing::EncodeField;
using testing::Field;
using testing::FieldSpecs;
using testing::MakeField;
using testing::SameCells;

TEST(Attributes, LosslessRoundTripIsBitExact) {
  const Field f = MakeField(23, 17, 9);
  EncoderOptions options;
  options.keyframe_interval = 4;
  const std::vector<uint8_t> bytes = EncodeField(f, FieldSpecs(), options);
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok()) << d.status().message();
  Decoder& decoder = *d.value();
  // Coded fields: the rate caps; the default "auto" positions and the
  // velocity array: the velocity rule.
  EXPECT_EQ(decoder.info().version_minor, format::kVersionMinor);
  EXPECT_EQ(decoder.info().predictor, Predictor::kAuto);
  ASSERT_EQ(decoder.attributes().size(), 4u);
  EXPECT_EQ(decoder.attributes()[1].spec.components, 3u);
  EXPECT_EQ(decoder.attributes()[1].spec.role, 1);
  EXPECT_EQ(decoder.attributes()[2].spec.association, Association::kCell);
  EXPECT_TRUE(SameCells(decoder.cells().polys, f.mesh.cells.polys));
  EXPECT_TRUE(SameCells(decoder.cells().lines, f.mesh.cells.lines));
  EXPECT_TRUE(SameCells(decoder.cells().verts, f.mesh.cells.verts));
  // Any order of frames.
  for (uint32_t frame : {0u, 5u, 1u, 8u, 2u, 7u, 3u, 4u, 6u}) {
    std::vector<float> temp(f.mesh.num_points);
    std::vector<double> velocity(3 * f.mesh.num_points), stress(f.mesh.cells.num_cells());
    std::vector<int32_t> material(f.mesh.cells.num_cells());
    ASSERT_TRUE(decoder.DecodeAttribute(frame, 0, temp.data()).ok());
    ASSERT_TRUE(decoder.DecodeAttribute(frame, 1, velocity.data()).ok());
    ASSERT_TRUE(decoder.DecodeAttribute(frame, 2, material.data()).ok());
    ASSERT_TRUE(decoder.DecodeAttribute(frame, 3, stress.data()).ok());
    EXPECT_EQ(0, std::memcmp(temp.data(), f.temperature[frame].data(), 4 * temp.size())) << frame;
    EXPECT_EQ(0, std::memcmp(velocity.data(), f.velocity[frame].data(), 8 * velocity.size())) << frame;
    EXPECT_EQ(material, f.material[frame]) << frame;
    EXPECT_EQ(0, std::memcmp(stress.data(), f.stress[frame].data(), 8 * stress.size())) << frame;
    Result<std::vector<LooseArray>> loose = decoder.DecodeLooseArrays(frame);
    ASSERT_TRUE(loose.ok()) << loose.status().message();
    ASSERT_EQ(loose.value().size(), 2u);
    EXPECT_EQ(loose.value()[0].strings, std::vector<std::string>{"heat run"});
    EXPECT_EQ(loose.value()[1], AttributesOf(f, int(frame)).loose[1]);
  }
}

// Every special float and every integer type's extremes come back exactly.
TEST(Attributes, SpecialValuesAndIntegerTypes) {
  PolyMesh mesh;
  mesh.num_points = 6;
  mesh.cells.polys.connectivity = {0, 1, 2, 2, 1, 3, 3, 4, 5};
  mesh.cells.polys.offsets = {0, 3, 6, 9};
  uint32_t nan_payload = 0x7fc01234u, negative_nan = 0xffa00001u;
  float qnan, nnan;
  std::memcpy(&qnan, &nan_payload, 4);
  std::memcpy(&nnan, &negative_nan, 4);
  const float specials32[6] = {qnan, std::numeric_limits<float>::infinity(), -0.0f,
                               std::numeric_limits<float>::denorm_min(), nnan, -std::numeric_limits<float>::infinity()};
  const double specials64[6] = {std::numeric_limits<double>::quiet_NaN(), -0.0, 4.9e-324, -1e308,
                                std::numeric_limits<double>::infinity(), 1.0};
  const int8_t i8[6] = {-128, 127, 0, -1, 1, 5};
  const uint16_t u16[6] = {65535, 0, 1, 2, 40000, 7};
  const int64_t i64[6] = {std::numeric_limits<int64_t>::min(), std::numeric_limits<int64_t>::max(), 0, -1, 1, 3};
  const uint64_t u64[6] = {~0ull, 0, 1ull << 63, 12345, 1, 2};
  std::vector<AttributeSpec> specs = {testing::SpecOf("f32", Association::kPoint, ValueType::kFloat32, 1),
                                      testing::SpecOf("f64", Association::kPoint, ValueType::kFloat64, 1),
                                      testing::SpecOf("i8", Association::kPoint, ValueType::kInt8, 1),
                                      testing::SpecOf("u16", Association::kPoint, ValueType::kUInt16, 1),
                                      testing::SpecOf("i64", Association::kPoint, ValueType::kInt64, 1),
                                      testing::SpecOf("u64", Association::kPoint, ValueType::kUInt64, 1)};
  specs[0].tolerance = {Tolerance::Mode::kAbsolute, 0.1};
  specs[0].has_non_finite = true;  // what a first pass reports: kept lossless
  MemorySink sink;
  EncoderOptions options;
  options.lossless = true;
  auto encoder = Encoder::Open(&sink, mesh, specs, options);
  ASSERT_TRUE(encoder.ok()) << encoder.status().message();
  EXPECT_EQ(encoder.value()->attributes()[0].tolerance.mode, Tolerance::Mode::kLossless);
  std::vector<float> points(18);
  for (int i = 0; i < 18; ++i) points[i] = float(i) * 0.37f;
  points[4] = qnan;
  points[7] = -0.0f;
  points[9] = std::numeric_limits<float>::denorm_min();
  for (int frame = 0; frame < 3; ++frame) {
    FrameAttributes a;
    a.values = {{specials32, 6}, {specials64, 6}, {i8, 6}, {u16, 6}, {i64, 6}, {u64, 6}};
    points[0] += 1.0f;
    ASSERT_TRUE(encoder.value()->PushFrame(points.data(), frame, a).ok());
  }
  ASSERT_TRUE(encoder.value()->Finish().ok());
  auto d = Decoder::OpenBuffer(sink.bytes());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_TRUE(d.value()->info().lossless);
  for (uint32_t frame = 0; frame < 3; ++frame) {
    std::vector<float> xyz(18);
    ASSERT_TRUE(d.value()->DecodeFrame(frame, xyz.data()).ok());
    std::vector<float> expected = points;
    expected[0] = float(0.0f + float(frame + 1));
    EXPECT_EQ(0, std::memcmp(xyz.data() + 1, expected.data() + 1, 17 * 4));
    uint8_t out[6 * 8];
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 0, out).ok());
    EXPECT_EQ(0, std::memcmp(out, specials32, sizeof specials32));
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 1, out).ok());
    EXPECT_EQ(0, std::memcmp(out, specials64, sizeof specials64));
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 2, out).ok());
    EXPECT_EQ(0, std::memcmp(out, i8, sizeof i8));
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 3, out).ok());
    EXPECT_EQ(0, std::memcmp(out, u16, sizeof u16));
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 4, out).ok());
    EXPECT_EQ(0, std::memcmp(out, i64, sizeof i64));
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 5, out).ok());
    EXPECT_EQ(0, std::memcmp(out, u64, sizeof u64));
  }
}

TEST(Attributes, LosslessFloat64PositionsAreBitExact) {
  const Field f = MakeField(11, 9, 5);
  EncoderOptions options;
  options.lossless = true;
  std::vector<std::vector<double>> frames = f.points;
  frames[2][5] = std::numeric_limits<double>::quiet_NaN();
  frames[3][6] = -std::numeric_limits<double>::infinity();
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, f.mesh, {}, options);
  ASSERT_TRUE(encoder.ok());
  for (size_t i = 0; i < frames.size(); ++i)
    ASSERT_TRUE(encoder.value()->PushFrame(frames[i].data(), double(i), FrameAttributes{}).ok());
  ASSERT_TRUE(encoder.value()->Finish().ok());
  auto d = Decoder::OpenBuffer(sink.bytes());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().point_type, PointType::kFloat64);
  EXPECT_EQ(d.value()->info().max_error, 0);
  for (uint32_t i = 0; i < frames.size(); ++i) {
    std::vector<double> xyz(frames[i].size());
    ASSERT_TRUE(d.value()->DecodeFrame(i, xyz.data()).ok());
    EXPECT_EQ(0, std::memcmp(xyz.data(), frames[i].data(), 8 * xyz.size())) << i;
  }
}

// Each tolerance holds value by value, absolute and relative.
TEST(Attributes, TolerancesHoldElementByElement) {
  const Field f = MakeField(31, 19, 6);
  for (const char* text : {"0.01", "rel:1e-3", "rel:1e-5"}) {
    std::vector<AttributeSpec> specs = FieldSpecs();
    double lo = 1e300, hi = -1e300;
    for (const auto& frame : f.temperature)
      for (float v : frame) lo = std::min(lo, double(v)), hi = std::max(hi, double(v));
    specs[0].tolerance = *ParseTolerance(text);
    specs[0].range = std::array<double, 2>{lo, hi};
    double slo = 1e300, shi = -1e300;
    for (const auto& frame : f.stress)
      for (double v : frame) slo = std::min(slo, v), shi = std::max(shi, v);
    specs[3].tolerance = *ParseTolerance(text);
    specs[3].range = std::array<double, 2>{slo, shi};
    const std::vector<uint8_t> bytes = EncodeField(f, specs, EncoderOptions());
    auto d = Decoder::OpenBuffer(bytes);
    ASSERT_TRUE(d.ok()) << d.status().message();
    const double bound0 = d.value()->attributes()[0].max_error, bound3 = d.value()->attributes()[3].max_error;
    const bool relative = std::string(text).rfind("rel:", 0) == 0;
    const double asked = relative ? std::stod(std::string(text).substr(4)) : std::stod(text);
    EXPECT_LE(bound0, relative ? asked * (hi - lo) * (1 + 1e-12) : asked) << text;
    for (uint32_t frame = 0; frame < f.points.size(); ++frame) {
      std::vector<float> temp(f.mesh.num_points);
      std::vector<double> stress(f.mesh.cells.num_cells());
      ASSERT_TRUE(d.value()->DecodeAttribute(frame, 0, temp.data()).ok());
      ASSERT_TRUE(d.value()->DecodeAttribute(frame, 3, stress.data()).ok());
      for (size_t i = 0; i < temp.size(); ++i)
        ASSERT_LE(std::fabs(double(temp[i]) - f.temperature[frame][i]), bound0) << text << " " << i;
      for (size_t i = 0; i < stress.size(); ++i)
        ASSERT_LE(std::fabs(stress[i] - f.stress[frame][i]), bound3) << text << " " << i;
    }
  }
}

// A float32 array whose tolerance is a few times the spacing of float32 at
// its magnitude (temperatures near 300 K, spaced 2^-15 apart there): the
// decoded value is rounded to float32, and that rounding must not push any
// value out of its tolerance, nor make the encoder refuse the array. At
// 13.9 spacings, a value midway between two codes was within the tolerance
// of neither once they were rounded (about one value in 40).
TEST(Attributes, TolerancesHoldNearTheTypesPrecision) {
  Field f = MakeField(31, 19, 6);
  std::mt19937 random(7);
  std::uniform_real_distribution<float> kelvin(299.0f, 303.0f);
  float lo = 1e30f, hi = -1e30f;
  for (auto& frame : f.temperature)
    for (float& v : frame) {
      v = kelvin(random);
      lo = std::min(lo, v), hi = std::max(hi, v);
    }
  const double tolerance = 13.9 * std::ldexp(1.0, -15);
  std::vector<AttributeSpec> specs = FieldSpecs();
  specs[0].tolerance = {Tolerance::Mode::kAbsolute, tolerance};
  specs[0].range = std::array<double, 2>{lo, hi};
  const std::vector<uint8_t> bytes = EncodeField(f, specs, EncoderOptions());
  ASSERT_FALSE(bytes.empty());
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok()) << d.status().message();
  const double bound = d.value()->attributes()[0].max_error;
  EXPECT_EQ(bound, tolerance);
  std::vector<float> decoded(f.mesh.num_points);
  for (uint32_t frame = 0; frame < f.points.size(); ++frame) {
    ASSERT_TRUE(d.value()->DecodeAttribute(frame, 0, decoded.data()).ok());
    for (size_t i = 0; i < decoded.size(); ++i)
      ASSERT_LE(std::fabs(double(decoded[i]) - f.temperature[frame][i]), bound) << frame << " " << i;
  }
}

TEST(Attributes, ConstantArraysCostNextToNothing) {
  Field f = MakeField(40, 40, 12);
  std::vector<AttributeSpec> specs = FieldSpecs();
  const std::vector<uint8_t> moving = EncodeField(f, specs, EncoderOptions(), 1);
  for (auto& frame : f.stress) frame = f.stress[0];
  for (auto& frame : f.temperature) frame = f.temperature[0];
  const std::vector<uint8_t> still = EncodeField(f, specs, EncoderOptions(), 1);
  auto d = Decoder::OpenBuffer(still);
  ASSERT_TRUE(d.ok());
  Result<std::vector<uint64_t>> bytes = d.value()->MeasureAttributeBytes();
  ASSERT_TRUE(bytes.ok());
  // Frame 0 pays; each later frame a couple of bytes.
  auto dm = Decoder::OpenBuffer(moving);
  Result<std::vector<uint64_t>> moving_bytes = dm.value()->MeasureAttributeBytes();
  EXPECT_LT(bytes.value()[0], moving_bytes.value()[0] / 5);
  EXPECT_LT(bytes.value()[3], moving_bytes.value()[3] / 5);
  EXPECT_LT(still.size(), moving.size());
}

TEST(Attributes, DisabledArraysAreNotDecodedAndCanComeBack) {
  const Field f = MakeField(15, 12, 6);
  const std::vector<uint8_t> bytes = EncodeField(f, FieldSpecs(), EncoderOptions());
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok());
  Decoder& decoder = *d.value();
  decoder.SetAttributeEnabled(1, false);
  std::vector<double> velocity(3 * f.mesh.num_points);
  std::vector<float> temp(f.mesh.num_points);
  EXPECT_FALSE(decoder.DecodeAttribute(2, 1, velocity.data()).ok());
  ASSERT_TRUE(decoder.DecodeAttribute(3, 0, temp.data()).ok());
  decoder.SetAttributeEnabled(1, true);
  ASSERT_TRUE(decoder.DecodeAttribute(3, 1, velocity.data()).ok());
  EXPECT_EQ(0, std::memcmp(velocity.data(), f.velocity[3].data(), 8 * velocity.size()));
  ASSERT_TRUE(decoder.DecodeAttribute(4, 0, temp.data()).ok());
  EXPECT_EQ(0, std::memcmp(temp.data(), f.temperature[4].data(), 4 * temp.size()));
}

TEST(Attributes, BadInputsAreRefusedWithAMessage) {
  const Field f = MakeField(6, 5, 2);
  MemorySink sink;
  std::vector<AttributeSpec> specs = FieldSpecs();
  specs.push_back(specs[0]);
  auto twice = Encoder::Open(&sink, f.mesh, specs, EncoderOptions());
  ASSERT_FALSE(twice.ok());
  EXPECT_NE(twice.status().message().find("temperature"), std::string::npos);
  specs = FieldSpecs();
  specs[0].tolerance = {Tolerance::Mode::kRelative, 1e-3};
  auto no_range = Encoder::Open(&sink, f.mesh, specs, EncoderOptions());
  ASSERT_FALSE(no_range.ok());
  EXPECT_NE(no_range.status().message().find("range"), std::string::npos);
  auto encoder = Encoder::Open(&sink, f.mesh, FieldSpecs(), EncoderOptions());
  ASSERT_TRUE(encoder.ok());
  FrameAttributes a = AttributesOf(f, 0);
  a.values[2].tuples -= 1;
  Status s = encoder.value()->PushFrame(f.points[0].data(), 0, a);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.message().find("material"), std::string::npos) << s.message();
  PolyMesh bad = f.mesh;
  bad.cells.polys.connectivity[3] = 999;
  auto refused = Encoder::Open(&sink, bad, {}, EncoderOptions());
  ASSERT_FALSE(refused.ok());
  EXPECT_NE(refused.status().message().find("999"), std::string::npos);
  EXPECT_FALSE(ParseTolerance("rel:").has_value());
  EXPECT_FALSE(ParseTolerance("abc").has_value());
  EXPECT_FALSE(ParseTolerance("-1").has_value());
}

// ATTR's components are a bare claim until frame 0 shows the bytes to code
// every value: raising one to 4096 is refused at open, not sized.
TEST(Attributes, ComponentsClaimedBeyondFrameZerosBytesAreRefused) {
  const Field f = MakeField(6, 5, 2);
  EncoderOptions options;
  const std::vector<uint8_t> file = EncodeField(f, FieldSpecs(), options);
  std::optional<fuzz::ChunkFile> chunks = fuzz::SplitChunks(file.data(), file.size());
  ASSERT_TRUE(chunks);
  bool raised = false;
  for (fuzz::Chunk& c : chunks->chunks) {
    if (c.tag != format::kTagAttributes) continue;
    // The first attribute: count, name length, name, association, type, then
    // its components (1, one byte) become 4096 (two).
    const size_t at = 2 + c.payload[1] + 2;
    ASSERT_EQ(c.payload[at], 1);
    c.payload[at] = 0x80;
    c.payload.insert(c.payload.begin() + at + 1, 0x20);
    raised = true;
  }
  ASSERT_TRUE(raised);
  const std::vector<uint8_t> claiming = fuzz::JoinChunks(*chunks);
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(claiming);
  ASSERT_FALSE(d.ok());
  EXPECT_NE(d.status().message().find("array 'temperature': more values than frame 0 can hold"), std::string::npos)
      << d.status().message();
}

TEST(Attributes, OrderPreservingMapIsABijection) {
  std::mt19937 rng(7);
  for (int i = 0; i < 100000; ++i) {
    const uint32_t a = rng(), b = rng();
    EXPECT_EQ(Float32BitsFromOrdered(OrderedFromFloat32Bits(a)), a);
    float fa, fb;
    std::memcpy(&fa, &a, 4);
    std::memcpy(&fb, &b, 4);
    if (!std::isnan(fa) && !std::isnan(fb) && fa < fb) {
      ASSERT_LT(OrderedFromFloat32Bits(a), OrderedFromFloat32Bits(b));
    }
    const uint64_t w = uint64_t(a) << 32 | b;
    EXPECT_EQ(Float64BitsFromOrdered(OrderedFromFloat64Bits(w)), w);
  }
}

TEST(Attributes, StripsAndSmallPolygonsComeBack) {
  PolyMesh mesh;
  mesh.num_points = 8;
  mesh.cells.polys.connectivity = {0, 1, 2, 3, 4, 5, 6, 1, 2};
  mesh.cells.polys.offsets = {0, 5, 7, 9};  // a pentagon, then two 2-point "polygons"
  mesh.cells.strips.connectivity = {2, 3, 6, 7, 5};
  mesh.cells.strips.offsets = {0, 5};
  std::vector<double> xyz(24);
  for (int i = 0; i < 24; ++i) xyz[i] = std::sin(i);
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, {}, EncoderOptions());
  ASSERT_TRUE(encoder.ok());
  ASSERT_TRUE(encoder.value()->PushFrame(xyz.data(), 0, FrameAttributes{}).ok());
  ASSERT_TRUE(encoder.value()->Finish().ok());
  auto d = Decoder::OpenBuffer(sink.bytes());
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_TRUE(SameCells(d.value()->cells().polys, mesh.cells.polys));
  EXPECT_TRUE(SameCells(d.value()->cells().strips, mesh.cells.strips));
}

}  // namespace
}  // namespace dynapack

namespace dynapack {
namespace {

// Format 2.0's VTK writer kept its cells in a CELL chunk and its arrays in
// each frame's application bytes (FORMAT.md, Compatibility). Such a file,
// made here byte by byte as that writer made it, reads through the Core API:
// cells restored, arrays as loose arrays, "same as frame 0" resolved.
std::vector<uint8_t> LegacyCellChunk() {
  // One quad (fanned into two triangles), no small polygons, one vertex
  // cell, no lines, no strips; ids as plain varints.
  return {1, /*runs*/ 1, 4, 1, /*small*/ 0, /*verts*/ 1, 1, 3, /*lines*/ 0, /*strips*/ 0};
}

std::vector<uint8_t> LegacyArrays(float temperature, bool same_ids) {
  std::vector<uint8_t> out = {1, 2};  // version, two arrays
  // Point array "T": association 0, inline, role 0 (scalars) + 1, VTK_FLOAT (10), 1 component, 4 tuples.
  out.insert(out.end(), {0, 0, 1, 'T', 1, 10, 1, 4});
  for (int i = 0; i < 4; ++i) {
    const float v = temperature + float(i);
    uint8_t b[4];
    std::memcpy(b, &v, 4);
    out.insert(out.end(), b, b + 4);
  }
  // Cell array "id": association 1, VTK_ID_TYPE (12), 1 component, 2 tuples (quad + vertex).
  out.insert(out.end(), {1, uint8_t(same_ids ? 1 : 0), 2, 'i', 'd', 0, 12, 1, 2});
  if (!same_ids)
    for (int64_t id : {int64_t(7), int64_t(-9)}) {
      uint8_t b[8];
      std::memcpy(b, &id, 8);
      out.insert(out.end(), b, b + 8);
    }
  return out;
}

TEST(Attributes, Version20VtkFilesStillRead) {
  Mesh mesh;
  mesh.num_vertices = 4;
  mesh.triangles = {0, 1, 2, 0, 2, 3};
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, EncoderOptions());
  ASSERT_TRUE(encoder.ok());
  ASSERT_TRUE(encoder.value()->AddChunk(ChunkTag("CELX"), LegacyCellChunk()).ok());
  const double xyz[12] = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  ASSERT_TRUE(encoder.value()->PushFrame(xyz, 0, LegacyArrays(20, false)).ok());
  ASSERT_TRUE(encoder.value()->PushFrame(xyz, 1, LegacyArrays(30, true)).ok());
  ASSERT_TRUE(encoder.value()->Finish().ok());
  // The tag as 2.0 wrote it, its CRC recomputed.
  std::vector<uint8_t> bytes = sink.TakeBytes();
  const uint32_t from = ChunkTag("CELX"), to = ChunkTag("CELL");
  for (size_t at = 16; at + 8 <= bytes.size();) {
    uint32_t tag, size;
    std::memcpy(&tag, &bytes[at], 4);
    std::memcpy(&size, &bytes[at + 4], 4);
    if (tag == from) {
      std::memcpy(&bytes[at], &to, 4);
      const uint32_t crc = Crc32(&bytes[at], 8 + size_t(size));
      std::memcpy(&bytes[at + 8 + size], &crc, 4);
      break;
    }
    at += 12 + size_t(size);
  }
  auto d = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(d.ok()) << d.status().message();
  const Cells& cells = d.value()->cells();
  EXPECT_EQ(cells.polys.connectivity, (std::vector<uint32_t>{0, 1, 2, 3}));
  EXPECT_EQ(cells.verts.connectivity, (std::vector<uint32_t>{3}));
  for (uint32_t frame : {1u, 0u}) {
    Result<std::vector<LooseArray>> arrays = d.value()->DecodeLooseArrays(frame);
    ASSERT_TRUE(arrays.ok()) << arrays.status().message();
    ASSERT_EQ(arrays.value().size(), 2u);
    const LooseArray& t = arrays.value()[0];
    EXPECT_EQ(t.name, "T");
    EXPECT_EQ(t.type, ValueType::kFloat32);
    EXPECT_EQ(t.role, 0);
    EXPECT_EQ(t.app_type, 10u);
    float first;
    std::memcpy(&first, t.values.data(), 4);
    EXPECT_EQ(first, frame == 0 ? 20.0f : 30.0f);
    const LooseArray& id = arrays.value()[1];
    EXPECT_EQ(id.association, Association::kCell);
    EXPECT_EQ(id.type, ValueType::kInt64);
    int64_t second;
    std::memcpy(&second, id.values.data() + 8, 8);
    EXPECT_EQ(second, -9);  // frame 1 refers to frame 0's
  }
}

}  // namespace
}  // namespace dynapack

#include "test_meshes.h"

namespace dynapack {
namespace {

// Predictor auto codes the same quantized integers as the fixed predictors,
// in any seek order, with keyframes and a reference window.
TEST(Attributes, AutoPredictorGivesTheQuantizedFramesBack) {
  const testing::TestMesh m = testing::ManyComponents();
  std::vector<std::vector<double>> frames = testing::Wobble(m.positions, 10, 5);
  for (int f = 6; f < 10; ++f) frames[f] = frames[f - 6];  // a loop, for the window
  auto encode = [&](Predictor p) {
    EncoderOptions options;
    options.predictor = p;
    options.bits = 11;
    options.keyframe_interval = 4;
    options.reference_window = 6;
    MemorySink sink;
    auto encoder = Encoder::Open(&sink, m.mesh, options);
    EXPECT_TRUE(encoder.ok());
    for (size_t f = 0; f < frames.size(); ++f) EXPECT_TRUE(encoder.value()->PushFrame(frames[f].data(), double(f)).ok());
    EXPECT_TRUE(encoder.value()->Finish().ok());
    return sink.TakeBytes();
  };
  auto fixed = Decoder::OpenBuffer(encode(Predictor::kElp));
  auto chosen = Decoder::OpenBuffer(encode(Predictor::kAuto));
  ASSERT_TRUE(fixed.ok() && chosen.ok()) << chosen.status().message();
  EXPECT_EQ(chosen.value()->info().predictor, Predictor::kAuto);
  EXPECT_EQ(chosen.value()->triangles(), m.mesh.triangles);
  std::vector<int32_t> a(3 * m.mesh.num_vertices), b(a.size());
  std::vector<double> xyz(a.size());
  for (uint32_t f : {9u, 0u, 5u, 3u, 8u, 1u, 2u, 7u, 6u, 4u}) {
    ASSERT_TRUE(fixed.value()->DecodeFrameQuantized(f, a.data()).ok());
    ASSERT_TRUE(chosen.value()->DecodeFrameQuantized(f, b.data()).ok());
    EXPECT_EQ(a, b) << "frame " << f;
    ASSERT_TRUE(chosen.value()->DecodeFrame(f, xyz.data()).ok());
    for (size_t i = 0; i < xyz.size(); ++i)
      ASSERT_LE(std::fabs(xyz[i] - frames[f][i]), chosen.value()->info().max_error * (1 + 1e-12)) << f;
  }
}

}  // namespace
}  // namespace dynapack

#include <fstream>
#include <iterator>

namespace dynapack {
namespace {

// Every frame, attribute and loose array of a file; an error is fine.
Status DecodeEverything(const std::vector<uint8_t>& bytes) {
  auto d = Decoder::OpenBuffer(bytes);
  if (!d.ok()) return d.status();
  Decoder& decoder = *d.value();
  const FileInfo& info = decoder.info();
  std::vector<double> xyz(3ull * info.num_vertices);
  Status last;
  for (uint32_t f = 0; f < info.num_frames; ++f) {
    Status s = decoder.DecodeFrame(f, xyz.data());
    if (!s.ok()) last = s;
    for (size_t i = 0; i < decoder.attributes().size(); ++i) {
      const AttributeSpec& spec = decoder.attributes()[i].spec;
      const uint64_t tuples = info.TuplesOf(spec.association);
      std::vector<uint8_t> values(size_t(tuples) * spec.components * ValueTypeSize(spec.type));
      if (!(s = decoder.DecodeAttribute(f, i, values.data())).ok()) last = s;
    }
    if (!decoder.DecodeLooseArrays(f).ok()) last = Status(StatusCode::kCorruptData, "loose");
  }
  if (!decoder.MeasureAttributeBytes().ok()) last = Status(StatusCode::kCorruptData, "measure");
  return last;
}

// Damage behind recomputed CRCs in every chunk of the 2.1 golden files
// (cells, attribute table, attribute sections, lossless positions): an
// error or some values, never a crash or a read out of bounds (the
// sanitizer builds watch).
TEST(Attributes, DamageBehindValidCrcsIsAnErrorNotACrash) {
  for (const char* name : {"golden-fields.dpk", "golden-fields-lossless.dpk"}) {
    std::ifstream in(std::string(DYNAPACK_SOURCE_DIR) + "/Testing/Data/" + name, std::ios::binary);
    const std::vector<uint8_t> full((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    ASSERT_FALSE(full.empty()) << name;
    ASSERT_TRUE(DecodeEverything(full).ok()) << name;
    int tries = 0;
    const int errors = testing::CountDamageBehindCrcs(
        full, 40, 23, [](const std::vector<uint8_t>& bad) { return DecodeEverything(bad).ok(); }, &tries);
    EXPECT_GT(errors, tries / 4) << name;
  }
}

// Quantized three-component values come back as Dequantized gives each, in
// float32 and float64 and in any element order, on the fast path (codes
// below 2^51) and when a code lies beyond it, which maps the frame again.
TEST(ValueMapping, QuantizedVectorsComeBackAsEachValueAlone) {
  std::mt19937_64 random(9);
  const size_t n = 777;
  std::vector<uint32_t> order(n);
  for (uint32_t i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), random);
  const int64_t edge = int64_t(1) << 51;
  for (ValueType type : {ValueType::kFloat64, ValueType::kFloat32})
    for (int64_t far : {edge - 1, -edge, -edge - 1, edge + 3, int64_t(1) << 61}) {
      ValueMapping mapping;
      mapping.type = type;
      mapping.step = 0.37e-3;
      std::vector<int64_t> codes(3 * n);
      for (size_t j = 0; j < codes.size(); ++j)
        codes[j] = j % 5 == 0 ? int64_t(random() % 20001) - 10000 : int64_t(random() % uint64_t(edge)) - edge / 2;
      codes[3 * 500 + (far % 2 == 0 ? 0 : 1)] = far;  // an x or a y
      std::vector<uint8_t> out(3 * n * (type == ValueType::kFloat32 ? 4 : 8));
      mapping.FromCodes(codes.data(), order, 3, out.data());
      for (size_t i = 0; i < n; ++i)
        for (int k = 0; k < 3; ++k) {
          const int64_t q = codes[3 * i + k];
          const size_t at = 3 * size_t(order[i]) + k;
          if (type == ValueType::kFloat32) {
            float v;
            std::memcpy(&v, out.data() + 4 * at, 4);
            ASSERT_EQ(double(v), mapping.Dequantized(q)) << "element " << i << " code " << q;
          } else {
            double v;
            std::memcpy(&v, out.data() + 8 * at, 8);
            ASSERT_EQ(v, mapping.Dequantized(q)) << "element " << i << " code " << q;
          }
        }
    }
}

}  // namespace
}  // namespace dynapack
