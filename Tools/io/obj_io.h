// Wavefront OBJ frames: `v x y z` and `f a b c ...` (1-based, negative
// indices relative, `a/b/c` forms accepted; polygons are fanned).
#ifndef DYNAPACK_TOOLS_OBJ_IO_H_
#define DYNAPACK_TOOLS_OBJ_IO_H_

#include "frame_files.h"

namespace dynapack::io {
Result<MeshFrame> ReadObj(const std::string& path, bool want_triangles);
}  // namespace dynapack::io

#endif  // DYNAPACK_TOOLS_OBJ_IO_H_
