// The decoder on any bytes (Decoder::OpenBuffer, plain and salvaging, and
// Verify): every frame in order, then backwards and in a shuffled order;
// every attribute, loose array, frame's application bytes and the cells.
// Each call gives an error or values, never a crash, a hang or a read out
// of bounds (the sanitizers watch); what opens is consistent (ids in range,
// cells that fan to the triangles, increasing times, a salvage that keeps
// what verifies), and what a frame decodes to does not depend on the order
// of the calls.
#include <dynapack/dynapack.h>

#include <cmath>
#include <cstring>
#include <random>
#include <vector>

#include "cell_structure.h"
#include "fuzz_cells.h"
#include "fuzz_check.h"
#include "fuzz_hash.h"
#include "fuzz_loose_arrays.h"

namespace dynapack::fuzz {
namespace {

// One frame as a pass saw it: whether it decoded, and a hash of the values.
struct Seen {
  bool ok = false;
  uint64_t hash = 0;
  bool operator==(const Seen& o) const { return ok == o.ok && hash == o.hash; }
};

class FrameChecker {
 public:
  explicit FrameChecker(Decoder* decoder) : d_(*decoder), info_(decoder->info()) {
    xyz_.resize(3ull * info_.num_vertices);
    for (const AttributeInfo& a : d_.attributes()) {
      const uint64_t tuples = info_.TuplesOf(a.spec.association);
      values_.emplace_back(size_t(tuples) * a.spec.components * ValueTypeSize(a.spec.type));
    }
  }

  // The positions and every attribute of `frame`, one Seen each.
  std::vector<Seen> Decode(uint32_t frame) {
    std::vector<Seen> seen;
    Status s = d_.DecodeFrame(frame, xyz_.data());
    seen.push_back({s.ok(), s.ok() ? HashBytes(xyz_.data(), 8 * xyz_.size()) : 0});
    for (size_t i = 0; i < values_.size(); ++i) {
      s = d_.DecodeAttribute(frame, i, values_[i].data());
      seen.push_back({s.ok(), s.ok() ? HashBytes(values_[i].data(), values_[i].size()) : 0});
    }
    return seen;
  }

  // The float and quantized views of the frame just decoded agree with
  // the doubles.
  void CheckOtherViews(uint32_t frame) {
    std::vector<float> floats(xyz_.size());
    if (!d_.DecodeFrame(frame, floats.data()).ok()) return;
    for (size_t i = 0; i < floats.size(); ++i) {
      const float expected = float(xyz_[i]);
      FUZZ_CHECK(std::memcmp(&floats[i], &expected, 4) == 0 || (std::isnan(floats[i]) && std::isnan(expected)),
                 "frame %u coordinate %zu: float %g, double %g", frame, i, double(floats[i]), xyz_[i]);
    }
    if (info_.lossless) return;
    std::vector<int32_t> q(xyz_.size());
    if (!d_.DecodeFrameQuantized(frame, q.data()).ok()) return;
    for (size_t i = 0; i < q.size(); ++i) {
      const double x = info_.origin[i % 3] + double(q[i]) * info_.step;
      FUZZ_CHECK(std::memcmp(&x, &xyz_[i], 8) == 0, "frame %u coordinate %zu: %g from q %d, decoded %g",
                 frame, i, x, q[i], xyz_[i]);
    }
  }

