// Pins the exact bytes of the format: a change to any stage (quantizer,
// traversal, predictors, entropy coder, container) shows up here. Run with
// DYNAPACK_REGENERATE_GOLDEN=1 to rewrite the files on purpose, and say why
// in the commit; files of released versions must keep decoding.
#include <gtest/gtest.h>

#include <cstdlib>
#include <cmath>
#include <fstream>
#include <iterator>

#include "codec_helpers.h"
#include "format.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

std::string GoldenPath(const std::string& name) {
  return std::string(DYNAPACK_SOURCE_DIR) + "/Testing/Data/" + name;
}

// Byte for byte: not by a CRC of the whole file, which every chunk's own
// CRC32 makes blind to the chunks' contents (a message followed by its
// CRC leaves the register in a state that does not depend on the message,
// so two files with chunks of the same lengths have the same CRC).
bool SameBytes(const std::vector<uint8_t>& a, const std::vector<uint8_t>& b) { return a == b; }

std::vector<uint8_t> ReadFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::vector<uint8_t>(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

struct GoldenCase {
  const char* file;
  Predictor predictor;
  uint32_t keyframe_interval;
  uint32_t reference_window = 1;  // above 1: a looped clip, coded from its last cycle
};

class Golden : public ::testing::TestWithParam<GoldenCase> {};

// The case's animation, encoded by the encoder of today.
std::vector<uint8_t> EncodeCase(const GoldenCase& c, const testing::TestMesh& m) {
  EncoderOptions options;
  options.predictor = c.predictor;
  options.bits = 12;
  options.keyframe_interval = c.keyframe_interval;
  options.reference_window = c.reference_window;
  std::vector<std::vector<double>> frames = testing::Wobble(m.positions, 8, 21);
  if (c.reference_window > 1) {
    // Frames 4..7 replay 0..3 with one vertex elsewhere: near repeats.
    for (int f = 4; f < 8; ++f) frames[f] = frames[f - 4];
    for (int f = 4; f < 8; ++f) frames[f][0] += 0.05;
  }
  return testing::EncodeFrames(m.mesh, frames, options);
}

// The stored file decodes to the integers of today's encoding.
void ExpectSameFrames(const std::vector<uint8_t>& stored, const std::vector<uint8_t>& fresh_bytes,
                      const testing::TestMesh& m) {
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(stored);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->triangles(), m.mesh.triangles);
  Result<std::unique_ptr<Decoder>> fresh = Decoder::OpenBuffer(fresh_bytes);
  ASSERT_TRUE(fresh.ok());
  std::vector<int32_t> a(3 * m.mesh.num_vertices), b(a.size());
  for (uint32_t f = 0; f < 8; ++f) {
    ASSERT_TRUE(d.value()->DecodeFrameQuantized(f, a.data()).ok());
    ASSERT_TRUE(fresh.value()->DecodeFrameQuantized(f, b.data()).ok());
    EXPECT_EQ(a, b) << "frame " << f;
  }
}

TEST_P(Golden, BytesAreUnchanged) {
  const testing::TestMesh m = testing::ManyComponents();
  const std::vector<uint8_t> bytes = EncodeCase(GetParam(), m);
  const std::string path = GoldenPath(GetParam().file);
  if (std::getenv("DYNAPACK_REGENERATE_GOLDEN")) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                std::streamsize(bytes.size()));
  }
  const std::vector<uint8_t> golden = ReadFile(path);
  ASSERT_FALSE(golden.empty()) << "missing " << path;
  EXPECT_EQ(bytes.size(), golden.size());
  EXPECT_TRUE(SameBytes(bytes, golden)) << "the encoder's output changed; if on purpose, regenerate (see the file's comment)";
  ExpectSameFrames(golden, bytes, m);
}

