#include "vtkDynapackReader.h"

#include "vtkBitArray.h"
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArraySelection.h"
#include "vtkDoubleArray.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"
#include "vtkTypeUInt64Array.h"

#include <vtksys/SystemTools.hxx>

#include <dynapack/dynapack.h>

#include <algorithm>
#include <cstring>
#include <fstream>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDynapackReader);

namespace
{
// The VTK type an attribute's values come back in: the writer's own type
// when this VTK has it with the same size, else the codec type's usual one.
vtkSmartPointer<vtkAbstractArray> NewArray(dynapack::ValueType type, uint32_t appType)
{
  using dynapack::ValueType;
  if (type == ValueType::kString)
  {
    return vtkSmartPointer<vtkStringArray>::New();
  }
  if (appType == VTK_BIT && type == ValueType::kUInt8)
  {
    return vtkSmartPointer<vtkBitArray>::New();
  }
  vtkSmartPointer<vtkDataArray> array =
    vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(static_cast<int>(appType)));
  if (array && array->HasStandardMemoryLayout() && appType != VTK_BIT &&
    size_t(array->GetDataTypeSize()) == dynapack::ValueTypeSize(type))
  {
    return array;
  }
  static const int usual[] = { VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT,
    VTK_INT, VTK_UNSIGNED_INT, VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG, VTK_FLOAT, VTK_DOUBLE };
  return vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(usual[size_t(type)]));
}

// Fills `array` (made by NewArray) with `values` one byte a value for bits,
// else in the array's own layout.
void SetValues(vtkAbstractArray* array, const void* values, dynapack::ValueType type)
{
  if (array->GetNumberOfValues() == 0)
  {
    return;
  }
  if (vtkBitArray* bits = vtkBitArray::SafeDownCast(array))
  {
    const uint8_t* bytes = static_cast<const uint8_t*>(values);
    for (vtkIdType i = 0; i < bits->GetNumberOfValues(); ++i)
    {
      bits->SetValue(i, bytes[i]);
    }
    return;
  }
  std::memcpy(array->GetVoidPointer(0), values,
    size_t(array->GetNumberOfValues()) * dynapack::ValueTypeSize(type));
}

vtkSmartPointer<vtkAbstractArray> ArrayOf(const dynapack::LooseArray& loose)
{
  vtkSmartPointer<vtkAbstractArray> array = NewArray(loose.type, loose.app_type);
  array->SetName(loose.name.c_str());
  array->SetNumberOfComponents(int(loose.components));
  array->SetNumberOfTuples(vtkIdType(loose.tuples));
  if (vtkStringArray* strings = vtkStringArray::SafeDownCast(array))
  {
    for (size_t i = 0; i < loose.strings.size(); ++i)
    {
      strings->SetValue(vtkIdType(i), loose.strings[i]);
    }
  }
  else
  {
    SetValues(array, loose.values.data(), loose.type);
  }
  return array;
}

void AddArray(vtkPolyData* output, dynapack::Association association, int role,
  vtkAbstractArray* array)
{
  if (association == dynapack::Association::kField)
  {
    output->GetFieldData()->AddArray(array);
    return;
  }
  vtkDataSetAttributes* attributes = association == dynapack::Association::kPoint
    ? static_cast<vtkDataSetAttributes*>(output->GetPointData())
    : static_cast<vtkDataSetAttributes*>(output->GetCellData());
  if (role >= 0 && role < vtkDataSetAttributes::NUM_ATTRIBUTES && vtkDataArray::SafeDownCast(array))
  {
    attributes->SetAttribute(array, role);
  }
  else
  {
    attributes->AddArray(array);
  }
}

vtkDataArraySelection* SelectionFor(dynapack::Association association,
  vtkDataArraySelection* points, vtkDataArraySelection* cells)
{
  return association == dynapack::Association::kPoint ? points
    : association == dynapack::Association::kCell     ? cells
                                                      : nullptr;
}

void SetCells(const dynapack::CellArray& cells, vtkCellArray* out)
{
  if (cells.num_cells() == 0)
  {
    out->Initialize();
    return;
  }
  vtkNew<vtkIdTypeArray> offsets, ids;
  offsets->SetNumberOfValues(vtkIdType(cells.offsets.size()));
  ids->SetNumberOfValues(vtkIdType(cells.connectivity.size()));
  std::copy(cells.offsets.begin(), cells.offsets.end(), offsets->GetPointer(0));
  std::copy(cells.connectivity.begin(), cells.connectivity.end(), ids->GetPointer(0));
  out->SetData(offsets, ids);
}
} // namespace

