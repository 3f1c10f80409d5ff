// One frame of an N-component attribute: the frame codec's scheme (a walk
// order in which each element has earlier neighbours a, b, o; space-time
// predictors; residuals in context-modelled rANS streams) on 64-bit
// integers, so that it carries point arrays, cell arrays and bit-exact
// positions alike. The integers come from value_mapping.h.
//
// The encoder picks each frame's predictor by the residuals it would leave
// on a sample of the elements, so a field that is smooth in space, in time
// or in both is coded by the rule that fits it, with no tuned constants.
#ifndef DYNAPACK_ATTRIBUTE_CODEC_H_
#define DYNAPACK_ATTRIBUTE_CODEC_H_

#include <dynapack/dynapack.h>

#include <algorithm>
#include <vector>

#include "container.h"
#include "format.h"
#include "frame_ring.h"
#include "rans_coder.h"
#include "attribute_residuals.h"
#include "ratio_rule.h"
#include "residual_coder.h"
#include "traversal.h"
#include "value_mapping.h"

namespace dynapack {

// The prediction of element i, component k, from its neighbours a, b, o
// (their values v this frame and v' in the reference frame; v' = 0 at a
// keyframe), all arithmetic modulo 2^64:
enum class ValuePredictor : uint8_t {
  kSpace = 0,  // a + b - o; (a + b) >> 1 with a and b; a; the previous element
  kTime = 1,   // v'(i)
  kElp = 2,    // v'(i) + the change of a + b - o (or of the mean of a and b, or of a)
  kMean = 3,   // v'(i) + the mean change of a and b (or the change of a)
  // v'(i) + (A (s - s') + B (s - v'(i))) / 16, s and s' the space rule in
  // this frame and the reference frame: time (A = B = 0), ELP (16, 0) and
  // space (0, 16) are its corners; the encoder fits A and B to the frame.
  kBlend = 4,
  // Lossless floats (format 2.5, kFeatureRatioRule): a * b / o on the float
  // values (ratio_rule.h); the space rule elsewhere.
  kRatio = 5,
  // Three components (format 2.6, kFeatureReplicaRule): the paper's Replica
  // on the values (replica_rule.h); ELP where it does not apply.
  kReplica = 6,
  // Three components (format 2.8, kFeatureVelocityRule): v'(i) + d(i), d a
  // per-frame offset field the caller gives (velocity_rule.h: a weight times
  // another attribute's values in the reference frame, a velocity); from
  // 2.11 (kFeatureTrendRule) any attribute, d a weight times its own change
  // into the reference frame (the trend rule).
  kVelocity = 7,
};
constexpr int kNumValuePredictors = 8;
constexpr int kBlendOne = 16;  // the weights' unit
const char* ValuePredictorName(ValuePredictor p);

// A frame's rule: the predictor, the blend's weights (0..32), and (2.7) the
// finest rate of the models while they code the frame.
struct ValueRule {
  ValuePredictor predictor = ValuePredictor::kTime;
  uint8_t change_weight = 0, space_weight = 0;  // A, B of kBlend
  uint8_t rate_cap = format::kBaseRateCap;      // 5..7; 5 before 2.7
  // kVelocity: the attribute whose values make the offsets, and their weight.
  uint32_t source = 0;
  double weight = 0;
  // 2.14, the kinematic rule: the source's values in this frame too, at
  // now_weight (the caller's offsets carry them; the codec reads offsets).
  bool now = false;
  double now_weight = 0;
};

// The chooser's test for a rule that decodes more slowly than the fixed
// ones (the blend: about 1.5x their instructions per value; Replica: about
// 2.8x): its estimated cost must be below the best so far and, on integer
// codes (values quantized at a tolerance, integer arrays), below the fixed
// rules' best by more than 1/margin of it. The estimate counts the
// residuals' magnitudes, not the bytes the context coder makes of them,
// and is a few percent off either way there; lossless floats' residuals
// are mostly raw bits, which it counts closely, and they decode slowly
// whatever the rule.
inline bool SlowRuleTaken(uint64_t cost, uint64_t best, uint64_t fixed_best, uint64_t margin, bool at_tolerance) {
  return cost < best && cost < fixed_best - (at_tolerance ? fixed_best / margin : 0);
}
constexpr uint64_t kBlendMargin = 64;
constexpr uint64_t kReplicaMargin = 16;

// The attribute coding features a file has (HEAD's feature bits).
struct AttributeCoding {
  bool neighbour_contexts = false;  // 2.5, kFeatureNeighbourContexts
  bool ratio_rule = false;          // 2.5, kFeatureRatioRule: predictor 5
  bool replica_rule = false;        // 2.6, kFeatureReplicaRule: predictor 6
  // 2.7, kFeatureRateCaps: rate caps above 5, and the contexts of the
  // previous component's class and of wider classes for the high models.
  bool rate_caps = false;
  bool velocity_rule = false;  // 2.8, kFeatureVelocityRule: predictor 7
  bool still_blocks = false;   // 2.9, kFeatureStillBlocks
  bool compact_frames = false;  // 2.10, kFeatureCompactFrames: small frames on one stream
  bool trend_rule = false;      // 2.11, kFeatureTrendRule: predictor 7 on any attribute
  bool value_tables = false;    // 2.12, kFeatureValueTables (value_table.h)
  bool lean_frames = false;     // 2.13, kFeatureLeanFrames: one-stream attributes share a stream
};
// The features of a file's HEAD.
AttributeCoding AttributeCodingOf(uint32_t required_features);

// Streams of a frame: one per component (two for one component, elements
// alternating, so that a scalar decodes on two chains at once).
constexpr uint32_t AttributeStreams(uint32_t components) { return components == 1 ? 2 : components; }
// 2.10: a frame of fewer than format::kSingleStreamValues values codes them
// on one stream.
inline bool OneStream(const AttributeCoding& coding, uint32_t components, uint64_t elements) {
  return coding.compact_frames && uint64_t(components) * elements < format::kSingleStreamValues;
}

class AttributeCodec {
 public:
  // records: per coding index, its neighbours (coding indices).
  // coding: the file's attribute coding features; floats: the floats the
  // integers are the ordered bits of (lossless float32 and float64), which
  // the ratio and Replica rules read, or kNone (integers).
  AttributeCodec(const std::vector<VertexRecord>* records, uint32_t components, const AttributeCoding& coding,
                 FloatBits floats);
  // Fresh models and class memory: at a keyframe or a fresh start.
  void Reset();
  // The floats of lossless positions, whose type their first frame sets.
  void SetFloats(FloatBits floats) {
    float_bits_ = coding_.ratio_rule ? floats : FloatBits::kNone;
    replica_floats_ = floats;
  }

