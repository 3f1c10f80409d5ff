// The four predictors of the paper, shared by encoder and decoder so that the
// two cannot drift. Positions are quantized integers in coding order, 3 per
// vertex; `cur` holds this frame's vertices coded so far, `prev` the whole
// previous frame. n = b, p = a in the paper's notation.
#ifndef DYNAPACK_PREDICTORS_H_
#define DYNAPACK_PREDICTORS_H_

#include <cmath>
#include <cstdint>

#if defined(__SSE2__)
#include <emmintrin.h>
#endif

#include "replica_frame.h"
#include "rounding.h"
#include "traversal.h"

namespace dynapack {

// Format 2 codes each residual as q - p modulo 2^32 (a signed 32-bit
// value), so q comes back exactly whatever p is, and a prediction only
// matters modulo 2^32. The frame loop takes the parallelogram rules in
// 32-bit lanes, all three axes at once; the rules below give the same
// values exactly, modulo 2^32.
inline int32_t Wrap32(int64_t p) { return int32_t(uint32_t(uint64_t(p))); }

// The full-neighbourhood rule of space (kElp false: a + b - o) or ELP
// (prev_i + motion of a + motion of b - motion of o), modulo 2^32, into
// out[0..2] (out[3] is scratch). a, b, o are coding indices. Reads the
// value after each vertex it reads: the frame buffers keep a spare one.
template <bool kElp>
inline void PredictParallelogramWrapped(uint32_t a, uint32_t b, uint32_t o, const int32_t* cur,
                                        const int32_t* prev, uint32_t i, int32_t out[4]) {
#if defined(__SSE2__)
  auto load = [](const int32_t* p) { return _mm_loadu_si128(reinterpret_cast<const __m128i*>(p)); };
  __m128i p = _mm_sub_epi32(_mm_add_epi32(load(cur + 3 * a), load(cur + 3 * b)), load(cur + 3 * o));
  if constexpr (kElp) {
    const __m128i before = _mm_sub_epi32(_mm_add_epi32(load(prev + 3 * a), load(prev + 3 * b)),
                                         load(prev + 3 * o));
    p = _mm_add_epi32(_mm_sub_epi32(p, before), load(prev + 3 * i));
  }
  _mm_store_si128(reinterpret_cast<__m128i*>(out), p);
#else
  for (int k = 0; k < 3; ++k) {
    uint32_t p = uint32_t(cur[3 * a + k]) + uint32_t(cur[3 * b + k]) - uint32_t(cur[3 * o + k]);
    if constexpr (kElp)
      p += uint32_t(prev[3 * i + k]) - uint32_t(prev[3 * a + k]) - uint32_t(prev[3 * b + k]) +
           uint32_t(prev[3 * o + k]);
    out[k] = int32_t(p);
  }
#endif
}

// The same rules exactly, for every other caller.
inline void PredictSpaceParallelogram(uint32_t a, uint32_t b, uint32_t o, const int32_t* cur,
                                      int64_t out[3]) {
  for (int k = 0; k < 3; ++k) out[k] = int64_t(cur[3 * a + k]) + cur[3 * b + k] - cur[3 * o + k];
}
inline void PredictElpParallelogram(uint32_t a, uint32_t b, uint32_t o, const int32_t* cur,
                                    const int32_t* prev, uint32_t i, int64_t out[3]) {
  for (int k = 0; k < 3; ++k) {
    const int64_t motion = (int64_t(cur[3 * a + k]) - prev[3 * a + k]) +
                           (int64_t(cur[3 * b + k]) - prev[3 * b + k]) -
                           (int64_t(cur[3 * o + k]) - prev[3 * o + k]);
    out[k] = prev[3 * i + k] + motion;
  }
}

// Space only: the parallelogram n + p - o, reduced where neighbours lack.
inline void PredictSpace(const VertexRecord& r, const int32_t* cur, uint32_t i, int64_t out[3]) {
  const int32_t* a = cur + 3 * r.a;
  const int32_t* b = cur + 3 * r.b;
  switch (r.level) {
    case Neighbourhood::kTriangle:
      PredictSpaceParallelogram(r.a, r.b, r.o, cur, out);
      break;
    case Neighbourhood::kEdge:
      for (int k = 0; k < 3; ++k) out[k] = (int64_t(a[k]) + b[k]) >> 1;
      break;
    case Neighbourhood::kOne:
      for (int k = 0; k < 3; ++k) out[k] = a[k];
      break;
    case Neighbourhood::kNone:
      for (int k = 0; k < 3; ++k) out[k] = i ? cur[3 * (i - 1) + k] : 0;
      break;
  }
}

// Time only: where the vertex was in the previous frame.
inline void PredictTime(const int32_t* prev, uint32_t i, int64_t out[3]) {
  for (int k = 0; k < 3; ++k) out[k] = prev[3 * i + k];
}

// Extended Lorenzo: v(f-1) + parallelogram(f) - parallelogram(f-1), which
// is exact for translations; with fewer neighbours, the neighbours' motion.
inline void PredictElp(const VertexRecord& r, const int32_t* cur, const int32_t* prev, uint32_t i,
                       int64_t out[3]) {
  if (r.level == Neighbourhood::kTriangle)
    return PredictElpParallelogram(r.a, r.b, r.o, cur, prev, i, out);
  const uint32_t a = 3 * r.a, b = 3 * r.b;
  for (int k = 0; k < 3; ++k) {
    int64_t motion = 0;
    switch (r.level) {
      case Neighbourhood::kEdge:
        motion = ((int64_t(cur[a + k]) - prev[a + k]) + (int64_t(cur[b + k]) - prev[b + k])) >> 1;
        break;
      case Neighbourhood::kOne:
        motion = int64_t(cur[a + k]) - prev[a + k];
        break;
      case Neighbourhood::kNone:
      case Neighbourhood::kTriangle:  // returned above
        break;
    }
    out[k] = prev[3 * i + k] + motion;
  }
}

// Replica: the vertex's coordinates in the local frame (A, B, C) of the
// opposite triangle in frame f-1, replayed in that triangle's frame f.
// C = (A x B) / sqrt|A x B| scales like an edge, so the prediction is exact
// for rigid motion with uniform scaling. IEEE double arithmetic with the
// operation order fixed here (and no FMA contraction: -ffp-contract=off)
// gives the same integers on every build. Falls back to ELP when either
// triangle is degenerate or neighbours lack.
inline void PredictReplica(const VertexRecord& r, const int32_t* cur, const int32_t* prev,
                           uint32_t i, int64_t out[3]) {
  if (r.level != Neighbourhood::kTriangle) return PredictElp(r, cur, prev, i, out);
  const uint32_t a = 3 * r.a, b = 3 * r.b, o = 3 * r.o, v = 3 * i;
  double A[3], B[3], D[3], A2[3], B2[3];
  for (int k = 0; k < 3; ++k) {
    A[k] = double(int64_t(prev[a + k]) - prev[o + k]);
    B[k] = double(int64_t(prev[b + k]) - prev[o + k]);
    D[k] = double(int64_t(prev[v + k]) - prev[o + k]);
    A2[k] = double(int64_t(cur[a + k]) - cur[o + k]);
    B2[k] = double(int64_t(cur[b + k]) - cur[o + k]);
  }
  ReplicaFrame f;
  if (!LocalFrame(A, B, D, A2, B2, &f)) return PredictElp(r, cur, prev, i, out);
  constexpr double kLimit = 1099511627776.0;  // 2^40: far outside any frame
  for (int k = 0; k < 3; ++k) {
    double p = double(cur[o + k]) + f.alpha * A2[k] + f.beta * B2[k] + f.gamma * (f.normal[k] * f.scale) + 0.5;
    if (!(p > -kLimit)) p = -kLimit;  // also NaN
    if (!(p < kLimit)) p = kLimit;
    out[k] = FloorToInt64(p);
  }
}

}  // namespace dynapack

#endif  // DYNAPACK_PREDICTORS_H_
