#include "vtkDynapackWriter.h"

#include "vtkAppendFilter.h"
#include "vtkBitArray.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkCompositeDataIterator.h"
#include "vtkCompositeDataSet.h"
#include "vtkDataArray.h"
#include "vtkDataSetSurfaceFilter.h"
#include "vtkErrorCode.h"
#include "vtkFieldData.h"
#include "vtkIntArray.h"
#include "vtkPointData.h"
#include "vtkStringArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkMultiProcessStream.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkUnstructuredGrid.h"

#include <dynapack/dynapack.h>

#include <array>
#include <cmath>
#include <cstring>
#include <limits>
#include <map>
#include <numeric>
#include <memory>
#include <optional>
#include <set>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDynapackWriter);

namespace
{
// The arrays the reader adds to its output: a report of the quantization
// (field data) and, when it reads in pieces, the points' and cells' numbers
// in the file read. Not user data.
bool IsReaderReport(dynapack::Association association, const std::string& name)
{
  switch (association)
  {
    case dynapack::Association::kField:
      return name == "DynapackQuantizationStep" || name == "DynapackMaxError";
    case dynapack::Association::kPoint: return name == "DynapackPointIds";
    case dynapack::Association::kCell: return name == "DynapackCellIds";
  }
  return false;
}

// True on every process when `ok` is true on all of them.
bool AllOk(vtkMultiProcessController* controller, bool ok)
{
  const int mine = ok ? 1 : 0;
  int all = 0;
  controller->AllReduce(&mine, &all, 1, vtkCommunicator::MIN_OP);
  return all == 1;
}

// What every process's coded arrays must agree on, as one string.
std::string SpecsSignature(const std::vector<dynapack::AttributeSpec>& specs)
{
  std::string signature;
  for (const dynapack::AttributeSpec& spec : specs)
  {
    signature += std::string(dynapack::AssociationName(spec.association)) + " array '" +
      spec.name + "' (" + dynapack::ValueTypeName(spec.type) + " x " +
      std::to_string(spec.components) + ", role " + std::to_string(spec.role) + "); ";
  }
  return signature.empty() ? std::string("no arrays") : signature;
}

// Per array (association, name): min and max over the steps, and the arrays
// that had a value that is not finite.
using ArrayKey = std::pair<int, std::string>;
using RangeMap = std::map<ArrayKey, std::array<double, 2>>;

void WriteRanges(const RangeMap& ranges, const std::set<ArrayKey>& nonFinite,
  vtkMultiProcessStream* stream)
{
  *stream << int(ranges.size());
  for (const auto& range : ranges)
  {
    *stream << range.first.first << range.first.second << range.second[0] << range.second[1]
            << (nonFinite.count(range.first) > 0);
  }
}

// The file's pieces from every process's part (its point and cell counts
// and SpecsSignature): the processes with points, in order (process 0 alone
// when none has any); points numbered process 0's first, then process 1's...,
// cells per kind likewise, every process's verts before the lines. An error
// message, or empty.
std::string LayOutPieces(std::vector<vtkMultiProcessStream>& parts, std::vector<int>* pieceRanks,
  uint32_t* numPoints, std::array<uint64_t, 4>* cellCounts,
  std::vector<dynapack::PieceLayout>* layouts)
{
  std::vector<std::array<vtkTypeUInt64, 5>> counts(parts.size());
  std::vector<std::string> signatures(parts.size());
  uint64_t points = 0;
  cellCounts->fill(0);
  (*pieceRanks).clear();
  for (size_t r = 0; r < parts.size(); ++r)
  {
    for (vtkTypeUInt64& count : counts[r])
    {
      parts[r] >> count;
    }
    parts[r] >> signatures[r];
    points += counts[r][0];
    for (size_t kind = 0; kind < 4; ++kind)
    {
      (*cellCounts)[kind] += counts[r][kind + 1];
    }
    if (counts[r][0] > 0)
    {
      (*pieceRanks).push_back(int(r));
    }
  }
  if ((*pieceRanks).empty())
  {
    (*pieceRanks).push_back(0);
  }
  if (points > std::numeric_limits<uint32_t>::max())
  {
    return "too many points for one Dynapack file: " + std::to_string(points);
  }
  const int first = (*pieceRanks).front();
  for (int r : (*pieceRanks))
  {
    if (signatures[size_t(r)] != signatures[size_t(first)])
    {
      return "the processes' parts have different arrays: process " + std::to_string(first) +
        " has " + signatures[size_t(first)] + "process " + std::to_string(r) + " has " +
        signatures[size_t(r)] + "every part must have the same point and cell arrays.";
    }
  }
  const std::array<uint64_t, 4>& c = *cellCounts;
  std::array<uint64_t, 4> nextCell{ 0, c[0], c[0] + c[1], c[0] + c[1] + c[2] };
  uint32_t nextPoint = 0;
  for (int r : (*pieceRanks))
  {
    dynapack::PieceLayout layout;
    layout.points.resize(size_t(counts[size_t(r)][0]));
    std::iota(layout.points.begin(), layout.points.end(), nextPoint);
    nextPoint += uint32_t(layout.points.size());
    for (size_t kind = 0; kind < 4; ++kind)
    {
      for (vtkTypeUInt64 i = 0; i < counts[size_t(r)][kind + 1]; ++i)
      {
        layout.cells.push_back(nextCell[kind]++);
      }
    }
    layouts->push_back(std::move(layout));
  }
  *numPoints = uint32_t(points);
  return std::string();
}

// Merges the ranges a stream holds into `ranges` (the union of the two).
void ReadRanges(vtkMultiProcessStream* stream, RangeMap* ranges, std::set<ArrayKey>* nonFinite)
{
  int count = 0;
  *stream >> count;
  for (int i = 0; i < count; ++i)
  {
    ArrayKey key;
    std::array<double, 2> range;
    bool hasNonFinite = false;
    *stream >> key.first >> key.second >> range[0] >> range[1] >> hasNonFinite;
    std::array<double, 2>& merged = ranges->emplace(key, range).first->second;
    merged = { std::min(merged[0], range[0]), std::max(merged[1], range[1]) };
    if (hasNonFinite)
    {
      nonFinite->insert(key);
    }
  }
}

std::string NameOf(vtkAbstractArray* array)
{
  return array->GetName() ? array->GetName() : "";
}

// The codec's type of a VTK data type (bit arrays go as one byte a value).
bool ValueTypeOf(int vtkType, dynapack::ValueType* type)
{
  using dynapack::ValueType;
  switch (vtkType)
  {
    case VTK_BIT: *type = ValueType::kUInt8; return true;
    case VTK_CHAR: case VTK_SIGNED_CHAR: *type = ValueType::kInt8; return true;
    case VTK_UNSIGNED_CHAR: *type = ValueType::kUInt8; return true;
    case VTK_SHORT: *type = ValueType::kInt16; return true;
    case VTK_UNSIGNED_SHORT: *type = ValueType::kUInt16; return true;
    case VTK_INT: *type = ValueType::kInt32; return true;
    case VTK_UNSIGNED_INT: *type = ValueType::kUInt32; return true;
    case VTK_LONG: *type = sizeof(long) == 8 ? ValueType::kInt64 : ValueType::kInt32; return true;
    case VTK_UNSIGNED_LONG:
      *type = sizeof(long) == 8 ? ValueType::kUInt64 : ValueType::kUInt32;
      return true;
    case VTK_LONG_LONG: case VTK_ID_TYPE: *type = ValueType::kInt64; return true;
    case VTK_UNSIGNED_LONG_LONG: *type = ValueType::kUInt64; return true;
    case VTK_FLOAT: *type = ValueType::kFloat32; return true;
    case VTK_DOUBLE: *type = ValueType::kFloat64; return true;
    default: return false;
  }
}

// A numeric array's values in the codec's layout: its own memory, or (bit
// arrays) one byte a value in `scratch`.
const void* ValuesOf(vtkDataArray* array, std::vector<uint8_t>* scratch)
{
  if (vtkBitArray* bits = vtkBitArray::SafeDownCast(array))
  {
    scratch->resize(size_t(bits->GetNumberOfValues()));
    for (vtkIdType i = 0; i < bits->GetNumberOfValues(); ++i)
    {
      (*scratch)[size_t(i)] = uint8_t(bits->GetValue(i));
    }
    return scratch->data();
  }
  return array->GetVoidPointer(0);
}

dynapack::CellArray CoreCells(vtkCellArray* cells)
{
  dynapack::CellArray out;
  if (!cells || cells->GetNumberOfCells() == 0)
  {
    return out;
  }
  vtkDataArray* offsets = cells->GetOffsetsArray();
  vtkDataArray* ids = cells->GetConnectivityArray();
  out.offsets.resize(size_t(offsets->GetNumberOfValues()));
  out.connectivity.resize(size_t(ids->GetNumberOfValues()));
  for (vtkIdType i = 0; i < offsets->GetNumberOfValues(); ++i)
  {
    out.offsets[size_t(i)] = uint64_t(offsets->GetComponent(i, 0));
  }
  for (vtkIdType i = 0; i < ids->GetNumberOfValues(); ++i)
  {
    out.connectivity[size_t(i)] = uint32_t(ids->GetComponent(i, 0));
  }
  return out;
}

dynapack::Cells CoreCellsOf(vtkPolyData* input)
{
  dynapack::Cells cells;
  cells.verts = CoreCells(input->GetVerts());
  cells.lines = CoreCells(input->GetLines());
  cells.polys = CoreCells(input->GetPolys());
  cells.strips = CoreCells(input->GetStrips());
  return cells;
}

bool SameCells(const dynapack::CellArray& a, const dynapack::CellArray& b)
{
  return a.offsets == b.offsets && a.connectivity == b.connectivity;
}

// An array stored as it is.
dynapack::LooseArray LooseOf(vtkAbstractArray* array, dynapack::Association association, int role)
{
  dynapack::LooseArray loose;
  loose.name = NameOf(array);
  loose.association = association;
  loose.components = uint32_t(std::max(1, array->GetNumberOfComponents()));
  loose.tuples = uint64_t(array->GetNumberOfTuples());
  loose.role = role;
  loose.app_type = uint32_t(array->GetDataType());
  if (vtkStringArray* strings = vtkStringArray::SafeDownCast(array))
  {
    loose.type = dynapack::ValueType::kString;
    for (vtkIdType i = 0; i < strings->GetNumberOfValues(); ++i)
    {
      loose.strings.push_back(strings->GetValue(i));
    }
    loose.tuples = loose.strings.size() / loose.components;
    return loose;
  }
  vtkDataArray* data = vtkDataArray::SafeDownCast(array);
  ValueTypeOf(data->GetDataType(), &loose.type);
  std::vector<uint8_t> scratch;
  const uint8_t* values = static_cast<const uint8_t*>(ValuesOf(data, &scratch));
  loose.values.assign(values,
    values + size_t(data->GetNumberOfValues()) * dynapack::ValueTypeSize(loose.type));
  return loose;
}

bool Storable(vtkAbstractArray* array)
{
  if (vtkStringArray::SafeDownCast(array))
  {
    return true;
  }
  vtkDataArray* data = vtkDataArray::SafeDownCast(array);
  dynapack::ValueType type;
  return data && ValueTypeOf(data->GetDataType(), &type) &&
    (data->HasStandardMemoryLayout() || vtkBitArray::SafeDownCast(data));
}

// Parses "NAME=ABS;NAME2=rel:REL;*=rel:REL"; false with `error` naming the
// entry that is malformed.
bool ParseTolerances(const std::string& text, std::map<std::string, dynapack::Tolerance>* named,
  std::optional<dynapack::Tolerance>* fallback, std::string* error)
{
  named->clear();
  fallback->reset();
  std::stringstream entries(text);
  std::string entry;
  while (std::getline(entries, entry, ';'))
  {
    const size_t begin = entry.find_first_not_of(" \t");
    if (begin == std::string::npos)
    {
      continue;
    }
    entry = entry.substr(begin, entry.find_last_not_of(" \t") + 1 - begin);
    const size_t equals = entry.rfind('=');
    const std::optional<dynapack::Tolerance> tolerance = equals == std::string::npos
      ? std::nullopt
      : dynapack::ParseTolerance(entry.substr(equals + 1));
    if (equals == 0 || !tolerance)
    {
      *error = "malformed ArrayTolerances entry '" + entry +
        "' (expected NAME=ABS, NAME=rel:REL or NAME=lossless)";
      return false;
    }
    const std::string name = entry.substr(0, equals);
    if (name == "*")
    {
      *fallback = *tolerance;
    }
    else
    {
      (*named)[name] = *tolerance;
    }
  }
  return true;
}
} // namespace