  uint32_t components() const { return components_; }
  const AttributeCoding& coding() const { return coding_; }
  size_t num_elements() const { return loop_.size(); }
  // A frame's streams: AttributeStreams(components), or from 2.10 one for
  // fewer than format::kSingleStreamValues values.
  int num_streams() const { return SingleStream() ? 1 : int(coders_.size()); }

  // The predictor that leaves the smallest residuals on a sample (a slower
  // one only where SlowRuleTaken). prev is null at a keyframe; offsets,
  // when not null, are the velocity rule's (which is then a candidate).
  ValueRule Choose(const int64_t* cur, const int64_t* prev, const int64_t* offsets = nullptr) const;

  // cur and prev (null at a keyframe): components x elements in coding
  // order; offsets: the velocity rule's, for that predictor only.
  std::vector<std::vector<uint8_t>> Encode(const int64_t* cur, const int64_t* prev, const ValueRule& rule,
                                           const int64_t* offsets = nullptr);
  Status Decode(const ByteSpan* streams, size_t num_streams, const int64_t* prev, const ValueRule& rule,
                int64_t* cur, const int64_t* offsets = nullptr);
  // 2.13 (lean frames): a frame of a codec on one stream, from the frame's
  // shared stream, which goes on to the next attribute (its caller checks
  // that it ends where it should).
  Status DecodeShared(RansDecoder* shared, const int64_t* prev, const ValueRule& rule, int64_t* cur,
                      const int64_t* offsets = nullptr);
  // 2.13: the steps the last Encode of a one-stream frame recorded, which a
  // frame's shared stream takes in the attributes' order.
  const std::vector<uint64_t>& last_steps() const { return last_steps_; }
  // Whether the file's features let this codec use the velocity rule.
  // (2.11: the trend rule, which is predictor 7 too, applies to any.)
  bool VelocityApplies() const { return (coding_.velocity_rule && components_ == 3) || coding_.trend_rule; }
  // A keyframe whose elements go on past the records with `unused` ones no
  // face uses: decodes the records' elements, then reads the others'
  // residuals without keeping them (in a keyframe their contexts are all
  // one). Shows that the streams hold every element a header claims before
  // the decoder sizes anything by the claim.
  Status ShowKeyframeTail(const ByteSpan* streams, size_t num_streams, const ValueRule& rule, uint64_t unused);

