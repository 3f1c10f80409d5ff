// Wavefront OBJ frames: `v x y z` and `f a b c ...` (1-based, negative
// indices relative, `a/b/c` forms accepted; polygons are fanned).
#ifndef DYNAPACK_TOOLS_OBJ_IO_H_
#define DYNAPACK_TOOLS_OBJ_IO_H_

#include "frame_files.h"

namespace dynapack::io {
// want_triangles: the faces are kept (the first frame). first_triangles (a
// later frame): the faces must be these, checked as they are read and not
// kept. Neither: faces are skipped.
Result<MeshFrame> ReadObj(const std::string& path, bool want_triangles,
                          const std::vector<uint32_t>* first_triangles = nullptr);
}  // namespace dynapack::io

#endif  // DYNAPACK_TOOLS_OBJ_IO_H_
