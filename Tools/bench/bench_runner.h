// Running one method and setting on the animation: encode and decode `runs`
// times each for the median speed, then the error of the decoded frames
// against the originals.
#ifndef DYNAPACK_TOOLS_BENCH_BENCH_RUNNER_H_
#define DYNAPACK_TOOLS_BENCH_BENCH_RUNNER_H_

#include "bench_codec.h"
#include "bench_report.h"
#include "frame_files.h"

namespace dynapack::bench {

// The float32 copy and the sequence's bounding box, from frames as read.
BenchAnimation MakeBenchAnimation(io::Animation animation);

BenchRow RunCodec(Codec& codec, const BenchAnimation& animation, int runs);

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_BENCH_RUNNER_H_