struct vtkDynapackWriter::vtkInternals
{
  std::vector<double> TimeSteps;  // of the input, from RequestInformation
  double CurrentTime = 0;         // of the step being written

  // The file being written, between the first and last step.
  std::unique_ptr<dynapack::FileSink> Sink;
  std::unique_ptr<dynapack::Encoder> Encoder;
  dynapack::PolyMesh FirstMesh;
  std::vector<dynapack::AttributeSpec> Specs;  // the coded arrays, from the first step
  // First pass (only when a tolerance needs a range): per association and
  // name, min and max over all steps, and whether a value was not finite.
  bool Scanning = false;
  bool AfterScan = false;  // the writing pass that follows a scan
  RangeMap Ranges;
  std::set<ArrayKey> NonFinite;
  // ArrayTolerances parsed: per name, and "*".
  std::map<std::string, dynapack::Tolerance> Tolerances;
  std::optional<dynapack::Tolerance> DefaultTolerance;
  std::vector<std::vector<uint8_t>> Scratch;  // bit arrays as bytes, this step
  bool Failed = false;
  vtkSmartPointer<vtkPolyData> Whole;  // the step being written (this process's part)
  dynapack::EncoderOptions Options;    // of the file being written

  // Under MPI (several processes; null otherwise): this process's part as a
  // piece (when it has points), and on process 0 the file of all pieces.
  vtkMultiProcessController* Controller = nullptr;
  std::unique_ptr<dynapack::PieceEncoder> PieceEncoder;
  std::unique_ptr<dynapack::PiecedFileWriter> FileWriter;
  std::vector<int> PieceRanks;  // process 0: the processes whose parts are the pieces, in order
  bool HasLooseArrays = false;  // this process's piece is the file's piece 0
  bool ReportedOthers = false;  // said that another process failed
  std::set<std::string> WarnedArrays;
  std::vector<double> Coordinates;  // points of other types, as doubles
};

