#include "frame_codec.h"

#include <algorithm>

#include "format.h"
#include "predictors.h"
#include "residual_coder_v1.h"
#include "residual_contexts.h"

namespace dynapack {
namespace {
constexpr int kAxisContexts = kComponentContexts;
// The contexts of vertices without the full neighbourhood: the second half.
constexpr uint16_t kPartialNeighbourhood = 3 * kAxisContexts;
}  // namespace

FrameCodec::FrameCodec(const std::vector<VertexRecord>* records, Predictor predictor)
    : records_(records), predictor_(predictor) {
  const uint32_t n = uint32_t(records->size());
  loop_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const VertexRecord& r = (*records)[i];
    LoopVertex& v = loop_[i];
    v.context_group = r.level == Neighbourhood::kTriangle ? 0 : kPartialNeighbourhood;
    v.parallelogram = r.level == Neighbourhood::kTriangle || r.level == Neighbourhood::kOne;
    switch (r.level) {
      case Neighbourhood::kTriangle: v.a = r.a, v.b = r.b, v.o = r.o; break;
      case Neighbourhood::kEdge: v.a = r.a, v.b = r.b, v.o = r.a; break;
      case Neighbourhood::kOne: v.a = v.b = v.o = r.a; break;
      case Neighbourhood::kNone: v.a = v.b = v.o = n; break;  // the sentinel
    }
  }
  Reset();
}

void FrameCodec::Reset() {
  low_models_.assign(kContexts, ResidualLowModel());
  high_models_.assign(kContexts, ResidualHighModel());
  previous_class_.assign(3 * (records_->size() + 1), ClassMemory{0});
}

template <bool kEncode, Predictor kPredictor, typename Coder>
bool FrameCodec::Run(Coder* coder, int32_t* cur, const int32_t* prev) {
  const VertexRecord* records = records_->data();
  const LoopVertex* loop = loop_.data();
  const uint32_t n = uint32_t(loop_.size());
  ClassMemory* previous_class = previous_class_.data();
  ResidualLowModel* low_models = low_models_.data();
  ResidualHighModel* high_models = high_models_.data();
  bool corrupt = false;
  // Three local coders, not an array: the compiler then keeps each
  // decoder's state in registers instead of going through memory.
  Coder x_coder = std::move(coder[0]), y_coder = std::move(coder[1]),
        z_coder = std::move(coder[2]);
  for (uint32_t i = 0; i < n; ++i) {
    const LoopVertex& v = loop[i];
    // Modulo 2^32, as the residuals are (format 2): see predictors.h.
    alignas(16) int32_t predicted[4];
    if (__builtin_expect(v.parallelogram, 1) &&
        (kPredictor == Predictor::kSpace || kPredictor == Predictor::kElp)) {
      PredictParallelogramWrapped<kPredictor == Predictor::kElp>(v.a, v.b, v.o, cur, prev, i, predicted);
    } else {
      int64_t exact[3] = {0, 0, 0};
      switch (kPredictor) {
        case Predictor::kSpace: PredictSpace(records[i], cur, i, exact); break;
        case Predictor::kTime: PredictTime(prev, i, exact); break;
        case Predictor::kElp: PredictElp(records[i], cur, prev, i, exact); break;
        case Predictor::kReplica: PredictReplica(records[i], cur, prev, i, exact); break;
        case Predictor::kAuto:
        case Predictor::kDefault: break;  // coded by the attribute codec, or resolved by the encoder: never here
      }
      for (int k = 0; k < 3; ++k) predicted[k] = Wrap32(exact[k]);
    }
    auto axis = [&](Coder& c, uint32_t k) {
      const uint32_t own = uint32_t(previous_class[3 * i + k]);
      const uint32_t a = uint32_t(previous_class[3 * v.a + k]);
      const uint32_t b = uint32_t(previous_class[3 * v.b + k]);
      const uint32_t context = v.context_group + k * kAxisContexts +
                               ContextWithin(own, a, b);
      ResidualLowModel& low = low_models[context];
      ResidualHighModel& high = high_models[context];
      uint8_t class_and_sign;
      if constexpr (kEncode) {
        const int32_t residual = int32_t(uint32_t(cur[3 * i + k]) - uint32_t(predicted[k]));
        class_and_sign = EncodeResidual(c, low, high, residual);
      } else {
        const int64_t residual = DecodeResidual(c, low, high, &class_and_sign, &corrupt);
        cur[3 * i + k] = int32_t(uint32_t(predicted[k]) + uint32_t(uint64_t(residual)));
      }
      previous_class[3 * i + k] = ClassMemory(class_and_sign);
    };
    axis(x_coder, 0);
    axis(y_coder, 1);
    axis(z_coder, 2);
  }
  coder[0] = std::move(x_coder);
  coder[1] = std::move(y_coder);
  coder[2] = std::move(z_coder);
  return !corrupt;
}

