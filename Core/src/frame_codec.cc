#include "frame_codec.h"

#include <algorithm>

#include "format.h"
#include "predictors.h"

namespace dynapack {

FrameCodec::FrameCodec(const std::vector<VertexRecord>* records, Predictor predictor)
    : records_(records), predictor_(predictor) {
  Reset();
}

void FrameCodec::Reset() {
  models_.assign(kContexts, ResidualModel());
  previous_class_.assign(3 * records_->size(), ClassMemory{0});
}

template <bool kEncode, Predictor kPredictor, typename Coder, typename Bits>
bool FrameCodec::Run(Coder* coder, Bits* bits, int32_t* cur, const int32_t* prev) {
  const VertexRecord* records = records_->data();
  const uint32_t n = uint32_t(records_->size());
  ClassMemory* previous_class = previous_class_.data();
  ResidualModel* models = models_.data();
  bool corrupt = false;
  int64_t out_of_range = 0;
  // Local copies of the three axes' coders: with the axis loop unrolled their
  // state stays in registers instead of going through memory every symbol.
  Coder c[3] = {coder[0], coder[1], coder[2]};
  Bits b[3] = {bits[0], bits[1], bits[2]};
  for (uint32_t i = 0; i < n; ++i) {
    const VertexRecord& r = records[i];
    int64_t predicted[3] = {0, 0, 0};
    switch (kPredictor) {
      case Predictor::kSpace: PredictSpace(r, cur, i, predicted); break;
      case Predictor::kTime: PredictTime(prev, i, predicted); break;
      case Predictor::kElp: PredictElp(r, cur, prev, i, predicted); break;
      case Predictor::kReplica: PredictReplica(r, cur, prev, i, predicted); break;
    }
    constexpr int kGroup = 3 * kClassBuckets * kNeighbourBuckets * kSignStates;
    const int group = r.level == Neighbourhood::kTriangle ? 0 : kGroup;
    const bool has_a = r.level != Neighbourhood::kNone;
    const bool has_b = r.level >= Neighbourhood::kEdge;
#pragma GCC unroll 3
    for (int k = 0; k < 3; ++k) {
      ClassMemory& memory = previous_class[3 * i + k];
      const int own = int(memory);
      const int a = has_a ? int(previous_class[3 * r.a + k]) : 0;
      const int b_class = has_b ? int(previous_class[3 * r.b + k]) & 15 : 0;
      const int neighbour_bucket = std::min(std::max(a & 15, b_class), kNeighbourBuckets - 1);
      // Which way: neighbour a this frame, else the vertex last frame.
      const int hint = (a & 15) ? a : own;
      const int direction = (hint & 15) == 0 ? 0 : 1 + (hint >> 4);
      ResidualModel& model =
          models[group + ((k * kClassBuckets + std::min(own & 15, kClassBuckets - 1)) *
                              kNeighbourBuckets + neighbour_bucket) * kSignStates + direction];
      int cls;
      int64_t residual;
      if constexpr (kEncode) {
        residual = int64_t(cur[3 * i + k]) - predicted[k];
        cls = EncodeResidual(c[k], b[k], model, residual);
      } else {
        residual = DecodeResidual(c[k], b[k], model, &cls, &corrupt);
        const int64_t q = predicted[k] + residual;
        // Out-of-range values only come from corrupt data; flag, don't branch.
        out_of_range |= (q + format::kMaxQuantized) >> 31;
        cur[3 * i + k] = int32_t(q);
      }
      memory = ClassMemory(cls | (residual < 0) << 4);
    }
  }
  for (int k = 0; k < 3; ++k) {
    coder[k] = c[k];
    bits[k] = b[k];
  }
  return !corrupt && out_of_range == 0;
}

template <bool kEncode, typename Coder, typename Bits>
bool FrameCodec::Dispatch(Predictor p, Coder* coder, Bits* bits, int32_t* cur,
                          const int32_t* prev) {
  switch (p) {
    case Predictor::kSpace: return Run<kEncode, Predictor::kSpace>(coder, bits, cur, prev);
    case Predictor::kTime: return Run<kEncode, Predictor::kTime>(coder, bits, cur, prev);
    case Predictor::kElp: return Run<kEncode, Predictor::kElp>(coder, bits, cur, prev);
    case Predictor::kReplica: return Run<kEncode, Predictor::kReplica>(coder, bits, cur, prev);
  }
  return false;
}

std::vector<std::vector<uint8_t>> FrameCodec::Encode(const int32_t* cur, const int32_t* prev,
                                                     bool keyframe, bool fresh) {
  if (keyframe || fresh) Reset();
  RangeEncoder coders[3];
  BitWriter bits[3];
  Dispatch<true>(keyframe ? Predictor::kSpace : predictor_, coders, bits,
                 const_cast<int32_t*>(cur), prev);
  std::vector<std::vector<uint8_t>> streams;
  for (RangeEncoder& c : coders) streams.push_back(c.Finish());
  for (BitWriter& b : bits) streams.push_back(b.Finish());
  return streams;
}

Status FrameCodec::Decode(const uint8_t* const* streams, const size_t* sizes, const int32_t* prev,
                          bool keyframe, bool fresh, int32_t* cur) {
  if (keyframe || fresh) Reset();
  RangeDecoder coders[3] = {{streams[0], sizes[0]}, {streams[1], sizes[1]}, {streams[2], sizes[2]}};
  std::vector<uint8_t> padded[3];
  for (int k = 0; k < 3; ++k) padded[k] = BitReader::PaddedCopy(streams[3 + k], sizes[3 + k]);
  BitReader bits[3] = {{padded[0].data(), sizes[3]}, {padded[1].data(), sizes[4]},
                       {padded[2].data(), sizes[5]}};
  bool ok = Dispatch<false>(keyframe ? Predictor::kSpace : predictor_, coders, bits, cur, prev);
  for (int k = 0; k < 3; ++k) ok = ok && !coders[k].overran() && !bits[k].overran();
  if (!ok) return Status(StatusCode::kCorruptData, "frame data damaged");
  return Status::Ok();
}

}  // namespace dynapack