vtkDynapackWriter::vtkDynapackWriter()
  : Internals(new vtkInternals)
{
}

vtkDynapackWriter::~vtkDynapackWriter()
{
  this->SetFileName(nullptr);
  delete this->Internals;
}

int vtkDynapackWriter::FillInputPortInformation(int, vtkInformation* info)
{
  // Polydata as it is; any other data set or composite data is surfaced.
  info->Remove(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE());
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkDataSet");
  info->Append(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkCompositeDataSet");
  return 1;
}

vtkTypeBool vtkDynapackWriter::ProcessRequest(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector* outputVector)
{
  if (request->Has(vtkDemandDrivenPipeline::REQUEST_INFORMATION()))
  {
    return this->RequestInformation(request, inputVector, outputVector);
  }
  if (request->Has(vtkStreamingDemandDrivenPipeline::REQUEST_UPDATE_EXTENT()))
  {
    return this->RequestUpdateExtent(request, inputVector, outputVector);
  }
  return this->Superclass::ProcessRequest(request, inputVector, outputVector);
}

int vtkDynapackWriter::RequestInformation(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  std::vector<double>& steps = this->Internals->TimeSteps;
  steps.clear();
  if (inInfo->Has(vtkStreamingDemandDrivenPipeline::TIME_STEPS()))
  {
    const double* values = inInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
    steps.assign(
      values, values + inInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()));
  }
  this->NumberOfTimeSteps = static_cast<int>(steps.size());
  return 1;
}

int vtkDynapackWriter::RequestUpdateExtent(
  vtkInformation*, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  if (this->WriteAllTimeSteps && this->CurrentTimeIndex < this->NumberOfTimeSteps)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP(),
      this->Internals->TimeSteps[this->CurrentTimeIndex]);
  }
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_PIECE_NUMBER(),
      controller->GetLocalProcessId());
    inInfo->Set(vtkStreamingDemandDrivenPipeline::UPDATE_NUMBER_OF_PIECES(),
      controller->GetNumberOfProcesses());
  }
  return 1;
}