 private:
  struct LoopElement {
    uint32_t a, b, o;     // coding indices; the sentinel for missing ones
    Neighbourhood level;
    uint16_t low_group;   // LowContext's first context for the element's neighbourhood
  };
  // kComponents: 1 or 3, or 0 for any other count; kSingle: (2.10) the
  // frame is on one stream. RunOn picks kSingle by single_.
  template <bool kEncode, ValuePredictor kPredictor, uint32_t kComponents, bool kSingle, typename Coder>
  bool Run(Coder* coders, int64_t* cur, const int64_t* prev, const ValueRule& rule);
  template <bool kEncode, ValuePredictor kPredictor, uint32_t kComponents, typename Coder>
  bool RunOn(Coder* coders, int64_t* cur, const int64_t* prev, const ValueRule& rule) {
    return single_ ? Run<kEncode, kPredictor, kComponents, true>(coders, cur, prev, rule)
                   : Run<kEncode, kPredictor, kComponents, false>(coders, cur, prev, rule);
  }
  template <bool kEncode, ValuePredictor kPredictor, typename Coder>
  bool RunFor(Coder* coders, int64_t* cur, const int64_t* prev, const ValueRule& rule);
  template <bool kEncode, typename Coder>
  bool Dispatch(const ValueRule& rule, Coder* coders, int64_t* cur, const int64_t* prev);
  static std::vector<RansDecoder> Decoders(const ByteSpan* streams, size_t num_streams);
  // The checks of a frame's rule before it decodes.
  Status CheckRule(const ValueRule& rule, const int64_t* prev, const int64_t* offsets) const;
  // A checked frame on `decoders` (one when single); false when corrupt.
  bool DecodeOn(RansDecoder* decoders, bool single, const int64_t* prev, const ValueRule& rule, int64_t* cur,
                const int64_t* offsets);

