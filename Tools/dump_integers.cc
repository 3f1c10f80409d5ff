// dynapack-dump-integers FILE.dpk: what the C++ decoder gives, as JSON, for
// Testing/Python/test_reference_decoder.py to compare with the decoder
// written from docs/FORMAT.md alone. Per frame: the quantized positions
// (Decoder::DecodeFrameQuantized), or with lossless positions the
// order-preserving integer of each coordinate's bits; every attribute's
// integers (the value mapping inverted: integers as they are, lossless
// floats through their bits, quantized floats as round(value / step)) and
// its values' bit patterns; the loose arrays. Then the triangles, the cells
// and the times. Uses the public API only.
#include <dynapack/dynapack.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <string>
#include <vector>

namespace {

using dynapack::ValueType;

void Ints(const char* name, const std::vector<long long>& v, bool comma = true) {
  std::printf("\"%s\":[", name);
  for (size_t i = 0; i < v.size(); ++i) std::printf(i ? ",%lld" : "%lld", v[i]);
  std::printf("]%s", comma ? "," : "");
}

void Unsigned(const char* name, const std::vector<unsigned long long>& v, bool comma = true) {
  std::printf("\"%s\":[", name);
  for (size_t i = 0; i < v.size(); ++i) std::printf(i ? ",%llu" : "%llu", v[i]);
  std::printf("]%s", comma ? "," : "");
}

std::string Quoted(const std::string& s) {
  std::string out = "\"";
  for (unsigned char c : s) {
    if (c == '"' || c == '\\') {
      out += '\\';
      out += char(c);
    } else if (c < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", c);
      out += buf;
    } else {
      out += char(c);
    }
  }
  return out + "\"";
}

// The order-preserving integer of float bits (FORMAT.md, ATTR).
long long Ordered32(uint32_t bits) {
  const int32_t s = int32_t(bits);
  return s >= 0 ? s : int32_t(uint32_t(s) ^ 0x7fffffffu);
}
long long Ordered64(uint64_t bits) {
  const int64_t s = int64_t(bits);
  return s >= 0 ? s : int64_t(bits ^ 0x7fffffffffffffffull);
}

template <typename T>
T Load(const std::vector<uint8_t>& bytes, size_t i) {
  T v;
  std::memcpy(&v, bytes.data() + i * sizeof(T), sizeof(T));
  return v;
}

// An attribute's values (as DecodeAttribute gives them) as codes and bits.
void Codes(const dynapack::AttributeInfo& a, const std::vector<uint8_t>& bytes, size_t n,
           std::vector<long long>* codes, std::vector<unsigned long long>* bits) {
  for (size_t i = 0; i < n; ++i) {
    switch (a.spec.type) {
      case ValueType::kInt8: codes->push_back(Load<int8_t>(bytes, i)); bits->push_back(Load<uint8_t>(bytes, i)); break;
      case ValueType::kUInt8: codes->push_back(Load<uint8_t>(bytes, i)); bits->push_back(Load<uint8_t>(bytes, i)); break;
      case ValueType::kInt16: codes->push_back(Load<int16_t>(bytes, i)); bits->push_back(Load<uint16_t>(bytes, i)); break;
      case ValueType::kUInt16: codes->push_back(Load<uint16_t>(bytes, i)); bits->push_back(Load<uint16_t>(bytes, i)); break;
      case ValueType::kInt32: codes->push_back(Load<int32_t>(bytes, i)); bits->push_back(Load<uint32_t>(bytes, i)); break;
      case ValueType::kUInt32: codes->push_back(Load<uint32_t>(bytes, i)); bits->push_back(Load<uint32_t>(bytes, i)); break;
      case ValueType::kInt64: codes->push_back(Load<int64_t>(bytes, i)); bits->push_back(Load<uint64_t>(bytes, i)); break;
      case ValueType::kUInt64:
        codes->push_back((long long)(Load<uint64_t>(bytes, i)));
        bits->push_back(Load<uint64_t>(bytes, i));
        break;
      case ValueType::kFloat32: {
        const uint32_t b = Load<uint32_t>(bytes, i);
        bits->push_back(b);
        codes->push_back(a.step > 0 ? std::llround(double(Load<float>(bytes, i)) / a.step) : Ordered32(b));
        break;
      }
      case ValueType::kFloat64: {
        const uint64_t b = Load<uint64_t>(bytes, i);
        bits->push_back(b);
        codes->push_back(a.step > 0 ? std::llround(Load<double>(bytes, i) / a.step) : Ordered64(b));
        break;
      }
      case ValueType::kString: break;
    }
  }
}

void Cells(const char* name, const dynapack::CellArray& cells, bool comma) {
  std::printf("\"%s\":[", name);
  for (uint64_t c = 0; c < cells.num_cells(); ++c) {
    std::printf(c ? ",[" : "[");
    for (uint64_t i = cells.offsets[c]; i < cells.offsets[c + 1]; ++i)
      std::printf(i > cells.offsets[c] ? ",%u" : "%u", cells.connectivity[i]);
    std::printf("]");
  }
  std::printf("]%s", comma ? "," : "");
}

// A lossless frame's positions as the order-preserving integers of their bits.
template <typename T, typename Bits>
dynapack::Status OrderedPositions(dynapack::Decoder& d, uint32_t frame, size_t nv, long long (*ordered)(Bits),
                                  std::vector<long long>* out) {
  std::vector<T> xyz(3 * nv);
  dynapack::Status s = d.DecodeFrame(frame, xyz.data());
  for (T x : xyz) {
    Bits b;
    std::memcpy(&b, &x, sizeof b);
    out->push_back(ordered(b));
  }
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: dynapack-dump-integers FILE.dpk\n");
    return 2;
  }
  auto opened = dynapack::Decoder::OpenFile(argv[1]);
  if (!opened.ok()) {
    std::fprintf(stderr, "%s\n", opened.status().message().c_str());
    return 1;
  }
  dynapack::Decoder& d = *opened.value();
  const dynapack::FileInfo& info = d.info();
  const size_t nv = info.num_vertices;
  std::printf("{\"version\":[%u,%u],\"lossless\":%s,", unsigned(info.version_major), unsigned(info.version_minor),
              info.lossless ? "true" : "false");
  std::vector<long long> triangles(d.triangles().begin(), d.triangles().end());
  Ints("triangles", triangles);
  std::printf("\"times\":[");
  for (size_t f = 0; f < d.times().size(); ++f) std::printf(f ? ",%.17g" : "%.17g", d.times()[f]);
  std::printf("],\"cells\":{");
  Cells("verts", d.cells().verts, true);
  Cells("lines", d.cells().lines, true);
  Cells("polys", d.cells().polys, true);
  Cells("strips", d.cells().strips, false);
  std::printf("},\"attributes\":[");
  const auto& attributes = d.attributes();
  for (size_t i = 0; i < attributes.size(); ++i)
    std::printf("%s{\"name\":%s,\"association\":%d,\"type\":%s,\"components\":%u,\"step\":%.17g}", i ? "," : "",
                Quoted(attributes[i].spec.name).c_str(), int(attributes[i].spec.association),
                Quoted(dynapack::ValueTypeName(attributes[i].spec.type)).c_str(), attributes[i].spec.components,
                attributes[i].step);
  std::printf("],\"frames\":[");
  for (uint32_t f = 0; f < info.num_frames; ++f) {
    std::printf(f ? ",{" : "{");
    std::vector<long long> positions;
    if (info.lossless) {
      const dynapack::Status s = info.point_type == dynapack::PointType::kFloat64
                                     ? OrderedPositions<double, uint64_t>(d, f, nv, Ordered64, &positions)
                                     : OrderedPositions<float, uint32_t>(d, f, nv, Ordered32, &positions);
      if (!s.ok()) return std::fprintf(stderr, "frame %u: %s\n", f, s.message().c_str()), 1;
    } else {
      std::vector<int32_t> q(3 * nv);
      dynapack::Status s = d.DecodeFrameQuantized(f, q.data());
      if (!s.ok()) return std::fprintf(stderr, "frame %u: %s\n", f, s.message().c_str()), 1;
      positions.assign(q.begin(), q.end());
    }
    Ints("positions", positions);
    std::printf("\"attributes\":[");
    std::vector<std::vector<unsigned long long>> all_bits;
    for (size_t i = 0; i < attributes.size(); ++i) {
      const dynapack::AttributeInfo& a = attributes[i];
      const size_t tuples = size_t(info.TuplesOf(a.spec.association));
      const size_t n = tuples * a.spec.components;
      std::vector<uint8_t> bytes(n * dynapack::ValueTypeSize(a.spec.type));
      dynapack::Status s = d.DecodeAttribute(f, i, bytes.data());
      if (!s.ok()) return std::fprintf(stderr, "frame %u, array %zu: %s\n", f, i, s.message().c_str()), 1;
      std::vector<long long> codes;
      std::vector<unsigned long long> bits;
      Codes(a, bytes, n, &codes, &bits);
      std::printf(i ? ",[" : "[");
      for (size_t k = 0; k < codes.size(); ++k) std::printf(k ? ",%lld" : "%lld", codes[k]);
      std::printf("]");
      all_bits.push_back(std::move(bits));
    }
    std::printf("],\"attribute_bits\":[");
    for (size_t i = 0; i < all_bits.size(); ++i) {
      std::printf(i ? ",[" : "[");
      for (size_t k = 0; k < all_bits[i].size(); ++k) std::printf(k ? ",%llu" : "%llu", all_bits[i][k]);
      std::printf("]");
    }
    std::printf("],\"loose\":[");
    auto loose = d.DecodeLooseArrays(f);
    if (!loose.ok()) return std::fprintf(stderr, "frame %u: %s\n", f, loose.status().message().c_str()), 1;
    for (size_t i = 0; i < loose.value().size(); ++i) {
      const dynapack::LooseArray& a = loose.value()[i];
      std::printf("%s{\"name\":%s,\"association\":%d,\"type\":%s,\"components\":%u,\"role\":%d,\"app_type\":%u,"
                  "\"tuples\":%llu,",
                  i ? "," : "", Quoted(a.name).c_str(), int(a.association), Quoted(dynapack::ValueTypeName(a.type)).c_str(),
                  a.components, a.role, a.app_type, (unsigned long long)a.tuples);
      if (a.type == ValueType::kString) {
        std::printf("\"strings\":[");
        for (size_t k = 0; k < a.strings.size(); ++k) std::printf("%s%s", k ? "," : "", Quoted(a.strings[k]).c_str());
        std::printf("]}");
      } else {
        // The machine's order: little-endian here, as the file's.
        std::printf("\"values\":\"");
        for (uint8_t b : a.values) std::printf("%02x", b);
        std::printf("\"}");
      }
    }
    std::printf("]}");
  }
  std::printf("]}\n");
  return 0;
}