struct vtkDynapackReader::vtkInternals
{
  std::unique_ptr<dynapack::Decoder> Decoder;
  int OpenThreads = 0;  // DecoderOptions::threads it was opened with
  std::string OpenFileName;
  std::string OpenFileStamp;  // see FileStamp

  // Built once per open and shared by every step's output.
  vtkNew<vtkCellArray> Verts, Lines, Polys, Strips;
  vtkNew<vtkDoubleArray> StepArray, MaxErrorArray;
  vtkNew<vtkDataArraySelection> PointSelection, CellSelection;

  // One decoded step: its points, the coded arrays that are enabled (null
  // for the others) and its loose arrays.
  struct Frame
  {
    vtkSmartPointer<vtkPoints> Points;
    std::vector<vtkSmartPointer<vtkAbstractArray>> Arrays;
    std::vector<dynapack::LooseArray> Loose;
  };
  // Decoded frames by index (see Get) and the last frame the decoder
  // produced, from which it continues without a keyframe.
  std::map<uint32_t, Frame> Frames;
  long LastDecoded = -1;
  std::vector<bool> Enabled;  // per coded attribute, as the cached frames were decoded

  void Close()
  {
    this->ClosePieces();
    this->Decoder.reset();
    this->OpenFileName.clear();
    this->Frames.clear();
    this->LastDecoded = -1;
  }

  bool IsSelected(dynapack::Association association, const std::string& name)
  {
    vtkDataArraySelection* selection =
      SelectionFor(association, this->PointSelection, this->CellSelection);
    // Arrays only later steps have are not listed: they are read.
    return !selection || !selection->ArrayExists(name.c_str()) ||
      selection->ArrayIsEnabled(name.c_str());
  }

