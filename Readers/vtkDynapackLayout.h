/**
 * @class vtkDynapackLayout
 * @brief How a vtkPolyData is stored around the Dynapack codec.
 *
 * The codec compresses points and triangles only. Everything else a
 * vtkPolyData holds is kept losslessly beside it:
 * - the "CELL" chunk restores the original cells from the codec's triangles:
 *   polygons are fanned into the codec's mesh and given back exactly, strips
 *   are split into triangles for the codec and kept as strips, vertex and
 *   line cells are stored as they are;
 * - each frame's extra bytes hold its point, cell and field data arrays
 *   (names, types, components, attribute roles, raw values); an array equal
 *   to the first frame's is stored as a reference to it.
 *
 * Reader and writer both use this class, so the two cannot drift. Values are
 * stored in the machine's byte order, which is little-endian on every
 * platform ParaView ships for.
 */
#ifndef vtkDynapackLayout_h
#define vtkDynapackLayout_h

#include "DynapackIOReaderModule.h"  // for export macro
#include "vtkSmartPointer.h"        // for vtkSmartPointer
#include "vtkType.h"                // for vtkIdType

#include <cstdint>
#include <map>
#include <string>
#include <utility>
#include <vector>

class vtkAbstractArray;
class vtkCellArray;
class vtkPolyData;

class DYNAPACKIOREADER_EXPORT vtkDynapackLayout
{
public:
  /// ChunkTag("CELL"): the original cell structure.
  static constexpr uint32_t CellChunkTag = 0x4C4C4543u;

  /// Field data arrays the reader adds to its output; the writer skips them.
  static const char* QuantizationStepArrayName() { return "DynapackQuantizationStep"; }
  static const char* MaxErrorArrayName() { return "DynapackMaxError"; }

  /// The mesh as the codec sees it plus what restores the original cells.
  struct Connectivity
  {
    uint32_t NumberOfPoints = 0;
    std::vector<uint32_t> Triangles;  // polygons fanned, then strips split
    std::vector<uint8_t> CellChunk;
    bool operator==(const Connectivity& other) const
    {
      return this->NumberOfPoints == other.NumberOfPoints &&
        this->Triangles == other.Triangles && this->CellChunk == other.CellChunk;
    }
    bool operator!=(const Connectivity& other) const { return !(*this == other); }
  };

  /// Builds the codec's triangles and the cell chunk of `input`. False, with
  /// `error` set, when the input cannot be stored (too many points).
  static bool BuildConnectivity(vtkPolyData* input, Connectivity* connectivity, std::string* error);

  /// The inverse: fills the four cell arrays from the codec's triangles and
  /// the cell chunk. False, with `error` set, when the two do not agree.
  static bool RestoreCells(const std::vector<uint8_t>& cellChunk,
    const std::vector<uint32_t>& triangles, vtkIdType numberOfPoints, vtkCellArray* verts,
    vtkCellArray* lines, vtkCellArray* polys, vtkCellArray* strips, std::string* error);

  /// Serializes the data arrays of successive frames.
  class DYNAPACKIOREADER_EXPORT ArrayEncoder
  {
  public:
    /// The extra bytes for one frame. Arrays that cannot be stored (strings,
    /// bits, variants) are named in `skipped` so the caller can warn.
    std::vector<uint8_t> Encode(vtkPolyData* input, std::vector<std::string>* skipped);

  private:
    // The first frame's raw values, keyed by association and name.
    std::map<std::pair<int, std::string>, std::vector<uint8_t>> FirstFrameValues;
    bool HaveFirstFrame = false;
  };

  /// Restores the arrays of any frame. SetFirstFrame must come first: later
  /// frames may refer to its arrays, which are then shared (same objects, so
  /// a static array keeps its MTime while the animation plays).
  class DYNAPACKIOREADER_EXPORT ArrayDecoder
  {
  public:
    bool SetFirstFrame(const std::vector<uint8_t>& bytes, std::string* error);
    /// Adds the first frame's arrays to `output` (no decoding).
    void AddFirstFrame(vtkPolyData* output) const;
    /// Adds a later frame's arrays to `output`'s point, cell and field data.
    bool Decode(const std::vector<uint8_t>& bytes, vtkPolyData* output, std::string* error) const;

  private:
    struct DecodedArray
    {
      int Association = 0;
      int AttributeType = -1;
      vtkSmartPointer<vtkAbstractArray> Array;
    };
    bool Parse(const std::vector<uint8_t>& bytes, std::vector<DecodedArray>* arrays,
      std::string* error) const;
    static void Add(const DecodedArray& decoded, vtkPolyData* output);
    std::vector<DecodedArray> FirstFrameArrays;  // in stored order
    std::map<std::pair<int, std::string>, size_t> FirstFrameIndex;
  };
};

#endif
// VTK-HeaderTest-Exclude: vtkDynapackLayout.h
