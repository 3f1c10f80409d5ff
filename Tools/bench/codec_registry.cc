#include <algorithm>
#include <filesystem>
#include <system_error>

#include "codecs.h"

namespace dynapack::bench {

uint64_t Encoded::bytes() const {
  uint64_t total = 0;
  for (const auto& buffer : buffers) total += buffer.size();
  for (const auto& file : files) {
    std::error_code error;
    const auto size = std::filesystem::file_size(file, error);
    if (!error) total += size;
  }
  return total;
}

std::vector<std::string> AllMethodNames() {
  return {"dynapack-space", "dynapack-time", "dynapack-elp", "dynapack-replica", "dynapack-auto", "dynapack-lossless",
          "draco",          "meshopt-zstd",  "fpzip",        "zfp",
          "zstd-raw",       "delta-xz",      "delta-zstd",   "vtk-xml-zlib",
          "raw"};
}

namespace {
bool Wanted(const CodecPlan& plan, const std::string& method) {
  return plan.methods.empty() ||
         std::find(plan.methods.begin(), plan.methods.end(), method) != plan.methods.end();
}
}  // namespace

std::vector<std::unique_ptr<Codec>> MakeDynapackCodecs(const CodecPlan& plan,
                                                       const std::vector<int>& bits,
                                                       const Bounds& sequence_bounds) {
  std::vector<std::unique_ptr<Codec>> codecs;
  for (Predictor predictor :
       {Predictor::kSpace, Predictor::kTime, Predictor::kElp, Predictor::kReplica, Predictor::kAuto})
    for (int window : plan.reference_windows)
      if (window == 1 || predictor != Predictor::kSpace)
        for (int pieces : plan.pieces)
          for (int b : bits) {
            std::unique_ptr<Codec> codec = MakeDynapackCodec(predictor, b, window, sequence_bounds, pieces);
            if (Wanted(plan, codec->method())) codecs.push_back(std::move(codec));
          }
  return codecs;
}

CodecList MakeCodecs(const BenchAnimation& animation, const CodecPlan& plan) {
  CodecList list;
  const Bounds& box = animation.bounds;
  [[maybe_unused]] auto skip = [&](const std::string& method, const std::string& why) {
    if (Wanted(plan, method)) list.skipped.push_back(method + " (" + why + ")");
  };
  auto add = [&](std::unique_ptr<Codec> codec) {
    if (Wanted(plan, codec->method())) list.codecs.push_back(std::move(codec));
  };

  list.codecs = MakeDynapackCodecs(plan, plan.bits, box);
  for (int window : plan.reference_windows)
    for (int pieces : plan.pieces) add(MakeDynapackLosslessCodec(window, pieces));

#ifdef DYNAPACK_BENCH_HAVE_DRACO
  for (int bits : plan.bits) add(MakeDracoCodec(bits, box));
#else
  skip("draco", "built without libdraco-dev");
#endif

#if defined(DYNAPACK_BENCH_HAVE_MESHOPT) && defined(DYNAPACK_BENCH_HAVE_ZSTD)
  // 16-bit storage, as KHR_mesh_quantization allows at most.
  for (int bits : plan.bits)
    if (bits <= 16) add(MakeMeshoptZstdCodec(bits, box));
#else
  skip("meshopt-zstd", "built without libmeshoptimizer-dev or libzstd-dev");
#endif

#ifdef DYNAPACK_BENCH_HAVE_FPZIP
  for (int precision : plan.fpzip_precisions) add(MakeFpzipCodec(precision));
#else
  skip("fpzip", "built without libfpzip-dev");
#endif

#ifdef DYNAPACK_BENCH_HAVE_ZFP
  for (int bits : plan.bits) add(MakeZfpCodec(bits, box));
#else
  skip("zfp", "built without libzfp-dev");
#endif

#ifdef DYNAPACK_BENCH_HAVE_ZSTD
  for (int level : {3, 19}) add(MakeZstdRawCodec(level));
#else
  skip("zstd-raw", "built without libzstd-dev");
#endif

#ifdef DYNAPACK_BENCH_HAVE_LZMA
  for (int order : {1, 2})
    for (int bits : plan.bits) add(MakeDeltaCodec(DeltaBackend::kXz, order, bits, box));
#endif
#ifdef DYNAPACK_BENCH_HAVE_ZSTD
  for (int order : {1, 2})
    for (int bits : plan.bits) add(MakeDeltaCodec(DeltaBackend::kZstdLong, order, bits, box));
#endif
#ifndef DYNAPACK_BENCH_HAVE_LZMA
  skip("delta-xz", "built without liblzma-dev");
#endif
#ifndef DYNAPACK_BENCH_HAVE_ZSTD
  skip("delta-zstd", "built without libzstd-dev");
#endif

#ifdef DYNAPACK_HAVE_VTK_IO
  add(MakeVtkXmlCodec(plan.scratch_dir + "/vtk-xml"));
#else
  skip("vtk-xml-zlib", "tools built without VTK");
#endif

  add(MakeRawCodec());
  return list;
}

}  // namespace dynapack::bench
