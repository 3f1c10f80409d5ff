// The CONN chunk: the mesh's connectivity, coded once per file.
//
// Edgebreaker symbols and S tips, then what gives the input back exactly:
// walk vertex -> input vertex (merges split copies, marks dummies), walk face
// -> input triangle and its rotation (the input's order and corner order),
// and the degenerate triangles verbatim. All integers go through the same
// adaptive coder as residuals, as deltas, so locality in the input's
// numbering is cheap. The vertex numbers and rotations come in one of two
// layouts, whichever is smaller for the mesh: in walk order (1.0), or in the
// input's triangle order (format 2.0), where vertices numbered by first use and
// triangles that start at their lowest vertex cost next to nothing.
#ifndef DYNAPACK_CONNECTIVITY_CODEC_H_
#define DYNAPACK_CONNECTIVITY_CODEC_H_

#include <dynapack/dynapack.h>

#include <optional>
#include <vector>

#include "traversal.h"

namespace dynapack {

// kAdjacentFaces (format 2.1): as kInputOrder, and the triangles' order is
// coded in the input's order too, each triangle as one of the faces around
// the one before it (ranked), so an input whose triangles follow each other
// across the mesh (grids, fans, subdivisions, solver meshes) costs a few
// bits a triangle instead of a walk-order delta.
enum class MapLayout { kWalkOrder, kInputOrder, kAdjacentFaces };

struct Connectivity {
  Walk walk;  // its counts and parents (the faces are freed once coded)
  std::vector<uint32_t> walk_input_vertex;  // kDummyVertex for dummies
  CodingOrder order;
  std::vector<uint32_t> triangles;  // decoder: the input's, 3 per triangle (the encoder has them)
  // Per walked face: the input triangle, or kNoTriangle for a dummy face.
  std::vector<uint32_t> face_triangle;
  static constexpr uint32_t kNoTriangle = 0xffffffffu;
  uint32_t num_components = 0;
  // Encoder: the layout the payload uses (HEAD feature bits).
  MapLayout layout = MapLayout::kWalkOrder;
  // The vertex numbers of layouts kInputOrder and kAdjacentFaces are coded
  // by runs (format 2.3, HEAD feature bit 8).
  bool cursor_numbers = false;
  // Their triangle order and rotations are coded with order contexts, and
  // escaped triangles by rings (format 2.4, HEAD feature bit 9).
  bool order_contexts = false;
};

// Builds the manifold, walks it and serializes everything into `payload`, in
// `layout`, or in the smaller one when none is given.
Result<Connectivity> EncodeConnectivity(const Mesh& mesh, std::vector<uint8_t>* payload,
                                        std::optional<MapLayout> layout = std::nullopt,
                                        bool number_runs = true, bool order_contexts = true);

// The coding order it gives stops after the vertices faces use: those no
// face uses are a bare claim of the header until the frames show them
// (AppendUnusedVertices).
Result<Connectivity> DecodeConnectivity(const uint8_t* data, size_t size, uint32_t num_vertices,
                                        uint32_t num_triangles, MapLayout layout, bool cursor_numbers = false,
                                        bool order_contexts = false);

}  // namespace dynapack

#endif  // DYNAPACK_CONNECTIVITY_CODEC_H_
