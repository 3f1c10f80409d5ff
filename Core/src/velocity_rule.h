// The velocity rule (format 2.8, attribute predictor 7): a three-component
// point attribute coded on integers (the "auto" positions, a quantized
// vector) predicted by its value in the reference frame plus W times
// another three-component point attribute's values there, rounded:
//   v(i) ~ v'(i) + round(W u'(i)).
// Solvers write each step's velocity beside its positions, and a velocity
// known to its own (finer) tolerance tells where a point goes next far
// better than its neighbours' motion does; W takes in the frame interval
// and the quantization step, so the encoder fits it to each frame (least
// squares) and the frame names it with its source.
#ifndef DYNAPACK_VELOCITY_RULE_H_
#define DYNAPACK_VELOCITY_RULE_H_

#include <cstddef>
#include <cstdint>

#include "value_mapping.h"

namespace dynapack {

// What the decoder gives back for an attribute's integers, as numbers:
// quantized floats dequantized, lossless floats as themselves, integers as
// integers (count values).
void NumbersOf(const ValueMapping& mapping, bool lossless_floats, const int64_t* codes, size_t count,
               double* numbers);

// The least-squares W of v - v' ~ W u' over count values; 0 when u' is all
// zero or not finite.
double FitVelocityWeight(const int64_t* cur, const int64_t* prev, const double* source, size_t count);

// round(W u'), per value; 0 where the product is not finite or not below
// 2^62 in magnitude (a NaN or infinite velocity predicts no motion).
void VelocityOffsets(const double* source, double weight, size_t count, int64_t* offsets);

}  // namespace dynapack

#endif  // DYNAPACK_VELOCITY_RULE_H_