 private:
  Decoder& d_;
  const FileInfo& info_;
  std::vector<double> xyz_;
  std::vector<std::vector<uint8_t>> values_;
};

// What Open gives is consistent: counts, ids in range, increasing times.
void CheckOpened(const Decoder& d) {
  const FileInfo& info = d.info();
  FUZZ_CHECK(d.triangles().size() == 3ull * info.num_triangles, "%zu ids for %u triangles",
             d.triangles().size(), info.num_triangles);
  for (uint32_t v : d.triangles()) FUZZ_CHECK(v < info.num_vertices, "vertex %u of %u", v, info.num_vertices);
  FUZZ_CHECK(d.times().size() == info.num_frames);
  for (size_t f = 1; f < d.times().size(); ++f) FUZZ_CHECK(d.times()[f] > d.times()[f - 1]);
  const Cells& cells = d.cells();
  FUZZ_CHECK(cells.num_cells() == info.num_cells);
  CheckCells(cells, info.num_vertices);
  // The cells are the triangles' (FORMAT.md, CELS: a reader checks it).
  Result<CellTriangles> fanned = TriangulateCells(cells, info.num_vertices);
  FUZZ_CHECK(fanned.ok() && fanned.value().triangles == d.triangles(), "the cells are not the triangles");
}

void Exercise(Decoder& d, const uint8_t* data, size_t size) {
  CheckOpened(d);
  const uint32_t frames = d.info().num_frames;
  FrameChecker checker(&d);
  std::vector<std::vector<Seen>> in_order;
  for (uint32_t f = 0; f < frames; ++f) {
    in_order.push_back(checker.Decode(f));
    checker.CheckOtherViews(f);
    d.FrameExtra(f);
    Result<std::vector<LooseArray>> loose = d.DecodeLooseArrays(f);
    if (loose.ok()) CheckLooseArrays(loose.value());
  }
  d.MeasureAttributeBytes();
  FUZZ_CHECK(d.DecodeFrame(frames, std::vector<double>(3ull * d.info().num_vertices).data()).code() ==
             StatusCode::kOutOfRange);

  // Backwards over the last frames, then jumps: each seek decodes from a
  // fresh start or on from the frames held, and must come to the same.
  std::vector<uint32_t> order;
  for (uint32_t k = 0; k < std::min<uint32_t>(frames, 8); ++k) order.push_back(frames - 1 - k);
  std::minstd_rand rng(uint32_t(HashBytes(data, size)));
  for (int k = 0; frames && k < 8; ++k) order.push_back(rng() % frames);
  for (uint32_t f : order)
    FUZZ_CHECK(checker.Decode(f) == in_order[f], "frame %u decodes otherwise out of order", f);

  // An attribute switched off and on again comes back the same.
  if (!d.attributes().empty() && frames) {
    const uint32_t f = rng() % frames;
    d.SetAttributeEnabled(0, false);
    d.DecodeFrame(f, std::vector<double>(3ull * d.info().num_vertices).data());
    d.SetAttributeEnabled(0, true);
    FUZZ_CHECK(checker.Decode(f) == in_order[f], "frame %u decodes otherwise after re-enabling", f);
  }
}

}  // namespace
}  // namespace dynapack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using namespace dynapack;
  using namespace dynapack::fuzz;
  const std::vector<uint8_t> bytes(data, data + size);
  Result<std::unique_ptr<Decoder>> opened = Decoder::OpenBuffer(bytes);
  DecoderOptions salvage;
  salvage.salvage = true;
  Result<std::unique_ptr<Decoder>> salvaged = Decoder::OpenBuffer(bytes, salvage);
  if (opened.ok()) {
    // What opens opens salvaged too: all of it when every frame verifies,
    // else the frames before the first damaged one, and says so.
    FUZZ_CHECK(salvaged.ok(), "a file that opens fails to open salvaged");
    const Status verified = opened.value()->Verify();
    const FileInfo& s = salvaged.value()->info();
    const uint32_t frames = opened.value()->info().num_frames;
    FUZZ_CHECK(verified.ok() ? s.num_frames == frames && s.damage.empty() : s.num_frames < frames && !s.damage.empty(),
               "salvage keeps %u of %u frames, verify says '%s'", s.num_frames, frames, verified.message().c_str());
    Exercise(*opened.value(), data, size);
  } else if (salvaged.ok()) {
    FUZZ_CHECK(salvaged.value()->info().complete ? !salvaged.value()->info().damage.empty() : true,
               "a finished file that fails to open is salvaged without a word");
    Exercise(*salvaged.value(), data, size);
  }
  return 0;
}