  // Brings the decoder's enabled attributes in line with the selections; a
  // change drops the frames cached with the old ones.
  void ApplySelection()
  {
    const std::vector<dynapack::AttributeInfo>& attributes = this->Decoder->attributes();
    std::vector<bool> enabled(attributes.size());
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      enabled[i] = this->IsSelected(attributes[i].spec.association, attributes[i].spec.name);
    }
    if (enabled == this->Enabled)
    {
      return;
    }
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      this->Decoder->SetAttributeEnabled(i, enabled[i]);
    }
    this->Enabled = enabled;
    this->Frames.clear();
    this->LastDecoded = -1;
  }

  size_t FrameBytes() const
  {
    const dynapack::FileInfo& info = this->Decoder->info();
    size_t bytes = size_t(info.num_vertices) * 3 *
      (info.point_type == dynapack::PointType::kFloat64 ? sizeof(double) : sizeof(float));
    const std::vector<dynapack::AttributeInfo>& attributes = this->Decoder->attributes();
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      if (this->Enabled[i])
      {
        const dynapack::AttributeSpec& spec = attributes[i].spec;
        const size_t tuples = spec.association == dynapack::Association::kPoint
          ? size_t(info.num_vertices)
          : size_t(info.num_cells);
        bytes += tuples * spec.components * dynapack::ValueTypeSize(spec.type);
      }
    }
    return bytes;
  }

  // The frame: cached, or decoded from the nearest place the decoder can
  // start from (the frame after the last one decoded, or where the Decoder
  // says decoding `frame` starts). Every frame decoded on the way is cached, so stepping
  // back through them later costs nothing.
  dynapack::Status Get(uint32_t frame, size_t cacheBytes, const Frame** out)
  {
    this->ApplySelection();
    const size_t maxFrames = std::max<size_t>(1, cacheBytes / std::max<size_t>(this->FrameBytes(), 1));
    this->Evict(frame, maxFrames);  // the cache size may have been lowered
    auto cached = this->Frames.find(frame);
    if (cached != this->Frames.end())
    {
      *out = &cached->second;
      return dynapack::Status::Ok();
    }
    uint32_t from = this->Decoder->DecodeStart(frame);
    if (this->LastDecoded >= long(from) && this->LastDecoded < long(frame))
    {
      from = uint32_t(this->LastDecoded + 1);
    }
    for (uint32_t f = from; f <= frame; ++f)
    {
      Frame decoded;
      const dynapack::Status status = this->Decode(f, &decoded);
      if (!status.ok())
      {
        this->LastDecoded = -1;
        return status;
      }
      this->LastDecoded = f;
      // A frame decoded again only to reach `frame` keeps its first objects.
      this->Frames.emplace(f, std::move(decoded));
      this->Evict(frame, maxFrames);
    }
    *out = &this->Frames[frame];
    return dynapack::Status::Ok();
  }

  dynapack::Status Decode(uint32_t frame, Frame* out)
  {
    const dynapack::FileInfo& info = this->Decoder->info();
    vtkNew<vtkPoints> points;
    dynapack::Status status;
    if (info.point_type == dynapack::PointType::kFloat64)
    {
      vtkNew<vtkDoubleArray> xyz;
      xyz->SetNumberOfComponents(3);
      xyz->SetNumberOfTuples(info.num_vertices);
      points->SetData(xyz);
      status = this->Decoder->DecodeFrame(frame, xyz->GetPointer(0));
    }
    else
    {
      vtkNew<vtkFloatArray> xyz;
      xyz->SetNumberOfComponents(3);
      xyz->SetNumberOfTuples(info.num_vertices);
      points->SetData(xyz);
      status = this->Decoder->DecodeFrame(frame, xyz->GetPointer(0));
    }
    if (!status.ok())
    {
      return status;
    }
    out->Points = points;
    const std::vector<dynapack::AttributeInfo>& attributes = this->Decoder->attributes();
    out->Arrays.assign(attributes.size(), nullptr);
    std::vector<uint8_t> bits;
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      if (!this->Enabled[i])
      {
        continue;
      }
      const dynapack::AttributeSpec& spec = attributes[i].spec;
      vtkSmartPointer<vtkAbstractArray> array = NewArray(spec.type, spec.app_type);
      array->SetName(spec.name.c_str());
      array->SetNumberOfComponents(int(spec.components));
      array->SetNumberOfTuples(vtkIdType(info.TuplesOf(spec.association)));
      if (vtkBitArray::SafeDownCast(array))
      {
        bits.resize(size_t(array->GetNumberOfValues()));
        status = this->Decoder->DecodeAttribute(frame, i, bits.data());
        SetValues(array, bits.data(), spec.type);
      }
      else
      {
        status = this->Decoder->DecodeAttribute(frame, i, array->GetVoidPointer(0));
      }
      if (!status.ok())
      {
        return status;
      }
      out->Arrays[i] = array;
    }
    auto loose = this->Decoder->DecodeLooseArrays(frame);
    if (!loose.ok())
    {
      return loose.status();
    }
    out->Loose = loose.take();
    return dynapack::Status::Ok();
  }

  // Drops the frames farthest from `keep` until at most maxFrames remain.
  void Evict(uint32_t keep, size_t maxFrames)
  {
    auto distance = [keep](uint32_t f) { return f > keep ? f - keep : keep - f; };
    while (this->Frames.size() > maxFrames)
    {
      auto first = this->Frames.begin();
      auto last = std::prev(this->Frames.end());
      this->Frames.erase(distance(first->first) >= distance(last->first) ? first : last);
    }
  }

  // Reading pieces (a parallel request): this requester's file pieces
  // [Begin, End), each with its own decoder kept between steps, joined into
  // one output whose points are the pieces' points (each once, ascending
  // file number) and whose cells are theirs in the file's order.
  struct PieceSet
  {
    uint32_t Begin = 0, End = 0;
    bool Built = false;
    std::vector<std::unique_ptr<dynapack::Decoder>> Decoders;
    // Per piece, its local points' and cells' places in the output.
    std::vector<std::vector<vtkIdType>> PointIndex, CellIndex;
    vtkNew<vtkCellArray> Verts, Lines, Polys, Strips;
    vtkNew<vtkIdTypeArray> PointIds, CellIds;  // the file's numbers
    std::vector<bool> Enabled;
    long LastFrame = -1;  // the step in Last, -1 when none
    Frame Last;
  };
  PieceSet Pieces;

  void ClosePieces()
  {
    this->Pieces.Decoders.clear();  // before the decoder they share the file with
    this->Pieces.Built = false;
    this->Pieces.LastFrame = -1;
    this->Pieces.Last = Frame();
  }

  // Opens pieces [begin, end) and lays out the output they make.
  dynapack::Status OpenPieces(uint32_t begin, uint32_t end)
  {
    PieceSet& set = this->Pieces;
    if (set.Built && set.Begin == begin && set.End == end)
    {
      return dynapack::Status::Ok();
    }
    this->ClosePieces();
    set.Begin = begin;
    set.End = end;
    std::vector<uint32_t> points;
    for (uint32_t k = begin; k < end; ++k)
    {
      auto piece = this->Decoder->OpenPiece(k);
      if (!piece.ok())
      {
        return piece.status();
      }
      const std::vector<uint32_t>& own = this->Decoder->PiecePoints(k);
      if (piece.value()->info().num_vertices != own.size() ||
        piece.value()->cells().num_cells() != this->Decoder->PieceCells(k).size())
      {
        return dynapack::Status(dynapack::StatusCode::kCorruptData,
          "piece " + std::to_string(k) + " has other points or cells than the file lists for it");
      }
      set.Decoders.push_back(piece.take());
      points.insert(points.end(), own.begin(), own.end());
    }
    std::sort(points.begin(), points.end());
    points.erase(std::unique(points.begin(), points.end()), points.end());
    set.PointIds->SetName("DynapackPointIds");
    set.PointIds->SetNumberOfValues(vtkIdType(points.size()));
    std::copy(points.begin(), points.end(), set.PointIds->GetPointer(0));
    set.PointIndex.assign(set.Decoders.size(), {});
    for (uint32_t k = begin; k < end; ++k)
    {
      std::vector<vtkIdType>& index = set.PointIndex[k - begin];
      for (uint32_t global : this->Decoder->PiecePoints(k))
      {
        const auto place = std::lower_bound(points.begin(), points.end(), global);
        index.push_back(vtkIdType(place - points.begin()));
      }
    }

    // Cells kind by kind, every piece's in the file's order.
    struct Place
    {
      uint64_t Global;
      size_t Piece;
      uint64_t Local;  // in the piece's kind
      uint64_t LocalCell;  // in the piece's cells
    };
    using Kind = dynapack::CellArray dynapack::Cells::*;
    const Kind kinds[] = { &dynapack::Cells::verts, &dynapack::Cells::lines,
      &dynapack::Cells::polys, &dynapack::Cells::strips };
    vtkCellArray* outs[] = { set.Verts, set.Lines, set.Polys, set.Strips };
    std::vector<uint64_t> kindStart(set.Decoders.size(), 0);
    std::vector<uint64_t> cellIds;
    set.CellIndex.assign(set.Decoders.size(), {});
    for (size_t p = 0; p < set.Decoders.size(); ++p)
    {
      set.CellIndex[p].resize(size_t(this->Decoder->PieceCells(begin + uint32_t(p)).size()));
    }
    for (int kind = 0; kind < 4; ++kind)
    {
      std::vector<Place> places;
      for (size_t p = 0; p < set.Decoders.size(); ++p)
      {
        const std::vector<uint64_t>& global = this->Decoder->PieceCells(begin + uint32_t(p));
        const dynapack::CellArray& cells = set.Decoders[p]->cells().*kinds[kind];
        for (uint64_t j = 0; j < cells.num_cells(); ++j)
        {
          places.push_back({ global[size_t(kindStart[p] + j)], p, j, kindStart[p] + j });
        }
        kindStart[p] += cells.num_cells();
      }
      std::sort(places.begin(), places.end(),
        [](const Place& a, const Place& b) { return a.Global < b.Global; });
      dynapack::CellArray joined;
      joined.offsets.push_back(0);
      for (const Place& place : places)
      {
        const dynapack::CellArray& cells = set.Decoders[place.Piece]->cells().*kinds[kind];
        const std::vector<vtkIdType>& index = set.PointIndex[place.Piece];
        const size_t local = size_t(place.Local);
        for (uint64_t i = cells.offsets[local]; i < cells.offsets[local + 1]; ++i)
        {
          joined.connectivity.push_back(uint32_t(index[cells.connectivity[size_t(i)]]));
        }
        joined.offsets.push_back(joined.connectivity.size());
        set.CellIndex[place.Piece][size_t(place.LocalCell)] = vtkIdType(cellIds.size());
        cellIds.push_back(place.Global);
      }
      SetCells(joined, outs[kind]);
    }
    set.CellIds->SetName("DynapackCellIds");
    set.CellIds->SetNumberOfValues(vtkIdType(cellIds.size()));
    std::copy(cellIds.begin(), cellIds.end(), set.CellIds->GetPointer(0));
    set.Enabled.clear();
    set.Built = true;
    return dynapack::Status::Ok();
  }

  // The enabled attributes in the piece decoders; a change drops the step kept.
  void ApplyPieceSelection()
  {
    const std::vector<dynapack::AttributeInfo>& attributes = this->Decoder->attributes();
    std::vector<bool> enabled(attributes.size());
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      enabled[i] = this->IsSelected(attributes[i].spec.association, attributes[i].spec.name);
    }
    if (enabled == this->Pieces.Enabled)
    {
      return;
    }
    for (const auto& piece : this->Pieces.Decoders)
    {
      for (size_t i = 0; i < attributes.size(); ++i)
      {
        piece->SetAttributeEnabled(i, enabled[i]);
      }
    }
    this->Pieces.Enabled = enabled;
    this->Pieces.LastFrame = -1;
  }

  // An array of attribute `i` with `tuples` tuples (values not set).
  vtkSmartPointer<vtkAbstractArray> NewAttributeArray(size_t i, vtkIdType tuples) const
  {
    const dynapack::AttributeSpec& spec = this->Decoder->attributes()[i].spec;
    vtkSmartPointer<vtkAbstractArray> array = NewArray(spec.type, spec.app_type);
    array->SetName(spec.name.c_str());
    array->SetNumberOfComponents(int(spec.components));
    array->SetNumberOfTuples(tuples);
    return array;
  }

  // The pieces' step `frame`, joined: each piece decoded into its own
  // buffer, its tuples scattered to their places in the output.
  dynapack::Status DecodePieces(uint32_t frame, const Frame** out)
  {
    PieceSet& set = this->Pieces;
    this->ApplyPieceSelection();
    if (set.LastFrame == long(frame))
    {
      *out = &set.Last;
      return dynapack::Status::Ok();
    }
    set.LastFrame = -1;
    const dynapack::FileInfo& info = this->Decoder->info();
    const bool isDouble = info.point_type == dynapack::PointType::kFloat64;
    const vtkIdType numPoints = set.PointIds->GetNumberOfValues();
    const vtkIdType numCells = set.CellIds->GetNumberOfValues();
    Frame decoded;
    decoded.Points = vtkSmartPointer<vtkPoints>::New();
    decoded.Points->SetDataType(isDouble ? VTK_DOUBLE : VTK_FLOAT);
    decoded.Points->SetNumberOfPoints(numPoints);
    const std::vector<dynapack::AttributeInfo>& attributes = this->Decoder->attributes();
    decoded.Arrays.assign(attributes.size(), nullptr);
    std::vector<std::vector<uint8_t>> joined(attributes.size());
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      if (set.Enabled[i])
      {
        const bool point = attributes[i].spec.association == dynapack::Association::kPoint;
        decoded.Arrays[i] = this->NewAttributeArray(i, point ? numPoints : numCells);
        joined[i].resize(size_t(decoded.Arrays[i]->GetNumberOfValues()) *
          dynapack::ValueTypeSize(attributes[i].spec.type));
      }
    }
    std::vector<uint8_t> buffer;
    // Copies tuple t of `from` (tuples of `size` bytes) to index[t] of `to`.
    auto scatter = [](const uint8_t* from, const std::vector<vtkIdType>& index, size_t size,
                     uint8_t* to) {
      for (size_t t = 0; t < index.size(); ++t)
      {
        std::memcpy(to + size_t(index[t]) * size, from + t * size, size);
      }
    };
    for (size_t p = 0; p < set.Decoders.size(); ++p)
    {
      dynapack::Decoder& piece = *set.Decoders[p];
      const size_t pointSize = 3 * (isDouble ? sizeof(double) : sizeof(float));
      buffer.resize(set.PointIndex[p].size() * pointSize);
      const dynapack::Status status = isDouble
        ? piece.DecodeFrame(frame, reinterpret_cast<double*>(buffer.data()))
        : piece.DecodeFrame(frame, reinterpret_cast<float*>(buffer.data()));
      if (!status.ok())
      {
        return status;
      }
      scatter(buffer.data(), set.PointIndex[p], pointSize,
        static_cast<uint8_t*>(decoded.Points->GetData()->GetVoidPointer(0)));
      for (size_t i = 0; i < attributes.size(); ++i)
      {
        if (!set.Enabled[i])
        {
          continue;
        }
        const dynapack::AttributeSpec& spec = attributes[i].spec;
        const std::vector<vtkIdType>& index =
          spec.association == dynapack::Association::kPoint ? set.PointIndex[p] : set.CellIndex[p];
        const size_t tupleSize = spec.components * dynapack::ValueTypeSize(spec.type);
        buffer.resize(index.size() * tupleSize);
        const dynapack::Status decodedAttribute = piece.DecodeAttribute(frame, i, buffer.data());
        if (!decodedAttribute.ok())
        {
          return decodedAttribute;
        }
        scatter(buffer.data(), index, tupleSize, joined[i].data());
      }
    }
    for (size_t i = 0; i < attributes.size(); ++i)
    {
      if (decoded.Arrays[i])
      {
        SetValues(decoded.Arrays[i], joined[i].data(), attributes[i].spec.type);
      }
    }
    // Loose arrays are piece 0's: its requester gives the field data.
    if (set.Begin == 0 && !set.Decoders.empty())
    {
      auto loose = set.Decoders[0]->DecodeLooseArrays(frame);
      if (!loose.ok())
      {
        return loose.status();
      }
      for (dynapack::LooseArray& array : loose.value())
      {
        const bool point = array.association == dynapack::Association::kPoint;
        const bool cell = array.association == dynapack::Association::kCell;
        const uint64_t tuples = point ? uint64_t(numPoints) : cell ? uint64_t(numCells) : array.tuples;
        if (array.tuples == tuples)
        {
          decoded.Loose.push_back(std::move(array));
        }
      }
    }
    set.Last = std::move(decoded);
    set.LastFrame = long(frame);
    *out = &set.Last;
    return dynapack::Status::Ok();
  }

  // The stored step nearest to `time` (a tie goes to the earlier step), so
  // floating-point noise in a requested time cannot pick a neighbour.
  uint32_t NearestFrame(double time) const
  {
    const std::vector<double>& times = this->Decoder->times();
    auto next = std::lower_bound(times.begin(), times.end(), time);
    if (next == times.begin())
    {
      return 0;
    }
    if (next == times.end())
    {
      return static_cast<uint32_t>(times.size() - 1);
    }
    auto previous = next - 1;
    return static_cast<uint32_t>(
      (time - *previous <= *next - time ? previous : next) - times.begin());
  }

  // Lists the file's point and cell arrays in the selections, keeping the
  // status of arrays already listed.
  void ListArrays()
  {
    auto reset = [](vtkDataArraySelection* selection) {
      std::map<std::string, int> previous;
      for (int i = 0; i < selection->GetNumberOfArrays(); ++i)
      {
        previous[selection->GetArrayName(i)] = selection->GetArraySetting(i);
      }
      selection->RemoveAllArrays();
      return previous;
    };
    const std::map<std::string, int> points = reset(this->PointSelection);
    const std::map<std::string, int> cells = reset(this->CellSelection);
    auto add = [&](dynapack::Association association, const std::string& name) {
      vtkDataArraySelection* selection =
        SelectionFor(association, this->PointSelection, this->CellSelection);
      if (!selection || selection->ArrayExists(name.c_str()))
      {
        return;
      }
      const std::map<std::string, int>& previous =
        association == dynapack::Association::kPoint ? points : cells;
      auto it = previous.find(name);
      selection->AddArray(name.c_str(), it == previous.end() || it->second != 0);
    };
    for (const dynapack::AttributeInfo& a : this->Decoder->attributes())
    {
      add(a.spec.association, a.spec.name);
    }
    auto first = this->Decoder->DecodeLooseArrays(0);
    if (first.ok())
    {
      for (const dynapack::LooseArray& a : first.value())
      {
        add(a.association, a.name);
      }
    }
  }
};

