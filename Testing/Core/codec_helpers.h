// Encoding and checking whole animations in the tests.
#ifndef DYNAPACK_TESTING_CODEC_HELPERS_H_
#define DYNAPACK_TESTING_CODEC_HELPERS_H_

#include <dynapack/dynapack.h>
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

namespace dynapack::testing {

inline std::vector<uint8_t> EncodeFrames(const Mesh& mesh,
                                         const std::vector<std::vector<double>>& frames,
                                         const EncoderOptions& options) {
  MemorySink sink;
  Result<std::unique_ptr<Encoder>> encoder = Encoder::Open(&sink, mesh, options);
  EXPECT_TRUE(encoder.ok()) << encoder.status().message();
  if (!encoder.ok()) return {};
  for (size_t f = 0; f < frames.size(); ++f) {
    Status s = encoder.value()->PushFrame(frames[f].data(), 0.5 * double(f));
    EXPECT_TRUE(s.ok()) << s.message();
  }
  Status s = encoder.value()->Finish();
  EXPECT_TRUE(s.ok()) << s.message();
  return sink.TakeBytes();
}

inline double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_CODEC_HELPERS_H_
