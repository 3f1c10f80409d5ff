#include "vtkDynapackLayout.h"

#include "vtkAbstractArray.h"
#include "vtkCellArray.h"
#include "vtkCellArrayIterator.h"
#include "vtkCellData.h"
#include "vtkDataArray.h"
#include "vtkFieldData.h"
#include "vtkIdTypeArray.h"
#include "vtkNew.h"
#include "vtkPointData.h"
#include "vtkPolyData.h"

#include <cstring>
#include <limits>

namespace
{
// Associations as stored in the extra bytes.
enum Association : uint8_t
{
  PointAssociation = 0,
  CellAssociation = 1,
  FieldAssociation = 2,
};
// How an array's values are stored.
enum Storage : uint8_t
{
  InlineValues = 0,
  SameAsFirstFrame = 1,
};
constexpr uint8_t CellChunkVersion = 1;
constexpr uint8_t ArraysVersion = 1;

class ByteWriter
{
public:
  explicit ByteWriter(std::vector<uint8_t>* bytes)
    : Bytes(bytes)
  {
  }
  void Byte(uint8_t value) { this->Bytes->push_back(value); }
  void Varint(uint64_t value)
  {
    while (value >= 0x80)
    {
      this->Bytes->push_back(static_cast<uint8_t>(value | 0x80));
      value >>= 7;
    }
    this->Bytes->push_back(static_cast<uint8_t>(value));
  }
  void Raw(const void* data, size_t size)
  {
    const uint8_t* begin = static_cast<const uint8_t*>(data);
    this->Bytes->insert(this->Bytes->end(), begin, begin + size);
  }
  void String(const std::string& text)
  {
    this->Varint(text.size());
    this->Raw(text.data(), text.size());
  }

private:
  std::vector<uint8_t>* Bytes;
};

// Reads what ByteWriter wrote; every read checks the bytes remaining, so a
// corrupt file gives an error, never an overread or a huge allocation.
class ByteReader
{
public:
  ByteReader(const std::vector<uint8_t>& bytes)
    : Data(bytes.data())
    , Size(bytes.size())
  {
  }
  bool Byte(uint8_t* value)
  {
    if (this->Position >= this->Size)
    {
      return false;
    }
    *value = this->Data[this->Position++];
    return true;
  }
  bool Varint(uint64_t* value)
  {
    uint64_t result = 0;
    for (int shift = 0; shift < 64; shift += 7)
    {
      uint8_t byte;
      if (!this->Byte(&byte))
      {
        return false;
      }
      result |= uint64_t(byte & 0x7F) << shift;
      if (!(byte & 0x80))
      {
        *value = result;
        return true;
      }
    }
    return false;
  }
  // A count of items each taking at least `minItemBytes` of what remains.
  bool Count(uint64_t* value, uint64_t minItemBytes)
  {
    return this->Varint(value) && (minItemBytes == 0 || *value <= this->Remaining() / minItemBytes);
  }
  bool Raw(void* data, size_t size)
  {
    if (size > this->Remaining())
    {
      return false;
    }
    std::memcpy(data, this->Data + this->Position, size);
    this->Position += size;
    return true;
  }
  bool String(std::string* text)
  {
    uint64_t size;
    if (!this->Count(&size, 1))
    {
      return false;
    }
    text->assign(reinterpret_cast<const char*>(this->Data + this->Position), size);
    this->Position += size;
    return true;
  }
  size_t Remaining() const { return this->Size - this->Position; }

private:
  const uint8_t* Data;
  size_t Size;
  size_t Position = 0;
};

// Vertex, line and strip cells (and polygons too small to fan) are stored as
// they are: count, then size and point ids of each cell.
void WriteCellsAsIs(vtkCellArray* cells, ByteWriter* out)
{
  out->Varint(cells ? cells->GetNumberOfCells() : 0);
  if (!cells)
  {
    return;
  }
  auto iter = vtk::TakeSmartPointer(cells->NewIterator());
  for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell())
  {
    vtkIdType size;
    const vtkIdType* ids;
    iter->GetCurrentCell(size, ids);
    out->Varint(size);
    for (vtkIdType i = 0; i < size; ++i)
    {
      out->Varint(ids[i]);
    }
  }
}