namespace
{
// What tells a changed file from the same one: modification time (to the
// nanosecond where the system keeps it), size and inode. The writer replaces
// files by renaming, so a rewrite within the same second still shows.
std::string FileStamp(const char* path)
{
  vtksys::SystemTools::Stat_t info;
  if (vtksys::SystemTools::Stat(path, &info) != 0)
  {
    return std::string();
  }
  std::string stamp = std::to_string(info.st_mtime) + ":" + std::to_string(info.st_size) + ":" +
    std::to_string(info.st_ino);
#if defined(__linux__)
  stamp += ":" + std::to_string(info.st_mtim.tv_nsec);
#endif
  return stamp;
}
} // namespace

vtkDynapackReader::vtkDynapackReader()
  : Internals(new vtkInternals)
{
  this->SetNumberOfInputPorts(0);
  this->Internals->StepArray->SetName("DynapackQuantizationStep");
  this->Internals->MaxErrorArray->SetName("DynapackMaxError");
  // A changed selection re-executes the reader.
  vtkNew<vtkCallbackCommand> modified;
  modified->SetClientData(this);
  modified->SetCallback([](vtkObject*, unsigned long, void* self, void*) {
    static_cast<vtkDynapackReader*>(self)->Modified();
  });
  this->Internals->PointSelection->AddObserver(vtkCommand::ModifiedEvent, modified);
  this->Internals->CellSelection->AddObserver(vtkCommand::ModifiedEvent, modified);
}

