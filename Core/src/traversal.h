// The dynapack traversal: the order in which vertex positions are coded and,
// for each vertex, the neighbours its predictors read. It follows the
// Edgebreaker walk (the same order as the paper's recursive dynapack(c)):
// a vertex is coded where the walk first meets it, predicted from the gate
// vertices a, b and the vertex o facing the gate in the parent face.
// Split copies of a vertex are coded once; dummy vertices never; vertices no
// triangle uses come last.
#ifndef DYNAPACK_TRAVERSAL_H_
#define DYNAPACK_TRAVERSAL_H_

#include <dynapack/dynapack.h>

#include <vector>

#include "edgebreaker.h"

namespace dynapack {

// Which neighbours a vertex has for prediction (all earlier in coding order).
enum class Neighbourhood : uint8_t {
  kNone = 0,      // seed vertex or unused vertex: previous coded vertex
  kOne = 1,       // a only
  kEdge = 2,      // a and b (the parent face is a dummy)
  kTriangle = 3,  // a, b and o: the full space-time predictors apply
};

struct VertexRecord {
  uint32_t a = 0, b = 0, o = 0;  // coding-order indices
  Neighbourhood level = Neighbourhood::kNone;
};

struct CodingOrder {
  std::vector<uint32_t> input_vertex;  // coding index -> input vertex
  std::vector<VertexRecord> records;   // per coding index
};

constexpr uint32_t kDummyVertex = 0xffffffffu;

// walk_input_vertex: per walk vertex, the input vertex (kDummyVertex for a
// dummy). Fails when the map is inconsistent (decoder input). Without
// `with_unused`, the order stops after the vertices faces use, and nothing
// is sized by num_input_vertices: a decoder appends the others once the
// first frame has shown it holds them.
Result<CodingOrder> BuildCodingOrder(const Walk& walk,
                                     const std::vector<uint32_t>& walk_input_vertex,
                                     uint32_t num_input_vertices, bool with_unused = true);
// Appends the vertices no face uses, in input order.
void AppendUnusedVertices(uint32_t num_input_vertices, CodingOrder* order);

}  // namespace dynapack

#endif  // DYNAPACK_TRAVERSAL_H_