int vtkDynapackWriter::RequestData(
  vtkInformation* request, vtkInformationVector** inputVector, vtkInformationVector*)
{
  vtkInternals& internals = *this->Internals;
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  internals.Controller =
    controller && controller->GetNumberOfProcesses() > 1 ? controller : nullptr;
  const bool firstStep = this->CurrentTimeIndex == 0;
  if (firstStep && !internals.Scanning && !internals.AfterScan)
  {
    this->SetErrorCode(vtkErrorCode::NoError);
    this->FileSize = 0;
    internals.Failed = false;
    internals.ReportedOthers = false;
    this->InvokeEvent(vtkCommand::StartEvent, nullptr);
    std::string error;
    if (!ParseTolerances(
          this->ArrayTolerances, &internals.Tolerances, &internals.DefaultTolerance, &error))
    {
      vtkErrorMacro("Cannot write " << (this->FileName ? this->FileName : "") << ": " << error);
      internals.Failed = true;
    }
    // A tolerance needs the arrays' ranges: one pass over the steps first.
    internals.Scanning =
      !internals.Failed && (internals.DefaultTolerance || !internals.Tolerances.empty());
    internals.Ranges.clear();
    internals.NonFinite.clear();
  }

  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkDataObject* data = inInfo->Get(vtkDataObject::DATA_OBJECT());
  vtkSmartPointer<vtkPolyData> input = data ? this->AsPolyData(data) : nullptr;
  if (!input)
  {
    // Under MPI the other processes still run the step, and stop with this one.
    vtkErrorMacro("The input is no data set: nothing to write.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    internals.Failed = true;
    if (!internals.Controller)
    {
      return 0;
    }
  }

  // The step's time: what the input says it holds, else the requested one.
  if (data && data->GetInformation()->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    internals.CurrentTime = data->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP());
  }
  else if (this->WriteAllTimeSteps && this->CurrentTimeIndex < this->NumberOfTimeSteps)
  {
    internals.CurrentTime = internals.TimeSteps[this->CurrentTimeIndex];
  }
  else
  {
    internals.CurrentTime = 0;  // a lone frame without time
  }

  internals.Whole = input;
  if (internals.Scanning)
  {
    if (!internals.Failed)
    {
      this->ScanRanges(input);
    }
  }
  else if (!internals.Failed || internals.Controller)
  {
    this->WriteData();  // under MPI on every process: it meets the others there
  }
  internals.Whole = nullptr;

  // Every process runs the same loop: stop everywhere when one failed.
  if (internals.Controller)
  {
    internals.Failed = !this->AllProcessesOk(!internals.Failed);
  }

  const int stepsToWrite = this->WriteAllTimeSteps && this->NumberOfTimeSteps > 0
    ? this->NumberOfTimeSteps
    : 1;
  ++this->CurrentTimeIndex;
  const int passes = internals.Scanning || internals.AfterScan ? 2 : 1;
  const int done = (internals.Scanning ? 0 : passes - 1) * stepsToWrite + this->CurrentTimeIndex;
  if (!internals.Failed && this->CurrentTimeIndex >= stepsToWrite && internals.Scanning)
  {
    this->ReduceRanges();  // ranges known: now the pass that writes
    internals.Scanning = false;
    internals.AfterScan = true;
    this->CurrentTimeIndex = 0;
  }
  if (!internals.Failed && this->CurrentTimeIndex < stepsToWrite)
  {
    this->UpdateProgress(double(done) / (passes * stepsToWrite));
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }

  // Last step written, or a failure: finish (or drop) the file.
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  this->CurrentTimeIndex = 0;
  internals.Scanning = internals.AfterScan = false;
  if (!internals.Failed && !this->FinishFile())
  {
    internals.Failed = true;
  }
  this->Abandon();  // releases the encoders; removes the temporary file on failure
  internals.Ranges.clear();
  this->UpdateProgress(1.0);
  this->InvokeEvent(vtkCommand::EndEvent, nullptr);
  if (internals.Failed && this->GetErrorCode() == vtkErrorCode::NoError)
  {
    this->SetErrorCode(vtkErrorCode::UnknownError);
  }
  return internals.Failed ? 0 : 1;
}

bool vtkDynapackWriter::AllProcessesOk(bool ok)
{
  vtkInternals& internals = *this->Internals;
  const bool all = AllOk(internals.Controller, ok);
  if (ok && !all && !internals.ReportedOthers)
  {
    // The process that failed said why; this one says that it stopped.
    vtkErrorMacro("Cannot write " << (this->FileName ? this->FileName : "")
                                  << ": another process failed (its error says why); this one "
                                  << "stopped with it and nothing was written.");
    internals.ReportedOthers = true;
  }
  return all;
}

bool vtkDynapackWriter::FinishFile()
{
  vtkInternals& internals = *this->Internals;
  dynapack::Status finished;
  if (internals.Encoder)
  {
    finished = internals.Encoder->Finish();
    this->FileSize = finished.ok() ? internals.Encoder->bytes_written() : 0;
  }
  else if (internals.FileWriter)  // process 0 under MPI
  {
    finished = internals.FileWriter->Finish();
    this->FileSize = finished.ok() ? internals.FileWriter->bytes_written() : 0;
  }
  if (!finished.ok())
  {
    vtkErrorMacro("Cannot finish " << this->FileName << ": " << finished.message());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
  }
  if (!internals.Controller)
  {
    return finished.ok();
  }
  // Every process reports the file process 0 wrote, or that it failed.
  vtkTypeUInt64 size = this->FileSize;
  internals.Controller->Broadcast(&size, 1, 0);
  this->FileSize = size;
  return this->AllProcessesOk(finished.ok());
}

