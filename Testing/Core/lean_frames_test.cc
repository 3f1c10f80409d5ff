// Format 2.13's lean frames (kFeatureLeanFrames): the attributes of a frame
// that are coded on one stream each share one stream, and an entry's
// storage, predictor and rate cap take one byte. The frames' sections as
// written, arrays given out or not (members of a shared stream are decoded
// together), and the bytes MeasureAttributeBytes gives each array.
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>

#include "array_chunks.h"
#include "chunk_file.h"
#include "codec_helpers.h"
#include "container.h"
#include "format.h"

namespace dynapack {
namespace {

using fuzz::Chunk;
using fuzz::ChunkFile;
using fuzz::SplitChunks;

constexpr int kNx = 12, kNy = 10, kFrames = 8;
constexpr uint32_t kPoints = kNx * kNy;

PolyMesh Quads() { return testing::QuadGrid(kNx, kNy); }
constexpr uint32_t kCells = (kNx - 1) * (kNy - 1);

struct Frame {
  std::vector<float> xyz, heat;
  std::vector<double> flow;
  std::vector<int32_t> zone;
};

// A waving sheet: its heat (lossless float32), flow (float64 vectors within
// 1e-3) and zones (int32 cells, still from frame 0 on).
Frame MakeFrame(int f) {
  Frame out;
  for (uint32_t p = 0; p < kPoints; ++p) {
    const float x = float(p % kNx), y = float(p / kNx);
    out.xyz.insert(out.xyz.end(), {x, y, 0.2f * std::sin(0.5f * x + 0.3f * float(f))});
    out.heat.push_back(300 + std::cos(0.4f * x - 0.2f * float(f)) * y);
    for (int k = 0; k < 3; ++k) out.flow.push_back(std::sin(0.1 * (p + k) + 0.07 * f));
  }
  for (uint32_t c = 0; c < kCells; ++c) out.zone.push_back(int32_t(c % 3));
  return out;
}

// loop: the last frame repeats frame 0 (a copy frame, whose source a
// decoder going on from the frame before no longer holds).
std::vector<uint8_t> Encode(Predictor predictor, bool loop = false) {
  const std::vector<AttributeSpec> specs = testing::HeatFlowZoneSpecs(1);
  EncoderOptions options;
  options.predictor = predictor;
  MemorySink sink;
  auto encoder = Encoder::Open(&sink, Quads(), specs, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (int f = 0; f < kFrames; ++f) {
    const Frame fr = MakeFrame(loop && f == kFrames - 1 ? 0 : f);
    FrameAttributes a;
    a.values = {{fr.heat.data(), kPoints}, {fr.flow.data(), kPoints}, {fr.zone.data(), kCells}};
    EXPECT_TRUE(encoder.value()->PushFrame(fr.xyz.data(), 0.1 * f, a).ok());
  }
  EXPECT_TRUE(encoder.value()->Finish().ok());
  return sink.TakeBytes();
}

// Each frame's attribute section, parsed.
std::vector<AttributeSection> Sections(const std::vector<uint8_t>& file, std::vector<uint64_t>* sizes,
                                       std::vector<std::vector<uint8_t>>* keep) {
  const std::optional<ChunkFile> chunks = SplitChunks(file.data(), file.size());
  EXPECT_TRUE(chunks.has_value());
  std::vector<AttributeSection> out;
  if (!chunks) return out;
  for (const Chunk& c : chunks->chunks) {
    if (c.tag != format::kTagFrame) continue;
    keep->push_back(c.payload);  // the sections' spans point into it
    Result<FrameChunk> f = FrameChunk::Parse(keep->back(), true, true);
    EXPECT_TRUE(f.ok());
    if (!f.ok()) continue;
    sizes->push_back(f.value().attributes.size);
    Result<AttributeSection> s = ParseAttributeSection(f.value().attributes, f.value().index,
                                                       format::kFeatureRateCaps | format::kFeatureCompactFrames |
                                                           format::kFeatureTrendRule | format::kFeatureValueTables |
                                                           format::kFeatureLeanFrames | format::kFeatureVelocityRule);
    EXPECT_TRUE(s.ok()) << s.status().message();
    if (s.ok()) out.push_back(s.take());
  }
  return out;
}

TEST(LeanFrames, SmallArraysShareAFramesStream) {
  const std::vector<uint8_t> file = Encode(Predictor::kElp);
  auto d = Decoder::OpenBuffer(file);
  ASSERT_TRUE(d.ok()) << d.status().message();
  EXPECT_EQ(d.value()->info().version_minor, format::kVersionMinorLeanFrames);
  std::vector<uint64_t> sizes;
  std::vector<std::vector<uint8_t>> keep;
  keep.reserve(kFrames);
  const std::vector<AttributeSection> sections = Sections(file, &sizes, &keep);
  ASSERT_EQ(sections.size(), size_t(kFrames));
  for (size_t f = 0; f < sections.size(); ++f) {
    SCOPED_TRACE(f);
    const AttributeSection& s = sections[f];
    ASSERT_EQ(s.coded.size(), 3u);
    bool coded = false;
    for (const CodedAttribute& c : s.coded) {
      if (c.storage == AttributeStorage::kSameAsReference) continue;
      coded = true;
      EXPECT_TRUE(c.streams.empty());  // each of them has fewer than 4096 values
    }
    EXPECT_EQ(s.shared.size > 0, coded);
    if (f > 0) {
      EXPECT_EQ(s.coded[2].storage, AttributeStorage::kSameAsReference);  // the zones hold still
    }
  }
  // Every frame comes back: heat bit for bit, flow within its bound.
  for (int f = kFrames - 1; f >= 0; --f) {
    const Frame want = MakeFrame(f);
    std::vector<float> heat(kPoints);
    std::vector<double> flow(3 * kPoints);
    std::vector<int32_t> zone(kCells);
    ASSERT_TRUE(d.value()->DecodeAttribute(uint32_t(f), 0, heat.data()).ok());
    ASSERT_TRUE(d.value()->DecodeAttribute(uint32_t(f), 1, flow.data()).ok());
    ASSERT_TRUE(d.value()->DecodeAttribute(uint32_t(f), 2, zone.data()).ok());
    EXPECT_EQ(std::memcmp(heat.data(), want.heat.data(), 4 * kPoints), 0);
    for (size_t v = 0; v < flow.size(); ++v) ASSERT_LE(std::fabs(flow[v] - want.flow[v]), 1e-3 * (1 + 1e-9));
    EXPECT_EQ(zone, want.zone);
  }
}

// Auto positions are on the shared stream too (so it is always decoded);
// ELP ones are not, and the shared stream is then left out with its arrays.
class LeanFramesSelection : public ::testing::TestWithParam<Predictor> {};

TEST_P(LeanFramesSelection, ArraysOfASharedStreamCanBeLeftOutAndComeBack) {
  const std::vector<uint8_t> file = Encode(GetParam());
  auto opened = Decoder::OpenBuffer(file);
  ASSERT_TRUE(opened.ok()) << opened.status().message();
  Decoder& d = *opened.value();
  std::vector<float> heat(kPoints), xyz(3 * kPoints);
  std::vector<double> flow(3 * kPoints);
  // Heat left out: the others still decode, heat is refused, though its
  // stream's other members keep it decoded (AttributeDecoded).
  d.SetAttributeEnabled(0, false);
  ASSERT_TRUE(d.DecodeAttribute(3, 1, flow.data()).ok());
  EXPECT_FALSE(d.DecodeAttribute(3, 0, heat.data()).ok());
  EXPECT_TRUE(d.AttributeDecoded(0));
  EXPECT_FALSE(d.AttributeDecoded(3));  // no such attribute
  // All left out: the positions alone, which decode the shared stream only
  // when they are on it (auto).
  d.SetAttributeEnabled(1, false);
  d.SetAttributeEnabled(2, false);
  ASSERT_TRUE(d.DecodeFrame(5, xyz.data()).ok());
  for (size_t i = 0; i < 3; ++i) EXPECT_EQ(d.AttributeDecoded(i), GetParam() == Predictor::kAuto) << i;
  // Heat back, mid-run and then backwards.
  d.SetAttributeEnabled(0, true);
  for (uint32_t f : {6u, 2u, 7u}) {
    SCOPED_TRACE(f);
    ASSERT_TRUE(d.DecodeAttribute(f, 0, heat.data()).ok());
    EXPECT_EQ(std::memcmp(heat.data(), MakeFrame(int(f)).heat.data(), 4 * kPoints), 0);
    ASSERT_TRUE(d.DecodeFrame(f, xyz.data()).ok());
  }
  d.SetAttributeEnabled(1, true);
  ASSERT_TRUE(d.DecodeAttribute(4, 1, flow.data()).ok());
  const Frame want = MakeFrame(4);
  for (size_t v = 0; v < flow.size(); ++v) ASSERT_LE(std::fabs(flow[v] - want.flow[v]), 1e-3 * (1 + 1e-9));
}

INSTANTIATE_TEST_SUITE_P(Positions, LeanFramesSelection, ::testing::Values(Predictor::kAuto, Predictor::kElp));

class LeanFramesBytes : public ::testing::TestWithParam<bool> {};

TEST_P(LeanFramesBytes, MeasuredBytesAddUpToTheSections) {
  // ELP positions: the sections hold the arrays alone, so the arrays' bytes
  // and the loose arrays' are all of them. Looped: the last frame is a copy
  // of frame 0, which measuring decodes again, and counts once.
  const std::vector<uint8_t> file = Encode(Predictor::kElp, GetParam());
  auto d = Decoder::OpenBuffer(file);
  ASSERT_TRUE(d.ok()) << d.status().message();
  Result<std::vector<uint64_t>> bytes = d.value()->MeasureAttributeBytes();
  ASSERT_TRUE(bytes.ok()) << bytes.status().message();
  std::vector<uint64_t> sizes;
  std::vector<std::vector<uint8_t>> keep;
  keep.reserve(kFrames);
  Sections(file, &sizes, &keep);
  uint64_t sections = 0, measured = 0;
  for (uint64_t s : sizes) sections += s;
  for (uint64_t b : bytes.value()) measured += b;
  EXPECT_EQ(measured, sections);
  // Each array has its part of the shared streams: the lossless heat the
  // most, the zones (still after frame 0) the least.
  std::printf("measured: heat %llu, flow %llu, zone %llu, loose %llu bytes\n",
              (unsigned long long)bytes.value()[0], (unsigned long long)bytes.value()[1],
              (unsigned long long)bytes.value()[2], (unsigned long long)bytes.value()[3]);
  EXPECT_GT(bytes.value()[0], bytes.value()[1]);
  EXPECT_GT(bytes.value()[1], bytes.value()[2]);
  EXPECT_GT(bytes.value()[2], 0u);
  for (uint64_t b : bytes.value()) EXPECT_LE(b, sections);
}

INSTANTIATE_TEST_SUITE_P(Loops, LeanFramesBytes, ::testing::Bool());

}  // namespace
}  // namespace dynapack
