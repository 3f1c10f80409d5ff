// The array parsers (Core/src/array_chunks.h), by the first byte:
//   0: the ATTR table;
//   1: a frame's attribute section (the second byte: the frame's number,
//      whose low bits say the file's features);
//   2: format 2.0's VTK arrays: frame 0's, then a later frame's that may
//      refer to them (the second and third bytes: frame 0's length).
// Each gives an error, or arrays of consistent sizes that serialize to
// bytes which parse and serialize to the same bytes again.
#include <vector>

#include "array_chunks.h"
#include "fuzz_check.h"
#include "fuzz_input.h"
#include "fuzz_loose_arrays.h"

namespace dynapack::fuzz {
namespace {

void AttributeTable(FuzzInput& in) {
  const std::vector<uint8_t> bytes = in.Rest();
  Result<std::vector<AttributeInfo>> table = ParseAttributeTable(bytes.data(), bytes.size());
  if (!table.ok()) return;
  const std::vector<uint8_t> once = SerializeAttributeTable(table.value());
  Result<std::vector<AttributeInfo>> again = ParseAttributeTable(once.data(), once.size());
  FUZZ_CHECK(again.ok(), "a parsed table serializes to one that does not parse: %s",
             again.status().message().c_str());
  FUZZ_CHECK(SerializeAttributeTable(again.value()) == once);
}

std::vector<uint8_t> Reserialize(const AttributeSection& section, uint32_t features) {
  std::vector<std::vector<std::vector<uint8_t>>> streams;
  for (const CodedAttribute& c : section.coded) {
    streams.emplace_back();
    for (const ByteSpan& s : c.streams) streams.back().emplace_back(s.data, s.data + s.size);
    // 2.12: a value table's streams follow the ranks'.
    for (const ByteSpan& s : c.table_streams) streams.back().emplace_back(s.data, s.data + s.size);
  }
  std::vector<uint8_t> out;
  SerializeAttributeSection(section.coded, streams, section.loose, features, &out,
                            std::vector<uint8_t>(section.shared.data, section.shared.data + section.shared.size));
  return out;
}

void CheckSection(const AttributeSection& section) {
  std::vector<LooseArray> stored;
  for (const LooseEntry& e : section.loose)
    if (e.stored_here) stored.push_back(e.array);
  CheckLooseArrays(stored);
}

void Section(FuzzInput& in) {
  const uint32_t frame = in.Byte();
  // A 2.14 file's sections (the kinematic rule, with lean frames and the
  // velocity rule), a 2.13 one's (lean frames), a 2.12 one's (value tables), a
  // 2.11 one's (the trend rule's predictor 7 entries), a 2.10 one's
  // (compact), a 2.8 one's, a 2.7 one's, or an older one's.
  const uint32_t features = (frame & 1 ? format::kFeatureRateCaps : 0) | (frame & 2 ? format::kFeatureVelocityRule : 0) |
                            (frame & 4 ? format::kFeatureCompactFrames : 0) |
                            (frame & 8 ? format::kFeatureTrendRule : 0) |
                            (frame & 16 ? format::kFeatureValueTables : 0) |
                            (frame & 32 ? format::kFeatureLeanFrames : 0) |
                            ((frame & 34) == 34 ? format::kFeatureKinematicRule : 0);
  const std::vector<uint8_t> bytes = in.Rest();
  Result<AttributeSection> section = ParseAttributeSection(ByteSpan{bytes.data(), bytes.size()}, frame, features);
  if (!section.ok()) return;
  CheckSection(section.value());
  const std::vector<uint8_t> once = Reserialize(section.value(), features);
  Result<AttributeSection> again = ParseAttributeSection(ByteSpan{once.data(), once.size()}, frame, features);
  FUZZ_CHECK(again.ok(), "a parsed section serializes to one that does not parse: %s",
             again.status().message().c_str());
  FUZZ_CHECK(Reserialize(again.value(), features) == once);
}

void LegacyArrays(FuzzInput& in) {
  const size_t first_size = size_t(in.Byte() | in.Byte() << 8);
  const std::vector<uint8_t> first = in.Bytes(first_size), later = in.Rest();
  Result<std::vector<LooseArray>> zero = ParseLegacyArrays(ByteSpan{first.data(), first.size()}, nullptr);
  if (!zero.ok()) return;
  CheckLooseArrays(zero.value());
  Result<std::vector<LooseArray>> next = ParseLegacyArrays(ByteSpan{later.data(), later.size()}, &zero.value());
  if (next.ok()) CheckLooseArrays(next.value());
}

}  // namespace
}  // namespace dynapack::fuzz

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  dynapack::fuzz::FuzzInput in(data, size);
  switch (in.Byte() % 3) {
    case 0: dynapack::fuzz::AttributeTable(in); break;
    case 1: dynapack::fuzz::Section(in); break;
    default: dynapack::fuzz::LegacyArrays(in); break;
  }
  return 0;
}