vtkDynapackReader::~vtkDynapackReader()
{
  this->SetFileName(nullptr);
  delete this->Internals;
}

int vtkDynapackReader::CanReadFile(const char* fileName)
{
  if (!fileName || !vtksys::SystemTools::FileExists(fileName, /*isFile=*/true))
  {
    return 0;
  }
  // The preamble: the magic, then the major version (1 and 2 are read).
  std::ifstream in(fileName, std::ios::binary);
  unsigned char preamble[10] = {};
  if (!in.read(reinterpret_cast<char*>(preamble), sizeof preamble))
  {
    return 0;
  }
  static const unsigned char magic[8] = { 0x89, 'D', 'P', 'K', '\r', '\n', 0x1a, '\n' };
  const int major = preamble[8] | preamble[9] << 8;
  return std::memcmp(preamble, magic, 8) == 0 && (major == 1 || major == 2) ? 1 : 0;
}

bool vtkDynapackReader::OpenIfNeeded()
{
  vtkInternals& internals = *this->Internals;
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    internals.Close();
    return false;
  }
  const std::string stamp = FileStamp(this->FileName);
  if (internals.Decoder && internals.OpenFileName == this->FileName &&
    internals.OpenFileStamp == stamp && internals.OpenThreads == this->NumberOfThreads)
  {
    return true;
  }
  internals.Close();

  // Salvaging: a damaged file is reported as an error, and the frames that
  // are intact stay readable.
  dynapack::DecoderOptions options;
  options.salvage = true;
  options.threads = uint32_t(this->NumberOfThreads);
  auto opened = dynapack::Decoder::OpenFile(this->FileName, options);
  if (!opened.ok())
  {
    vtkErrorMacro("Cannot read " << this->FileName << ": " << opened.status().message());
    return false;
  }
  std::unique_ptr<dynapack::Decoder> decoder = opened.take();
  const dynapack::FileInfo& info = decoder->info();
  if (!info.damage.empty())
  {
    vtkErrorMacro(<< this->FileName << " is damaged: " << info.damage << "; the " << info.num_frames
                  << " frames before it are read.");
  }
  else if (!info.complete)
  {
    vtkWarningMacro(<< this->FileName << " has no index (its writer stopped early); " << info.num_frames
                    << " complete frames recovered.");
  }
  if (info.num_frames == 0)
  {
    vtkErrorMacro(<< this->FileName << " holds no complete frame.");
    return false;
  }

  // Cells as the writer gave them, shared by every step.
  const dynapack::Cells& cells = decoder->cells();
  SetCells(cells.verts, internals.Verts);
  SetCells(cells.lines, internals.Lines);
  SetCells(cells.polys, internals.Polys);
  SetCells(cells.strips, internals.Strips);
  internals.StepArray->SetNumberOfValues(1);
  internals.StepArray->SetValue(0, info.step);
  internals.MaxErrorArray->SetNumberOfValues(1);
  internals.MaxErrorArray->SetValue(0, info.max_error);
  internals.StepArray->Modified();
  internals.MaxErrorArray->Modified();

  internals.Decoder = std::move(decoder);
  internals.Enabled.assign(internals.Decoder->attributes().size(), true);
  internals.ListArrays();
  internals.OpenFileName = this->FileName;
  internals.OpenFileStamp = stamp;
  internals.OpenThreads = this->NumberOfThreads;
  ++this->NumberOfOpens;
  return true;
}

