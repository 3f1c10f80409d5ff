// libFuzzer's hooks for the decoder's fuzzer: the chunk-aware mutations
// of chunk_mutator.h, libFuzzer's own when none applies (the input is no
// longer a chunked file).
#include <cstring>
#include <random>

#include "chunk_mutator.h"

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size, unsigned int seed) {
  using namespace dynapack::fuzz;
  std::minstd_rand rng(seed);
  const std::vector<uint8_t> bytes(data, data + size);
  for (int attempt = 0; attempt < 4; ++attempt) {
    const std::vector<uint8_t> out = MutateChunks(PickMutation(rng), bytes, max_size, rng, LLVMFuzzerMutate);
    if (out.empty()) continue;
    std::memcpy(data, out.data(), out.size());
    return out.size();
  }
  return LLVMFuzzerMutate(data, size, max_size);
}

extern "C" size_t LLVMFuzzerCustomCrossOver(const uint8_t* data1, size_t size1, const uint8_t* data2,
                                            size_t size2, uint8_t* out, size_t max_out_size,
                                            unsigned int seed) {
  std::minstd_rand rng(seed);
  const std::vector<uint8_t> joined = dynapack::fuzz::CrossOverChunks(
      std::vector<uint8_t>(data1, data1 + size1), std::vector<uint8_t>(data2, data2 + size2), max_out_size, rng);
  if (!joined.empty()) std::memcpy(out, joined.data(), joined.size());
  return joined.size();  // 0: libFuzzer tries another mutation
}