vtkSmartPointer<vtkPolyData> vtkDynapackWriter::AsPolyData(vtkDataObject* input)
{
  if (vtkPolyData* polyData = vtkPolyData::SafeDownCast(input))
  {
    return polyData;
  }
  vtkSmartPointer<vtkDataSet> dataSet = vtkDataSet::SafeDownCast(input);
  if (vtkCompositeDataSet* composite = vtkCompositeDataSet::SafeDownCast(input))
  {
    // Every leaf, in order, its index kept as a cell array.
    vtkNew<vtkAppendFilter> append;
    append->MergePointsOff();
    auto iter = vtk::TakeSmartPointer(composite->NewIterator());
    int block = 0;
    for (iter->InitTraversal(); !iter->IsDoneWithTraversal(); iter->GoToNextItem(), ++block)
    {
      vtkDataSet* leaf = vtkDataSet::SafeDownCast(iter->GetCurrentDataObject());
      if (!leaf || leaf->GetNumberOfPoints() == 0)
      {
        continue;
      }
      vtkSmartPointer<vtkDataSet> copy = vtk::TakeSmartPointer(leaf->NewInstance());
      copy->ShallowCopy(leaf);
      vtkNew<vtkIntArray> blockId;
      blockId->SetName("BlockId");
      blockId->SetNumberOfTuples(copy->GetNumberOfCells());
      blockId->FillValue(block);
      copy->GetCellData()->AddArray(blockId);
      append->AddInputData(copy);
    }
    if (append->GetNumberOfInputConnections(0) == 0)
    {
      return vtkSmartPointer<vtkPolyData>::New();
    }
    append->Update();
    dataSet = append->GetOutput();
  }
  if (!dataSet)
  {
    return nullptr;
  }
  if (vtkPolyData* polyData = vtkPolyData::SafeDownCast(dataSet))
  {
    return polyData;
  }
  vtkNew<vtkDataSetSurfaceFilter> surface;
  surface->SetInputData(dataSet);
  surface->Update();
  return surface->GetOutput();
}

void vtkDynapackWriter::ScanRanges(vtkPolyData* input)
{
  vtkInternals& internals = *this->Internals;
  for (int association : { 0, 1 })
  {
    vtkFieldData* data = association == 0 ? static_cast<vtkFieldData*>(input->GetPointData())
                                          : static_cast<vtkFieldData*>(input->GetCellData());
    for (int i = 0; i < data->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* array = data->GetArray(i);
      if (!array || !(array->GetDataType() == VTK_FLOAT || array->GetDataType() == VTK_DOUBLE))
      {
        continue;
      }
      const auto key = std::make_pair(association, NameOf(array));
      auto range = internals.Ranges.emplace(key, std::array<double, 2>{ VTK_DOUBLE_MAX, -VTK_DOUBLE_MAX });
      std::array<double, 2>& r = range.first->second;
      const vtkIdType n = array->GetNumberOfValues();
      bool finite = true;
      auto scan = [&](const auto* values) {
        for (vtkIdType k = 0; k < n; ++k)
        {
          const double v = double(values[k]);
          if (!std::isfinite(v))
          {
            finite = false;
            continue;
          }
          r[0] = std::min(r[0], v);
          r[1] = std::max(r[1], v);
        }
      };
      if (array->GetDataType() == VTK_FLOAT)
      {
        scan(static_cast<const float*>(array->GetVoidPointer(0)));
      }
      else
      {
        scan(static_cast<const double*>(array->GetVoidPointer(0)));
      }
      if (!finite)
      {
        internals.NonFinite.insert(key);
      }
    }
  }
}

void vtkDynapackWriter::ReduceRanges()
{
  vtkInternals& internals = *this->Internals;
  if (!internals.Controller)
  {
    return;
  }
  // Every process's ranges to process 0, merged there, and back to all.
  vtkMultiProcessStream mine;
  WriteRanges(internals.Ranges, internals.NonFinite, &mine);
  std::vector<vtkMultiProcessStream> all;
  internals.Controller->Gather(mine, all, 0);
  internals.Ranges.clear();
  internals.NonFinite.clear();
  vtkMultiProcessStream merged;
  if (internals.Controller->GetLocalProcessId() == 0)
  {
    for (vtkMultiProcessStream& stream : all)
    {
      ReadRanges(&stream, &internals.Ranges, &internals.NonFinite);
    }
    WriteRanges(internals.Ranges, internals.NonFinite, &merged);
  }
  internals.Controller->Broadcast(merged, 0);
  if (internals.Controller->GetLocalProcessId() != 0)
  {
    ReadRanges(&merged, &internals.Ranges, &internals.NonFinite);
  }
}

void vtkDynapackWriter::WriteData()
{
  vtkInternals& internals = *this->Internals;
  vtkPolyData* input = internals.Whole;
  bool ok = !internals.Failed && input;
  if (internals.Controller)
  {
    // Every process goes through OpenPieces and GatherFrame, one that has
    // failed too: they agree there whether to go on.
    internals.Controller->Broadcast(&internals.CurrentTime, 1, 0);
    if (this->CurrentTimeIndex == 0)
    {
      ok = this->OpenPieces(ok ? input : nullptr);
    }
    ok = ok && this->AppendFrame(input, internals.CurrentTime);
    ok = this->GatherFrame(internals.CurrentTime, ok);
  }
  else
  {
    ok = ok && (this->CurrentTimeIndex > 0 || this->OpenFile(input)) &&
      this->AppendFrame(input, internals.CurrentTime);
  }
  if (!ok)
  {
    internals.Failed = true;
    if (this->GetErrorCode() == vtkErrorCode::NoError)
    {
      this->SetErrorCode(vtkErrorCode::UnknownError);
    }
  }
}

