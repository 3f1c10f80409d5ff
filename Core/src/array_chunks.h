// The bytes of the attributes: the ATTR chunk (what each coded attribute
// is), each frame's attribute section (the coded attributes' streams, then
// the loose arrays), and the arrays that format 2.0's VTK writer kept in
// each frame's application bytes, which this reader still gives back.
// docs/FORMAT.md specifies all of them.
#ifndef DYNAPACK_ARRAY_CHUNKS_H_
#define DYNAPACK_ARRAY_CHUNKS_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <vector>

#include "container.h"
#include "format.h"

namespace dynapack {

// The ATTR chunk: the coded attributes, with their steps.
std::vector<uint8_t> SerializeAttributeTable(const std::vector<AttributeInfo>& attributes);
Result<std::vector<AttributeInfo>> ParseAttributeTable(const uint8_t* data, size_t size);

// How an attribute is stored in a frame.
enum class AttributeStorage : uint8_t {
  kCoded = 0,          // a predictor and the streams
  kSameAsReference = 1,  // equal to the reference frame's values: nothing stored
  // 2.12 (kFeatureValueTables): the values' ranks in a table of their
  // distinct values, coded by the space rule, then the table.
  kOnValueTable = 2,
};

// 2.12: a value table's streams. The table is coded as a one-component
// attribute frame of its own, so it takes AttributeStreams(1) streams, or
// one below format::kSingleStreamValues values with compact frames.
uint32_t ValueTableStreams(uint32_t required_features, uint64_t table_values);

struct CodedAttribute {
  AttributeStorage storage = AttributeStorage::kCoded;
  uint8_t predictor = 0;
  uint8_t weights[2] = {0, 0};  // with predictor 4 (blend): its A and B
  uint8_t rate_cap = format::kBaseRateCap;  // 2.7 (kFeatureRateCaps): the models' finest rate, 5..7
  // With predictor 7 (2.8, kFeatureVelocityRule): the attribute whose
  // reference-frame values drive the prediction, and their weight; from
  // 2.11 (kFeatureTrendRule) the attribute itself names the trend rule,
  // and the weight is a float32.
  uint32_t source = 0;
  double weight = 0;
  // 2.14 (kFeatureKinematicRule), predictor 7 with another source: the
  // weight of the source's values in this frame too (`now`), which then
  // decodes before this attribute.
  bool now = false;
  double now_weight = 0;
  std::vector<ByteSpan> streams;
  // kOnValueTable: the table's length (1 or more) and, once parsed, its
  // streams (serializing, they are the last ValueTableStreams of the
  // attribute's streams).
  uint64_t table_values = 0;
  std::vector<ByteSpan> table_streams;
};

// A loose array in a frame: stored here, or the same as in an earlier frame.
struct LooseEntry {
  LooseArray array;              // the description, and the values when stored here
  bool stored_here = true;
  uint32_t frame = 0;            // where the values are, when not here
  // When not here, in a file with compact frames (2.10): the array's index
  // in that frame's list, which then describes it (this entry's `array` is
  // empty once parsed).
  uint32_t entry = 0;
};

// The section after a frame's position streams: coded attributes, then
// loose arrays. required_features: the file's (with kFeatureRateCaps a
// coded attribute names its rate cap; with kFeatureVelocityRule or
// kFeatureTrendRule predictor 7 names its source and weight; with
// kFeatureCompactFrames the streams' sizes are varints and a loose array
// stored earlier is named by its frame and index there).
// With kFeatureLeanFrames, `shared` is the frame's shared stream (empty:
// none), which the attributes coded on one stream share.
void SerializeAttributeSection(const std::vector<CodedAttribute>& coded,
                               const std::vector<std::vector<std::vector<uint8_t>>>& streams,
                               const std::vector<LooseEntry>& loose, uint32_t required_features,
                               std::vector<uint8_t>* out, const std::vector<uint8_t>& shared = {});
// The bytes a coded attribute takes in its frame's section (its entry and
// its streams), as SerializeAttributeSection writes it.
uint64_t CodedAttributeBytes(const CodedAttribute& coded, uint32_t required_features);
struct AttributeSection {
  // 2.13 (kFeatureLeanFrames): the stream the attributes coded on one
  // stream share, in their order (size 0: none).
  ByteSpan shared{nullptr, 0};
  std::vector<CodedAttribute> coded;  // spans into the payload parsed
  std::vector<LooseEntry> loose;
};
Result<AttributeSection> ParseAttributeSection(const ByteSpan& section, uint32_t frame, uint32_t required_features);

// Format 2.0's VTK arrays (a frame's application bytes): arrays of VTK type
// codes in the machine's order, where "same as the first frame" points at
// frame 0's. Each comes back as a loose array; `frame_zero` resolves the
// references (null while parsing frame 0 itself).
Result<std::vector<LooseArray>> ParseLegacyArrays(const ByteSpan& bytes,
                                                  const std::vector<LooseArray>* frame_zero);

// A loose array's values in the machine's order, from/to little-endian.
void SwapToLittleEndian(ValueType type, std::vector<uint8_t>* values);

}  // namespace dynapack

#endif  // DYNAPACK_ARRAY_CHUNKS_H_