int vtkDynapackReader::RequestInformation(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->OpenIfNeeded())
  {
    return 0;
  }
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  const std::vector<double>& times = this->Internals->Decoder->times();
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(),
    static_cast<int>(times.size()));
  const double range[2] = { times.front(), times.back() };
  outInfo->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
  // Each requester of a parallel update reads its share of the file's pieces.
  outInfo->Set(vtkAlgorithm::CAN_HANDLE_PIECE_REQUEST(), 1);
  return 1;
}

int vtkDynapackReader::RequestData(
  vtkInformation*, vtkInformationVector**, vtkInformationVector* outputVector)
{
  if (!this->OpenIfNeeded())
  {
    return 0;
  }
  vtkInternals& internals = *this->Internals;
  vtkInformation* outInfo = outputVector->GetInformationObject(0);
  vtkPolyData* output = vtkPolyData::GetData(outInfo);

  // Requester `piece` of `requesters` gets the file's pieces [begin, end):
  // a contiguous, balanced share (a file of one piece goes to requester 0).
  const uint32_t filePieces = internals.Decoder->info().num_pieces;
  const int piece = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER())
    : 0;
  const int requesters = outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    ? outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES())
    : 1;
  uint32_t begin = 0, end = filePieces;
  if (requesters > 1)
  {
    auto share = [&](int r) {
      return uint32_t((uint64_t(r) * filePieces + uint64_t(requesters) - 1) / uint64_t(requesters));
    };
    const bool valid = piece >= 0 && piece < requesters;
    begin = valid ? share(piece) : filePieces;
    end = valid ? share(piece + 1) : filePieces;
  }

  uint32_t frame = 0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    frame = internals.NearestFrame(
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
  const vtkInternals::Frame* decoded = nullptr;
  const bool whole = begin == 0 && end == filePieces;
  dynapack::Status status = whole ? dynapack::Status::Ok() : internals.OpenPieces(begin, end);
  if (status.ok())
  {
    status = whole ? internals.Get(frame, size_t(this->DecodedFrameCacheSize) << 20, &decoded)
                   : internals.DecodePieces(frame, &decoded);
  }
  if (!status.ok())
  {
    const std::string which =
      whole ? "" : " (pieces " + std::to_string(begin) + " to " + std::to_string(end - 1) + ")";
    vtkErrorMacro("Cannot decode frame " << frame << " of " << this->FileName << which << ": "
                                         << status.message());
    return 0;
  }

  output->SetPoints(decoded->Points);
  vtkInternals::PieceSet& set = internals.Pieces;
  output->SetVerts(whole ? internals.Verts.Get() : set.Verts.Get());
  output->SetLines(whole ? internals.Lines.Get() : set.Lines.Get());
  output->SetPolys(whole ? internals.Polys.Get() : set.Polys.Get());
  output->SetStrips(whole ? internals.Strips.Get() : set.Strips.Get());
  const std::vector<dynapack::AttributeInfo>& attributes = internals.Decoder->attributes();
  for (size_t i = 0; i < attributes.size(); ++i)
  {
    if (decoded->Arrays[i])
    {
      AddArray(output, attributes[i].spec.association, attributes[i].spec.role, decoded->Arrays[i]);
    }
  }
  for (const dynapack::LooseArray& loose : decoded->Loose)
  {
    if (internals.IsSelected(loose.association, loose.name))
    {
      AddArray(output, loose.association, loose.role, ArrayOf(loose));
    }
  }
  if (!whole && filePieces > 1)
  {
    // The file's numbers of the points and cells, as global ids: points at
    // the pieces' borders are in several requesters' outputs.
    output->GetPointData()->SetGlobalIds(set.PointIds);
    output->GetCellData()->SetGlobalIds(set.CellIds);
  }
  output->GetFieldData()->AddArray(internals.StepArray);
  output->GetFieldData()->AddArray(internals.MaxErrorArray);

  output->GetInformation()->Set(
    vtkDataObject::DATA_TIME_STEP(), internals.Decoder->times()[frame]);
  return 1;
}

