// Replica's local frame, shared by the positions' predictor (predictors.h)
// and the attribute codec's rule (replica_rule.h): the element's offset D
// from o as coordinates along the reference frame's edges A = a - o,
// B = b - o and along their normal scaled like an edge, and this frame's
// normal with its scale. IEEE double arithmetic in the order written (no
// FMA contraction: -ffp-contract=off), which docs/FORMAT.md specifies.
#ifndef DYNAPACK_REPLICA_FRAME_H_
#define DYNAPACK_REPLICA_FRAME_H_

#include <cmath>

namespace dynapack {

struct ReplicaFrame {
  double alpha, beta, gamma;  // along A, B and their normal
  double normal[3];           // A2 x B2
  double scale;               // 1 / sqrt(|A2 x B2|): the normal, scaled like an edge
};

// False when either triangle is degenerate.
inline bool LocalFrame(const double A[3], const double B[3], const double D[3], const double A2[3],
                       const double B2[3], ReplicaFrame* out) {
  const double N[3] = {A[1] * B[2] - A[2] * B[1], A[2] * B[0] - A[0] * B[2], A[0] * B[1] - A[1] * B[0]};
  double* N2 = out->normal;
  N2[0] = A2[1] * B2[2] - A2[2] * B2[1];
  N2[1] = A2[2] * B2[0] - A2[0] * B2[2];
  N2[2] = A2[0] * B2[1] - A2[1] * B2[0];
  const double nn = N[0] * N[0] + N[1] * N[1] + N[2] * N[2];
  const double nn2 = N2[0] * N2[0] + N2[1] * N2[1] + N2[2] * N2[2];
  const double aa = A[0] * A[0] + A[1] * A[1] + A[2] * A[2];
  const double bb = B[0] * B[0] + B[1] * B[1] + B[2] * B[2];
  const double ab = A[0] * B[0] + A[1] * B[1] + A[2] * B[2];
  const double ad = A[0] * D[0] + A[1] * D[1] + A[2] * D[2];
  const double bd = B[0] * D[0] + B[1] * D[1] + B[2] * D[2];
  const double den = aa * bb - ab * ab;
  if (!(nn > 0) || !(nn2 > 0) || !(den > 0)) return false;
  out->alpha = (ad * bb - bd * ab) / den;
  out->beta = (bd * aa - ad * ab) / den;
  const double len = std::sqrt(nn);
  out->gamma = (D[0] * N[0] + D[1] * N[1] + D[2] * N[2]) / (len * std::sqrt(len));
  out->scale = 1.0 / std::sqrt(std::sqrt(nn2));
  return true;
}

}  // namespace dynapack

#endif  // DYNAPACK_REPLICA_FRAME_H_
