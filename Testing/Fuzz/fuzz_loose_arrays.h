// The check on loose arrays shared by the fuzz targets: each holds exactly
// tuples x components values (strings, or bytes of its type).
#ifndef DYNAPACK_TESTING_FUZZ_LOOSE_ARRAYS_H_
#define DYNAPACK_TESTING_FUZZ_LOOSE_ARRAYS_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "fuzz_check.h"

namespace dynapack::fuzz {

inline void CheckLooseArrays(const std::vector<LooseArray>& arrays) {
  for (const LooseArray& a : arrays) {
    const uint64_t count = a.tuples * a.components;
    if (a.type == ValueType::kString) FUZZ_CHECK(a.strings.size() == count && a.values.empty(), "'%s'", a.name.c_str());
    else FUZZ_CHECK(a.values.size() == count * ValueTypeSize(a.type) && a.strings.empty(), "'%s'", a.name.c_str());
  }
}

}  // namespace dynapack::fuzz

#endif  // DYNAPACK_TESTING_FUZZ_LOOSE_ARRAYS_H_
