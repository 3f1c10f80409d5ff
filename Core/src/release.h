// Giving a container's memory back: `v = {}` keeps a vector's capacity
// (it assigns from an empty list), which is not what freeing a working
// structure needs.
#ifndef DYNAPACK_RELEASE_H_
#define DYNAPACK_RELEASE_H_

#include <utility>

namespace dynapack {

template <typename Container>
void Release(Container& c) {
  Container empty;
  std::swap(c, empty);
}

}  // namespace dynapack

#endif  // DYNAPACK_RELEASE_H_
