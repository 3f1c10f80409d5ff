// Format 2.9's still blocks (kFeatureStillBlocks): each component of each
// block of 16 elements says first whether its residuals are all zero. A
// field that changes in one region codes smaller with them, one that
// changes everywhere about as before, a still component beside moving ones
// is told apart, and everything comes back exactly, through the codec and
// through whole files (vertices no face uses among them).
#include <gtest/gtest.h>


#include "attribute_codec.h"
#include "attribute_coding_helpers.h"
#include "codec_helpers.h"
#include "coding_order_of.h"
#include "format.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

AttributeCoding Coding(bool still_blocks) {
  AttributeCoding coding{true, true, true, true, true};
  coding.still_blocks = still_blocks;
  return coding;
}

// The bytes of `frames` coded with or without still blocks; checks the
// decode.
size_t CodedBytes(const CodingOrder& order, uint32_t C, const std::vector<std::vector<int64_t>>& frames,
                  bool still_blocks) {
  SCOPED_TRACE(still_blocks ? "with still blocks" : "without");
  return testing::CodedAttributeBytes(order, C, Coding(still_blocks), frames);
}

template <typename Moves>
std::vector<std::vector<int64_t>> Frames(size_t elements, uint32_t C, int frames, Moves moves) {
  return testing::NoisyFrames(elements, C, frames, moves);
}

// (Where it holds still the context models already make a zero residual
// cheap, so the bytes gain little; the decoder gains the time of every
// residual it no longer reads: dynapack-fields-bench measures it.)
TEST(StillBlocks, AFieldThatChangesInOneRegionCodesSmaller) {
  const testing::TestMesh m = testing::SphereLike(24);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const size_t n = order.records.size();
  // The traversal keeps a run of coding indices together on the surface.
  for (uint32_t C : {1u, 3u, 5u}) {
    SCOPED_TRACE(C);
    const auto region = Frames(n, C, 10, [&](size_t i, uint32_t) { return i >= n / 3 && i < n / 3 + n / 10; });
    const size_t with = CodedBytes(order, C, region, true), without = CodedBytes(order, C, region, false);
    EXPECT_LT(with, without) << with << " bytes with still blocks, " << without << " without";
    // Changing everywhere: a still symbol a block costs next to nothing.
    const auto everywhere = Frames(n, C, 10, [](size_t, uint32_t) { return true; });
    const size_t with_all = CodedBytes(order, C, everywhere, true), without_all = CodedBytes(order, C, everywhere, false);
    EXPECT_LT(with_all, without_all + without_all / 100) << with_all << " with, " << without_all << " without";
  }
}

TEST(StillBlocks, AStillComponentBesideMovingOnesIsToldApart) {
  const testing::TestMesh m = testing::SphereLike(16);
  const CodingOrder order = testing::CodingOrderOf(m.mesh);
  const size_t n = order.records.size();
  // A vector whose y holds still while x and z change, and elements whose
  // z holds still in every other block.
  const auto frames = Frames(n, 3, 8, [](size_t i, uint32_t k) { return k != 1 && (k != 2 || (i / 16) % 2); });
  const size_t with = CodedBytes(order, 3, frames, true), without = CodedBytes(order, 3, frames, false);
  EXPECT_LT(with, without) << with << " bytes with still blocks, " << without << " without";
}

// Vertices no face uses, all at one place, beyond what a decoder takes on
// trust: frame 0 codes them in still blocks (each the previous one's
// value), so it is small, and a decoder must still accept it and give every
// one back.
TEST(StillBlocks, UnusedVerticesInStillBlocksAreShownAndKept) {
  constexpr uint32_t kUnused = 100000;
  Mesh mesh;
  mesh.num_vertices = 3 + kUnused;
  mesh.triangles = {0, 1, 2};
  std::vector<std::vector<double>> frames(2, std::vector<double>(3ull * mesh.num_vertices, 0.25));
  for (size_t f = 0; f < frames.size(); ++f)
    for (int k = 0; k < 9; ++k) frames[f][k] = 0.5 * k + 0.125 * double(f);
  for (bool lossless : {false, true}) {
    SCOPED_TRACE(lossless ? "lossless" : "auto");
    EncoderOptions options;
    options.lossless = lossless;
    if (!lossless) {
      options.predictor = Predictor::kAuto;
      options.step = 0.002;
    }
    const std::vector<uint8_t> file = testing::EncodeFrames(mesh, frames, options);
    EXPECT_LT(file.size(), 4096u) << "100,000 still vertices should cost next to nothing";
    Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(file);
    ASSERT_TRUE(d.ok()) << d.status().message();
    EXPECT_EQ(d.value()->info().version_minor, format::kVersionMinorLeanFrames);  // no velocity pair: no 2.14
    std::vector<double> xyz(3ull * mesh.num_vertices);
    for (uint32_t f = 0; f < 2; ++f) {
      ASSERT_TRUE(d.value()->DecodeFrame(f, xyz.data()).ok());
      EXPECT_LE(testing::MaxError(xyz, frames[f]), lossless ? 0.0 : 0.001 * (1 + 1e-9)) << "frame " << f;
    }
  }
}

}  // namespace
}  // namespace dynapack