// Format 2.1's additions pinned: quads, a line, point and cell attributes
// (lossless float32, quantized float64 vectors, int32), a string array,
// lossless positions in a second file.
std::vector<uint8_t> EncodeFields(bool lossless, uint32_t pieces = 1) {
  constexpr int nx = 9, ny = 7, frames = 6;
  PolyMesh mesh = testing::QuadGrid(nx, ny);
  mesh.cells.lines = {{0, 3}, {0, 1, 2}};
  const uint64_t cells = mesh.cells.num_cells();
  const std::vector<AttributeSpec> specs = testing::HeatFlowZoneSpecs(2);
  EncoderOptions options;
  options.lossless = lossless;
  options.keyframe_interval = 4;
  options.pieces = pieces;
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, mesh, specs, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (int f = 0; f < frames; ++f) {
    std::vector<float> xyz(3 * mesh.num_points), heat(mesh.num_points);
    std::vector<double> flow(3 * mesh.num_points);
    std::vector<int32_t> zone(cells);
    for (uint32_t p = 0; p < mesh.num_points; ++p) {
      const float x = float(p % nx), y = float(p / nx);
      xyz[3 * p] = x, xyz[3 * p + 1] = y, xyz[3 * p + 2] = 0.1f * std::sin(x + 0.3f * f);
      heat[p] = 300 + std::cos(0.5f * x - 0.2f * f) * y;
      for (int k = 0; k < 3; ++k) flow[3 * p + k] = std::sin(0.1 * (p + k) + 0.05 * f);
    }
    for (uint64_t c = 0; c < cells; ++c) zone[c] = int32_t(c % 5);
    FrameAttributes a;
    a.values = {{heat.data(), mesh.num_points}, {flow.data(), mesh.num_points}, {zone.data(), cells}};
    LooseArray title;
    title.name = "Title";
    title.type = ValueType::kString;
    title.tuples = 1;
    title.strings = {"golden"};
    a.loose = {title};
    EXPECT_TRUE(encoder.value()->PushFrame(xyz.data(), 0.1 * f, a).ok());
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

TEST(Golden, FieldsBytesAreUnchanged) {
  for (bool lossless : {false, true}) {
    const std::vector<uint8_t> bytes = EncodeFields(lossless);
    const std::string path = GoldenPath(lossless ? "golden-fields-lossless.dpk" : "golden-fields.dpk");
    if (std::getenv("DYNAPACK_REGENERATE_GOLDEN"))
      std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                  std::streamsize(bytes.size()));
    const std::vector<uint8_t> golden = ReadFile(path);
    ASSERT_FALSE(golden.empty()) << "missing " << path;
    EXPECT_TRUE(SameBytes(bytes, golden)) << path << ": the encoder's output changed; if on purpose, regenerate";
    auto d = Decoder::OpenBuffer(golden);
    ASSERT_TRUE(d.ok()) << d.status().message();
    EXPECT_EQ(d.value()->attributes().size(), 3u);
    EXPECT_EQ(d.value()->cells().lines.num_cells(), 1u);
    std::vector<double> flow(3 * 63);
    EXPECT_TRUE(d.value()->DecodeAttribute(5, 1, flow.data()).ok());
    EXPECT_NEAR(flow[4], std::sin(0.1 * (1 + 1) + 0.05 * 5), 1e-3);  // point 1, component 1
  }
}

// A file of pieces (2.2): its bytes, and the one-piece file's values.
TEST(Golden, PiecesBytesAreUnchanged) {
  const std::vector<uint8_t> bytes = EncodeFields(false, 3);
  const std::string path = GoldenPath("golden-fields-pieces.dpk");
  if (std::getenv("DYNAPACK_REGENERATE_GOLDEN"))
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                std::streamsize(bytes.size()));
  const std::vector<uint8_t> golden = ReadFile(path);
  ASSERT_FALSE(golden.empty()) << "missing " << path;
  EXPECT_TRUE(SameBytes(bytes, golden)) << path << ": the encoder's output changed; if on purpose, regenerate";
  auto pieces = Decoder::OpenBuffer(golden);
  auto whole = Decoder::OpenBuffer(ReadFile(GoldenPath("golden-fields.dpk")));
  ASSERT_TRUE(pieces.ok() && whole.ok()) << pieces.status().message();
  EXPECT_EQ(pieces.value()->info().num_pieces, 3u);
  EXPECT_EQ(pieces.value()->info().version_minor, format::kVersionMinor);  // coded attributes: compact frames
  for (uint32_t f : {0u, 5u, 2u}) {
    std::vector<float> a(3 * 63), b(3 * 63);
    ASSERT_TRUE(pieces.value()->DecodeFrame(f, a.data()).ok());
    ASSERT_TRUE(whole.value()->DecodeFrame(f, b.data()).ok());
    EXPECT_EQ(a, b);
    std::vector<double> flow_a(3 * 63), flow_b(3 * 63);
    ASSERT_TRUE(pieces.value()->DecodeAttribute(f, 1, flow_a.data()).ok());
    ASSERT_TRUE(whole.value()->DecodeAttribute(f, 1, flow_b.data()).ok());
    EXPECT_EQ(flow_a, flow_b);
  }
}

// Files that version 1.0 wrote (before the 1.1 features) still decode.
class Version10 : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Version10, FilesStillDecode) {
  const std::vector<uint8_t> old = ReadFile(GoldenPath(std::string("v1.0/") + GetParam().file));
  ASSERT_FALSE(old.empty()) << "missing v1.0/" << GetParam().file;
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(old);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_major, 1);
  const testing::TestMesh m = testing::ManyComponents();
  ExpectSameFrames(old, EncodeCase(GetParam(), m), m);
}