// Builds a cell array from offsets and connectivity in one go.
class CellBuilder
{
public:
  CellBuilder()
  {
    this->Offsets->InsertNextValue(0);
  }
  void AddId(vtkIdType id) { this->Ids->InsertNextValue(id); }
  void EndCell() { this->Offsets->InsertNextValue(this->Ids->GetNumberOfValues()); }
  void Finish(vtkCellArray* cells)
  {
    this->Offsets->Squeeze();
    this->Ids->Squeeze();
    cells->SetData(this->Offsets, this->Ids);
  }

private:
  vtkNew<vtkIdTypeArray> Offsets;
  vtkNew<vtkIdTypeArray> Ids;
};

bool ReadCellsAsIs(ByteReader* in, vtkIdType numberOfPoints, vtkCellArray* cells)
{
  uint64_t count;
  if (!in->Count(&count, 1))
  {
    return false;
  }
  CellBuilder builder;
  for (uint64_t c = 0; c < count; ++c)
  {
    uint64_t size;
    if (!in->Count(&size, 1))
    {
      return false;
    }
    for (uint64_t i = 0; i < size; ++i)
    {
      uint64_t id;
      if (!in->Varint(&id) || id >= uint64_t(numberOfPoints))
      {
        return false;
      }
      builder.AddId(static_cast<vtkIdType>(id));
    }
    builder.EndCell();
  }
  builder.Finish(cells);
  return true;
}

bool IsStorable(vtkAbstractArray* array)
{
  vtkDataArray* data = vtkDataArray::SafeDownCast(array);
  return data && data->GetDataType() != VTK_BIT && data->GetDataTypeSize() > 0 &&
    data->HasStandardMemoryLayout();
}

std::string ArrayName(vtkAbstractArray* array)
{
  return array->GetName() ? array->GetName() : "";
}
} // namespace

bool vtkDynapackLayout::BuildConnectivity(
  vtkPolyData* input, Connectivity* connectivity, std::string* error)
{
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  if (numberOfPoints > vtkIdType(std::numeric_limits<uint32_t>::max()))
  {
    *error = "too many points for one Dynapack file: " + std::to_string(numberOfPoints);
    return false;
  }
  connectivity->NumberOfPoints = static_cast<uint32_t>(numberOfPoints);
  connectivity->Triangles.clear();
  connectivity->CellChunk.clear();
  ByteWriter chunk(&connectivity->CellChunk);
  chunk.Byte(CellChunkVersion);

  // Polygons: the sizes as runs (size, count); polygons of three or more
  // points are fanned into the codec's triangles and come back from them,
  // smaller ones are kept as they are after the runs.
  vtkCellArray* polys = input->GetPolys();
  std::vector<std::pair<vtkIdType, uint64_t>> runs;
  vtkNew<vtkCellArray> smallPolys;
  if (polys)
  {
    auto iter = vtk::TakeSmartPointer(polys->NewIterator());
    for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell())
    {
      vtkIdType size;
      const vtkIdType* ids;
      iter->GetCurrentCell(size, ids);
      if (!runs.empty() && runs.back().first == size)
      {
        ++runs.back().second;
      }
      else
      {
        runs.emplace_back(size, 1);
      }
      if (size < 3)
      {
        smallPolys->InsertNextCell(size, ids);
        continue;
      }
      for (vtkIdType i = 1; i + 1 < size; ++i)
      {
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[0]));
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[i]));
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[i + 1]));
      }
    }
  }
  chunk.Varint(runs.size());
  for (const auto& run : runs)
  {
    chunk.Varint(run.first);
    chunk.Varint(run.second);
  }
  WriteCellsAsIs(smallPolys, &chunk);
  WriteCellsAsIs(input->GetVerts(), &chunk);
  WriteCellsAsIs(input->GetLines(), &chunk);

  // Strips are kept as they are and also split into triangles (alternating
  // orientation), so the codec predicts across them like any surface.
  vtkCellArray* strips = input->GetStrips();
  WriteCellsAsIs(strips, &chunk);
  if (strips)
  {
    auto iter = vtk::TakeSmartPointer(strips->NewIterator());
    for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell())
    {
      vtkIdType size;
      const vtkIdType* ids;
      iter->GetCurrentCell(size, ids);
      for (vtkIdType i = 0; i + 2 < size; ++i)
      {
        const bool even = (i % 2) == 0;
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[even ? i : i + 1]));
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[even ? i + 1 : i]));
        connectivity->Triangles.push_back(static_cast<uint32_t>(ids[i + 2]));
      }
    }
  }
  return true;
}