vtkDataArraySelection* vtkDynapackReader::GetPointDataArraySelection()
{
  return this->Internals->PointSelection;
}
vtkDataArraySelection* vtkDynapackReader::GetCellDataArraySelection()
{
  return this->Internals->CellSelection;
}
int vtkDynapackReader::GetNumberOfPointArrays()
{
  return this->Internals->PointSelection->GetNumberOfArrays();
}
const char* vtkDynapackReader::GetPointArrayName(int index)
{
  return this->Internals->PointSelection->GetArrayName(index);
}
int vtkDynapackReader::GetPointArrayStatus(const char* name)
{
  return this->Internals->PointSelection->ArrayIsEnabled(name);
}
void vtkDynapackReader::SetPointArrayStatus(const char* name, int status)
{
  this->Internals->PointSelection->SetArraySetting(name, status);
}
int vtkDynapackReader::GetNumberOfCellArrays()
{
  return this->Internals->CellSelection->GetNumberOfArrays();
}
const char* vtkDynapackReader::GetCellArrayName(int index)
{
  return this->Internals->CellSelection->GetArrayName(index);
}
int vtkDynapackReader::GetCellArrayStatus(const char* name)
{
  return this->Internals->CellSelection->ArrayIsEnabled(name);
}
void vtkDynapackReader::SetCellArrayStatus(const char* name, int status)
{
  this->Internals->CellSelection->SetArraySetting(name, status);
}

