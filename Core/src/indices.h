// Strongly typed indices: a vertex index cannot be passed where a corner or a
// face index is wanted, the typical mix-up of mesh code.
#ifndef DYNAPACK_INDICES_H_
#define DYNAPACK_INDICES_H_

#include <cstdint>

namespace dynapack {

template <typename Tag>
struct TypedIndex {
  static constexpr uint32_t kInvalidValue = 0xffffffffu;
  uint32_t value = kInvalidValue;

  constexpr TypedIndex() = default;
  constexpr explicit TypedIndex(uint32_t v) : value(v) {}
  constexpr bool valid() const { return value != kInvalidValue; }
  constexpr bool operator==(TypedIndex o) const { return value == o.value; }
  constexpr bool operator!=(TypedIndex o) const { return value != o.value; }
  constexpr bool operator<(TypedIndex o) const { return value < o.value; }
};

using CornerIndex = TypedIndex<struct CornerTag>;
using VertexIndex = TypedIndex<struct VertexTag>;
using FaceIndex = TypedIndex<struct FaceTag>;

constexpr CornerIndex kNoCorner{};
constexpr VertexIndex kNoVertex{};
constexpr FaceIndex kNoFace{};

}  // namespace dynapack

#endif  // DYNAPACK_INDICES_H_