bool vtkDynapackLayout::RestoreCells(const std::vector<uint8_t>& cellChunk,
  const std::vector<uint32_t>& triangles, vtkIdType numberOfPoints, vtkCellArray* verts,
  vtkCellArray* lines, vtkCellArray* polys, vtkCellArray* strips, std::string* error)
{
  ByteReader chunk(cellChunk);
  uint8_t version;
  if (!chunk.Byte(&version) || version != CellChunkVersion)
  {
    *error = "unsupported cell chunk version";
    return false;
  }
  uint64_t runCount;
  if (!chunk.Count(&runCount, 2))
  {
    *error = "truncated cell chunk (polygon sizes)";
    return false;
  }
  std::vector<std::pair<uint64_t, uint64_t>> runs(runCount);
  for (auto& run : runs)
  {
    if (!chunk.Varint(&run.first) || !chunk.Varint(&run.second))
    {
      *error = "truncated cell chunk (polygon sizes)";
      return false;
    }
  }
  vtkNew<vtkCellArray> smallPolys;
  if (!ReadCellsAsIs(&chunk, numberOfPoints, smallPolys) ||
    !ReadCellsAsIs(&chunk, numberOfPoints, verts) ||
    !ReadCellsAsIs(&chunk, numberOfPoints, lines) ||
    !ReadCellsAsIs(&chunk, numberOfPoints, strips))
  {
    *error = "truncated or corrupt cell chunk";
    return false;
  }

  // Polygons of three or more points come back from their fans.
  const size_t triangleCount = triangles.size() / 3;
  size_t triangle = 0;
  vtkIdType smallPoly = 0;
  CellBuilder builder;
  for (const auto& run : runs)
  {
    const uint64_t size = run.first;
    for (uint64_t c = 0; c < run.second; ++c)
    {
      if (size < 3)
      {
        if (smallPoly >= smallPolys->GetNumberOfCells())
        {
          *error = "cell chunk lists more small polygons than it holds";
          return false;
        }
        vtkIdType smallSize;
        const vtkIdType* ids;
        smallPolys->GetCellAtId(smallPoly++, smallSize, ids);
        for (vtkIdType i = 0; i < smallSize; ++i)
        {
          builder.AddId(ids[i]);
        }
      }
      else
      {
        if (size - 2 > triangleCount - triangle)
        {
          *error = "cell chunk lists more polygons than the file has triangles";
          return false;
        }
        const uint32_t* fan = &triangles[3 * triangle];
        builder.AddId(fan[0]);
        builder.AddId(fan[1]);
        for (uint64_t i = 0; i + 2 < size; ++i)
        {
          builder.AddId(fan[3 * i + 2]);
        }
        triangle += size - 2;
      }
      builder.EndCell();
    }
  }
  builder.Finish(polys);

  // The strips' triangles follow the polygons' fans.
  vtkIdType stripTriangles = 0;
  auto iter = vtk::TakeSmartPointer(strips->NewIterator());
  for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell())
  {
    vtkIdType size;
    const vtkIdType* ids;
    iter->GetCurrentCell(size, ids);
    stripTriangles += size > 2 ? size - 2 : 0;
  }
  if (triangle + size_t(stripTriangles) != triangleCount)
  {
    *error = "the cell chunk does not match the file's " + std::to_string(triangleCount) +
      " triangles";
    return false;
  }
  return true;
}

