// Giving a container's memory back: `v = {}` keeps a vector's capacity
// (it assigns from an empty list), which is not what freeing a working
// structure needs.
#ifndef DYNAPACK_RELEASE_H_
#define DYNAPACK_RELEASE_H_

namespace dynapack {

template <typename Container>
void Release(Container& c) {
  Container().swap(c);
}

}  // namespace dynapack

#endif  // DYNAPACK_RELEASE_H_
