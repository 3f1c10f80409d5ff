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
      array->SetNumberOfTuples(vtkIdType(
        spec.association == dynapack::Association::kPoint ? info.num_vertices : info.num_cells));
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
    internals.OpenFileStamp == stamp)
  {
    return true;
  }
  internals.Close();

  // Salvaging: a damaged file is reported as an error, and the frames that
  // are intact stay readable.
  dynapack::DecoderOptions options;
  options.salvage = true;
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

  // Pieces other than the first get an empty output: the file is one piece.
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) &&
    outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER()) > 0)
  {
    return 1;
  }

  uint32_t frame = 0;
  if (outInfo->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
  {
    frame = internals.NearestFrame(
      outInfo->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()));
  }
  const vtkInternals::Frame* decoded = nullptr;
  const dynapack::Status status =
    internals.Get(frame, size_t(this->DecodedFrameCacheSize) << 20, &decoded);
  if (!status.ok())
  {
    vtkErrorMacro(
      "Cannot decode frame " << frame << " of " << this->FileName << ": " << status.message());
    return 0;
  }

  output->SetPoints(decoded->Points);
  output->SetVerts(internals.Verts);
  output->SetLines(internals.Lines);
  output->SetPolys(internals.Polys);
  output->SetStrips(internals.Strips);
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

vtkIdType vtkDynapackReader::GetNumberOfFramesDecoded()
{
  return this->Internals->Decoder ? vtkIdType(this->Internals->Decoder->frames_decoded()) : 0;
}

void vtkDynapackReader::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "NumberOfTimeSteps: " << this->GetNumberOfTimeSteps() << "\n";
  os << indent << "MaxError: " << this->GetMaxError() << "\n";
  os << indent << "DecodedFrameCacheSize: " << this->DecodedFrameCacheSize << " MiB\n";
}