  // The model row and column of a residual's length: its own last length,
  // and in format 2.5 its neighbours' (a noisy region is noisy around).
  // Inline, as LengthModelAt: most values of a lossless float escape.
  __attribute__((always_inline)) uint32_t LengthContext(uint32_t own, uint32_t a, uint32_t b) const {
    if (!coding_.neighbour_contexts) return own;
    const uint32_t near = std::max(a, b);
    if (own == 0) return near;                    // row 0: the neighbours' length
    if (near == 0) return kLengthContexts + own;  // row 1: own, small neighbours
    const int d = std::clamp(int(near) - int(own), -6, 6);
    return uint32_t(2 + d + 6) * kLengthContexts + own;  // rows 2..14
  }
  // A predictor this codec cannot apply: unknown, or the ratio rule without
  // its floats (a file without kFeatureRatioRule, or not a lossless float).
  bool UnknownPredictor(ValuePredictor p) const {
    return int(p) >= kNumValuePredictors || (p == ValuePredictor::kRatio && float_bits_ == FloatBits::kNone) ||
           (p == ValuePredictor::kReplica && !ReplicaApplies()) ||
           (p == ValuePredictor::kVelocity && !VelocityApplies());
  }
  bool ReplicaApplies() const { return coding_.replica_rule && components_ == 3; }
  bool SingleStream() const { return OneStream(coding_, components_, loop_.size()); }
  // Replica's prediction of element i's three components, ELP's where the
  // rule does not apply.
  void ReplicaPredictions(const LoopElement& e, const int64_t* cur, const int64_t* prev, uint32_t i,
                          int64_t out[3]) const;
  // The row is made on first use (MakeLengthRow, out of line).
  __attribute__((always_inline)) LengthModel* LengthModelAt(uint32_t bucket, uint32_t context) {
    std::vector<LengthModel>& row = length_rows_[bucket * kLengthRows + context / kLengthContexts];
    if (__builtin_expect(row.empty(), 0)) MakeLengthRow(&row);
    return &row[context % kLengthContexts];
  }
  __attribute__((noinline)) void MakeLengthRow(std::vector<LengthModel>* row);
  // A residual past the low model (the decoder's out-of-line path) and the
  // models it reads, from the value's indices: element i, component k.
  struct LargeResidual {
    int64_t value;
    uint8_t class_and_sign;
  };
  // kComponents: Run's (0: any count).
  template <ValuePredictor kPredictor, uint32_t kComponents>
  __attribute__((noinline)) LargeResidual DecodeLarge(RansDecoder& rc, uint32_t i, uint32_t k, int64_t predicted,
                                                      const int64_t* cur, const int64_t* prev, bool* corrupt);
  inline ResidualHighModel& HighModelOf(bool partial, uint32_t k, uint32_t own, uint32_t a, uint32_t b);
  // 2.5: null before (the sign is then a raw bit); own, a, b: class
  // memories. C: the component count, which the callers know.
  template <ValuePredictor kPredictor>
  inline AdaptiveModel<2>* SignModelOf(uint32_t C, uint32_t i, uint32_t k, int64_t predicted, const int64_t* cur,
                                       const int64_t* prev, uint32_t own, uint32_t a, uint32_t b);
  inline LengthModel* LengthModelOf(uint32_t C, uint32_t i, uint32_t k);
  // Sets every model's finest rate (rows made later take it too).
  void SetRateCap(int cap);
  static void SetRowRateCap(std::vector<LengthModel>* row, int cap);
  // A rate cap this codec cannot apply: out of 5..7, or above 5 in a file
  // without kFeatureRateCaps.
  bool UnknownRateCap(int cap) const {
    return cap < format::kBaseRateCap || cap > (coding_.rate_caps ? format::kFinestRateCap : format::kBaseRateCap);
  }
  // The contexts of a residual's low and high models (one before 2.7):
  // own, a, b are class memories, previous the class and sign of the
  // element's previous component this frame (read for k > 0); partial: no
  // full neighbourhood; rate_caps: the file's.
  static uint32_t LowContext(bool rate_caps, bool partial, uint32_t k, uint32_t own, uint32_t a, uint32_t b,
                             uint32_t previous);
  static uint32_t HighContext(bool rate_caps, bool partial, uint32_t k, uint32_t own, uint32_t a, uint32_t b);
  static constexpr uint32_t kLengthRows = 15;
  // 2.5: the sign model of a large residual, from the side of the
  // prediction its alternative lies on (0 on it, 1 above, 2 below) and the
  // class memories of the element and of a and b.
  static uint32_t SignContext(uint32_t side, uint32_t own, uint32_t a, uint32_t b);
  // partial: the element has no full (triangle) neighbourhood.
  static AdaptiveModel<2>* SignModelAt(AdaptiveModel<2>* models, uint32_t bucket, bool partial, uint32_t context);
  static constexpr uint32_t kSignContexts = 81;
  // 2.9: the model of block j's still symbol for component k, by whether
  // block j - 1 was still in k this frame and block j when last coded.
  AdaptiveModel<2>& StillModel(uint32_t k, uint32_t previous_block, uint32_t last_time) {
    return still_models_[std::min(k, kStillBuckets - 1) * 4 + previous_block * 2 + last_time];
  }
  static constexpr uint32_t kStillBuckets = 4;  // components 0, 1, 2 and the rest share

