// FNV-1a over bytes: the fuzz targets compare what two decodes gave by it
// without keeping every frame.
#ifndef DYNAPACK_TESTING_FUZZ_HASH_H_
#define DYNAPACK_TESTING_FUZZ_HASH_H_

#include <cstddef>
#include <cstdint>

namespace dynapack::fuzz {

inline uint64_t HashBytes(const void* data, size_t size, uint64_t hash = 14695981039346656037ull) {
  const uint8_t* p = static_cast<const uint8_t*>(data);
  for (size_t i = 0; i < size; ++i) hash = (hash ^ p[i]) * 1099511628211ull;
  return hash;
}

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_FUZZ_HASH_H_