bool vtkDynapackWriter::PrepareFile(vtkPolyData* input)
{
  vtkInternals& internals = *this->Internals;
  this->Abandon();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return false;
  }
  const vtkIdType numberOfPoints = input->GetNumberOfPoints();
  if (numberOfPoints > vtkIdType(std::numeric_limits<uint32_t>::max()))
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": too many points for one Dynapack file: "
                                  << numberOfPoints);
    return false;
  }
  internals.FirstMesh.num_points = uint32_t(numberOfPoints);
  internals.FirstMesh.cells = CoreCellsOf(input);

  // The coded arrays: every numeric point and cell array of the first step,
  // with the tolerance ArrayTolerances gives it.
  internals.Specs.clear();
  std::set<std::string> named;
  for (int association : { 0, 1 })
  {
    vtkDataSetAttributes* data = association == 0
      ? static_cast<vtkDataSetAttributes*>(input->GetPointData())
      : static_cast<vtkDataSetAttributes*>(input->GetCellData());
    for (int i = 0; i < data->GetNumberOfArrays(); ++i)
    {
      vtkDataArray* array = data->GetArray(i);
      dynapack::ValueType type;
      if (!array || !Storable(array) || !ValueTypeOf(array->GetDataType(), &type))
      {
        continue;  // strings and the like go as loose arrays
      }
      dynapack::AttributeSpec spec;
      spec.name = NameOf(array);
      spec.association = association == 0 ? dynapack::Association::kPoint : dynapack::Association::kCell;
      if (IsReaderReport(spec.association, spec.name))
      {
        continue;
      }
      spec.type = type;
      spec.components = uint32_t(array->GetNumberOfComponents());
      spec.role = data->IsArrayAnAttribute(i);
      spec.app_type = uint32_t(array->GetDataType());
      auto tolerance = internals.Tolerances.find(spec.name);
      if (tolerance != internals.Tolerances.end())
      {
        spec.tolerance = tolerance->second;
        named.insert(spec.name);
      }
      else if (internals.DefaultTolerance)
      {
        spec.tolerance = *internals.DefaultTolerance;
      }
      const auto key = std::make_pair(association, spec.name);
      auto range = internals.Ranges.find(key);
      if (range != internals.Ranges.end() && range->second[0] <= range->second[1])
      {
        spec.range = range->second;
      }
      spec.has_non_finite = internals.NonFinite.count(key) > 0;
      internals.Specs.push_back(spec);
    }
  }
  // (A process without points under MPI has no arrays to name.)
  for (const auto& entry : internals.Tolerances)
  {
    if (!named.count(entry.first) && !(internals.Controller && numberOfPoints == 0))
    {
      vtkErrorMacro("Cannot write " << this->FileName << ": ArrayTolerances names '" << entry.first
                                    << "', which is no numeric point or cell array of the input.");
      return false;
    }
  }

  dynapack::EncoderOptions& options = internals.Options;
  options = dynapack::EncoderOptions();
  options.predictor = this->Predictor == DEFAULT ? dynapack::Predictor::kDefault
                                                 : static_cast<dynapack::Predictor>(this->Predictor);
  options.bits = this->QuantizationBits;
  options.step = this->MaxError > 0 ? 2 * this->MaxError : 0;
  options.keyframe_interval = static_cast<uint32_t>(this->KeyframeInterval);
  options.reference_window = static_cast<uint32_t>(this->ReferenceWindow);
  options.lossless = this->Lossless != 0;
  // At most one piece a cell; under MPI each process's part is one piece.
  const uint64_t cells = std::max<uint64_t>(1, internals.FirstMesh.cells.num_cells());
  options.pieces =
    internals.Controller ? 1 : uint32_t(std::min<uint64_t>(this->NumberOfPieces, cells));
  options.threads = static_cast<uint32_t>(this->NumberOfThreads);
  vtkPoints* points = input->GetPoints();
  const bool isDouble = points && points->GetDataType() == VTK_DOUBLE;
  options.point_type = isDouble ? dynapack::PointType::kFloat64 : dynapack::PointType::kFloat32;
  if (points && points->GetDataType() != VTK_DOUBLE && points->GetDataType() != VTK_FLOAT)
  {
    vtkWarningMacro("Points of type " << points->GetData()->GetDataTypeAsString()
                                      << " are stored as double.");
  }
  internals.WarnedArrays.clear();
  return true;
}

bool vtkDynapackWriter::OpenSink()
{
  vtkInternals& internals = *this->Internals;
  // Atomic: the file appears under its name only once complete.
  auto sink = dynapack::FileSink::Open(this->FileName, /*atomic=*/true);
  if (!sink.ok())
  {
    vtkErrorMacro("Cannot open " << this->FileName << ": " << sink.status().message());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return false;
  }
  internals.Sink = sink.take();
  return true;
}

bool vtkDynapackWriter::OpenFile(vtkPolyData* input)
{
  vtkInternals& internals = *this->Internals;
  if (!this->PrepareFile(input) || !this->OpenSink())
  {
    return false;
  }
  auto encoder = dynapack::Encoder::Open(
    internals.Sink.get(), internals.FirstMesh, internals.Specs, internals.Options);
  if (!encoder.ok())
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << encoder.status().message());
    this->Abandon();
    return false;
  }
  internals.Encoder = encoder.take();
  return true;
}

