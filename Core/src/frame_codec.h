// One frame's vertices: predictor, residuals, entropy coding. The encoder
// and the decoder run the same templated loop.
//
// Context modelling: each coordinate's class model is chosen by its axis,
// whether the full neighbourhood was there, the class the same vertex and
// axis had in the previous frame (parts that moved keep moving) and the class
// of the gate vertices on that axis in this frame (parts move together), and
// the direction the neighbour a moved (or, when it did not, the vertex
// itself last frame), which small residuals' symbols carry. The models and
// the memory adapt across frames and restart at keyframes.
#ifndef DYNAPACK_FRAME_CODEC_H_
#define DYNAPACK_FRAME_CODEC_H_

#include <dynapack/dynapack.h>

#include <memory>
#include <vector>

#include "rans_coder.h"
#include "residual_contexts.h"
#include "residual_coder.h"
#include "traversal.h"

namespace dynapack {

// Each axis has its own rANS stream: three independent dependency chains
// that the processor decodes side by side.
constexpr int kStreamsPerFrame = 3;  // x, y, z

// How a file's frames are entropy coded: rANS (format 2), or the range coder
// and raw-bit streams of 1.0 files (decoding only).
enum class FrameCoding { kRans, kRangeCoded };
constexpr int kStreamsPerRangeCodedFrame = 6;  // x, y, z range-coded, then x, y, z raw bits
constexpr int StreamsPerFrame(FrameCoding coding) {
  return coding == FrameCoding::kRans ? kStreamsPerFrame : kStreamsPerRangeCodedFrame;
}

class FrameCodec {
 public:
  FrameCodec(const std::vector<VertexRecord>* records, Predictor predictor);
  // Fresh models: at a keyframe (or before a seek to one).
  void Reset();

  // cur, prev: quantized positions in coding order, each with one more
  // readable int32 after the last vertex. prev is ignored at keyframes,
  // which are coded space-only. Keyframes, and frames after a
  // copy frame, start with fresh models (`fresh`).
  std::vector<std::vector<uint8_t>> Encode(const int32_t* cur, const int32_t* prev, bool keyframe,
                                           bool fresh);
  // streams: StreamsPerFrame(coding) spans, as the encoder wrote them.
  Status Decode(const uint8_t* const* streams, const size_t* sizes, const int32_t* prev,
                bool keyframe, bool fresh, int32_t* cur, FrameCoding coding = FrameCoding::kRans);

  // A keyframe whose vertices go on past the records with `unused` ones no
  // face uses: decodes the records' vertices, then reads the others'
  // residuals without keeping them (in a keyframe their contexts are all
  // one). Shows that the streams hold every vertex a header claims before
  // the decoder sizes anything by the claim.
  Status ShowKeyframeTail(const uint8_t* const* streams, const size_t* sizes, uint64_t unused,
                          FrameCoding coding);

  // Full neighbourhood or not, per axis (residual_contexts.h).
  static constexpr int kContexts = 2 * 3 * kComponentContexts;

 private:
  template <typename Coder>
  bool DecodeKeyframeTail(Coder* coder, uint64_t unused);
  // Per vertex, its neighbours as the loop reads them. A lone neighbour
  // stands as a, b and o: a + a - a = a and max(a, a) = a give the
  // one-neighbour predictions and contexts without a branch. A missing
  // neighbour's class memory is a sentinel vertex's, which stays 0.
  struct LoopVertex {
    uint32_t a, b, o;          // coding indices
    uint16_t context_group;    // 0 with the full neighbourhood, else the second half
    bool parallelogram;        // a + b - o predicts (kTriangle, kOne); else see records_
  };

  template <bool kEncode, Predictor kPredictor, typename Coder>
  bool Run(Coder* coder, int32_t* cur, const int32_t* prev);
  template <bool kEncode, typename Coder>
  bool Dispatch(Predictor p, Coder* coder, int32_t* cur, const int32_t* prev);

  const std::vector<VertexRecord>* records_;
  Predictor predictor_;
  std::vector<LoopVertex> loop_;
  std::vector<ResidualLowModel> low_models_;  // per context
  std::vector<ResidualHighModel> high_models_;
  // Per coordinate (and the sentinel's three): ClassAndSign of its last
  // residual (this frame's once coded, else the previous frame's). Not a
  // character type, so its stores cannot alias the coders' state and force
  // it out of registers.
  enum class ClassMemory : uint8_t {};
  std::vector<ClassMemory> previous_class_;
  RansEncoder encoders_[kStreamsPerFrame];
};

}  // namespace dynapack

#endif  // DYNAPACK_FRAME_CODEC_H_
