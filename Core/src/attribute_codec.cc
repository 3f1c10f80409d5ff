#include "attribute_codec.h"

#include <algorithm>

#include "residual_contexts.h"

namespace dynapack {
namespace {

constexpr uint32_t kComponentBuckets = 4;  // components 0, 1, 2 and the rest share
constexpr uint32_t kGroupContexts = kComponentBuckets * kComponentContexts;
constexpr uint32_t kContexts = 2 * kGroupContexts;  // full neighbourhood or not
constexpr size_t kChooserSamples = 4096;

inline uint64_t U(int64_t v) { return uint64_t(v); }
inline int64_t S(uint64_t v) { return int64_t(v); }
// floor((x + y) / 2) without overflow: deterministic for any int64 pair.
inline int64_t Mean(int64_t x, int64_t y) { return (x >> 1) + (y >> 1) + (x & y & 1); }

// Prediction of element i, component k (C components), modulo 2^64.
template <ValuePredictor kPredictor>
inline int64_t Predict(Neighbourhood level, uint32_t a, uint32_t b, uint32_t o, const int64_t* cur,
                       const int64_t* prev, size_t i, uint32_t k, uint32_t C) {
  const size_t ia = size_t(a) * C + k, ib = size_t(b) * C + k, io = size_t(o) * C + k;
  if constexpr (kPredictor == ValuePredictor::kTime) {
    return prev[i * C + k];
  } else if constexpr (kPredictor == ValuePredictor::kSpace) {
    switch (level) {
      case Neighbourhood::kTriangle: return S(U(cur[ia]) + U(cur[ib]) - U(cur[io]));
      case Neighbourhood::kEdge: return Mean(cur[ia], cur[ib]);
      case Neighbourhood::kOne: return cur[ia];
      case Neighbourhood::kNone: return i ? cur[(i - 1) * C + k] : 0;
    }
    return 0;
  } else {
    const int64_t before = prev[i * C + k];
    auto change = [&](size_t j) { return S(U(cur[j]) - U(prev[j])); };
    switch (level) {
      case Neighbourhood::kTriangle:
        if constexpr (kPredictor == ValuePredictor::kElp)
          return S(U(before) + U(change(ia)) + U(change(ib)) - U(change(io)));
        else
          return S(U(before) + U(Mean(change(ia), change(ib))));
      case Neighbourhood::kEdge: return S(U(before) + U(Mean(change(ia), change(ib))));
      case Neighbourhood::kOne: return S(U(before) + U(change(ia)));
      case Neighbourhood::kNone: return before;
    }
    return before;
  }
}

// What a residual of magnitude m costs, roughly: its bit length.
inline int CostOf(int64_t r) {
  const uint64_t m = r < 0 ? uint64_t(0) - uint64_t(r) : uint64_t(r);
  return BitLength(m);
}

}  // namespace

const char* ValuePredictorName(ValuePredictor p) {
  switch (p) {
    case ValuePredictor::kSpace: return "space";
    case ValuePredictor::kTime: return "time";
    case ValuePredictor::kElp: return "elp";
    case ValuePredictor::kMean: return "mean";
  }
  return "unknown";
}

AttributeCodec::AttributeCodec(const std::vector<VertexRecord>* records, uint32_t components)
    : components_(components) {
  const uint32_t n = uint32_t(records->size());
  loop_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const VertexRecord& r = (*records)[i];
    LoopElement& e = loop_[i];
    e.level = r.level;
    // Missing neighbours read the sentinel's class memory, which stays 0.
    e.a = r.level >= Neighbourhood::kOne ? r.a : n;
    e.b = r.level >= Neighbourhood::kEdge ? r.b : e.a;
    e.o = r.level == Neighbourhood::kTriangle ? r.o : e.a;
  }
  coders_.resize(components == 1 ? 2 : components);
  Reset();
}

void AttributeCodec::Reset() {
  low_models_.assign(kContexts, ResidualLowModel());
  high_models_.assign(kContexts, ResidualHighModel());
  previous_class_.assign(size_t(components_) * (loop_.size() + 1), ClassMemory{0});
}

ValuePredictor AttributeCodec::Choose(const int64_t* cur, const int64_t* prev) const {
  const size_t n = loop_.size();
  const uint32_t C = components_;
  if (n == 0) return ValuePredictor::kTime;
  const size_t stride = std::max<size_t>(1, n / kChooserSamples);
  uint64_t cost[kNumValuePredictors] = {0, 0, 0, 0};
  for (size_t i = 0; i < n; i += stride) {
    const LoopElement& e = loop_[i];
    for (uint32_t k = 0; k < C; ++k) {
      const int64_t v = cur[i * C + k];
      auto residual = [&](int64_t p) { return S(U(v) - U(p)); };
      cost[0] += CostOf(residual(Predict<ValuePredictor::kSpace>(e.level, e.a, e.b, e.o, cur, prev, i, k, C)));
      if (!prev) continue;
      cost[1] += CostOf(residual(Predict<ValuePredictor::kTime>(e.level, e.a, e.b, e.o, cur, prev, i, k, C)));
      cost[2] += CostOf(residual(Predict<ValuePredictor::kElp>(e.level, e.a, e.b, e.o, cur, prev, i, k, C)));
      cost[3] += CostOf(residual(Predict<ValuePredictor::kMean>(e.level, e.a, e.b, e.o, cur, prev, i, k, C)));
    }
  }
  if (!prev) return ValuePredictor::kSpace;
  // Ties go to the cheaper rule to decode: time, then mean, elp, space.
  ValuePredictor best = ValuePredictor::kTime;
  for (ValuePredictor p : {ValuePredictor::kMean, ValuePredictor::kElp, ValuePredictor::kSpace})
    if (cost[int(p)] < cost[int(best)]) best = p;
  return best;
}

