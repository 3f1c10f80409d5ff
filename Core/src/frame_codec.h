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

#include "residual_coder.h"
#include "traversal.h"

namespace dynapack {

// Each axis has its own range coder and raw-bit stream: three independent
// dependency chains that the processor decodes side by side.
constexpr int kStreamsPerFrame = 6;  // x, y, z arithmetic, then x, y, z raw bits

class FrameCodec {
 public:
  FrameCodec(const std::vector<VertexRecord>* records, Predictor predictor);
  // Fresh models: at a keyframe (or before a seek to one).
  void Reset();

  // cur, prev: quantized positions in coding order. prev is ignored at
  // keyframes, which are coded space-only. Keyframes, and frames after a
  // copy frame, start with fresh models (`fresh`).
  std::vector<std::vector<uint8_t>> Encode(const int32_t* cur, const int32_t* prev, bool keyframe,
                                           bool fresh);
  // streams: kStreamsPerFrame spans, as Encode gave them.
  Status Decode(const uint8_t* const* streams, const size_t* sizes, const int32_t* prev,
                bool keyframe, bool fresh, int32_t* cur);

  static constexpr int kClassBuckets = 6;     // previous frame's class, capped
  static constexpr int kNeighbourBuckets = 5;  // neighbours' class, capped
  static constexpr int kSignStates = 3;        // which way: still, +, -
  static constexpr int kContexts = 2 * 3 * kClassBuckets * kNeighbourBuckets * kSignStates;

 private:
  template <bool kEncode, Predictor kPredictor, typename Coder, typename Bits>
  bool Run(Coder* coder, Bits* bits, int32_t* cur, const int32_t* prev);
  template <bool kEncode, typename Coder, typename Bits>
  bool Dispatch(Predictor p, Coder* coder, Bits* bits, int32_t* cur, const int32_t* prev);

  const std::vector<VertexRecord>* records_;
  Predictor predictor_;
  std::vector<ResidualModel> models_;
  // Per coordinate: class | negative << 4 of its last residual (this frame's
  // once coded, else the previous frame's). Not a character type, so its
  // stores cannot alias the coders' state and force it out of registers.
  enum class ClassMemory : uint8_t {};
  std::vector<ClassMemory> previous_class_;
};

}  // namespace dynapack

#endif  // DYNAPACK_FRAME_CODEC_H_
