// The velocity rule (format 2.8, attribute predictor 7): a three-component
// point attribute predicted by its value in the reference frame plus W
// times another three-component point attribute's values there,
//   v(i) ~ v'(i) + W u'(i),
// on its steps (quantized values, integers, the "auto" positions: the
// offset rounded to a whole step) or on its floats (lossless float32 and
// float64, the lossless positions among them: the sum taken on the float,
// then its ordered bits). Solvers write each step's velocity beside its
// positions, and a velocity known to its own (finer) tolerance tells where
// a point goes next far better than its neighbours' motion does; W takes in
// the frame interval and the quantization steps, so the encoder fits it to
// each frame (least squares) and the frame names it with its source.
// The trend rule (format 2.11) is the same rule on any attribute with its
// own change into the reference, u' = v' - v'' (TrendNumbers), as source.
#ifndef DYNAPACK_VELOCITY_RULE_H_
#define DYNAPACK_VELOCITY_RULE_H_

#include <cstddef>
#include <cstdint>

#include "ratio_rule.h"
#include "value_mapping.h"

namespace dynapack {

// What the decoder gives back for an attribute's integers, as numbers:
// quantized floats dequantized, lossless floats as themselves, integers as
// integers (count values).
void NumbersOf(const ValueMapping& mapping, bool lossless_floats, const int64_t* codes, size_t count,
               double* numbers);

// The trend rule's source (2.11): an attribute's change from the frame
// before its reference (`earlier`) to the reference (`before`), in what
// the weight multiplies: steps for integers and quantized values (the
// codes' difference, exact), the floats' difference for lossless floats
// (0 where either float or the difference is neither zero nor normal).
void TrendNumbers(FloatBits floats, const int64_t* before, const int64_t* earlier, size_t count, double* numbers);

// The least-squares W of v - v' ~ W u' over count values, v and v' the
// target's steps (target kNone) or floats; 0 when u' is all zero or not
// finite.
double FitVelocityWeight(FloatBits target, const int64_t* cur, const int64_t* prev, const double* source,
                         size_t count);

// The kinematic rule (format 2.14): v(i) ~ v'(i) + W u'(i) + W_now u(i),
// u the source's values in the frame being coded. A point moves over the
// frame interval by its velocity at both ends' mix (the solver's
// integrator and output interval set the mix), so the source read at both
// ends predicts where it goes to a fraction of the one-ended rule's
// residuals. The numbers W u' + W_now u, each product 0 where an input or
// it is neither zero nor normal (no flush-to-zero mode changes them), into
// `numbers` (which may be `before`); VelocityOffsets takes them at weight 1.
void KinematicNumbers(const double* before, const double* now, double weight, double now_weight, size_t count,
                      double* numbers);

// The least-squares (W, W_now) of v - v' ~ W u' + W_now u; false when the
// two sources are (nearly) proportional or not finite, where the one weight
// of FitVelocityWeight is all there is.
bool FitKinematicWeights(FloatBits target, const int64_t* cur, const int64_t* prev, const double* before,
                         const double* now, size_t count, double* weight, double* now_weight);

// The offsets p - v' (modulo 2^64) of the predictions p: on steps,
// round(W u') (0 where W u' is not finite or not below 2^62 in magnitude);
// on floats, the ordered bits of the float v' + W u' (0 where v', W u', the
// sum or the float it rounds to is neither zero nor normal, so that no
// flush-to-zero mode can change it).
void VelocityOffsets(FloatBits target, const int64_t* prev, const double* source, double weight, size_t count,
                     int64_t* offsets);

}  // namespace dynapack

#endif  // DYNAPACK_VELOCITY_RULE_H_
