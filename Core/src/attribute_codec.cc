#include "attribute_codec.h"

#include <algorithm>

#include "blend_rule.h"
#include "mean_rule.h"
#include "replica_rule.h"
#include "residual_contexts.h"

namespace dynapack {
namespace {

constexpr uint32_t kComponentBuckets = 4;  // components 0, 1, 2 and the rest share
constexpr uint32_t kGroupContexts = kComponentBuckets * kComponentContexts;
constexpr uint32_t kContexts = 2 * kGroupContexts;  // full neighbourhood or not
// 2.7: the low models of components after the first are chosen by the class
// of the element's previous component too (a vector's residuals are large
// together): 0, 1..2, 3 and up.
constexpr uint32_t kPreviousBuckets = 3;
constexpr uint32_t kLowGroupContexts = kComponentContexts * (1 + (kComponentBuckets - 1) * kPreviousBuckets);
constexpr uint32_t kLowContexts = 2 * kLowGroupContexts;
// 2.7: the high models (a large residual's class) by the whole class of the
// element's last residual and by how far the larger of its neighbours' lies
// from it (-3..3), so that fields coded finely or losslessly, whose
// residuals are large, still have their magnitudes told apart (the low
// model's contexts stop at 5 and 4).
constexpr uint32_t kClassMemoryClasses = 16;  // 0..15
constexpr int kNeighbourReach = 3;
constexpr uint32_t kHighComponentContexts = kClassMemoryClasses * (2 * kNeighbourReach + 1);
constexpr uint32_t kHighContexts = 2 * kComponentBuckets * kHighComponentContexts;
static_assert(format::kBaseRateCap == ResidualLowModel::kBaseRate &&
              format::kFinestRateCap == ResidualLowModel::kFinestRate,
              "the format's rate caps are the models'");
// The chooser looks at one element in kChooserStride, and at no fewer than
// kChooserMinSamples: its cost is then a fixed share of coding's, so time
// stays linear in elements x frames (a fixed count made small meshes slow).
constexpr size_t kChooserStride = 16;
constexpr size_t kChooserMinSamples = 1024;

inline uint64_t U(int64_t v) { return uint64_t(v); }
inline int64_t S(uint64_t v) { return int64_t(v); }

// The space rule on `values` (this frame's or the reference frame's).
inline int64_t SpaceRule(Neighbourhood level, size_t ia, size_t ib, size_t io, const int64_t* values,
                         size_t i, uint32_t k, uint32_t C) {
  switch (level) {
    case Neighbourhood::kTriangle: return S(U(values[ia]) + U(values[ib]) - U(values[io]));
    case Neighbourhood::kEdge: return Mean(values[ia], values[ib]);
    case Neighbourhood::kOne: return values[ia];
    case Neighbourhood::kNone: return i ? values[(i - 1) * C + k] : 0;
  }
  return 0;
}

// Prediction of element i, component k (C components), modulo 2^64.
template <ValuePredictor kPredictor>
inline int64_t Predict(Neighbourhood level, uint32_t a, uint32_t b, uint32_t o, const int64_t* cur,
                       const int64_t* prev, size_t i, uint32_t k, uint32_t C, const ValueRule& rule,
                       FloatBits float_bits) {
  const size_t ia = size_t(a) * C + k, ib = size_t(b) * C + k, io = size_t(o) * C + k;
  if constexpr (kPredictor == ValuePredictor::kRatio) {
    const int64_t space = SpaceRule(level, ia, ib, io, cur, i, k, C);
    return level == Neighbourhood::kTriangle && float_bits != FloatBits::kNone
               ? RatioRule(float_bits, cur[ia], cur[ib], cur[io], space)
               : space;
  } else if constexpr (kPredictor == ValuePredictor::kTime) {
    return prev[i * C + k];
  } else if constexpr (kPredictor == ValuePredictor::kSpace) {
    return SpaceRule(level, ia, ib, io, cur, i, k, C);
  } else if constexpr (kPredictor == ValuePredictor::kBlend) {
    return BlendRule(prev[i * C + k], SpaceRule(level, ia, ib, io, cur, i, k, C),
                     SpaceRule(level, ia, ib, io, prev, i, k, C), rule.change_weight, rule.space_weight);
  } else {
    const int64_t before = prev[i * C + k];
    auto change = [&](size_t j) { return S(U(cur[j]) - U(prev[j])); };
    // One formula for every level with a neighbour (without an edge, b is
    // a, and the mean of a change with itself is that change): one branch.
    if constexpr (kPredictor == ValuePredictor::kMean) return MeanRule(level, cur, prev, ia, ib, i * C + k);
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

}  // namespace

AttributeStream::AttributeStream(const AttributeInfo& attribute, const std::vector<uint32_t>* coding_order,
                                 const std::vector<VertexRecord>* records, uint32_t window,
                                 const AttributeCoding& coding)
    : info(attribute),
      order(coding_order),
      codec(new AttributeCodec(records, attribute.spec.components, coding, LosslessFloats(attribute))),
      values(size_t(attribute.spec.components) * coding_order->size()),
      // The trend rule reads the frame before the reference too.
      held(window + (coding.trend_rule ? 1 : 0), values) {
  mapping.type = attribute.spec.type;
  mapping.step = attribute.step;
  mapping.tolerance = attribute.max_error;
}

AttributeCoding AttributeCodingOf(uint32_t required_features) {
  AttributeCoding coding;
  coding.neighbour_contexts = required_features & format::kFeatureNeighbourContexts;
  coding.ratio_rule = required_features & format::kFeatureRatioRule;
  coding.replica_rule = required_features & format::kFeatureReplicaRule;
  coding.rate_caps = required_features & format::kFeatureRateCaps;
  coding.velocity_rule = required_features & format::kFeatureVelocityRule;
  coding.still_blocks = required_features & format::kFeatureStillBlocks;
  coding.compact_frames = required_features & format::kFeatureCompactFrames;
  coding.trend_rule = required_features & format::kFeatureTrendRule;
  coding.value_tables = required_features & format::kFeatureValueTables;
  coding.lean_frames = required_features & format::kFeatureLeanFrames;
  return coding;
}

FloatBits LosslessFloats(const AttributeInfo& attribute) {
  if (attribute.step > 0) return FloatBits::kNone;  // quantized: integers
  return attribute.spec.type == ValueType::kFloat32   ? FloatBits::k32
         : attribute.spec.type == ValueType::kFloat64 ? FloatBits::k64
                                                      : FloatBits::kNone;
}

AttributeInfo PositionsAttribute(ValueType type) {
  AttributeInfo positions;
  positions.spec.name = "points";
  positions.spec.components = 3;
  positions.spec.type = type;
  return positions;
}

const char* ValuePredictorName(ValuePredictor p) {
  switch (p) {
    case ValuePredictor::kSpace: return "space";
    case ValuePredictor::kTime: return "time";
    case ValuePredictor::kElp: return "elp";
    case ValuePredictor::kMean: return "mean";
    case ValuePredictor::kBlend: return "blend";
    case ValuePredictor::kRatio: return "ratio";
    case ValuePredictor::kReplica: return "replica";
    case ValuePredictor::kVelocity: return "velocity";
  }
  return "unknown";
}

AttributeCodec::AttributeCodec(const std::vector<VertexRecord>* records, uint32_t components,
                               const AttributeCoding& coding, FloatBits floats)
    : components_(components), coding_(coding) {
  SetFloats(floats);
  const uint32_t n = uint32_t(records->size());
  // LowContext is a sum of three terms: the neighbourhood's (low_group),
  // the class memories' (ContextWithin) and the bucket's and previous
  // class's (low_offsets_). The loops add them; the first and last are
  // taken from LowContext here.
  const uint32_t no_within = ContextWithin(0, 0, 0);
  low_offsets_.resize(kComponentBuckets * kLowOffsetRow);
  for (uint32_t bucket = 0; bucket < kComponentBuckets; ++bucket)
    for (uint32_t c = 0; c < 16; ++c) {
      const uint16_t offset = uint16_t(LowContext(coding_.rate_caps, false, bucket, 0, 0, 0, c) - no_within);
      low_offsets_[bucket * kLowOffsetRow + kLowOffsetOfClass + c] = offset;
      // By the low symbol too, for the decoder: the class is then one
      // table lookup fewer away. (Symbol kLowLarger's entry, class 0, is
      // never read: a large residual's offset goes by its class.)
      for (uint32_t symbol = 0; symbol < kLowOffsetOfClass; ++symbol)
        if (ClassPart(kLowSymbols[symbol].class_and_sign) == c) low_offsets_[bucket * kLowOffsetRow + symbol] = offset;
    }
  loop_.resize(n);
  for (uint32_t i = 0; i < n; ++i) {
    const VertexRecord& r = (*records)[i];
    LoopElement& e = loop_[i];
    e.level = r.level;
    e.low_group = uint16_t(
        LowContext(coding_.rate_caps, r.level != Neighbourhood::kTriangle, 0, 0, 0, 0, 0) - no_within);
    // Missing neighbours read the sentinel's class memory, which stays 0.
    e.a = r.level >= Neighbourhood::kOne ? r.a : n;
    e.b = r.level >= Neighbourhood::kEdge ? r.b : e.a;
    e.o = r.level == Neighbourhood::kTriangle ? r.o : e.a;
  }
  coders_.resize(AttributeStreams(components));
  Reset();
}

void AttributeCodec::Reset() {
  low_models_.assign(coding_.rate_caps ? kLowContexts : kContexts, ResidualLowModel());
  high_models_.assign(coding_.rate_caps ? kHighContexts : kContexts, ResidualHighModel());
  rate_cap_ = format::kBaseRateCap;  // the models' after their reset
  previous_class_.assign(size_t(components_) * (loop_.size() + 1), ClassMemory{0});
  // Rows of length models are made when first used: most files use few
  // (a file at a tolerance hardly any), and a keyframe then resets only those.
  length_rows_.clear();
  length_rows_.resize(size_t(kLengthRows) * kComponentBuckets);
  top_bit_models_.assign(kComponentBuckets, TopBitModels());
  sign_models_.assign(coding_.neighbour_contexts ? kComponentBuckets * 2 * kSignContexts : 0, AdaptiveModel<2>());
  last_length_.assign(size_t(components_) * (loop_.size() + 1), LengthMemory{0});  // and the sentinel's
  if (coding_.still_blocks) {
    still_models_.assign(kStillBuckets * 4, AdaptiveModel<2>());
    const size_t blocks = (loop_.size() + format::kStillBlockElements - 1) / format::kStillBlockElements;
    still_memory_.assign(blocks * components_, 0);
  }
}

void AttributeCodec::MakeLengthRow(std::vector<LengthModel>* row) {
  row->resize(kLengthContexts);
  if (rate_cap_ != format::kBaseRateCap) SetRowRateCap(row, rate_cap_);
}

void AttributeCodec::SetRateCap(int cap) {
  if (cap == rate_cap_) return;
  rate_cap_ = cap;
  // Every model of every kind has the same limit (a frame's cap costs a
  // visit to each of some thousands of models).
  const uint16_t limit = AdaptiveModel<2>::CountLimitOf(cap);  // the same for every alphabet
  auto set = [limit](auto& models) {
    for (auto& m : models) m.SetCountLimit(limit);
  };
  set(low_models_);
  set(high_models_);
  for (std::vector<LengthModel>& row : length_rows_) SetRowRateCap(&row, cap);
  for (TopBitModels& t : top_bit_models_) {
    set(t.by_length);
    set(t.by_class);
  }
  set(sign_models_);
  set(still_models_);
}

void AttributeCodec::SetRowRateCap(std::vector<LengthModel>* row, int cap) {
  for (LengthModel& m : *row) {
    m.quarter.SetRateCap(cap);
    for (AdaptiveModel<16>& w : m.within) w.SetRateCap(cap);
  }
}

// The loops add its parts, which the constructor takes from it (low_group,
// low_offsets_); ShowKeyframeTail asks it whole.
uint32_t AttributeCodec::LowContext(bool rate_caps, bool partial, uint32_t k, uint32_t own, uint32_t a, uint32_t b,
                                    uint32_t previous) {
  const uint32_t bucket = std::min(k, kComponentBuckets - 1);
  const uint32_t within = ContextWithin(own, a, b);
  if (!rate_caps) return (partial ? kGroupContexts : 0) + bucket * kComponentContexts + within;
  uint32_t low = (partial ? kLowGroupContexts : 0) + within;
  if (bucket > 0) {
    const uint32_t c = ClassPart(previous);
    const uint32_t previous_bucket = c == 0 ? 0 : c <= 2 ? 1 : 2;
    low += kComponentContexts * (1 + (bucket - 1) * kPreviousBuckets + previous_bucket);
  }
  return low;
}

// Forced inline: the encoder's loops ask it for every value.
__attribute__((always_inline)) inline uint32_t AttributeCodec::HighContext(bool rate_caps, bool partial, uint32_t k,
                                                                           uint32_t own, uint32_t a, uint32_t b) {
  if (!rate_caps) return LowContext(false, partial, k, own, a, b, 0);  // one context for both before 2.7
  const uint32_t bucket = std::min(k, kComponentBuckets - 1);
  const int near = int(std::max(ClassPart(a), ClassPart(b))) - int(ClassPart(own));
  return (partial ? kComponentBuckets * kHighComponentContexts : 0) + bucket * kHighComponentContexts +
         ClassPart(own) * (2 * kNeighbourReach + 1) + uint32_t(kNeighbourReach + std::clamp(near, -kNeighbourReach,
                                                                                         kNeighbourReach));
}

__attribute__((always_inline)) inline AdaptiveModel<2>* AttributeCodec::SignModelAt(AdaptiveModel<2>* models,
                                                                                   uint32_t bucket, bool partial,
                                                                                   uint32_t context) {
  return &models[(bucket * 2 + (partial ? 1 : 0)) * kSignContexts + context];
}

__attribute__((always_inline)) inline uint32_t AttributeCodec::SignContext(uint32_t side, uint32_t own, uint32_t a,
                                                                           uint32_t b) {
  // Per class memory: still, positive or negative.
  auto way = [](uint32_t m) { return ClassPart(m) == 0 ? 0u : 1u + SignPart(m); };
  return side * 27 + way(own) * 9 + way(a) * 3 + way(b);
}

ValueRule AttributeCodec::Choose(const int64_t* cur, const int64_t* prev, const int64_t* offsets) const {
  const size_t n = loop_.size();
  const uint32_t C = components_;
  ValueRule best;
  if (n == 0) return best;
  const size_t stride = std::max<size_t>(1, n / std::max(kChooserMinSamples, n / kChooserStride));
  // Per sampled value: itself, v', and the space rule now and before.
  struct Sample {
    int64_t value, before, space, space_before;
  };
  std::vector<Sample> samples;
  samples.reserve(C * (n / stride + 1));
  uint64_t cost_fixed[kNumValuePredictors] = {0, 0, 0, 0, 0, 0, 0, 0};
  const bool velocity = offsets && prev && VelocityApplies();
  const ValueRule none;
  int64_t replica[3];
  for (size_t i = 0; i < n; i += stride) {
    const LoopElement& e = loop_[i];
    for (uint32_t k = 0; k < C; ++k) {
      const int64_t v = cur[i * C + k];
      auto residual = [&](int64_t p) { return S(U(v) - U(p)); };
      cost_fixed[0] += MagnitudeBits(residual(Predict<ValuePredictor::kSpace>(e.level, e.a, e.b, e.o, cur, prev, i, k, C, none, float_bits_)));
      if (float_bits_ != FloatBits::kNone)
        cost_fixed[5] += MagnitudeBits(residual(Predict<ValuePredictor::kRatio>(e.level, e.a, e.b, e.o, cur, prev, i, k, C, none, float_bits_)));
      if (!prev) continue;
      cost_fixed[1] += MagnitudeBits(residual(prev[i * C + k]));
      cost_fixed[2] += MagnitudeBits(residual(Predict<ValuePredictor::kElp>(e.level, e.a, e.b, e.o, cur, prev, i, k, C, none, float_bits_)));
      cost_fixed[3] += MagnitudeBits(residual(Predict<ValuePredictor::kMean>(e.level, e.a, e.b, e.o, cur, prev, i, k, C, none, float_bits_)));
      if (ReplicaApplies()) {
        if (k == 0) ReplicaPredictions(e, cur, prev, uint32_t(i), replica);
        cost_fixed[6] += MagnitudeBits(residual(replica[k]));
      }
      if (velocity) cost_fixed[7] += MagnitudeBits(residual(S(U(prev[i * C + k]) + U(offsets[i * C + k]))));
      const size_t ia = size_t(e.a) * C + k, ib = size_t(e.b) * C + k, io = size_t(e.o) * C + k;
      samples.push_back({v, prev[i * C + k], SpaceRule(e.level, ia, ib, io, cur, i, k, C),
                         SpaceRule(e.level, ia, ib, io, prev, i, k, C)});
    }
  }
  // The ratio rule, a space rule for lossless floats, wins only where it
  // leaves smaller residuals (it decodes more slowly).
  auto ratio_wins = [&](uint64_t cost) { return float_bits_ != FloatBits::kNone && cost_fixed[5] < cost; };
  if (!prev) {
    best.predictor = ratio_wins(cost_fixed[0]) ? ValuePredictor::kRatio : ValuePredictor::kSpace;
    return best;
  }
  // The blend's weights on a grid (time, ELP and space among them); the
  // fixed rules decode a little faster, so they win ties.
  uint64_t best_cost = ~uint64_t(0);
  auto try_weights = [&](int change, int space) {
    if (change < 0 || space < 0 || change > 2 * kBlendOne || space > 2 * kBlendOne) return;
    uint64_t cost = 0;
    for (const Sample& x : samples)
      cost += MagnitudeBits(S(U(x.value) - U(BlendRule(x.before, x.space, x.space_before, change, space))));
    if (cost < best_cost) {
      best_cost = cost;
      best.predictor = ValuePredictor::kBlend;
      best.change_weight = uint8_t(change);
      best.space_weight = uint8_t(space);
    }
  };
  // A coarse grid, then finer steps around the best point.
  for (int change = 0; change <= 2 * kBlendOne; change += 8)
    for (int space = 0; space <= 2 * kBlendOne; space += 8) try_weights(change, space);
  for (int step : {4, 2, 1}) {
    const int c = best.change_weight, sp = best.space_weight;
    for (int dc = -step; dc <= step; dc += step)
      for (int ds = -step; ds <= step; ds += step)
        if (dc || ds) try_weights(c + dc, sp + ds);
  }
  const bool corner = best.change_weight % kBlendOne == 0 && best.space_weight % kBlendOne == 0;
  if (best.predictor == ValuePredictor::kBlend && corner && best.change_weight + best.space_weight <= kBlendOne) {
    // A corner of the grid is a fixed rule.
    best.predictor = best.change_weight ? ValuePredictor::kElp
                     : best.space_weight ? ValuePredictor::kSpace
                                         : ValuePredictor::kTime;
    best.change_weight = best.space_weight = 0;
  }
  // The fixed rules' best first; the blend's, if it is not a corner, waits
  // (SlowRuleTaken).
  const ValueRule blend = best;
  const uint64_t blend_cost = best.predictor == ValuePredictor::kBlend ? best_cost : ~uint64_t(0);
  if (best.predictor == ValuePredictor::kBlend) best_cost = ~uint64_t(0);
  if (velocity && cost_fixed[7] < best_cost) {
    best_cost = cost_fixed[7];
    best = ValueRule{ValuePredictor::kVelocity, 0, 0};
  }
  for (ValuePredictor p : {ValuePredictor::kTime, ValuePredictor::kMean, ValuePredictor::kElp, ValuePredictor::kSpace})
    if (cost_fixed[int(p)] <= best_cost) {
      best_cost = cost_fixed[int(p)];
      best = ValueRule{p, 0, 0};
    }
  const uint64_t fixed_best = best_cost;
  const bool at_tolerance = float_bits_ == FloatBits::kNone;
  if (SlowRuleTaken(blend_cost, best_cost, fixed_best, kBlendMargin, at_tolerance)) {
    best_cost = blend_cost;
    best = blend;
  }
  if (ReplicaApplies() && SlowRuleTaken(cost_fixed[6], best_cost, fixed_best, kReplicaMargin, at_tolerance)) {
    best_cost = cost_fixed[6];
    best = ValueRule{ValuePredictor::kReplica, 0, 0};
  }
  if (ratio_wins(best_cost)) best = ValueRule{ValuePredictor::kRatio, 0, 0};
  return best;
}

void AttributeCodec::ReplicaPredictions(const LoopElement& e, const int64_t* cur, const int64_t* prev, uint32_t i,
                                        int64_t out[3]) const {
  if (e.level == Neighbourhood::kTriangle && ReplicaRule(replica_floats_, cur, prev, e.a, e.b, e.o, i, out)) return;
  const ValueRule none;
  for (uint32_t k = 0; k < 3; ++k)
    out[k] = Predict<ValuePredictor::kElp>(e.level, e.a, e.b, e.o, cur, prev, i, k, 3, none, replica_floats_);
}

// Forced inline, as the two below: DecodeLarge's calls to them cost a fifth
// of its time.
__attribute__((always_inline)) inline ResidualHighModel& AttributeCodec::HighModelOf(bool partial, uint32_t k,
                                                                                   uint32_t own, uint32_t a,
                                                                                   uint32_t b) {
  return high_models_[HighContext(coding_.rate_caps, partial, k, own, a, b)];
}

template <ValuePredictor kPredictor>
__attribute__((always_inline)) inline AdaptiveModel<2>* AttributeCodec::SignModelOf(
    uint32_t C, uint32_t i, uint32_t k, int64_t predicted, const int64_t* cur, const int64_t* prev, uint32_t own,
    uint32_t a, uint32_t b) {
  if (!coding_.neighbour_contexts) return nullptr;
  const LoopElement& e = loop_[i];
  // The side of the prediction the alternative lies on: the space rule, or
  // for the space predictor the element's value in the reference; none for
  // an element without neighbours (whose keyframe residuals
  // ShowKeyframeTail reads without their values).
  int64_t side = 0;
  if (e.level != Neighbourhood::kNone) {
    const int64_t alternative =
        kPredictor == ValuePredictor::kSpace
            ? prev[size_t(i) * C + k]
            : SpaceRule(e.level, size_t(e.a) * C + k, size_t(e.b) * C + k, size_t(e.o) * C + k, cur, i, k, C);
    side = S(U(alternative) - U(predicted));
  }
  return SignModelAt(sign_models_.data(), std::min(k, kComponentBuckets - 1), e.level != Neighbourhood::kTriangle,
                     SignContext(side == 0 ? 0 : side > 0 ? 1 : 2, own, a, b));
}

__attribute__((always_inline)) inline LengthModel* AttributeCodec::LengthModelOf(uint32_t C, uint32_t i, uint32_t k) {
  const LoopElement& e = loop_[i];
  auto length_at = [this](size_t at) { return LengthOfLast(uint8_t(previous_class_[at]), last_length_[at]); };
  return LengthModelAt(std::min(k, kComponentBuckets - 1),
                       LengthContext(length_at(size_t(i) * C + k), length_at(size_t(e.a) * C + k),
                                     length_at(size_t(e.b) * C + k)));
}

template <ValuePredictor kPredictor, uint32_t kComponents>
AttributeCodec::LargeResidual AttributeCodec::DecodeLarge(RansDecoder& rc, uint32_t i, uint32_t k, int64_t predicted,
                                                          const int64_t* cur, const int64_t* prev, bool* corrupt) {
  const LoopElement& e = loop_[i];
  const uint32_t C = kComponents ? kComponents : components_;
  const size_t at = size_t(i) * C + k;
  const uint32_t own = uint32_t(previous_class_[at]);
  const uint32_t a = uint32_t(previous_class_[size_t(e.a) * C + k]);
  const uint32_t b = uint32_t(previous_class_[size_t(e.b) * C + k]);
  LargeResidual r;
  r.value = DecodeLargeAttributeResidual(
      rc, HighModelOf(e.level != Neighbourhood::kTriangle, k, own, a, b),
      SignModelOf<kPredictor>(C, i, k, predicted, cur, prev, own, a, b), [&] { return LengthModelOf(C, i, k); },
      &top_bit_models_[std::min(k, kComponentBuckets - 1)], &last_length_[at], &r.class_and_sign, corrupt);
  return r;
}

template <bool kEncode, ValuePredictor kPredictor, uint32_t kComponents, bool kSingle, typename Coder>
bool AttributeCodec::Run(Coder* coders, int64_t* cur, const int64_t* prev, const ValueRule& rule) {
  const LoopElement* loop = loop_.data();
  const uint32_t n = uint32_t(loop_.size());
  // A constant for one and three components, so that each value's indexing
  // and its component's models fold into the loop.
  const uint32_t C = kComponents ? kComponents : components_;
  ClassMemory* previous_class = previous_class_.data();
  LengthMemory* last_length = last_length_.data();
  ResidualLowModel* low_models = low_models_.data();
  const uint16_t* low_offsets = low_offsets_.data();
  // The members the loops read, in locals: the loops' stores could alias
  // the members, which would then be loaded again for every value.
  const bool blocks = coding_.still_blocks;
  const FloatBits float_bits = float_bits_;
  const int64_t* const offsets = offsets_;
  TopBitModels* const top_models = top_bit_models_.data();
  const ValueRule weights = rule;  // the blend's
  bool corrupt = false;
  // kReplica, and kMean of three components: the element's three
  // predictions, made at component 0.
  int64_t three[3];
  // The low models' offset for the element's next component, by the class
  // of this one (LowContext's previous): set by each value of component k
  // for k + 1.
  uint32_t next_low_offset = 0;
  // Component k + 1's offset at `index` of its row: a small residual's low
  // symbol, or class_index of component k's class and sign (a still
  // value's is 0).
  auto next_low_offset_at = [low_offsets](uint32_t k, uint32_t index) __attribute__((always_inline)) {
    return low_offsets[std::min(k + 1, kComponentBuckets - 1) * kLowOffsetRow + index];
  };
  auto class_index = [](uint32_t class_and_sign) { return kLowOffsetOfClass + ClassPart(class_and_sign); };
  // The prediction of element i, component k; asked once per value, in
  // coding order (Replica's three, and the mean rule's of three components,
  // are made at component 0).
  auto predict = [&](uint32_t i, uint32_t k) __attribute__((always_inline)) -> int64_t {
    if constexpr (kPredictor == ValuePredictor::kReplica) {
      if (k == 0) ReplicaPredictions(loop[i], cur, prev, i, three);
      return three[k];
    } else if constexpr (kPredictor == ValuePredictor::kVelocity) {
      return S(U(prev[size_t(i) * C + k]) + U(offsets[size_t(i) * C + k]));
    } else if constexpr (kPredictor == ValuePredictor::kMean && kComponents == 3) {
      if (k == 0) MeanRule3(loop[i].level, loop[i].a, loop[i].b, cur, prev, i, three);
      return three[k];
    } else {
      const LoopElement& e = loop[i];
      return Predict<kPredictor>(e.level, e.a, e.b, e.o, cur, prev, i, k, C, weights, float_bits);
    }
  };
  // 2.9, the encoder: the predictions of the block its look (below) made,
  // which the coding then reads instead of making them again.
  std::vector<int64_t> looked_predictions(kEncode ? size_t(C) * format::kStillBlockElements : 0);
  uint32_t looked_begin = 0;
  // One value: element i, component k, on `coder`; inlined, so that k is a
  // constant at each call (a call per value cost a third of decoding). A
  // residual past the low model goes out of line with the value's indices
  // only, and finds its models there (DecodeLarge): a small residual, the
  // common one, then keeps nothing in memory for them.
  auto value = [&](Coder& coder, uint32_t i, uint32_t k) __attribute__((always_inline)) {
    const LoopElement& e = loop[i];
    int64_t predicted;
    if constexpr (kEncode)
      predicted = blocks ? looked_predictions[size_t(i - looked_begin) * C + k] : predict(i, k);
    else
      predicted = predict(i, k);
    const size_t at = size_t(i) * C + k;
    const uint32_t own = uint32_t(previous_class[at]);
    const uint32_t a = uint32_t(previous_class[size_t(e.a) * C + k]);
    const uint32_t b = uint32_t(previous_class[size_t(e.b) * C + k]);
    // LowContext(rate_caps, partial, k, own, a, b, component k - 1's class).
    const uint32_t bucket = std::min(k, kComponentBuckets - 1);
    const bool has_next = k + 1 < C;
    ResidualLowModel& low = low_models[e.low_group + ContextWithin(own, a, b) + (k > 0 ? next_low_offset : 0)];
    uint8_t class_and_sign;
    if constexpr (kEncode) {
      auto high_model = [&]() -> ResidualHighModel& {
        return HighModelOf(e.level != Neighbourhood::kTriangle, k, own, a, b);
      };
      auto sign_model = [&] { return SignModelOf<kPredictor>(C, i, k, predicted, cur, prev, own, a, b); };
      auto length_model = [&] { return LengthModelOf(C, i, k); };
      class_and_sign =
          EncodeAttributeResidual(coder, low, high_model, sign_model, length_model,
                                  &top_models[bucket], &last_length[at],
                                  S(U(cur[at]) - U(predicted)));
      if (has_next) next_low_offset = next_low_offset_at(k, class_index(class_and_sign));
    } else {
      // Where component k + 1's low offset is in its row: by this low
      // symbol, or past it by the class.
      uint32_t offset_index = kLowOffsetOfClass;
      auto large = [&](RansDecoder& slow) {
        const LargeResidual r = DecodeLarge<kPredictor, kComponents>(slow, i, k, predicted, cur, prev, &corrupt);
        class_and_sign = r.class_and_sign;
        offset_index = class_index(r.class_and_sign);
        return r.value;
      };
      auto small = [&](int symbol) { offset_index = uint32_t(symbol); };
      const int64_t residual = DecodeAttributeResidual(coder, low, large, small, &class_and_sign);
      cur[at] = S(U(predicted) + U(residual));
      if (has_next) next_low_offset = next_low_offset_at(k, offset_index);
    }
    previous_class[at] = ClassMemory(class_and_sign);
  };
  // A value of a still block (2.9): its prediction, and memories of a zero
  // residual, as value() would leave them.
  auto still = [&](uint32_t i, uint32_t k) __attribute__((always_inline)) {
    const size_t at = size_t(i) * C + k;
    if constexpr (!kEncode) cur[at] = predict(i, k);  // the encoder's look made it
    previous_class[at] = ClassMemory(0);
    if (k + 1 < C) next_low_offset = next_low_offset_at(k, class_index(0));
  };
  // 2.9: per component, whether the block is still (block 0's context:
  // the block before it was not).
  block_still_.assign(C, 0);
  uint8_t* block_still = block_still_.data();
  // The encoder's look first: which components of the block [begin, end)
  // have only zero residuals, with the block's predictions kept for its
  // coding (asked in coding order, which Replica's need).
  std::vector<uint8_t> looked(kEncode ? C : 0);
  auto look = [&](uint32_t begin, uint32_t end) {
    looked_begin = begin;
    for (uint32_t k = 0; k < C; ++k) looked[k] = 1;
    for (uint32_t i = begin; i < end; ++i)
      for (uint32_t k = 0; k < C; ++k) {
        const int64_t p = predict(i, k);
        looked_predictions[size_t(i - begin) * C + k] = p;
        if (cur[size_t(i) * C + k] != p) looked[k] = 0;
      }
  };
  // The still symbol of the block at `begin`, component k, on `coder`.
  auto block = [&](Coder& coder, uint32_t begin, uint32_t k) __attribute__((always_inline)) {
    uint8_t& last_time = still_memory_[size_t(begin / format::kStillBlockElements) * C + k];
    AdaptiveModel<2>& model = StillModel(k, block_still[k], last_time);
    if constexpr (kEncode) {
      block_still[k] = looked[k];
      coder.Encode(model, block_still[k]);
    } else {
      block_still[k] = uint8_t(coder.Decode(model));
    }
    last_time = block_still[k];
  };
  // Opens the block [begin, end): the encoder's look, then each component's
  // still symbol on coder_of(k) (the shapes below hold their coders apart).
  auto open_block = [&](uint32_t begin, uint32_t end, auto coder_of) __attribute__((always_inline)) {
    if constexpr (kEncode) look(begin, end);
    for (uint32_t k = 0; k < C; ++k) block(coder_of(k), begin, k);
  };
  // Without still blocks, one span of all the elements: the loops are then
  // those of files before 2.9, with no step at each block.
  const uint32_t span = blocks ? format::kStillBlockElements : std::max(n, 1u);

  // Local coders, not an array: the compiler then keeps the decoders' state
  // in registers (as the frame codec does).
  // (2.10) A small frame on one stream runs the same loops, with its one
  // coder as each of theirs: the values are in the same order (the *_own
  // coders are then left unused).
  if constexpr (kComponents == 1) {
    Coder even = std::move(coders[0]), odd_own = std::move(coders[kSingle ? 0 : 1]);
    Coder& odd = kSingle ? even : odd_own;
    for (uint32_t begin = 0; begin < n; begin += span) {
      const uint32_t end = std::min(n, begin + span);
      if (blocks) {
        open_block(begin, end, [&](uint32_t) -> Coder& { return even; });
        if (block_still[0]) {
          for (uint32_t i = begin; i < end; ++i) still(i, 0);
          continue;
        }
      }
      uint32_t i = begin;
      for (; i + 1 < end; i += 2) {
        value(even, i, 0);
        value(odd, i + 1, 0);
      }
      if (i < end) value(even, i, 0);
    }
    coders[0] = std::move(even);
    if constexpr (!kSingle) coders[1] = std::move(odd);
  } else if constexpr (kComponents == 3) {
    Coder x = std::move(coders[0]), y_own = std::move(coders[kSingle ? 0 : 1]),
          z_own = std::move(coders[kSingle ? 0 : 2]);
    Coder& y = kSingle ? x : y_own;
    Coder& z = kSingle ? x : z_own;
    for (uint32_t begin = 0; begin < n; begin += span) {
      const uint32_t end = std::min(n, begin + span);
      if (blocks) {
        open_block(begin, end, [&](uint32_t k) -> Coder& { return k == 0 ? x : k == 1 ? y : z; });
        // In locals: the loops' byte stores could otherwise alias them.
        const bool sx = block_still[0], sy = block_still[1], sz = block_still[2];
        if (sx || sy || sz) {
          for (uint32_t i = begin; i < end; ++i) {
            if (sx) still(i, 0); else value(x, i, 0);
            if (sy) still(i, 1); else value(y, i, 1);
            if (sz) still(i, 2); else value(z, i, 2);
          }
          continue;
        }
      }
      for (uint32_t i = begin; i < end; ++i) {
        value(x, i, 0);
        value(y, i, 1);
        value(z, i, 2);
      }
    }
    coders[0] = std::move(x);
    if constexpr (!kSingle) {
      coders[1] = std::move(y);
      coders[2] = std::move(z);
    }
  } else {
    // Any other count. Coder 0 in a local, as the loops above: with one
    // stream its state then stays in registers (through `coders` each
    // step stored and loaded it).
    Coder first = std::move(coders[0]);
    auto coder_of = [&](uint32_t k) __attribute__((always_inline)) -> Coder& {
      return kSingle || k == 0 ? first : coders[k];
    };
    for (uint32_t begin = 0; begin < n; begin += span) {
      const uint32_t end = std::min(n, begin + span);
      if (blocks) open_block(begin, end, coder_of);
      for (uint32_t i = begin; i < end; ++i)
        for (uint32_t k = 0; k < C; ++k)
          if (blocks && block_still[k])
            still(i, k);
          else
            value(coder_of(k), i, k);
    }
    coders[0] = std::move(first);
  }
  return !corrupt;
}

template <bool kEncode, ValuePredictor kPredictor, typename Coder>
bool AttributeCodec::RunFor(Coder* coders, int64_t* cur, const int64_t* prev, const ValueRule& rule) {
  if constexpr (kPredictor == ValuePredictor::kReplica) {  // three components only
    if (components_ != 3) return false;
    return RunOn<kEncode, kPredictor, 3>(coders, cur, prev, rule);
  }
  // Three components, or any with the trend rule.
  if (kPredictor == ValuePredictor::kVelocity && !VelocityApplies()) return false;
  switch (components_) {
    case 1: return RunOn<kEncode, kPredictor, 1>(coders, cur, prev, rule);
    case 3: return RunOn<kEncode, kPredictor, 3>(coders, cur, prev, rule);
    default: return RunOn<kEncode, kPredictor, 0>(coders, cur, prev, rule);
  }
}

template <bool kEncode, typename Coder>
bool AttributeCodec::Dispatch(const ValueRule& rule, Coder* coders, int64_t* cur, const int64_t* prev) {
  switch (rule.predictor) {
    case ValuePredictor::kSpace: return RunFor<kEncode, ValuePredictor::kSpace>(coders, cur, prev, rule);
    case ValuePredictor::kTime: return RunFor<kEncode, ValuePredictor::kTime>(coders, cur, prev, rule);
    case ValuePredictor::kElp: return RunFor<kEncode, ValuePredictor::kElp>(coders, cur, prev, rule);
    case ValuePredictor::kMean: return RunFor<kEncode, ValuePredictor::kMean>(coders, cur, prev, rule);
    case ValuePredictor::kBlend: return RunFor<kEncode, ValuePredictor::kBlend>(coders, cur, prev, rule);
    case ValuePredictor::kRatio: return RunFor<kEncode, ValuePredictor::kRatio>(coders, cur, prev, rule);
    case ValuePredictor::kReplica: return RunFor<kEncode, ValuePredictor::kReplica>(coders, cur, prev, rule);
    case ValuePredictor::kVelocity: return RunFor<kEncode, ValuePredictor::kVelocity>(coders, cur, prev, rule);
  }
  return false;
}

std::vector<std::vector<uint8_t>> AttributeCodec::Encode(const int64_t* cur, const int64_t* prev,
                                                         const ValueRule& rule, const int64_t* offsets) {
  // A keyframe's reference, only while it is coded (keyframes are rare;
  // its 8 bytes a value would otherwise stay for the whole file).
  std::vector<int64_t> zeros;
  if (!prev) {
    zeros.assign(size_t(components_) * loop_.size(), 0);
    prev = zeros.data();
  }
  single_ = SingleStream();
  const size_t streams_used = size_t(num_streams());
  // About a step a value, shared by the streams; a few values take more.
  const size_t steps = size_t(components_) * loop_.size() / streams_used;
  for (size_t s = 0; s < streams_used; ++s) coders_[s].Reserve(steps + steps / 8 + 16);
  SetRateCap(rule.rate_cap);  // the encoder names only caps its file has
  offsets_ = offsets;  // the encoder asks for the velocity rule only with its offsets
  Dispatch<true>(rule, coders_.data(), const_cast<int64_t*>(cur), prev);
  offsets_ = nullptr;
  if (single_ && coding_.lean_frames) last_steps_ = coders_[0].steps();
  std::vector<std::vector<uint8_t>> streams;
  for (size_t s = 0; s < streams_used; ++s) streams.push_back(coders_[s].Finish());
  single_ = false;
  return streams;
}

Status AttributeCodec::CheckRule(const ValueRule& rule, const int64_t* prev, const int64_t* offsets) const {
  if (UnknownPredictor(rule.predictor) || rule.change_weight > 2 * kBlendOne || rule.space_weight > 2 * kBlendOne)
    return Status(StatusCode::kCorruptData, "unknown attribute predictor");
  if (UnknownRateCap(rule.rate_cap)) return Status(StatusCode::kCorruptData, "unknown attribute rate cap");
  if (rule.predictor == ValuePredictor::kVelocity && (!prev || !offsets))
    return Status(StatusCode::kCorruptData, "the velocity rule without a reference frame or its source");
  return Status::Ok();
}

bool AttributeCodec::DecodeOn(RansDecoder* decoders, bool single, const int64_t* prev, const ValueRule& rule,
                              int64_t* cur, const int64_t* offsets) {
  SetRateCap(rule.rate_cap);
  std::vector<int64_t> zeros;  // as in Encode
  if (!prev) {
    zeros.assign(size_t(components_) * loop_.size(), 0);
    prev = zeros.data();
  }
  offsets_ = offsets;
  single_ = single;
  const bool ok = Dispatch<false>(rule, decoders, cur, prev);
  offsets_ = nullptr;
  single_ = false;
  return ok;
}

Status AttributeCodec::DecodeShared(RansDecoder* shared, const int64_t* prev, const ValueRule& rule, int64_t* cur,
                                    const int64_t* offsets) {
  if (!SingleStream()) return Status(StatusCode::kCorruptData, "wrong number of attribute streams");
  Status s = CheckRule(rule, prev, offsets);
  if (!s.ok()) return s;
  if (!DecodeOn(shared, true, prev, rule, cur, offsets) || shared->overran())
    return Status(StatusCode::kCorruptData, "attribute data damaged");
  return Status::Ok();
}

Status AttributeCodec::Decode(const ByteSpan* streams, size_t num_streams, const int64_t* prev,
                              const ValueRule& rule, int64_t* cur, const int64_t* offsets) {
  if (num_streams != size_t(this->num_streams()))
    return Status(StatusCode::kCorruptData, "wrong number of attribute streams");
  Status checked = CheckRule(rule, prev, offsets);
  if (!checked.ok()) return checked;
  std::vector<RansDecoder> decoders = Decoders(streams, num_streams);
  bool ok = DecodeOn(decoders.data(), num_streams == 1, prev, rule, cur, offsets);
  for (const RansDecoder& d : decoders) ok = ok && d.Finished();
  if (!ok) return Status(StatusCode::kCorruptData, "attribute data damaged");
  return Status::Ok();
}

std::vector<RansDecoder> AttributeCodec::Decoders(const ByteSpan* streams, size_t num_streams) {
  std::vector<RansDecoder> decoders;
  decoders.reserve(num_streams);
  for (size_t s = 0; s < num_streams; ++s) decoders.emplace_back(streams[s].data, streams[s].size);
  return decoders;
}

Status AttributeCodec::ShowKeyframeTail(const ByteSpan* streams, size_t num_streams, const ValueRule& rule,
                                        uint64_t unused) {
  const uint32_t n = uint32_t(loop_.size()), C = components_;
  // The streams hold every element, the unused ones too.
  const bool single = OneStream(coding_, C, n + unused);
  if (num_streams != (single ? 1 : coders_.size()) || UnknownPredictor(rule.predictor) || UnknownRateCap(rule.rate_cap) ||
      rule.predictor == ValuePredictor::kVelocity)  // a keyframe has no reference
    return Status(StatusCode::kCorruptData, "wrong number of attribute streams");
  Reset();
  SetRateCap(rule.rate_cap);
  std::vector<int64_t> cur(size_t(C) * (n + 1)), zeros(size_t(C) * n, 0);
  std::vector<RansDecoder> decoders = Decoders(streams, num_streams);
  single_ = single;
  bool ok = Dispatch<false>(rule, decoders.data(), cur.data(), zeros.data());
  single_ = false;
  // Elements without neighbours read the sentinel's class (0); their own
  // last class and length a keyframe has reset.
  bool corrupt = false;
  uint8_t class_and_sign = 0;
  // 2.9: the tail goes on in the last block Run coded, then in blocks of
  // its own, whose memories a keyframe has reset.
  std::vector<uint8_t> still(block_still_);
  still.resize(C, 0);
  for (uint64_t i = n; i < n + unused; ++i) {
    if (i % 4096 == 0)
      for (const RansDecoder& d : decoders)
        if (d.overran()) return Status(StatusCode::kCorruptData, "frame 0 does not hold the vertices the header claims");
    if (coding_.still_blocks && i % format::kStillBlockElements == 0)
      for (uint32_t k = 0; k < C; ++k)
        still[k] = uint8_t(decoders[C == 1 || single ? 0 : k].Decode(StillModel(k, still[k], 0)));
    for (uint32_t k = 0; k < C; ++k) {
      if (coding_.still_blocks && still[k]) {
        class_and_sign = 0;
        continue;
      }
      const uint32_t bucket = std::min(k, kComponentBuckets - 1);
      // The previous component's class and sign: this element's, just read.
      const uint32_t low = LowContext(coding_.rate_caps, true, k, 0, 0, 0, k > 0 ? class_and_sign : 0);
      const uint32_t high = HighContext(coding_.rate_caps, true, k, 0, 0, 0);
      LengthMemory last_length{0};
      // No neighbours: the sentinel's memories (0), and no side.
      auto large = [&](RansDecoder& slow) {
        return DecodeLargeAttributeResidual(
            slow, high_models_[high],
            coding_.neighbour_contexts ? SignModelAt(sign_models_.data(), bucket, true, SignContext(0, 0, 0, 0))
                                       : nullptr,
            [&]() { return LengthModelAt(bucket, LengthContext(0, 0, 0)); }, &top_bit_models_[bucket], &last_length,
            &class_and_sign, &corrupt);
      };
      DecodeAttributeResidual(decoders[single ? 0 : C == 1 ? i % 2 : k], low_models_[low], large, [](int) {},
                              &class_and_sign);
    }
  }
  for (const RansDecoder& d : decoders) ok = ok && d.Finished();
  if (!ok || corrupt) return Status(StatusCode::kCorruptData, "frame 0 does not hold the vertices the header claims");
  return Status::Ok();
}

}  // namespace dynapack