template <bool kEncode, ValuePredictor kPredictor, typename Coder>
bool AttributeCodec::Run(Coder* coders, int64_t* cur, const int64_t* prev) {
  const LoopElement* loop = loop_.data();
  const uint32_t n = uint32_t(loop_.size());
  const uint32_t C = components_;
  ClassMemory* previous_class = previous_class_.data();
  bool corrupt = false;
  for (uint32_t i = 0; i < n; ++i) {
    const LoopElement& e = loop[i];
    const uint32_t group = e.level == Neighbourhood::kTriangle ? 0 : kGroupContexts;
    for (uint32_t k = 0; k < C; ++k) {
      const int64_t predicted = Predict<kPredictor>(e.level, e.a, e.b, e.o, cur, prev, i, k, C);
      const uint32_t own = uint32_t(previous_class[size_t(i) * C + k]);
      const uint32_t a = uint32_t(previous_class[size_t(e.a) * C + k]);
      const uint32_t b = uint32_t(previous_class[size_t(e.b) * C + k]);
      const uint32_t context =
          group + std::min(k, kComponentBuckets - 1) * kComponentContexts + ContextWithin(own, a, b);
      Coder& coder = coders[C == 1 ? (i & 1) : k];
      uint8_t class_and_sign;
      if constexpr (kEncode) {
        class_and_sign = EncodeResidual(coder, low_models_[context], high_models_[context],
                                        S(U(cur[size_t(i) * C + k]) - U(predicted)));
      } else {
        const int64_t residual = DecodeResidual(coder, low_models_[context], high_models_[context],
                                                &class_and_sign, &corrupt, kMaxAttributeResidual);
        cur[size_t(i) * C + k] = S(U(predicted) + U(residual));
      }
      previous_class[size_t(i) * C + k] = ClassMemory(class_and_sign);
    }
  }
  return !corrupt;
}

template <bool kEncode, typename Coder>
bool AttributeCodec::Dispatch(ValuePredictor p, Coder* coders, int64_t* cur, const int64_t* prev) {
  switch (p) {
    case ValuePredictor::kSpace: return Run<kEncode, ValuePredictor::kSpace>(coders, cur, prev);
    case ValuePredictor::kTime: return Run<kEncode, ValuePredictor::kTime>(coders, cur, prev);
    case ValuePredictor::kElp: return Run<kEncode, ValuePredictor::kElp>(coders, cur, prev);
    case ValuePredictor::kMean: return Run<kEncode, ValuePredictor::kMean>(coders, cur, prev);
  }
  return false;
}

std::vector<std::vector<uint8_t>> AttributeCodec::Encode(const int64_t* cur, const int64_t* prev,
                                                         ValuePredictor predictor) {
  if (!prev) {
    zeros_.assign(size_t(components_) * loop_.size(), 0);
    prev = zeros_.data();
  }
  Dispatch<true>(predictor, coders_.data(), const_cast<int64_t*>(cur), prev);
  std::vector<std::vector<uint8_t>> streams;
  for (RansEncoder& e : coders_) streams.push_back(e.Finish());
  return streams;
}

Status AttributeCodec::Decode(const ByteSpan* streams, size_t num_streams, const int64_t* prev,
                              ValuePredictor predictor, int64_t* cur) {
  if (num_streams != coders_.size())
    return Status(StatusCode::kCorruptData, "wrong number of attribute streams");
  if (int(predictor) >= kNumValuePredictors)
    return Status(StatusCode::kCorruptData, "unknown attribute predictor");
  if (!prev) {
    zeros_.assign(size_t(components_) * loop_.size(), 0);
    prev = zeros_.data();
  }
  std::vector<RansDecoder> decoders;
  decoders.reserve(num_streams);
  for (size_t s = 0; s < num_streams; ++s) decoders.emplace_back(streams[s].data, streams[s].size);
  bool ok = Dispatch<false>(predictor, decoders.data(), cur, prev);
  for (const RansDecoder& d : decoders) ok = ok && d.Finished();
  if (!ok) return Status(StatusCode::kCorruptData, "attribute data damaged");
  return Status::Ok();
}

}  // namespace dynapack
