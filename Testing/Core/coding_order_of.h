// The coding order (walk records) the encoder gives a mesh, for tests that
// drive the attribute codec directly.
#ifndef DYNAPACK_TESTING_CODING_ORDER_OF_H_
#define DYNAPACK_TESTING_CODING_ORDER_OF_H_

#include <gtest/gtest.h>

#include <vector>

#include "connectivity_codec.h"

namespace dynapack::testing {

inline CodingOrder CodingOrderOf(const Mesh& mesh) {
  std::vector<uint8_t> payload;
  Result<Connectivity> c = EncodeConnectivity(mesh, &payload);
  EXPECT_TRUE(c.ok()) << c.status().message();
  return c.value().order;
}

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_CODING_ORDER_OF_H_
