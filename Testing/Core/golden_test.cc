// Pins the exact bytes of the format: a change to any stage (quantizer,
// traversal, predictors, entropy coder, container) shows up here. Run with
// DYNAPACK_REGENERATE_GOLDEN=1 to rewrite the files on purpose, and say why
// in the commit; files of released versions must keep decoding.
#include <gtest/gtest.h>

#include <cstdlib>
#include <fstream>
#include <iterator>

#include "codec_helpers.h"
#include "crc32.h"
#include "test_meshes.h"

namespace dynapack {
namespace {

std::string GoldenPath(const std::string& name) {
  return std::string(DYNAPACK_SOURCE_DIR) + "/Testing/Data/" + name;
}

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

TEST_P(Golden, BytesAreUnchanged) {
  const GoldenCase c = GetParam();
  const testing::TestMesh m = testing::ManyComponents();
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
  const std::vector<uint8_t> bytes = testing::EncodeFrames(m.mesh, frames, options);
  const std::string path = GoldenPath(c.file);
  if (std::getenv("DYNAPACK_REGENERATE_GOLDEN")) {
    std::ofstream(path, std::ios::binary).write(reinterpret_cast<const char*>(bytes.data()),
                                                std::streamsize(bytes.size()));
  }
  const std::vector<uint8_t> golden = ReadFile(path);
  ASSERT_FALSE(golden.empty()) << "missing " << path;
  EXPECT_EQ(bytes.size(), golden.size());
  EXPECT_EQ(Crc32(bytes.data(), bytes.size()), Crc32(golden.data(), golden.size()))
      << "the encoder's output changed; if on purpose, regenerate (see the file's comment)";
  // And the stored file still decodes to the same geometry.
  Result<std::unique_ptr<Decoder>> d = Decoder::OpenBuffer(golden);
  ASSERT_TRUE(d.ok()) << d.status().message();
  Result<std::unique_ptr<Decoder>> fresh = Decoder::OpenBuffer(bytes);
  ASSERT_TRUE(fresh.ok());
  std::vector<int32_t> a(3 * m.mesh.num_vertices), b(a.size());
  for (uint32_t f = 0; f < 8; ++f) {
    ASSERT_TRUE(d.value()->DecodeFrameQuantized(f, a.data()).ok());
    ASSERT_TRUE(fresh.value()->DecodeFrameQuantized(f, b.data()).ok());
    EXPECT_EQ(a, b) << "frame " << f;
  }
}

INSTANTIATE_TEST_SUITE_P(Format, Golden,
                         ::testing::Values(GoldenCase{"golden-elp.dpk", Predictor::kElp, 0},
                                           GoldenCase{"golden-replica-k4.dpk", Predictor::kReplica, 4},
                                           GoldenCase{"golden-space.dpk", Predictor::kSpace, 0},
                                           GoldenCase{"golden-time.dpk", Predictor::kTime, 3},
                                           GoldenCase{"golden-elp-w4.dpk", Predictor::kElp, 0, 4}),
                         [](const ::testing::TestParamInfo<GoldenCase>& info) {
                           std::string name = info.param.file;
                           name = name.substr(7, name.size() - 11);  // golden-X.dpk -> X
                           for (char& ch : name)
                             if (ch == '-') ch = '_';
                           return name;
                         });

}  // namespace
}  // namespace dynapack
