// Encoding and checking whole animations in the tests.
#ifndef DYNAPACK_TESTING_CODEC_HELPERS_H_
#define DYNAPACK_TESTING_CODEC_HELPERS_H_

#include <dynapack/dynapack.h>
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstring>
#include <random>
#include <string>
#include <vector>

#include "crc32.h"
#include "value_mapping.h"

namespace dynapack::testing {

// An array declared by its name, association, type and components, the
// rest left as declared (lossless, no range): a test's shorthand that
// initializes every member.
inline AttributeSpec SpecOf(const std::string& name, Association association, ValueType type, uint32_t components) {
  AttributeSpec spec;
  spec.name = name;
  spec.association = association;
  spec.type = type;
  spec.components = components;
  return spec;
}

// A float's ordered integer (value_mapping.h): what the attribute codec
// codes for a lossless float.
inline int64_t Code32(float f) {
  uint32_t bits;
  std::memcpy(&bits, &f, 4);
  return OrderedFromFloat32Bits(bits);
}
inline int64_t Code64(double d) {
  uint64_t bits;
  std::memcpy(&bits, &d, 8);
  return OrderedFromFloat64Bits(bits);
}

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

// An nx x ny grid of quads (points numbered row by row).
inline PolyMesh QuadGrid(int nx, int ny) {
  PolyMesh mesh;
  mesh.num_points = uint32_t(nx * ny);
  mesh.cells.polys.offsets.push_back(0);
  for (int j = 0; j + 1 < ny; ++j)
    for (int i = 0; i + 1 < nx; ++i) {
      const uint32_t a = uint32_t(j * nx + i), w = uint32_t(nx);
      mesh.cells.polys.connectivity.insert(mesh.cells.polys.connectivity.end(), {a, a + 1, a + 1 + w, a + w});
      mesh.cells.polys.offsets.push_back(mesh.cells.polys.connectivity.size());
    }
  return mesh;
}

// Three arrays of the field tests: "heat" (float32 points, lossless),
// "flow" (float64 point vectors within 1e-3 over [-range, range]) and
// "zone" (int32 cells).
inline std::vector<AttributeSpec> HeatFlowZoneSpecs(double range) {
  std::vector<AttributeSpec> specs = {SpecOf("heat", Association::kPoint, ValueType::kFloat32, 1),
                                      SpecOf("flow", Association::kPoint, ValueType::kFloat64, 3),
                                      SpecOf("zone", Association::kCell, ValueType::kInt32, 1)};
  specs[1].tolerance = {Tolerance::Mode::kAbsolute, 1e-3};
  specs[1].range = std::array<double, 2>{-range, range};
  return specs;
}

inline double MaxError(const std::vector<double>& a, const std::vector<double>& b) {
  double worst = 0;
  for (size_t i = 0; i < a.size(); ++i) worst = std::max(worst, std::fabs(a[i] - b[i]));
  return worst;
}

// Damage that a CRC cannot see: `per_chunk` copies of `file` per chunk, each
// with one byte of that chunk's payload changed and its CRC recomputed,
// given to `decodes` (true when the copy decoded). Returns how many did
// not decode; `tries` gets how many were made.
template <typename Decodes>
int CountDamageBehindCrcs(const std::vector<uint8_t>& file, int per_chunk, uint32_t seed, Decodes decodes,
                          int* tries) {
  std::mt19937 rng(seed);
  int errors = 0;
  *tries = 0;
  for (size_t chunk = 16; chunk + 12 <= file.size();) {
    uint32_t length = 0;
    std::memcpy(&length, &file[chunk + 4], 4);
    for (int t = 0; t < per_chunk && length; ++t, ++*tries) {
      std::vector<uint8_t> bad = file;
      bad[chunk + 8 + rng() % length] ^= uint8_t(1 + rng() % 255);
      const uint32_t crc = Crc32(&bad[chunk], 8 + length);
      std::memcpy(&bad[chunk + 8 + length], &crc, 4);
      errors += !decodes(bad);
    }
    chunk += 12 + size_t(length);
  }
  return errors;
}

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_CODEC_HELPERS_H_
