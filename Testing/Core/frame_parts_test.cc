// A frame's parts (its positions and each array) decode at once on the
// decoder's threads, and its arrays code at once on the encoder's: any
// thread count gives the same bytes and the same values, and a damaged file
// the same error.
#include <gtest/gtest.h>

#include <atomic>
#include <cstring>
#include <new>
#include <string>
#include <vector>

#include "codec_helpers.h"
#include "field_case.h"
#include "thread_pool.h"

namespace dynapack {
namespace {

using testing::EncodeField;
using testing::Field;
using testing::FieldSpecs;
using testing::MakeField;

// A grid whose frames hold more values than the decoder's threshold for
// threads (2^15): 4,608 points, coded as positions, temperature, velocity,
// material and stress, some 41,000 values a frame.
Field LargeField() { return MakeField(72, 64, 7); }

// Every frame (in an order that seeks back and forth) of a file decoded on
// `threads` threads: its positions and arrays' bytes, and each status's
// message where one failed.
std::vector<std::string> DecodeAll(const std::vector<uint8_t>& bytes, uint32_t threads) {
  DecoderOptions options;
  options.threads = threads;
  auto d = Decoder::OpenBuffer(bytes, options);
  if (!d.ok()) return {"open: " + d.status().message()};
  Decoder& decoder = *d.value();
  const FileInfo& info = decoder.info();
  std::vector<std::string> out;
  std::vector<uint32_t> order;
  for (uint32_t f = 0; f < info.num_frames; ++f) order.push_back((f * 5 + 3) % info.num_frames);
  for (uint32_t f : order) {
    std::vector<double> xyz(3ull * info.num_vertices);
    Status s = decoder.DecodeFrame(f, xyz.data());
    out.push_back(s.ok() ? std::string(reinterpret_cast<const char*>(xyz.data()), 8 * xyz.size()) : s.message());
    for (size_t i = 0; i < decoder.attributes().size(); ++i) {
      const AttributeSpec& spec = decoder.attributes()[i].spec;
      const uint64_t tuples = info.TuplesOf(spec.association);
      std::string values(size_t(tuples) * spec.components * ValueTypeSize(spec.type), '\0');
      s = decoder.DecodeAttribute(f, i, values.data());
      out.push_back(s.ok() ? values : s.message());
    }
  }
  return out;
}

TEST(FrameParts, AnyThreadCountGivesTheSameValues) {
  const Field f = LargeField();
  std::vector<AttributeSpec> at_tolerance = FieldSpecs();
  at_tolerance[3].tolerance = *ParseTolerance("rel:1e-3");
  double lo = 1e300, hi = -1e300;
  for (const auto& frame : f.stress)
    for (double v : frame) lo = std::min(lo, v), hi = std::max(hi, v);
  at_tolerance[3].range = std::array<double, 2>{lo, hi};
  EncoderOptions lossless;
  lossless.lossless = true;
  EncoderOptions elp;  // positions on the frame codec: a part apart from the arrays
  elp.predictor = Predictor::kElp;
  for (const auto& [specs, options] : {std::pair{FieldSpecs(), EncoderOptions()}, std::pair{FieldSpecs(), lossless},
                                       std::pair{at_tolerance, elp}}) {
    const std::vector<uint8_t> bytes = EncodeField(f, specs, options);
    const std::vector<std::string> one = DecodeAll(bytes, 1);
    ASSERT_EQ(one.size(), 7u * 5u);
    for (const std::string& part : one) ASSERT_GT(part.size(), 100u) << part;  // no error
    for (uint32_t threads : {2u, 3u, 0u}) EXPECT_TRUE(DecodeAll(bytes, threads) == one) << threads;
    // The lossless arrays are bit-exact (the velocity: frame 3, decoded first).
    EXPECT_EQ(0, std::memcmp(one[2].data(), f.velocity[3].data(), one[2].size()));
  }
}

TEST(FrameParts, EncodingOnThreadsGivesTheSameBytes) {
  const Field f = LargeField();
  EncoderOptions lossless;
  lossless.lossless = true;
  EncoderOptions elp;
  elp.predictor = Predictor::kElp;
  for (EncoderOptions options : {EncoderOptions(), lossless, elp}) {
    options.threads = 1;
    const std::vector<uint8_t> one = EncodeField(f, FieldSpecs(), options);
    ASSERT_GT(one.size(), 1000u);
    for (uint32_t threads : {2u, 4u, 0u}) {
      options.threads = threads;
      EXPECT_TRUE(EncodeField(f, FieldSpecs(), options) == one) << threads;
    }
  }
}

// A task that throws (an allocation that fails) reaches the caller as on
// one thread, after the batch's other tasks, and the pool goes on.
TEST(FrameParts, ATaskThatThrowsReachesTheCaller) {
  ThreadPool pool(2, 64);
  ASSERT_EQ(pool.threads(), 2u);
  for (int round = 0; round < 20; ++round) {
    std::atomic<int> ran{0};
    EXPECT_THROW(pool.Run(64,
                          [&](size_t k) {
                            if (k == 5 || k == 40) throw std::bad_alloc();
                            ++ran;
                          }),
                 std::bad_alloc);
    EXPECT_EQ(ran.load(), 62);
    pool.Run(64, [&](size_t) { ++ran; });
    EXPECT_EQ(ran.load(), 126);
  }
}

TEST(FrameParts, DamageGivesTheSameErrorOnAnyThreads) {
  EncoderOptions elp;
  elp.predictor = Predictor::kElp;
  const std::vector<uint8_t> bytes = EncodeField(LargeField(), FieldSpecs(), elp);
  int tries = 0, differ = 0;
  testing::CountDamageBehindCrcs(
      bytes, 6, 41,
      [&](const std::vector<uint8_t>& bad) {
        const std::vector<std::string> one = DecodeAll(bad, 1);
        differ += DecodeAll(bad, 2) != one;
        return true;
      },
      &tries);
  EXPECT_GT(tries, 50);
  EXPECT_EQ(differ, 0) << "of " << tries;
}

}  // namespace
}  // namespace dynapack