bool vtkDynapackWriter::OpenPieces(vtkPolyData* input)
{
  vtkInternals& internals = *this->Internals;
  vtkMultiProcessController* controller = internals.Controller;
  const int rank = controller->GetLocalProcessId();
  if (!this->AllProcessesOk(input && this->PrepareFile(input)))
  {
    return false;
  }
  dynapack::EncoderOptions& options = internals.Options;

  // One quantization for every piece: the first step's box over all
  // processes (min of the minima, min of the negated maxima), and double
  // points when any process has them.
  std::array<double, 7> mine, all;
  mine.fill(VTK_DOUBLE_MAX);
  if (internals.FirstMesh.num_points > 0 && input->GetPoints())
  {
    double box[6];
    input->GetPoints()->GetBounds(box);
    mine = { box[0], box[2], box[4], -box[1], -box[3], -box[5], 0 };
  }
  mine[6] = options.point_type == dynapack::PointType::kFloat64 ? -1 : 0;
  controller->AllReduce(mine.data(), all.data(), 7, vtkCommunicator::MIN_OP);
  if (all[0] <= -all[3])
  {
    dynapack::Bounds bounds;
    bounds.min = { all[0], all[1], all[2] };
    bounds.max = { -all[3], -all[4], -all[5] };
    options.bounds = bounds;
  }
  options.point_type = all[6] < 0 ? dynapack::PointType::kFloat64 : dynapack::PointType::kFloat32;

  // The pieces: the processes with points, in order (process 0 alone when
  // none has any). Process 0 places them in the file and checks that they
  // code the same arrays.
  const dynapack::Cells& cells = internals.FirstMesh.cells;
  vtkMultiProcessStream part;
  part << vtkTypeUInt64(internals.FirstMesh.num_points) << vtkTypeUInt64(cells.verts.num_cells())
       << vtkTypeUInt64(cells.lines.num_cells()) << vtkTypeUInt64(cells.polys.num_cells())
       << vtkTypeUInt64(cells.strips.num_cells()) << SpecsSignature(internals.Specs);
  std::vector<vtkMultiProcessStream> parts;
  controller->Gather(part, parts, 0);
  std::string error;
  bool sinkFailed = false;
  int firstPiece = 0;
  if (rank == 0)
  {
    uint32_t numPoints = 0;
    std::array<uint64_t, 4> cellCounts;
    std::vector<dynapack::PieceLayout> layouts;
    error = LayOutPieces(parts, &internals.PieceRanks, &numPoints, &cellCounts, &layouts);
    firstPiece = internals.PieceRanks.empty() ? 0 : internals.PieceRanks.front();
    if (error.empty() && this->OpenSink())
    {
      auto writer = dynapack::PiecedFileWriter::Open(
        internals.Sink.get(), numPoints, cellCounts, std::move(layouts));
      if (writer.ok())
      {
        internals.FileWriter = writer.take();
      }
      else
      {
        error = writer.status().message();
      }
    }
    else if (error.empty())
    {
      sinkFailed = true;  // OpenSink said why
    }
  }
  controller->Broadcast(&firstPiece, 1, 0);
  const bool isPiece = internals.FirstMesh.num_points > 0 || (rank == 0 && firstPiece == 0);
  internals.HasLooseArrays = rank == firstPiece;
  if (error.empty() && isPiece)
  {
    // One thread per process: the processes are the parallelism, as when
    // the reader gives each process its pieces.
    dynapack::EncoderOptions pieceOptions = options;
    pieceOptions.threads = 1;
    auto encoder =
      dynapack::PieceEncoder::Open(internals.FirstMesh, internals.Specs, pieceOptions);
    if (encoder.ok())
    {
      internals.PieceEncoder = encoder.take();
    }
    else
    {
      error = "process " + std::to_string(rank) + "'s piece: " + encoder.status().message();
    }
  }
  if (!error.empty())
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << error);
  }
  return this->AllProcessesOk(error.empty() && !sinkFailed);
}

bool vtkDynapackWriter::AppendFrame(vtkPolyData* input, double time)
{
  vtkInternals& internals = *this->Internals;
  const int step = this->CurrentTimeIndex;
  const std::string where = internals.Controller
    ? " (process " + std::to_string(internals.Controller->GetLocalProcessId()) + "'s part)"
    : std::string();
  auto fail = [&](const std::string& why) {
    vtkErrorMacro("Cannot write time step " << step << " (time " << time << ")" << where << " to "
                                            << this->FileName << ": " << why);
    this->Abandon();
    return false;
  };

  if (step > 0)
  {
    const dynapack::Cells cells = CoreCellsOf(input);
    const dynapack::Cells& first = internals.FirstMesh.cells;
    if (input->GetNumberOfPoints() != vtkIdType(internals.FirstMesh.num_points))
    {
      return fail("its connectivity changed: " + std::to_string(input->GetNumberOfPoints()) +
        " points instead of " + std::to_string(internals.FirstMesh.num_points) +
        ". Dynapack needs the same points and cells in every step; nothing was written.");
    }
    if (!SameCells(cells.verts, first.verts) || !SameCells(cells.lines, first.lines) ||
      !SameCells(cells.polys, first.polys) || !SameCells(cells.strips, first.strips))
    {
      return fail("its connectivity changed: the cells differ from the first step's. Dynapack "
                  "needs the same points and cells in every step; nothing was written.");
    }
  }

  // The coded arrays in their declared order, then everything else as it is.
  dynapack::FrameAttributes attributes;
  internals.Scratch.assign(internals.Specs.size(), {});
  std::set<std::pair<int, std::string>> coded;
  for (size_t i = 0; i < internals.Specs.size(); ++i)
  {
    const dynapack::AttributeSpec& spec = internals.Specs[i];
    const bool point = spec.association == dynapack::Association::kPoint;
    vtkFieldData* data = point ? static_cast<vtkFieldData*>(input->GetPointData())
                               : static_cast<vtkFieldData*>(input->GetCellData());
    vtkDataArray* array = data->GetArray(spec.name.c_str());
    if (!array || uint32_t(array->GetDataType()) != spec.app_type ||
      uint32_t(array->GetNumberOfComponents()) != spec.components)
    {
      return fail(std::string(point ? "point" : "cell") + " array '" + spec.name +
        (array ? "' changed its type or components" : "' of the first step is missing") +
        "; every step must have the first step's arrays.");
    }
    attributes.values.push_back({ ValuesOf(array, &internals.Scratch[i]),
      uint64_t(array->GetNumberOfTuples()) });
    coded.insert({ int(spec.association), spec.name });
  }
  auto loose = [&](vtkFieldData* data, dynapack::Association association) {
    vtkDataSetAttributes* withRoles = vtkDataSetAttributes::SafeDownCast(data);
    for (int i = 0; data && i < data->GetNumberOfArrays(); ++i)
    {
      vtkAbstractArray* array = data->GetAbstractArray(i);
      const std::string name = NameOf(array);
      if (coded.count({ int(association), name }) || IsReaderReport(association, name))
      {
        continue;
      }
      if (internals.Controller && association != dynapack::Association::kField)
      {
        if (internals.WarnedArrays.insert(name).second)
        {
          vtkWarningMacro("Array '" << name << "' is stored as it is, which cannot be split into "
                                    << "pieces under MPI, and is not written.");
        }
        continue;
      }
      if (!Storable(array))
      {
        if (internals.WarnedArrays.insert(name).second)
        {
          vtkWarningMacro("Array '" << name << "' of type " << array->GetDataTypeAsString()
                                    << " cannot be stored and is not written.");
        }
        continue;
      }
      attributes.loose.push_back(
        LooseOf(array, association, withRoles ? withRoles->IsArrayAnAttribute(i) : -1));
    }
  };
  loose(input->GetPointData(), dynapack::Association::kPoint);
  loose(input->GetCellData(), dynapack::Association::kCell);
  if (!internals.Controller || internals.HasLooseArrays)
  {
    loose(input->GetFieldData(), dynapack::Association::kField);
  }

  // The whole file's encoder, or this process's piece's (a process without
  // points has none under MPI).
  auto push = [&](const auto* xyz) {
    return internals.PieceEncoder ? internals.PieceEncoder->PushFrame(xyz, time, attributes)
                                  : internals.Encoder->PushFrame(xyz, time, attributes);
  };
  if (!internals.PieceEncoder && !internals.Encoder)
  {
    return true;
  }
  dynapack::Status pushed;
  vtkPoints* points = input->GetPoints();
  const vtkIdType count = input->GetNumberOfPoints();
  if (count == 0 || !points)
  {
    static const double none = 0;
    pushed = push(&none);
  }
  else if (points->GetDataType() == VTK_FLOAT)
  {
    pushed = push(static_cast<const float*>(points->GetData()->GetVoidPointer(0)));
  }
  else if (points->GetDataType() == VTK_DOUBLE)
  {
    pushed = push(static_cast<const double*>(points->GetData()->GetVoidPointer(0)));
  }
  else
  {
    internals.Coordinates.resize(3 * size_t(count));
    for (vtkIdType i = 0; i < count; ++i)
    {
      points->GetPoint(i, &internals.Coordinates[3 * size_t(i)]);
    }
    pushed = push(internals.Coordinates.data());
  }
  if (!pushed.ok())
  {
    return fail(pushed.message());
  }
  return true;
}

