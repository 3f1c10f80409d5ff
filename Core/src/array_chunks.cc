#include "array_chunks.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "bytes.h"
#include "format.h"
#include "rans_coder.h"

namespace dynapack {
namespace {

Status Corrupt(const std::string& why) { return Status(StatusCode::kCorruptData, why); }
constexpr uint8_t kBlendPredictor = 4;     // attribute_codec.h: ValuePredictor::kBlend
constexpr uint8_t kVelocityPredictor = 7;  // attribute_codec.h: ValuePredictor::kVelocity

void PutString(ByteWriter* w, const std::string& s) {
  w->VarU64(s.size());
  w->Bytes(s.data(), s.size());
}
bool GetString(ByteReader* r, std::string* s) {
  uint64_t n;
  const uint8_t* p;
  if (!r->VarU64(&n) || n > r->remaining() || !r->Span(size_t(n), &p)) return false;
  s->assign(reinterpret_cast<const char*>(p), size_t(n));
  return true;
}

// The description every array shares: name, association, type,
// components, role, application type.
template <typename A>
void PutDescription(ByteWriter* w, const A& a) {
  PutString(w, a.name);
  w->U8(uint8_t(a.association));
  w->U8(uint8_t(a.type));
  w->VarU64(a.components);
  w->VarU64(uint64_t(int64_t(a.role) + 1));
  w->VarU64(a.app_type);
}
template <typename A>
bool GetDescription(ByteReader* r, A* a, bool coded) {
  uint8_t association, type;
  uint64_t components, role, app_type;
  if (!GetString(r, &a->name) || !r->U8(&association) || !r->U8(&type) || !r->VarU64(&components) ||
      !r->VarU64(&role) || !r->VarU64(&app_type))
    return false;
  const uint8_t last_type = coded ? uint8_t(ValueType::kFloat64) : uint8_t(ValueType::kString);
  if (association > uint8_t(Association::kField) || type > last_type || components == 0 ||
      components > format::kMaxComponents || role > uint64_t(INT32_MAX) || app_type > UINT32_MAX)
    return false;
  if (coded && association == uint8_t(Association::kField)) return false;
  a->association = Association(association);
  a->type = ValueType(type);
  a->components = uint32_t(components);
  a->role = int32_t(int64_t(role) - 1);
  a->app_type = uint32_t(app_type);
  return true;
}

bool HostIsLittleEndian() {
  const uint16_t one = 1;
  uint8_t first;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

}  // namespace

void SwapToLittleEndian(ValueType type, std::vector<uint8_t>* values) {
  const size_t size = ValueTypeSize(type);
  if (size <= 1 || HostIsLittleEndian()) return;
  for (size_t i = 0; i + size <= values->size(); i += size)
    std::reverse(values->begin() + i, values->begin() + i + size);
}

std::vector<uint8_t> SerializeAttributeTable(const std::vector<AttributeInfo>& attributes) {
  std::vector<uint8_t> out;
  ByteWriter w(&out);
  w.VarU64(attributes.size());
  for (const AttributeInfo& a : attributes) {
    PutDescription(&w, a.spec);
    w.U8(uint8_t(a.spec.tolerance.mode));
    w.F64(a.spec.tolerance.value);
    w.F64(a.step);
    w.F64(a.max_error);
  }
  return out;
}

Result<std::vector<AttributeInfo>> ParseAttributeTable(const uint8_t* data, size_t size) {
  ByteReader r(data, size);
  uint64_t count;
  // An attribute takes 30 bytes at least.
  if (!r.VarU64(&count) || count > r.remaining() / 30) return Corrupt("attribute table damaged");
  std::vector<AttributeInfo> out(count);
  for (AttributeInfo& a : out) {
    uint8_t mode;
    if (!GetDescription(&r, &a.spec, true) || !r.U8(&mode) || !r.F64(&a.spec.tolerance.value) ||
        !r.F64(&a.step) || !r.F64(&a.max_error))
      return Corrupt("attribute table damaged");
    if (mode > uint8_t(Tolerance::Mode::kAbsolute) || !std::isfinite(a.step) || a.step < 0 ||
        !std::isfinite(a.max_error) || (a.step > 0) != (mode == uint8_t(Tolerance::Mode::kAbsolute)) ||
        (a.step > 0 && !IsFloatType(a.spec.type)))
      return Corrupt("attribute '" + a.spec.name + "' has an impossible tolerance");
    a.spec.tolerance.mode = Tolerance::Mode(mode);
  }
  if (r.remaining() != 0) return Corrupt("attribute table damaged");
  return out;
}

namespace {

// Predictor 7's source and weight: a varint and a float32 from 2.11
// (kFeatureTrendRule), a u32 and a float64 in 2.8 to 2.10; nothing in a file
// without either feature (the codec refuses the predictor there).
// 2.14: a kinematic rule's (c->now) weight of the source's frame follows,
// a float32; its source is another attribute.
bool ReadVelocityRule(ByteReader* r, uint32_t required_features, uint64_t count, uint64_t index,
                      CodedAttribute* c) {
  if (c->now && !(required_features & format::kFeatureTrendRule)) return false;
  if (required_features & format::kFeatureTrendRule) {
    float weight;
    if (!r->VarU32(&c->source) || !r->F32(&weight)) return false;
    c->weight = weight;
    if (c->now) {
      if (!r->F32(&weight) || c->source == index || !std::isfinite(weight)) return false;
      c->now_weight = weight;
    }
  } else if (required_features & format::kFeatureVelocityRule) {
    if (!r->U32(&c->source) || !r->F64(&c->weight)) return false;
  } else {
    return true;
  }
  return std::isfinite(c->weight) && c->source < count;
}

// A section's entry for a coded attribute up to its streams' bytes.
void PutCodedHead(ByteWriter* w, const CodedAttribute& c, size_t num_streams, uint32_t required_features) {
  const bool lean = required_features & format::kFeatureLeanFrames;
  if (lean) {
    // 2.13: storage, predictor and rate cap in one byte.
    const bool same = c.storage == AttributeStorage::kSameAsReference;
    w->U8(uint8_t(uint8_t(c.storage) | (same ? 0 : c.predictor << 2 | (c.rate_cap - format::kBaseRateCap) << 5 |
                                                       (c.now ? 0x80 : 0))));
  } else {
    w->U8(uint8_t(c.storage));
  }
  if (c.storage == AttributeStorage::kSameAsReference) return;
  if (!lean) w->U8(c.predictor);
  if (c.predictor == kBlendPredictor) {
    w->U8(c.weights[0]);
    w->U8(c.weights[1]);
  }
  if (c.predictor == kVelocityPredictor) {
    if (required_features & format::kFeatureTrendRule) {  // 2.11: the encoder's weights are floats
      w->VarU64(c.source);
      w->F32(float(c.weight));
      if (c.now) w->F32(float(c.now_weight));
    } else if (required_features & format::kFeatureVelocityRule) {
      w->U32(c.source);
      w->F64(c.weight);
    }
  }
  if ((required_features & format::kFeatureRateCaps) && !lean) w->U8(c.rate_cap);
  w->VarU64(num_streams);
}

// 2.13: a packed head byte's storage (at most last_storage), predictor and
// rate cap; false for a byte no writer makes.
bool UnpackHead(uint8_t head, uint32_t required_features, uint8_t last_storage, CodedAttribute* c) {
  const uint8_t storage = head & 3, predictor = (head >> 2) & 7, cap = uint8_t(format::kBaseRateCap + ((head >> 5) & 3));
  // Bit 7 (2.14): the kinematic rule, on predictor 7 only.
  const bool now = head & 0x80;
  if ((now && (!(required_features & format::kFeatureKinematicRule) || predictor != kVelocityPredictor)) ||
      storage > last_storage || cap > format::kFinestRateCap ||
      (cap != format::kBaseRateCap && !(required_features & format::kFeatureRateCaps)))
    return false;
  c->storage = AttributeStorage(storage);
  if (c->storage == AttributeStorage::kSameAsReference) return head == storage;
  c->predictor = predictor;
  c->rate_cap = cap;
  c->now = now;
  return true;
}

}  // namespace

uint32_t ValueTableStreams(uint32_t required_features, uint64_t table_values) {
  return (required_features & format::kFeatureCompactFrames) && table_values < format::kSingleStreamValues ? 1 : 2;
}

uint64_t CodedAttributeBytes(const CodedAttribute& c, uint32_t required_features) {
  std::vector<uint8_t> head;
  ByteWriter w(&head);
  PutCodedHead(&w, c, c.streams.size(), required_features);
  uint64_t bytes = 0;
  auto add = [&](const std::vector<ByteSpan>& streams) {
    for (const ByteSpan& s : streams) {
      w.U32OrVarint(required_features & format::kFeatureCompactFrames, uint32_t(s.size));
      bytes += s.size;
    }
  };
  add(c.streams);
  if (c.storage == AttributeStorage::kOnValueTable) {
    w.VarU64(c.table_values);
    add(c.table_streams);
  }
  return bytes + head.size();
}

void SerializeAttributeSection(const std::vector<CodedAttribute>& coded,
                               const std::vector<std::vector<std::vector<uint8_t>>>& streams,
                               const std::vector<LooseEntry>& loose, uint32_t required_features,
                               std::vector<uint8_t>* out, const std::vector<uint8_t>& shared) {
  const bool compact = required_features & format::kFeatureCompactFrames;
  ByteWriter w(out);
  w.VarU64(coded.size());
  if ((required_features & format::kFeatureLeanFrames) && !coded.empty()) {
    w.VarU64(shared.size());
    w.Bytes(shared.data(), shared.size());
  }
  for (size_t i = 0; i < coded.size(); ++i) {
    const CodedAttribute& c = coded[i];
    const bool on_table = c.storage == AttributeStorage::kOnValueTable;
    const size_t table_streams = on_table ? ValueTableStreams(required_features, c.table_values) : 0;
    const size_t value_streams = streams[i].size() - std::min(table_streams, streams[i].size());
    PutCodedHead(&w, c, value_streams, required_features);
    if (c.storage == AttributeStorage::kSameAsReference) continue;
    for (size_t k = 0; k < streams[i].size(); ++k) {
      if (on_table && k == value_streams) w.VarU64(c.table_values);
      w.U32OrVarint(compact, uint32_t(streams[i][k].size()));
      w.Bytes(streams[i][k].data(), streams[i][k].size());
    }
  }
  w.VarU64(loose.size());
  for (const LooseEntry& e : loose) {
    const LooseArray& a = e.array;
    if (compact) {
      // 0: described and stored here; 1: entry `entry` of frame `frame`.
      w.U8(e.stored_here ? 0 : 1);
      if (!e.stored_here) {
        w.VarU64(e.frame);
        w.VarU64(e.entry);
        continue;
      }
    }
    PutDescription(&w, a);
    w.VarU64(a.tuples);
    if (!compact) w.U8(e.stored_here ? 0 : 1);
    if (!e.stored_here) {
      w.VarU64(e.frame);
    } else if (a.type == ValueType::kString) {
      for (const std::string& s : a.strings) PutString(&w, s);
    } else {
      std::vector<uint8_t> values = a.values;
      SwapToLittleEndian(a.type, &values);
      w.Bytes(values.data(), values.size());
    }
  }
}

Result<AttributeSection> ParseAttributeSection(const ByteSpan& span, uint32_t frame, uint32_t required_features) {
  const bool rate_caps = required_features & format::kFeatureRateCaps;
  const bool compact = required_features & format::kFeatureCompactFrames;
  // A stream takes its size and the 8-byte rANS state at least.
  const size_t stream_bytes = (compact ? 1 : 4) + kRansStateBytes;
  ByteReader r(span.data, span.size);
  AttributeSection out;
  uint64_t count;
  if (!r.VarU64(&count) || count > r.remaining()) return Corrupt("attribute section damaged");
  out.coded.resize(count);
  const bool lean = required_features & format::kFeatureLeanFrames;
  if (lean && count > 0) {
    uint64_t size;
    if (!r.VarU64(&size) || (size != 0 && size < kRansStateBytes) || size > r.remaining() ||
        !r.Span(size_t(size), &out.shared.data))
      return Corrupt("shared attribute stream truncated");
    out.shared.size = size_t(size);
  }
  const uint8_t last_storage = uint8_t(required_features & format::kFeatureValueTables
                                           ? AttributeStorage::kOnValueTable
                                           : AttributeStorage::kSameAsReference);
  for (uint64_t index = 0; index < count; ++index) {
    CodedAttribute& c = out.coded[index];
    uint8_t storage;
    if (lean) {
      if (!r.U8(&storage) || !UnpackHead(storage, required_features, last_storage, &c))
        return Corrupt("attribute section damaged");
    } else {
      if (!r.U8(&storage) || storage > last_storage) return Corrupt("attribute section damaged");
      c.storage = AttributeStorage(storage);
    }
    if (c.storage == AttributeStorage::kSameAsReference) continue;
    uint64_t streams;
    if ((!lean && !r.U8(&c.predictor)) ||
        (c.predictor == kBlendPredictor && (!r.U8(&c.weights[0]) || !r.U8(&c.weights[1]))) ||
        (c.predictor == kVelocityPredictor && !ReadVelocityRule(&r, required_features, count, index, &c)) ||
        (rate_caps && !lean &&
         (!r.U8(&c.rate_cap) || c.rate_cap < format::kBaseRateCap || c.rate_cap > format::kFinestRateCap)) ||
        !r.VarU64(&streams) || streams > r.remaining() / stream_bytes)
      return Corrupt("attribute section damaged");
    auto read_streams = [&](std::vector<ByteSpan>* spans) {
      for (ByteSpan& s : *spans) {
        uint32_t size;
        // Every stream starts with the rANS state, as the bound above has it.
        if (!r.U32OrVarint(compact, &size) || size < kRansStateBytes || !r.Span(size, &s.data)) return false;
        s.size = size;
      }
      return true;
    };
    c.streams.resize(streams);
    if (!read_streams(&c.streams)) return Corrupt("attribute stream truncated");
    if (c.storage != AttributeStorage::kOnValueTable) continue;
    // (A table of small steps takes far less than a bit a value: its length
    // is bounded by the attribute's values, which the decoder checks.)
    if (!r.VarU64(&c.table_values) || c.table_values == 0) return Corrupt("value table damaged");
    c.table_streams.resize(ValueTableStreams(required_features, c.table_values));
    if (!read_streams(&c.table_streams)) return Corrupt("value table truncated");
  }
  uint64_t loose;
  if (!r.VarU64(&loose) || loose > r.remaining()) return Corrupt("loose arrays damaged");
  out.loose.resize(loose);
  for (LooseEntry& e : out.loose) {
    LooseArray& a = e.array;
    uint8_t reference = 0;
    if (compact) {
      if (!r.U8(&reference) || reference > 1) return Corrupt("loose array damaged");
      if (reference == 1) {
        uint64_t at;
        if (!r.VarU64(&at) || !r.VarU32(&e.entry)) return Corrupt("loose array damaged");
        if (at >= frame) return Corrupt("a loose array refers to a later frame");
        e.stored_here = false;
        e.frame = uint32_t(at);
        continue;
      }
    }
    if (!GetDescription(&r, &a, false) || !r.VarU64(&a.tuples) || (!compact && (!r.U8(&reference) || reference > 1)))
      return Corrupt("loose array damaged");
    e.stored_here = reference == 0;
    if (!e.stored_here) {
      uint64_t at;
      if (!r.VarU64(&at) || at >= frame) return Corrupt("loose array '" + a.name + "' refers to a later frame");
      e.frame = uint32_t(at);
      continue;
    }
    e.frame = frame;
    if (a.components && a.tuples > r.remaining() / a.components)  // a value takes a byte at least
      return Corrupt("loose array '" + a.name + "' truncated");
    const uint64_t values = a.tuples * a.components;
    if (a.type == ValueType::kString) {
      a.strings.resize(values);
      for (std::string& s : a.strings)
        if (!GetString(&r, &s)) return Corrupt("loose array '" + a.name + "' truncated");
    } else {
      const uint64_t bytes = values * ValueTypeSize(a.type);
      const uint8_t* p;
      if (bytes > r.remaining() || !r.Span(size_t(bytes), &p))
        return Corrupt("loose array '" + a.name + "' truncated");
      a.values.assign(p, p + bytes);
      SwapToLittleEndian(a.type, &a.values);  // its own inverse
    }
  }
  if (r.remaining() != 0) return Corrupt("attribute section damaged");
  return out;
}

namespace {

// VTK's data type codes, as format 2.0's VTK writer stored them (LP64).
bool LegacyType(uint64_t code, ValueType* type) {
  switch (code) {
    case 2: case 15: *type = ValueType::kInt8; return true;          // char, signed char
    case 3: *type = ValueType::kUInt8; return true;
    case 4: *type = ValueType::kInt16; return true;
    case 5: *type = ValueType::kUInt16; return true;
    case 6: *type = ValueType::kInt32; return true;
    case 7: *type = ValueType::kUInt32; return true;
    case 8: case 12: case 16: *type = ValueType::kInt64; return true;  // long, id type, long long
    case 9: case 17: *type = ValueType::kUInt64; return true;
    case 10: *type = ValueType::kFloat32; return true;
    case 11: *type = ValueType::kFloat64; return true;
    default: return false;
  }
}
constexpr uint8_t kLegacyArraysVersion = 1;

}  // namespace

Result<std::vector<LooseArray>> ParseLegacyArrays(const ByteSpan& bytes,
                                                  const std::vector<LooseArray>* frame_zero) {
  std::vector<LooseArray> out;
  if (bytes.size == 0) return out;
  ByteReader r(bytes.data, bytes.size);
  uint8_t version;
  uint64_t count;
  if (!r.U8(&version) || version != kLegacyArraysVersion || !r.VarU64(&count) || count > r.remaining() / 6)
    return Corrupt("unsupported or damaged array data");
  for (uint64_t i = 0; i < count; ++i) {
    LooseArray a;
    uint8_t association, storage, role;
    uint64_t code, components;
    if (!r.U8(&association) || !r.U8(&storage) || !GetString(&r, &a.name) || !r.U8(&role) ||
        !r.VarU64(&code) || !r.VarU64(&components) || !r.VarU64(&a.tuples) ||
        association > uint8_t(Association::kField) || storage > 1 || components == 0 ||
        components > format::kMaxComponents)
      return Corrupt("damaged array header in frame data");
    a.association = Association(association);
    a.role = int32_t(role) - 1;
    a.app_type = uint32_t(code);
    a.components = uint32_t(components);
    if (storage == 1) {
      const LooseArray* first = nullptr;
      if (frame_zero)
        for (const LooseArray& z : *frame_zero)
          if (z.name == a.name && z.association == a.association) first = &z;
      if (!first) return Corrupt("frame data refers to array '" + a.name + "' missing from the first frame");
      out.push_back(*first);
      continue;
    }
    if (!LegacyType(code, &a.type)) return Corrupt("array '" + a.name + "' has an unknown type");
    const uint64_t size = ValueTypeSize(a.type);
    if (a.tuples > r.remaining() / components / size) return Corrupt("array '" + a.name + "' is truncated");
    const uint8_t* p = nullptr;
    if (!r.Span(size_t(a.tuples * components * size), &p)) return Corrupt("array '" + a.name + "' is truncated");
    a.values.assign(p, p + a.tuples * components * size);
    SwapToLittleEndian(a.type, &a.values);
    out.push_back(std::move(a));
  }
  return out;
}

}  // namespace dynapack
