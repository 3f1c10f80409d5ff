// The CONN chunk: the mesh's connectivity, coded once per file.
//
// Edgebreaker symbols and S tips, then what gives the input back exactly:
// walk vertex -> input vertex (merges split copies, marks dummies), walk face
// -> input triangle and its rotation (the input's order and corner order),
// and the degenerate triangles verbatim. All integers go through the same
// adaptive coder as residuals, as deltas, so locality in the input's
// numbering is cheap.
#ifndef DYNAPACK_CONNECTIVITY_CODEC_H_
#define DYNAPACK_CONNECTIVITY_CODEC_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "traversal.h"

namespace dynapack {

struct Connectivity {
  Walk walk;
  std::vector<uint32_t> walk_input_vertex;  // kDummyVertex for dummies
  CodingOrder order;
  std::vector<uint32_t> triangles;  // the input's, 3 per triangle
  uint32_t num_components = 0;
};

// Builds the manifold, walks it and serializes everything into `payload`.
Result<Connectivity> EncodeConnectivity(const Mesh& mesh, std::vector<uint8_t>* payload);

Result<Connectivity> DecodeConnectivity(const uint8_t* data, size_t size,
                                        uint32_t num_vertices, uint32_t num_triangles);

}  // namespace dynapack

#endif  // DYNAPACK_CONNECTIVITY_CODEC_H_
