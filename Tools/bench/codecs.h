// The methods dynapack-bench runs: one factory per method (each defined in its
// own <method>_codec.cc, compiled only when its library was found), and the
// list of every setting to run for an animation.
#ifndef DYNAPACK_TOOLS_BENCH_CODECS_H_
#define DYNAPACK_TOOLS_BENCH_CODECS_H_

#include <memory>
#include <string>
#include <vector>

#include "bench_codec.h"

namespace dynapack::bench {

// reference_window 1 is the paper's scheme (setting "B bits"); more adds
// ", window W" to the setting, and pieces > 1 ", P pieces".
std::unique_ptr<Codec> MakeDynapackCodec(Predictor predictor, int bits, int reference_window,
                                         const Bounds& sequence_bounds, int pieces = 1);
// Positions bit-exact (float32 frames).
std::unique_ptr<Codec> MakeDynapackLosslessCodec(int reference_window, int pieces = 1);
// What a Dynapack setting of `pieces` > 1 ends with.
std::string PiecesSuffix(int pieces);
std::unique_ptr<Codec> MakeRawCodec();
#ifdef DYNAPACK_BENCH_HAVE_DRACO
std::unique_ptr<Codec> MakeDracoCodec(int bits, const Bounds& sequence_bounds);
#endif
#if defined(DYNAPACK_BENCH_HAVE_MESHOPT) && defined(DYNAPACK_BENCH_HAVE_ZSTD)
std::unique_ptr<Codec> MakeMeshoptZstdCodec(int bits, const Bounds& sequence_bounds);
#endif
#ifdef DYNAPACK_BENCH_HAVE_FPZIP
std::unique_ptr<Codec> MakeFpzipCodec(int precision);  // 32: lossless
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZFP
std::unique_ptr<Codec> MakeZfpCodec(int bits, const Bounds& sequence_bounds);
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZSTD
std::unique_ptr<Codec> MakeZstdRawCodec(int level);
#endif
enum class DeltaBackend { kXz, kZstdLong };
std::unique_ptr<Codec> MakeDeltaCodec(DeltaBackend backend, int order, int bits,
                                      const Bounds& sequence_bounds);
#ifdef DYNAPACK_HAVE_VTK_IO
std::unique_ptr<Codec> MakeVtkXmlCodec(const std::string& scratch_dir);
#endif

struct CodecPlan {
  std::vector<int> bits;             // Dynapack and the quantizing peers
  std::vector<int> reference_windows;  // Dynapack's, each with every bits
  std::vector<int> fpzip_precisions;  // 32 = lossless
  std::vector<int> pieces = {1};     // Dynapack's piece counts, each with every setting
  std::vector<std::string> methods;  // only these; empty = all
  std::string scratch_dir;           // for methods that write files
};

struct CodecList {
  std::vector<std::unique_ptr<Codec>> codecs;
  // Methods this build lacks, each with the reason ("libdraco-dev not found").
  std::vector<std::string> skipped;
};

// Dynapack at each of `bits`: every predictor at every reference window of
// the plan (space at window 1 only: it uses no earlier frame), the plan's
// methods only; grouped by predictor and window, then by bits.
std::vector<std::unique_ptr<Codec>> MakeDynapackCodecs(const CodecPlan& plan,
                                                       const std::vector<int>& bits,
                                                       const Bounds& sequence_bounds);

// Every method and setting of the plan that this build has, in table order.
CodecList MakeCodecs(const BenchAnimation& animation, const CodecPlan& plan);

// Names of every method the bench knows, whether built in or not.
std::vector<std::string> AllMethodNames();

}  // namespace dynapack::bench

#endif  // DYNAPACK_TOOLS_BENCH_CODECS_H_
