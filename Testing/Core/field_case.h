// A field case for the tests: an nx x ny grid of quads with a line and two
// vertex cells, and a heat field diffused explicitly on it from a moving
// source (smooth in space and time, as solver output is), with point and
// cell arrays and loose arrays.
#ifndef DYNAPACK_TESTING_FIELD_CASE_H_
#define DYNAPACK_TESTING_FIELD_CASE_H_

#include <dynapack/dynapack.h>

#include <cstdint>
#include <vector>

namespace dynapack::testing {

struct Field {
  PolyMesh mesh;
  std::vector<std::vector<double>> points;       // per frame
  std::vector<std::vector<float>> temperature;   // per point
  std::vector<std::vector<double>> velocity;     // 3 per point
  std::vector<std::vector<int32_t>> material;    // per cell
  std::vector<std::vector<double>> stress;       // per cell
};

Field MakeField(int nx, int ny, int frames);
// temperature (float32, scalars), velocity (float64 x 3, vectors), material
// (int32 cells), stress (float64 cells).
std::vector<AttributeSpec> FieldSpecs();
// A frame's arrays, with a "Title" string and a "TimeValue" loose array.
FrameAttributes AttributesOf(const Field& f, int frame);
std::vector<uint8_t> EncodeField(const Field& f, const std::vector<AttributeSpec>& specs,
                                 const EncoderOptions& options, int skip_loose = 0);
bool SameCells(const CellArray& a, const CellArray& b);

}  // namespace dynapack::testing

#endif  // DYNAPACK_TESTING_FIELD_CASE_H_