// Files that version 2.0 wrote (before attributes, cells and lossless
// positions) decode to the integers today's encoder gives the same frames.
class Version20 : public ::testing::TestWithParam<GoldenCase> {};

// A golden file of format 2.`minor` (in folder v2.`minor`) decodes to what
// today's encoder gives the same frames.
void ExpectOldFileDecodes(const GoldenCase& c, int minor) {
  const testing::TestMesh m = testing::ManyComponents();
  const std::string folder = "v2." + std::to_string(minor) + "/";
  const std::vector<uint8_t> old = ReadFile(GoldenPath(folder + c.file));
  ASSERT_FALSE(old.empty()) << "missing " << folder << c.file;
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(old);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_major, 2);
  EXPECT_EQ(d.value()->info().version_minor, minor);
  ExpectSameFrames(old, EncodeCase(c, m), m);
}

TEST_P(Version20, FilesStillDecode) { ExpectOldFileDecodes(GetParam(), 0); }

// Files that versions 2.1 and 2.2 wrote (before CONN's number runs)
// decode to what today's files of the same frames do.
class Version21 : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Version21, FilesStillDecode) { ExpectOldFileDecodes(GetParam(), 1); }

// Every frame's positions and arrays of two files, equal.
void ExpectSameFields(const std::vector<uint8_t>& a_bytes, const std::vector<uint8_t>& b_bytes) {
  auto a = Decoder::OpenBuffer(a_bytes), b = Decoder::OpenBuffer(b_bytes);
  ASSERT_TRUE(a.ok() && b.ok());
  ASSERT_EQ(a.value()->info().num_frames, b.value()->info().num_frames);
  ASSERT_EQ(a.value()->attributes().size(), b.value()->attributes().size());
  const size_t n = a.value()->info().num_vertices;
  EXPECT_EQ(a.value()->triangles(), b.value()->triangles());
  for (uint32_t f = 0; f < a.value()->info().num_frames; ++f) {
    std::vector<double> pa(3 * n), pb(3 * n);
    ASSERT_TRUE(a.value()->DecodeFrame(f, pa.data()).ok() && b.value()->DecodeFrame(f, pb.data()).ok());
    EXPECT_EQ(pa, pb) << "frame " << f;
    for (size_t i = 0; i < a.value()->attributes().size(); ++i) {
      const AttributeSpec& spec = a.value()->attributes()[i].spec;
      const size_t tuples = size_t(a.value()->info().TuplesOf(spec.association));
      std::vector<uint8_t> va(tuples * spec.components * ValueTypeSize(spec.type)), vb(va.size());
      ASSERT_TRUE(a.value()->DecodeAttribute(f, i, va.data()).ok() && b.value()->DecodeAttribute(f, i, vb.data()).ok());
      EXPECT_EQ(va, vb) << "frame " << f << ", array " << i;
    }
  }
}

TEST(Version21, FieldsAndPiecesStillDecode) {
  for (const char* name : {"golden-fields.dpk", "golden-fields-lossless.dpk"}) {
    SCOPED_TRACE(name);
    ExpectSameFields(ReadFile(GoldenPath(std::string("v2.1/") + name)), ReadFile(GoldenPath(name)));
  }
  const std::vector<uint8_t> pieces = ReadFile(GoldenPath("v2.2/golden-fields-pieces.dpk"));
  auto d = Decoder::OpenBuffer(pieces);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_minor, 2);
  EXPECT_EQ(d.value()->info().num_pieces, 3u);
  ExpectSameFields(pieces, ReadFile(GoldenPath("golden-fields-pieces.dpk")));
}

// Files that version 2.3 wrote (before CONN's order contexts) decode to
// what today's files of the same frames do.
class Version23 : public ::testing::TestWithParam<GoldenCase> {};

TEST_P(Version23, FilesStillDecode) { ExpectOldFileDecodes(GetParam(), 3); }

// The field, lossless and pieces golden files of format 2.`minor` (folder
// v2.`minor`) decode to what today's files of the same frames do.
void ExpectOldFieldsDecode(int minor, std::vector<std::string> names = {"golden-fields.dpk",
                                                                        "golden-fields-lossless.dpk",
                                                                        "golden-fields-pieces.dpk"}) {
  const std::string folder = "v2." + std::to_string(minor) + "/";
  for (const std::string& name : names) {
    SCOPED_TRACE(folder + name);
    const std::vector<uint8_t> old = ReadFile(GoldenPath(folder + name));
    auto d = Decoder::OpenBuffer(old);
    ASSERT_TRUE(d.ok()) << d.status().message();
    EXPECT_EQ(d.value()->info().version_minor, minor);
    ExpectSameFields(old, ReadFile(GoldenPath(name)));
  }
}