std::vector<uint8_t> vtkDynapackLayout::ArrayEncoder::Encode(
  vtkPolyData* input, std::vector<std::string>* skipped)
{
  struct Entry
  {
    uint8_t Association;
    int AttributeType;
    vtkDataArray* Array;
  };
  std::vector<Entry> entries;
  auto collect = [&](vtkFieldData* data, uint8_t association) {
    vtkDataSetAttributes* attributes = vtkDataSetAttributes::SafeDownCast(data);
    for (int i = 0; data && i < data->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* array = data->GetAbstractArray(i);
      const std::string name = ArrayName(array);
      if (association == FieldAssociation &&
        (name == vtkDynapackLayout::QuantizationStepArrayName() ||
          name == vtkDynapackLayout::MaxErrorArrayName()))
      {
        continue;  // the reader's own report of the quantization, not user data
      }
      if (!IsStorable(array))
      {
        skipped->push_back(name);
        continue;
      }
      entries.push_back({ association, attributes ? attributes->IsArrayAnAttribute(i) : -1,
        vtkDataArray::SafeDownCast(array) });
    }
  };
  collect(input->GetPointData(), PointAssociation);
  collect(input->GetCellData(), CellAssociation);
  collect(input->GetFieldData(), FieldAssociation);

  std::vector<uint8_t> bytes;
  const bool firstFrame = !this->HaveFirstFrame;
  this->HaveFirstFrame = true;  // even without arrays: later ones are not "first"
  if (entries.empty())
  {
    return bytes;  // nothing to store: no extra bytes at all
  }
  ByteWriter out(&bytes);
  out.Byte(ArraysVersion);
  out.Varint(entries.size());
  for (const Entry& entry : entries)
  {
    vtkDataArray* array = entry.Array;
    const std::string name = ArrayName(array);
    const size_t valueBytes = size_t(array->GetNumberOfValues()) * array->GetDataTypeSize();
    const uint8_t* values = static_cast<const uint8_t*>(array->GetVoidPointer(0));
    const auto key = std::make_pair(int(entry.Association), name);

    bool sameAsFirst = false;
    if (!firstFrame)
    {
      auto first = this->FirstFrameValues.find(key);
      sameAsFirst = first != this->FirstFrameValues.end() && first->second.size() == valueBytes &&
        std::memcmp(first->second.data(), values, valueBytes) == 0;
    }
    out.Byte(entry.Association);
    out.Byte(sameAsFirst ? SameAsFirstFrame : InlineValues);
    out.String(name);
    out.Byte(static_cast<uint8_t>(entry.AttributeType + 1));  // -1 (none) becomes 0
    out.Varint(array->GetDataType());
    out.Varint(array->GetNumberOfComponents());
    out.Varint(array->GetNumberOfTuples());
    if (!sameAsFirst)
    {
      out.Raw(values, valueBytes);
    }
    if (firstFrame)
    {
      this->FirstFrameValues[key].assign(values, values + valueBytes);
    }
  }
  return bytes;
}

