// The context of a residual, shared by the position and attribute codecs:
// the class the same element and component had in the previous frame
// (parts that moved keep moving), the class of the gate neighbours a and b
// in this frame (parts move together), and the direction a moved (or, when
// it did not, the element itself last frame), which small residuals'
// symbols carry with their sign. Classes are remembered as ClassAndSign
// bytes (residual_coder.h).
#ifndef DYNAPACK_RESIDUAL_CONTEXTS_H_
#define DYNAPACK_RESIDUAL_CONTEXTS_H_

#include <algorithm>
#include <cstdint>

#include "residual_coder.h"

namespace dynapack {

constexpr int kClassBuckets = 6;      // previous frame's class, capped
constexpr int kNeighbourBuckets = 5;  // neighbours' class, capped
constexpr int kSignStates = 3;        // which way: still, +, -
// Contexts of one component with one kind of neighbourhood.
constexpr int kComponentContexts = kClassBuckets * kNeighbourBuckets * kSignStates;

// The context formula tabulated over the ClassAndSign bytes (32 values) it
// reads: a context within its component is
// own_and_hint[own][a] + neighbours[a][b].
struct ContextTables {
  uint8_t own_and_hint[32][32];  // own class bucket, direction hint
  uint8_t neighbours[32][32];    // neighbour class bucket
};

constexpr ContextTables MakeContextTables() {
  ContextTables t{};
  for (int x = 0; x < 32; ++x) {
    for (int y = 0; y < 32; ++y) {
      // x = own, y = a: which way a moved this frame, else the element last frame.
      const int hint = ClassPart(y) ? y : x;
      const int direction = ClassPart(hint) == 0 ? 0 : 1 + int(SignPart(hint));
      const int own = std::min(int(ClassPart(x)), kClassBuckets - 1);
      t.own_and_hint[x][y] = uint8_t(own * kNeighbourBuckets * kSignStates + direction);
      // x = a, y = b.
      const int bucket = std::min(int(std::max(ClassPart(x), ClassPart(y))), kNeighbourBuckets - 1);
      t.neighbours[x][y] = uint8_t(bucket * kSignStates);
    }
  }
  return t;
}
inline constexpr ContextTables kContextTables = MakeContextTables();

inline uint32_t ContextWithin(uint32_t own, uint32_t a, uint32_t b) {
  return kContextTables.own_and_hint[own][a] + kContextTables.neighbours[a][b];
}

}  // namespace dynapack

#endif  // DYNAPACK_RESIDUAL_CONTEXTS_H_