TEST(Version23, FieldsAndPiecesStillDecode) { ExpectOldFieldsDecode(3); }

// The golden files of fields from 2.8 on: those of 2.1's fields, and the
// velocity rule's.
const std::vector<std::string> kFieldsAndVelocity = {"golden-fields.dpk", "golden-fields-lossless.dpk",
                                                     "golden-fields-pieces.dpk", "golden-fields-velocity.dpk",
                                                     "golden-fields-velocity-lossless.dpk"};

// Files of fields that version 2.4 wrote (before the neighbour length
// contexts); its files of positions alone are today's.
TEST(Version24, FieldsAndPiecesStillDecode) { ExpectOldFieldsDecode(4); }

// Files of fields that version 2.5 wrote (before the attributes' Replica
// rule); its files of positions alone are today's.
TEST(Version25, FieldsAndPiecesStillDecode) { ExpectOldFieldsDecode(5); }

// Files of fields that version 2.6 wrote (before the attributes' rate caps
// and component contexts); its files of positions alone are today's.
TEST(Version26, FieldsAndPiecesStillDecode) { ExpectOldFieldsDecode(6); }

// Files of fields that version 2.7 wrote (before the velocity rule); its
// files without a pair of three-component point attributes are today's.
TEST(Version27, FieldsAndPiecesStillDecode) { ExpectOldFieldsDecode(7); }

// Files of fields that version 2.8 wrote (before the still blocks); its
// files that code no attribute are today's.
TEST(Version28, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(8, kFieldsAndVelocity);
}

// Files of fields that version 2.9 wrote (before compact frames); its
// files that code no attribute are today's.
TEST(Version29, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(9, kFieldsAndVelocity);
}

// Files of fields that version 2.10 wrote (before the trend rule); its
// files that code no attribute are today's.
TEST(Version210, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(10, kFieldsAndVelocity);
}

// Files of fields that version 2.11 wrote (before value tables); its
// files that code no attribute are today's.
TEST(Version211, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(11, kFieldsAndVelocity);
}

// Files of fields that version 2.12 wrote (before lean frames); its files
// that code no attribute are today's.
TEST(Version212, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(12, kFieldsAndVelocity);
}

// Files of fields that version 2.13 wrote (before the kinematic rule); its
// files that code no velocity pair are today's.
TEST(Version213, FieldsPiecesAndVelocityStillDecode) {
  ExpectOldFieldsDecode(13, kFieldsAndVelocity);
}

std::string CaseName(const ::testing::TestParamInfo<GoldenCase>& info) {
  std::string name = info.param.file;
  name = name.substr(7, name.size() - 11);  // golden-X.dpk -> X
  for (char& ch : name)
    if (ch == '-') ch = '_';
  return name;
}

// The cases version 1.0 had, whose files are kept in Testing/Data/v1.0.
const GoldenCase kVersion10Cases[] = {{"golden-elp.dpk", Predictor::kElp, 0},
                                      {"golden-replica-k4.dpk", Predictor::kReplica, 4},
                                      {"golden-space.dpk", Predictor::kSpace, 0},
                                      {"golden-time.dpk", Predictor::kTime, 3}};

INSTANTIATE_TEST_SUITE_P(Format, Golden,
                         ::testing::Values(kVersion10Cases[0], kVersion10Cases[1], kVersion10Cases[2],
                                           kVersion10Cases[3],
                                           GoldenCase{"golden-elp-w4.dpk", Predictor::kElp, 0, 4}),
                         CaseName);
INSTANTIATE_TEST_SUITE_P(Format, Version10, ::testing::ValuesIn(kVersion10Cases), CaseName);
INSTANTIATE_TEST_SUITE_P(Format, Version21,
                         ::testing::Values(kVersion10Cases[0], kVersion10Cases[1], kVersion10Cases[2],
                                           kVersion10Cases[3],
                                           GoldenCase{"golden-elp-w4.dpk", Predictor::kElp, 0, 4}),
                         CaseName);
INSTANTIATE_TEST_SUITE_P(Format, Version23,
                         ::testing::Values(kVersion10Cases[0], kVersion10Cases[1], kVersion10Cases[2],
                                           kVersion10Cases[3],
                                           GoldenCase{"golden-elp-w4.dpk", Predictor::kElp, 0, 4}),
                         CaseName);
INSTANTIATE_TEST_SUITE_P(Format, Version20,
                         ::testing::Values(kVersion10Cases[0], kVersion10Cases[1], kVersion10Cases[2],
                                           kVersion10Cases[3],
                                           GoldenCase{"golden-elp-w4.dpk", Predictor::kElp, 0, 4}),
                         CaseName);

}  // namespace
}  // namespace dynapack