bool vtkDynapackWriter::GatherFrame(double time, bool ok)
{
  vtkInternals& internals = *this->Internals;
  vtkMultiProcessController* controller = internals.Controller;
  if (!this->AllProcessesOk(ok))
  {
    return false;
  }
  // Every piece's bytes to process 0 (MPI counts are ints: at most 2 GiB a frame).
  const std::vector<uint8_t> bytes =
    internals.PieceEncoder ? internals.PieceEncoder->TakeBytes() : std::vector<uint8_t>();
  const int ranks = controller->GetNumberOfProcesses();
  const long long length = static_cast<long long>(bytes.size());
  std::vector<long long> lengths(static_cast<size_t>(ranks));
  controller->AllGather(&length, lengths.data(), 1);
  std::vector<vtkIdType> counts(lengths.begin(), lengths.end());
  std::vector<vtkIdType> offsets(static_cast<size_t>(ranks));
  std::partial_sum(counts.begin(), counts.end() - 1, offsets.begin() + 1);
  if (offsets.back() + counts.back() > std::numeric_limits<int>::max())
  {
    vtkErrorMacro("Cannot write time step " << this->CurrentTimeIndex << " to " << this->FileName
                                            << ": its pieces take more than 2 GiB.");
    return false;
  }
  const bool root = controller->GetLocalProcessId() == 0;
  std::vector<unsigned char> all(root ? size_t(offsets.back() + counts.back()) + 1 : 1);
  const unsigned char none = 0;
  controller->GatherV(bytes.empty() ? &none : bytes.data(), all.data(), length, counts.data(),
    offsets.data(), 0);
  if (!root)
  {
    return true;
  }
  std::vector<std::vector<uint8_t>> pieces;
  for (int r : internals.PieceRanks)
  {
    const unsigned char* begin = all.data() + offsets[size_t(r)];
    pieces.emplace_back(begin, begin + counts[size_t(r)]);
  }
  const dynapack::Status added = internals.FileWriter->AddFrame(time, pieces);
  if (!added.ok())
  {
    vtkErrorMacro("Cannot write time step " << this->CurrentTimeIndex << " (time " << time
                                            << ") to " << this->FileName << ": "
                                            << added.message());
    this->Abandon();
    return false;
  }
  return true;
}

void vtkDynapackWriter::Abandon()
{
  // The encoders refer to the sink: release them first. A sink that was not
  // committed removes its temporary file, leaving any previous file alone.
  this->Internals->Encoder.reset();
  this->Internals->PieceEncoder.reset();
  this->Internals->FileWriter.reset();
  this->Internals->Sink.reset();
}

void vtkDynapackWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Predictor: " << this->Predictor << "\n";
  os << indent << "QuantizationBits: " << this->QuantizationBits << "\n";
  os << indent << "MaxError: " << this->MaxError << "\n";
  os << indent << "Lossless: " << this->Lossless << "\n";
  os << indent << "ArrayTolerances: " << this->ArrayTolerances << "\n";
  os << indent << "KeyframeInterval: " << this->KeyframeInterval << "\n";
  os << indent << "ReferenceWindow: " << this->ReferenceWindow << "\n";
  os << indent << "NumberOfPieces: " << this->NumberOfPieces << "\n";
  os << indent << "NumberOfThreads: " << this->NumberOfThreads << "\n";
  os << indent << "WriteAllTimeSteps: " << this->WriteAllTimeSteps << "\n";
}