int vtkDynapackReader::GetNumberOfTimeSteps()
{
  return this->Internals->Decoder ? int(this->Internals->Decoder->info().num_frames) : 0;
}

double vtkDynapackReader::GetQuantizationStep()
{
  return this->Internals->Decoder ? this->Internals->Decoder->info().step : 0;
}

double vtkDynapackReader::GetMaxError()
{
  return this->Internals->Decoder ? this->Internals->Decoder->info().max_error : 0;
}

int vtkDynapackReader::GetNumberOfPointsInFile()
{
  return this->Internals->Decoder ? int(this->Internals->Decoder->info().num_vertices) : 0;
}

int vtkDynapackReader::GetNumberOfPiecesInFile()
{
  return this->Internals->Decoder ? int(this->Internals->Decoder->info().num_pieces) : 0;
}

vtkIdType vtkDynapackReader::GetNumberOfFramesDecoded()
{
  vtkInternals& internals = *this->Internals;
  vtkIdType frames = internals.Decoder ? vtkIdType(internals.Decoder->frames_decoded()) : 0;
  for (const auto& piece : internals.Pieces.Decoders)
  {
    frames += vtkIdType(piece->frames_decoded());
  }
  return frames;
}

void vtkDynapackReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "NumberOfTimeSteps: " << this->GetNumberOfTimeSteps() << "\n";
  os << indent << "MaxError: " << this->GetMaxError() << "\n";
  os << indent << "DecodedFrameCacheSize: " << this->DecodedFrameCacheSize << " MiB\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
}