  uint32_t components_;
  AttributeCoding coding_;
  FloatBits float_bits_ = FloatBits::kNone;      // kNone: no ratio rule
  FloatBits replica_floats_ = FloatBits::kNone;  // the floats the integers are; kNone: integers
  std::vector<LoopElement> loop_;
  std::vector<ResidualLowModel> low_models_;
  // LowContext's part from the component's bucket and the previous
  // component's class (ClassPart): with the element's low_group and the class
  // memories' ContextWithin, it is LowContext. A row per bucket: by the
  // previous component's low symbol (a small residual's), then by its class.
  static constexpr uint32_t kLowOffsetOfClass = 8, kLowOffsetRow = kLowOffsetOfClass + 16;
  std::vector<uint16_t> low_offsets_;
  std::vector<ResidualHighModel> high_models_;
  enum class ClassMemory : uint8_t {};
  std::vector<ClassMemory> previous_class_;  // per element and component, then the sentinel's
  // Per component bucket and row: kLengthContexts models, or none yet.
  std::vector<std::vector<LengthModel>> length_rows_;
  std::vector<TopBitModels> top_bit_models_;  // per component bucket
  std::vector<AdaptiveModel<2>> sign_models_;  // 2.5: per component bucket, group and SignContext
  std::vector<LengthMemory> last_length_;    // per element and component
  std::vector<AdaptiveModel<2>> still_models_;  // 2.9: kStillBuckets x 4
  std::vector<uint8_t> still_memory_;         // 2.9: per block and component, still when last coded
  // 2.9: per component, whether the block Run coded last was still (what
  // ShowKeyframeTail goes on from).
  std::vector<uint8_t> block_still_;
  int rate_cap_ = format::kBaseRateCap;      // the models' (SetRateCap)
  const int64_t* offsets_ = nullptr;         // kVelocity's, while a frame is coded
  bool single_ = false;                      // while a frame is coded: on one stream (2.10)
  std::vector<RansEncoder> coders_;
  std::vector<uint64_t> last_steps_;  // 2.13: see last_steps()
};

// An attribute as the encoder and the decoder both hold it: what it is, its
// value mapping and codec, and its integers (coding order) for the frames a
// reference may reach.
struct AttributeStream {
  AttributeStream(const AttributeInfo& info, const std::vector<uint32_t>* order,
                  const std::vector<VertexRecord>* records, uint32_t window, const AttributeCoding& coding);
  AttributeInfo info;
  ValueMapping mapping;
  const std::vector<uint32_t>* order;  // coding index -> point or cell
  std::unique_ptr<AttributeCodec> codec;
  size_t values;  // per frame
  BasicFrameRing<int64_t> held;
};

// The floats whose ordered bits an attribute's integers are (lossless
// float32 and float64), which the ratio and Replica rules read; none
// otherwise.
FloatBits LosslessFloats(const AttributeInfo& attribute);

// The velocity rule (2.8) predicts a three-component point attribute from
// another (velocity_rule.h).
inline bool VelocityPoints(const AttributeInfo& a) {
  return a.spec.components == 3 && a.spec.association == Association::kPoint;
}

// Attribute 0 when the positions are coded in the attribute section:
// lossless (float32 or float64) or "auto" (the quantizer's integers, int32).
AttributeInfo PositionsAttribute(ValueType type);

}  // namespace dynapack

#endif  // DYNAPACK_ATTRIBUTE_CODEC_H_
