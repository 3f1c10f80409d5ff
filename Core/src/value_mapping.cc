#include "value_mapping.h"

#include <cmath>
#include <cstring>
#include <string>
#include <type_traits>

// The two-at-once conversion below only where scalar doubles are SSE2's
// too (not i386's x87), so that both round alike.
#if defined(__SSE2__) && (defined(__x86_64__) || defined(__SSE2_MATH__))
#define DYNAPACK_UNMAP_SSE2 1
#include <emmintrin.h>
#endif

#include "rounding.h"

namespace dynapack {
namespace {

template <typename T>
T Load(const void* values, size_t index) {
  T v;
  std::memcpy(&v, static_cast<const uint8_t*>(values) + index * sizeof(T), sizeof(T));
  return v;
}
template <typename T>
void Store(void* values, size_t index, T v) {
  std::memcpy(static_cast<uint8_t*>(values) + index * sizeof(T), &v, sizeof(T));
}

// Calls body(C) with the component count C, a constant for 1 and 3: a
// frame's values go through the loops below, and a loop of unknown length
// per element cost about as much as the load or store.
template <typename Body>
void WithComponents(uint32_t components, Body body) {
  switch (components) {
    case 1: return body(std::integral_constant<uint32_t, 1>());
    case 3: return body(std::integral_constant<uint32_t, 3>());
    default: return body(components);
  }
}

// Integers (and exact floats through their bits) element by element.
template <typename T, typename F>
void MapExact(const void* values, const std::vector<uint32_t>& order, uint32_t components,
              int64_t* codes, F code_of) {
  WithComponents(components, [&](auto C) {
    for (size_t i = 0; i < order.size(); ++i)
      for (uint32_t k = 0; k < C; ++k) codes[i * C + k] = code_of(Load<T>(values, size_t(order[i]) * C + k));
  });
}
// value_of takes its inputs by value: the byte stores here may alias
// anything a reference reaches, which would then be loaded for every value.
template <typename T, typename F>
void UnmapExact(const int64_t* codes, const std::vector<uint32_t>& order, uint32_t components,
                void* values, F value_of) {
  const uint32_t* const elements = order.data();
  const size_t n = order.size();
  WithComponents(components, [&](auto C) {
    for (size_t i = 0; i < n; ++i) {
      // In a local: the stores would otherwise have it loaded for each.
      const size_t to = size_t(elements[i]) * C;
      for (uint32_t k = 0; k < C; ++k) Store<T>(values, to + k, value_of(codes[i * C + k]));
    }
  });
}

// A quantized code's value in T: the code times the step, in double, then
// rounded to T (float or double) once.
template <typename T>
T ScaledCode(int64_t q, double step) {
  return T(double(q) * step);
}

#if defined(DYNAPACK_UNMAP_SSE2)
// Quantized values of three components to T (float or double), each
// element's x and y in one SSE2 register: a tenth of an array value's
// decoding went to this conversion, one value at a time. SSE2 has no int64
// to double; a code below 2^51 in magnitude becomes its double exactly as
// the bits of 1.5 x 2^52 plus the code, less 1.5 x 2^52. The products and
// their rounding to float are those of one value at a time. False when a
// code of x or y was not below 2^51: the caller then maps the frame again.
template <typename T>
bool UnmapQuantized3(const int64_t* codes, const std::vector<uint32_t>& order, void* values, double step) {
  const uint32_t* const elements = order.data();
  const size_t n = order.size();
  const __m128i bias = _mm_set1_epi64x(int64_t(1) << 51);
  const __m128i to_magic = _mm_set1_epi64x(int64_t(0x4338000000000000) - (int64_t(1) << 51));
  const __m128d magic = _mm_set1_pd(0x1.8p52);
  const __m128d steps = _mm_set1_pd(step);
  __m128i seen = _mm_setzero_si128();  // the biased codes or-ed: all in range while below 2^52
  for (size_t i = 0; i < n; ++i) {
    uint8_t* const to = static_cast<uint8_t*>(values) + size_t(elements[i]) * 3 * sizeof(T);
    const __m128i biased =
        _mm_add_epi64(_mm_loadu_si128(reinterpret_cast<const __m128i*>(codes + 3 * i)), bias);
    seen = _mm_or_si128(seen, biased);
    const __m128d xy = _mm_mul_pd(_mm_sub_pd(_mm_castsi128_pd(_mm_add_epi64(biased, to_magic)), magic), steps);
    if constexpr (std::is_same_v<T, float>)
      _mm_storel_pi(reinterpret_cast<__m64*>(to), _mm_cvtpd_ps(xy));
    else
      _mm_storeu_pd(reinterpret_cast<double*>(to), xy);
    const T z = ScaledCode<T>(codes[3 * i + 2], step);
    std::memcpy(to + 2 * sizeof(T), &z, sizeof(T));
  }
  alignas(16) uint64_t lanes[2];
  _mm_store_si128(reinterpret_cast<__m128i*>(lanes), seen);
  return ((lanes[0] | lanes[1]) >> 52) == 0;
}
#endif

}  // namespace

double ValueMapping::Dequantized(int64_t q) const {
  return type == ValueType::kFloat32 ? double(ScaledCode<float>(q, step)) : ScaledCode<double>(q, step);
}

Status ValueMapping::ToCodes(const void* values, const std::vector<uint32_t>& order,
                             uint32_t components, int64_t* codes) const {
  if (step > 0) {
    // |q| below 2^62 keeps every prediction's arithmetic exact enough and
    // the residuals within 64 bits.
    const double limit = 4.0e18;
    const double inverse = 1.0 / step;
    for (size_t i = 0; i < order.size(); ++i) {
      for (uint32_t k = 0; k < components; ++k) {
        const size_t element = size_t(order[i]) * components + k;
        const double v = type == ValueType::kFloat32 ? double(Load<float>(values, element))
                                                     : Load<double>(values, element);
        const double scaled = v * inverse + 0.5;
        if (!(scaled > -limit && scaled < limit)) {
          return Status(StatusCode::kInvalidArgument,
                        "value " + NumberText(v) + " of tuple " + std::to_string(order[i]) +
                            (std::isfinite(v) ? " is too large for the tolerance"
                                              : " is not finite (keep the array lossless)"));
        }
        int64_t q = FloorToInt64(scaled);
        // The decoded value is rounded to the array's type: where that
        // rounding leaves the bound, a neighbouring integer may not.
        if (!(std::fabs(Dequantized(q) - v) <= tolerance)) {
          if (std::fabs(Dequantized(q - 1) - v) <= tolerance) --q;
          else if (std::fabs(Dequantized(q + 1) - v) <= tolerance) ++q;
          else
            return Status(StatusCode::kInvalidArgument,
                          "value " + NumberText(v) + " of tuple " + std::to_string(order[i]) +
                              " cannot be kept within " + NumberText(tolerance) + " in " +
                              ValueTypeName(type) + " (keep the array lossless)");
        }
        codes[i * components + k] = q;
      }
    }
    return Status::Ok();
  }
  switch (type) {
    case ValueType::kInt8: MapExact<int8_t>(values, order, components, codes, [](int8_t v) { return int64_t(v); }); break;
    case ValueType::kUInt8: MapExact<uint8_t>(values, order, components, codes, [](uint8_t v) { return int64_t(v); }); break;
    case ValueType::kInt16: MapExact<int16_t>(values, order, components, codes, [](int16_t v) { return int64_t(v); }); break;
    case ValueType::kUInt16: MapExact<uint16_t>(values, order, components, codes, [](uint16_t v) { return int64_t(v); }); break;
    case ValueType::kInt32: MapExact<int32_t>(values, order, components, codes, [](int32_t v) { return int64_t(v); }); break;
    case ValueType::kUInt32: MapExact<uint32_t>(values, order, components, codes, [](uint32_t v) { return int64_t(v); }); break;
    case ValueType::kInt64: MapExact<int64_t>(values, order, components, codes, [](int64_t v) { return v; }); break;
    case ValueType::kUInt64: MapExact<uint64_t>(values, order, components, codes, [](uint64_t v) { return int64_t(v); }); break;
    case ValueType::kFloat32: MapExact<uint32_t>(values, order, components, codes, OrderedFromFloat32Bits); break;
    case ValueType::kFloat64: MapExact<uint64_t>(values, order, components, codes, OrderedFromFloat64Bits); break;
    case ValueType::kString: return Status(StatusCode::kInvalidArgument, "string arrays are not coded");
  }
  return Status::Ok();
}

void ValueMapping::FromCodes(const int64_t* codes, const std::vector<uint32_t>& order,
                             uint32_t components, void* values) const {
  if (step > 0) {
#if defined(DYNAPACK_UNMAP_SSE2)
    if (components == 3 && (type == ValueType::kFloat32 ? UnmapQuantized3<float>(codes, order, values, step)
                                                         : UnmapQuantized3<double>(codes, order, values, step)))
      return;
#endif
    if (type == ValueType::kFloat32)
      UnmapExact<float>(codes, order, components, values, [s = step](int64_t q) { return ScaledCode<float>(q, s); });
    else
      UnmapExact<double>(codes, order, components, values, [s = step](int64_t q) { return ScaledCode<double>(q, s); });
    return;
  }
  switch (type) {
    case ValueType::kInt8: UnmapExact<int8_t>(codes, order, components, values, [](int64_t c) { return int8_t(c); }); break;
    case ValueType::kUInt8: UnmapExact<uint8_t>(codes, order, components, values, [](int64_t c) { return uint8_t(c); }); break;
    case ValueType::kInt16: UnmapExact<int16_t>(codes, order, components, values, [](int64_t c) { return int16_t(c); }); break;
    case ValueType::kUInt16: UnmapExact<uint16_t>(codes, order, components, values, [](int64_t c) { return uint16_t(c); }); break;
    case ValueType::kInt32: UnmapExact<int32_t>(codes, order, components, values, [](int64_t c) { return int32_t(c); }); break;
    case ValueType::kUInt32: UnmapExact<uint32_t>(codes, order, components, values, [](int64_t c) { return uint32_t(c); }); break;
    case ValueType::kInt64: UnmapExact<int64_t>(codes, order, components, values, [](int64_t c) { return c; }); break;
    case ValueType::kUInt64: UnmapExact<uint64_t>(codes, order, components, values, [](int64_t c) { return uint64_t(c); }); break;
    case ValueType::kFloat32: UnmapExact<uint32_t>(codes, order, components, values, Float32BitsFromOrdered); break;
    case ValueType::kFloat64: UnmapExact<uint64_t>(codes, order, components, values, Float64BitsFromOrdered); break;
    case ValueType::kString: break;
  }
}

}  // namespace dynapack