bool vtkDynapackLayout::ArrayDecoder::Parse(
  const std::vector<uint8_t>& bytes, std::vector<DecodedArray>* arrays, std::string* error) const
{
  arrays->clear();
  if (bytes.empty())
  {
    return true;  // a frame without arrays
  }
  ByteReader in(bytes);
  uint8_t version;
  uint64_t count;
  if (!in.Byte(&version) || version != ArraysVersion || !in.Count(&count, 6))
  {
    *error = "unsupported or corrupt array data";
    return false;
  }
  for (uint64_t a = 0; a < count; ++a)
  {
    uint8_t association, storage, attribute;
    std::string name;
    uint64_t type, components, tuples;
    if (!in.Byte(&association) || !in.Byte(&storage) || !in.String(&name) ||
      !in.Byte(&attribute) || !in.Varint(&type) || !in.Varint(&components) ||
      !in.Varint(&tuples) || association > FieldAssociation || storage > SameAsFirstFrame ||
      components == 0 || components > uint64_t(std::numeric_limits<int>::max()))
    {
      *error = "corrupt array header in frame data";
      return false;
    }
    DecodedArray decoded;
    decoded.Association = association;
    decoded.AttributeType = int(attribute) - 1;
    if (storage == SameAsFirstFrame)
    {
      auto first = this->FirstFrameIndex.find(std::make_pair(int(association), name));
      if (first == this->FirstFrameIndex.end())
      {
        *error = "frame data refers to array '" + name + "' missing from the first frame";
        return false;
      }
      decoded.Array = this->FirstFrameArrays[first->second].Array;
      arrays->push_back(decoded);
      continue;
    }
    vtkSmartPointer<vtkDataArray> array =
      vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(static_cast<int>(type)));
    if (!array || array->GetDataType() == VTK_BIT || !array->HasStandardMemoryLayout())
    {
      *error = "array '" + name + "' has an unknown type " + std::to_string(type);
      return false;
    }
    const uint64_t typeSize = uint64_t(array->GetDataTypeSize());
    if (tuples > in.Remaining() / components / typeSize)
    {
      *error = "array '" + name + "' is truncated";
      return false;
    }
    array->SetName(name.empty() ? nullptr : name.c_str());
    array->SetNumberOfComponents(static_cast<int>(components));
    array->SetNumberOfTuples(static_cast<vtkIdType>(tuples));
    in.Raw(array->GetVoidPointer(0), size_t(tuples * components * typeSize));
    decoded.Array = array;
    arrays->push_back(decoded);
  }
  return true;
}

bool vtkDynapackLayout::ArrayDecoder::SetFirstFrame(
  const std::vector<uint8_t>& bytes, std::string* error)
{
  this->FirstFrameArrays.clear();
  this->FirstFrameIndex.clear();
  std::vector<DecodedArray> arrays;
  if (!this->Parse(bytes, &arrays, error))
  {
    return false;
  }
  for (size_t i = 0; i < arrays.size(); ++i)
  {
    this->FirstFrameIndex[std::make_pair(arrays[i].Association, ArrayName(arrays[i].Array))] = i;
  }
  this->FirstFrameArrays = std::move(arrays);
  return true;
}

void vtkDynapackLayout::ArrayDecoder::Add(const DecodedArray& decoded, vtkPolyData* output)
{
  if (decoded.Association == FieldAssociation)
  {
    output->GetFieldData()->AddArray(decoded.Array);
    return;
  }
  vtkDataSetAttributes* attributes = decoded.Association == PointAssociation
    ? static_cast<vtkDataSetAttributes*>(output->GetPointData())
    : static_cast<vtkDataSetAttributes*>(output->GetCellData());
  if (decoded.AttributeType >= 0)
  {
    attributes->SetAttribute(decoded.Array, decoded.AttributeType);
  }
  else
  {
    attributes->AddArray(decoded.Array);
  }
}

void vtkDynapackLayout::ArrayDecoder::AddFirstFrame(vtkPolyData* output) const
{
  for (const DecodedArray& decoded : this->FirstFrameArrays)
  {
    Add(decoded, output);
  }
}

bool vtkDynapackLayout::ArrayDecoder::Decode(
  const std::vector<uint8_t>& bytes, vtkPolyData* output, std::string* error) const
{
  std::vector<DecodedArray> arrays;
  if (!this->Parse(bytes, &arrays, error))
  {
    return false;
  }
  for (const DecodedArray& decoded : arrays)
  {
    Add(decoded, output);
  }
  return true;
}