template <bool kEncode, typename Coder>
bool FrameCodec::Dispatch(Predictor p, Coder* coder, int32_t* cur, const int32_t* prev) {
  switch (p) {
    case Predictor::kSpace: return Run<kEncode, Predictor::kSpace>(coder, cur, prev);
    case Predictor::kTime: return Run<kEncode, Predictor::kTime>(coder, cur, prev);
    case Predictor::kElp: return Run<kEncode, Predictor::kElp>(coder, cur, prev);
    case Predictor::kReplica: return Run<kEncode, Predictor::kReplica>(coder, cur, prev);
    case Predictor::kAuto:     // positions on the attribute codec (encoder.cc)
    case Predictor::kDefault: break;  // resolved by the encoder before any frame
  }
  return false;
}

std::vector<std::vector<uint8_t>> FrameCodec::Encode(const int32_t* cur, const int32_t* prev,
                                                     bool keyframe, bool fresh) {
  if (keyframe || fresh) Reset();
  // About a step a coordinate (a stream an axis); a few take more.
  const size_t steps = records_->size();
  for (RansEncoder& e : encoders_) e.Reserve(steps + steps / 8 + 16);
  Dispatch<true>(keyframe ? Predictor::kSpace : predictor_, encoders_, const_cast<int32_t*>(cur),
                 prev);
  std::vector<std::vector<uint8_t>> streams;
  for (RansEncoder& e : encoders_) streams.push_back(e.Finish());
  return streams;
}

namespace {
bool Overran(const RansDecoder& d) { return d.overran(); }
bool Overran(const RangeCodedAxis& a) { return a.symbols.overran() || a.bits.overran(); }
}  // namespace

template <typename Coder>
bool FrameCodec::DecodeKeyframeTail(Coder* coder, uint64_t unused) {
  std::vector<int32_t> cur(3 * (loop_.size() + 1));
  bool ok = Dispatch<false>(Predictor::kSpace, coder, cur.data(), nullptr);
  // Unused vertices have no neighbours: the sentinel's class (0) and their
  // own last frame's, which a keyframe resets.
  const uint32_t within = ContextWithin(0, 0, 0);
  bool corrupt = false;
  uint8_t class_and_sign;
  for (uint64_t i = 0; i < unused; ++i) {
    if (i % 4096 == 0 && (Overran(coder[0]) || Overran(coder[1]) || Overran(coder[2]))) return false;
    for (uint32_t k = 0; k < 3; ++k) {
      const uint32_t context = kPartialNeighbourhood + k * kAxisContexts + within;
      DecodeResidual(coder[k], low_models_[context], high_models_[context], &class_and_sign, &corrupt);
    }
  }
  return ok && !corrupt;
}

namespace {

// Runs `decode` (a generic callable taking the three axes' decoders) on the
// frame's streams, then checks that it read them whole.
template <typename F>
bool DecodeStreams(const uint8_t* const* streams, const size_t* sizes, FrameCoding coding, F&& decode) {
  bool ok;
  if (coding == FrameCoding::kRangeCoded) {
    std::vector<uint8_t> padded[3];
    for (int k = 0; k < 3; ++k) padded[k] = BitReader::PaddedCopy(streams[3 + k], sizes[3 + k]);
    RangeCodedAxis axes[3] = {{{streams[0], sizes[0]}, {padded[0].data(), sizes[3]}},
                              {{streams[1], sizes[1]}, {padded[1].data(), sizes[4]}},
                              {{streams[2], sizes[2]}, {padded[2].data(), sizes[5]}}};
    ok = decode(axes);
    for (const RangeCodedAxis& a : axes) ok = ok && !a.symbols.overran() && !a.bits.overran();
  } else {
    RansDecoder decoders[3] = {{streams[0], sizes[0]}, {streams[1], sizes[1]}, {streams[2], sizes[2]}};
    ok = decode(decoders);
    for (const RansDecoder& d : decoders) ok = ok && d.Finished();
  }
  return ok;
}

}  // namespace

Status FrameCodec::ShowKeyframeTail(const uint8_t* const* streams, const size_t* sizes, uint64_t unused,
                                    FrameCoding coding) {
  Reset();
  if (!DecodeStreams(streams, sizes, coding, [&](auto* coders) { return DecodeKeyframeTail(coders, unused); }))
    return Status(StatusCode::kCorruptData, "frame 0 does not hold the vertices the header claims");
  return Status::Ok();
}

Status FrameCodec::Decode(const uint8_t* const* streams, const size_t* sizes, const int32_t* prev,
                          bool keyframe, bool fresh, int32_t* cur, FrameCoding coding) {
  if (keyframe || fresh) Reset();
  const Predictor predictor = keyframe ? Predictor::kSpace : predictor_;
  if (!DecodeStreams(streams, sizes, coding,
                     [&](auto* coders) { return Dispatch<false>(predictor, coders, cur, prev); }))
    return Status(StatusCode::kCorruptData, "frame data damaged");
  return Status::Ok();
}

}  // namespace dynapack
