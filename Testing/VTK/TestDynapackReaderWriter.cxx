// A time-varying polydata (polygons of several sizes, vertex and line cells,
// a strip, point/cell/field arrays) goes through vtkDynapackWriter and
// vtkDynapackReader: every step within the bound, times equal, point order,
// cells and arrays preserved, scrubbing cheap, changed connectivity refused
// without harm to an existing file; a file of pieces read by several
// requesters.
#include "vtkCallbackCommand.h"
#include "vtkCellArray.h"
#include "vtkCellData.h"
#include "vtkCommand.h"
#include "vtkDataArray.h"
#include "vtkDoubleArray.h"
#include "vtkDynapackReader.h"
#include "vtkDynapackWriter.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkIntArray.h"
#include "vtkMultiBlockDataSet.h"
#include "vtkUnstructuredGrid.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPointData.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataAlgorithm.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"
#include "vtkStringArray.h"

#include <vtksys/Directory.hxx>
#include <vtksys/SystemTools.hxx>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <iostream>
#include <iterator>
#include <sstream>
#include <string>
#include <vector>

#include "TestCheck.h"

namespace
{

constexpr int Columns = 10;
constexpr int Rows = 9;
constexpr int NumberOfSteps = 12;

double StepTime(int step)
{
  return 0.5 + 0.125 * step;  // not integers, not starting at 0
}

// A waving sheet with every kind of cell and array the writer must keep.
class WavingSheetSource : public vtkPolyDataAlgorithm
{
public:
  static WavingSheetSource* New();
  vtkTypeMacro(WavingSheetSource, vtkPolyDataAlgorithm);

  bool DoublePoints = false;
  bool ArraysFromSecondStep = false;  // the first step has no arrays
  int ChangeCellsAtStep = -1;  // this step and later get one cell fewer
  int ChangePointsAtStep = -1;

protected:
  WavingSheetSource() { this->SetNumberOfInputPorts(0); }

  int RequestInformation(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    std::vector<double> times;
    for (int s = 0; s < NumberOfSteps; ++s)
    {
      times.push_back(StepTime(s));
    }
    vtkInformation* info = out->GetInformationObject(0);
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_STEPS(), times.data(), NumberOfSteps);
    const double range[2] = { times.front(), times.back() };
    info->Set(vtkStreamingDemandDrivenPipeline::TIME_RANGE(), range, 2);
    return 1;
  }

  int RequestData(vtkInformation*, vtkInformationVector**, vtkInformationVector* out) override
  {
    vtkInformation* info = out->GetInformationObject(0);
    double time = StepTime(0);
    if (info->Has(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP()))
    {
      time = info->Get(vtkStreamingDemandDrivenPipeline::UPDATE_TIME_STEP());
    }
    int step = static_cast<int>(std::lround((time - StepTime(0)) / 0.125));
    step = step < 0 ? 0 : (step >= NumberOfSteps ? NumberOfSteps - 1 : step);
    vtkPolyData* output = vtkPolyData::GetData(info);
    Build(step, output);
    output->GetInformation()->Set(vtkDataObject::DATA_TIME_STEP(), StepTime(step));
    return 1;
  }

  void Build(int step, vtkPolyData* output)
  {
    const double t = StepTime(step);
    const int extraPoint = (this->ChangePointsAtStep >= 0 && step >= this->ChangePointsAtStep);
    const int pointCount = Columns * Rows + 1 + extraPoint;  // +1: a point no cell uses
    vtkNew<vtkPoints> points;
    points->SetDataType(this->DoublePoints ? VTK_DOUBLE : VTK_FLOAT);
    vtkNew<vtkFloatArray> temperature;
    temperature->SetName("Temperature");
    vtkNew<vtkDoubleArray> velocity;
    velocity->SetName("Velocity");
    velocity->SetNumberOfComponents(3);
    vtkNew<vtkIntArray> label;
    label->SetName("Label");
    for (int r = 0; r < Rows; ++r)
    {
      for (int c = 0; c < Columns; ++c)
      {
        const double x = c + 0.1 * t, y = r * 0.9;
        const double z = 0.4 * std::sin(0.7 * c + 1.3 * t) * std::cos(0.5 * r - t);
        points->InsertNextPoint(x, y, z);
        temperature->InsertNextValue(float(20 + z * 10 + step));
        velocity->InsertNextTuple3(0.1, 0.3 * std::cos(t), z * t);
        label->InsertNextValue(r * 100 + c);
      }
    }
    for (int p = Columns * Rows; p < pointCount; ++p)
    {
      points->InsertNextPoint(-1.0, -1.0, t);
      temperature->InsertNextValue(-1);
      velocity->InsertNextTuple3(0, 0, 0);
      label->InsertNextValue(-1);
    }
    auto id = [](int r, int c) { return vtkIdType(r * Columns + c); };

    vtkNew<vtkCellArray> polys, strips, lines, verts;
    // Rows 0-3: quads; rows 4-5: triangles; rows 6-7: a hexagon, then quads.
    for (int r = 0; r < 4; ++r)
    {
      for (int c = 0; c + 1 < Columns; ++c)
      {
        const vtkIdType quad[4] = { id(r, c), id(r, c + 1), id(r + 1, c + 1), id(r + 1, c) };
        polys->InsertNextCell(4, quad);
      }
    }
    for (int r = 4; r < 6; ++r)
    {
      for (int c = 0; c + 1 < Columns; ++c)
      {
        const vtkIdType a[3] = { id(r, c), id(r, c + 1), id(r + 1, c + 1) };
        const vtkIdType b[3] = { id(r, c), id(r + 1, c + 1), id(r + 1, c) };
        polys->InsertNextCell(3, a);
        polys->InsertNextCell(3, b);
      }
    }
    const vtkIdType hexagon[6] = { id(6, 0), id(6, 1), id(6, 2), id(7, 2), id(7, 1), id(7, 0) };
    polys->InsertNextCell(6, hexagon);
    const int lastQuad = (this->ChangeCellsAtStep >= 0 && step >= this->ChangeCellsAtStep) ? 1 : 0;
    for (int c = 2; c + 1 + lastQuad < Columns; ++c)
    {
      const vtkIdType quad[4] = { id(6, c), id(6, c + 1), id(7, c + 1), id(7, c) };
      polys->InsertNextCell(4, quad);
    }
    const vtkIdType sliver[2] = { id(0, 0), id(8, 9) };  // a degenerate two-point polygon
    polys->InsertNextCell(2, sliver);

    // Row 7-8: one strip zig-zagging along the rows.
    std::vector<vtkIdType> strip;
    for (int c = 0; c < Columns; ++c)
    {
      strip.push_back(id(8, c));
      strip.push_back(id(7, c));
    }
    strips->InsertNextCell(vtkIdType(strip.size()), strip.data());
    const vtkIdType polyline[4] = { id(0, 0), id(3, 3), id(5, 1), id(8, 9) };
    lines->InsertNextCell(4, polyline);
    const vtkIdType vertex[1] = { Columns * Rows };
    verts->InsertNextCell(1, vertex);
    const vtkIdType pair[2] = { id(2, 2), id(4, 4) };
    verts->InsertNextCell(2, pair);

    output->SetPoints(points);
    output->SetPolys(polys);
    output->SetStrips(strips);
    output->SetLines(lines);
    output->SetVerts(verts);
    if (this->ArraysFromSecondStep && step == 0)
    {
      return;
    }
    output->GetPointData()->SetScalars(temperature);
    output->GetPointData()->AddArray(velocity);
    output->GetPointData()->AddArray(label);

    const vtkIdType cellCount = output->GetNumberOfCells();
    vtkNew<vtkIdTypeArray> cellIds;
    cellIds->SetName("CellIds");
    vtkNew<vtkFloatArray> pressure;
    pressure->SetName("Pressure");
    pressure->SetNumberOfComponents(2);
    for (vtkIdType c = 0; c < cellCount; ++c)
    {
      cellIds->InsertNextValue(c);
      pressure->InsertNextTuple2(c * 0.5 + t, -t);
    }
    output->GetCellData()->AddArray(cellIds);
    output->GetCellData()->SetScalars(pressure);

    vtkNew<vtkIntArray> version;
    version->SetName("SheetVersion");
    version->InsertNextValue(7);
    output->GetFieldData()->AddArray(version);
    vtkNew<vtkStringArray> comment;  // kept as it is
    comment->SetName("Comment");
    comment->InsertNextValue("waving");
    output->GetFieldData()->AddArray(comment);
  }
};
vtkStandardNewMacro(WavingSheetSource);

// Collects the messages of error and warning events.
struct MessageLog
{
  std::string Errors, Warnings;
  vtkNew<vtkCallbackCommand> Callback;
  explicit MessageLog(vtkObject* object)
  {
    this->Callback->SetClientData(this);
    this->Callback->SetCallback([](vtkObject*, unsigned long event, void* self, void* text) {
      MessageLog* log = static_cast<MessageLog*>(self);
      (event == vtkCommand::ErrorEvent ? log->Errors : log->Warnings) +=
        static_cast<const char*>(text);
    });
    object->AddObserver(vtkCommand::ErrorEvent, this->Callback);
    object->AddObserver(vtkCommand::WarningEvent, this->Callback);
  }
};

std::string ReadBytes(const std::string& path)
{
  std::ifstream file(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(file), std::istreambuf_iterator<char>());
}

bool SameCells(vtkCellArray* a, vtkCellArray* b)
{
  if (a->GetNumberOfCells() != b->GetNumberOfCells())
  {
    return false;
  }
  for (vtkIdType c = 0; c < a->GetNumberOfCells(); ++c)
  {
    vtkNew<vtkIdList> x, y;
    a->GetCellAtId(c, x);
    b->GetCellAtId(c, y);
    if (x->GetNumberOfIds() != y->GetNumberOfIds())
    {
      return false;
    }
    for (vtkIdType i = 0; i < x->GetNumberOfIds(); ++i)
    {
      if (x->GetId(i) != y->GetId(i))
      {
        return false;
      }
    }
  }
  return true;
}

// The arrays of `expected` (numeric ones) are in `actual` with equal bytes,
// types, components and attribute roles.
void CheckArrays(vtkFieldData* expected, vtkFieldData* actual, const std::string& where)
{
  for (int i = 0; i < expected->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* want = expected->GetArray(i);
    if (!want)
    {
      // A string array: kept as it is.
      auto* wantStrings = vtkStringArray::SafeDownCast(expected->GetAbstractArray(i));
      auto* gotStrings = vtkStringArray::SafeDownCast(
        actual->GetAbstractArray(expected->GetAbstractArray(i)->GetName()));
      CHECK(wantStrings && gotStrings &&
          gotStrings->GetNumberOfValues() == wantStrings->GetNumberOfValues(),
        where << ": string array " << expected->GetAbstractArray(i)->GetName() << " lost");
      for (vtkIdType k = 0; gotStrings && wantStrings && k < wantStrings->GetNumberOfValues() &&
           k < gotStrings->GetNumberOfValues();
           ++k)
      {
        CHECK(gotStrings->GetValue(k) == wantStrings->GetValue(k), where << ": string " << k);
      }
      continue;
    }
    vtkDataArray* got = actual->GetArray(want->GetName());
    CHECK(got, where << ": array " << want->GetName() << " missing");
    if (!got)
    {
      continue;
    }
    CHECK(got->GetDataType() == want->GetDataType(), where << ": " << want->GetName() << " type");
    CHECK(got->GetNumberOfComponents() == want->GetNumberOfComponents(),
      where << ": " << want->GetName() << " components");
    CHECK(got->GetNumberOfTuples() == want->GetNumberOfTuples(),
      where << ": " << want->GetName() << " tuples");
    if (got->GetDataType() == want->GetDataType() &&
      got->GetNumberOfValues() == want->GetNumberOfValues())
    {
      CHECK(std::memcmp(got->GetVoidPointer(0), want->GetVoidPointer(0),
              size_t(want->GetNumberOfValues()) * want->GetDataTypeSize()) == 0,
        where << ": " << want->GetName() << " values differ");
    }
  }
  auto* wantAttributes = vtkDataSetAttributes::SafeDownCast(expected);
  auto* gotAttributes = vtkDataSetAttributes::SafeDownCast(actual);
  if (wantAttributes && gotAttributes && wantAttributes->GetScalars())
  {
    CHECK(gotAttributes->GetScalars() &&
        std::string(gotAttributes->GetScalars()->GetName()) ==
          wantAttributes->GetScalars()->GetName(),
      where << ": active scalars lost");
  }
}

double FieldValue(vtkPolyData* data, const char* name)
{
  vtkDataArray* array = data->GetFieldData()->GetArray(name);
  return array ? array->GetTuple1(0) : -1;
}

// Writes the sheet, reads it back and compares every step.
void RoundTrip(const std::string& path, bool doublePoints, double maxError, int bits,
  bool arraysFromSecondStep = false)
{
  const std::string label = std::string(doublePoints ? "double" : "float") + " points, " +
    (maxError > 0 ? "MaxError " + std::to_string(maxError) : std::to_string(bits) + " bits") +
    (arraysFromSecondStep ? ", no arrays in the first step" : "");
  vtkNew<WavingSheetSource> source;
  source->DoublePoints = doublePoints;
  source->ArraysFromSecondStep = arraysFromSecondStep;
  vtkNew<vtkDynapackWriter> writer;
  MessageLog writerLog(writer);
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->SetMaxError(maxError);
  writer->SetQuantizationBits(bits);
  writer->SetPredictor(vtkDynapackWriter::REPLICA);
  writer->SetKeyframeInterval(4);
  writer->SetReferenceWindow(3);
  std::vector<double> progress;
  vtkNew<vtkCallbackCommand> onProgress;
  onProgress->SetClientData(&progress);
  onProgress->SetCallback([](vtkObject*, unsigned long, void* seen, void* amount) {
    static_cast<std::vector<double>*>(seen)->push_back(*static_cast<double*>(amount));
  });
  writer->AddObserver(vtkCommand::ProgressEvent, onProgress);
  CHECK(writer->Write() == 1, label << ": write failed: " << writerLog.Errors);
  // Progress for ParaView's bar: rising over the steps, ending at 1.
  CHECK(progress.size() >= size_t(NumberOfSteps) && progress.back() == 1.0 &&
      std::is_sorted(progress.begin(), progress.end()),
    label << ": " << progress.size() << " progress events");
  CHECK(writer->GetNumberOfTimeSteps() == NumberOfSteps, label);
  CHECK(writerLog.Warnings.empty(), label << ": warnings: " << writerLog.Warnings);

  vtkNew<vtkDynapackReader> reader;
  MessageLog readerLog(reader);
  CHECK(reader->CanReadFile(path.c_str()) == 1, label);
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  vtkInformation* outInfo = reader->GetOutputInformation(0);
  CHECK(outInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()) == NumberOfSteps,
    label << ": TIME_STEPS");
  const double* times = outInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  for (int s = 0; s < NumberOfSteps && times; ++s)
  {
    CHECK(times[s] == StepTime(s), label << ": time " << s);
  }
  const double* range = outInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_RANGE());
  CHECK(range && range[0] == StepTime(0) && range[1] == StepTime(NumberOfSteps - 1), label);

  const double bound = reader->GetMaxError();
  if (maxError > 0)
  {
    CHECK(bound > 0 && bound <= maxError * (1 + 1e-12), label << ": bound " << bound);
  }
  else
  {
    // The first frame's largest extent over 2^bits - 1 steps, half a step.
    vtkNew<WavingSheetSource> firstFrame;
    firstFrame->DoublePoints = doublePoints;
    firstFrame->UpdateTimeStep(StepTime(0));
    const double* box = firstFrame->GetOutput()->GetBounds();
    const double extent = std::max({ box[1] - box[0], box[3] - box[2], box[5] - box[4] });
    const double expected = extent / ((1 << bits) - 1) / 2;
    CHECK(std::fabs(bound - expected) <= 1e-9 * expected,
      label << ": bound " << bound << " expected " << expected);
  }

  vtkCellArray* sharedPolys = nullptr;
  vtkMTimeType polysTime = 0;
  vtkNew<WavingSheetSource> expectedSource;
  expectedSource->DoublePoints = doublePoints;
  expectedSource->ArraysFromSecondStep = arraysFromSecondStep;
  for (int s = 0; s < NumberOfSteps; ++s)
  {
    const std::string where = label + ", step " + std::to_string(s);
    const vtkIdType decodedBefore = reader->GetNumberOfFramesDecoded();
    reader->UpdateTimeStep(StepTime(s));
    vtkPolyData* got = reader->GetOutput();
    CHECK(reader->GetNumberOfFramesDecoded() - decodedBefore <= 1,
      where << ": playing forward decoded more than one frame");
    expectedSource->UpdateTimeStep(StepTime(s));
    vtkPolyData* want = expectedSource->GetOutput();

    CHECK(got->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP()) == StepTime(s), where);
    CHECK(got->GetNumberOfPoints() == want->GetNumberOfPoints(), where);
    CHECK(got->GetPoints()->GetDataType() == (doublePoints ? VTK_DOUBLE : VTK_FLOAT),
      where << ": point type");
    double worst = 0;
    for (vtkIdType p = 0; p < want->GetNumberOfPoints() && p < got->GetNumberOfPoints(); ++p)
    {
      double a[3], b[3];
      want->GetPoint(p, a);
      got->GetPoint(p, b);
      for (int k = 0; k < 3; ++k)
      {
        worst = std::max(worst, std::fabs(a[k] - b[k]));
      }
    }
    // Float points carry their own rounding on top of the bound.
    const double slack = doublePoints ? 1e-12 : 1e-5;
    CHECK(worst <= bound + slack, where << ": error " << worst << " over bound " << bound);
    CHECK(SameCells(got->GetPolys(), want->GetPolys()), where << ": polys");
    CHECK(SameCells(got->GetStrips(), want->GetStrips()), where << ": strips");
    CHECK(SameCells(got->GetLines(), want->GetLines()), where << ": lines");
    CHECK(SameCells(got->GetVerts(), want->GetVerts()), where << ": verts");
    CheckArrays(want->GetPointData(), got->GetPointData(), where + " point data");
    CheckArrays(want->GetCellData(), got->GetCellData(), where + " cell data");
    CheckArrays(want->GetFieldData(), got->GetFieldData(), where + " field data");
    CHECK(FieldValue(got, "DynapackMaxError") == bound, where << ": field data bound");
    CHECK(FieldValue(got, "DynapackQuantizationStep") == reader->GetQuantizationStep(), where);

    // The cells are decoded once and shared by every step.
    if (s == 0)
    {
      sharedPolys = got->GetPolys();
      polysTime = sharedPolys->GetMTime();
    }
    CHECK(got->GetPolys() == sharedPolys && sharedPolys->GetMTime() == polysTime,
      where << ": cells rebuilt");
  }

  // Nearest step, whatever the floating-point noise; clamped at the ends.
  auto loaded = [&](double t) {
    reader->UpdateTimeStep(t);
    return reader->GetOutput()->GetInformation()->Get(vtkDataObject::DATA_TIME_STEP());
  };
  CHECK(loaded(StepTime(3) + 1e-12) == StepTime(3), label);
  CHECK(loaded(StepTime(3) - 1e-12) == StepTime(3), label);
  CHECK(loaded(StepTime(3) + 0.07) == StepTime(4), label);
  CHECK(loaded(-100) == StepTime(0), label);
  CHECK(loaded(100) == StepTime(NumberOfSteps - 1), label);

  // Playing backward over steps already seen decodes nothing: they are cached.
  const vtkIdType decodedForward = reader->GetNumberOfFramesDecoded();
  for (int s = NumberOfSteps - 1; s >= 0; --s)
  {
    loaded(StepTime(s));
  }
  CHECK(reader->GetNumberOfFramesDecoded() == decodedForward,
    label << ": playing backward decoded "
          << reader->GetNumberOfFramesDecoded() - decodedForward << " frames");

  // Without the cache, a jump decodes at most a keyframe interval (4) of
  // frames, and asking again for the step loaded decodes nothing.
  reader->SetDecodedFrameCacheSize(0);
  loaded(StepTime(NumberOfSteps - 1));
  const vtkIdType decodedBefore = reader->GetNumberOfFramesDecoded();
  loaded(StepTime(6));
  const vtkIdType jump = reader->GetNumberOfFramesDecoded() - decodedBefore;
  CHECK(jump >= 1 && jump <= 4, label << ": a jump decoded " << jump);
  const vtkIdType decodedAgain = reader->GetNumberOfFramesDecoded();
  loaded(StepTime(6));
  CHECK(reader->GetNumberOfFramesDecoded() == decodedAgain, label);
  // Stepping back from 6 to 5 decodes nothing: the decoder still holds 5
  // (it keeps the frames of its reference window, 3 here, and the one
  // decoded). Stepping back to 1 decodes from the keyframe at 0: 0 and 1.
  loaded(StepTime(5));
  CHECK(reader->GetNumberOfFramesDecoded() == decodedAgain,
    label << ": stepping back decoded " << reader->GetNumberOfFramesDecoded() - decodedAgain);
  loaded(StepTime(1));
  CHECK(reader->GetNumberOfFramesDecoded() - decodedAgain == 2,
    label << ": stepping back past a keyframe decoded "
          << reader->GetNumberOfFramesDecoded() - decodedAgain);
  CHECK(reader->GetNumberOfOpens() == 1, label << ": re-opened while scrubbing");
  CHECK(readerLog.Errors.empty(), label << ": " << readerLog.Errors);
}

// Changed connectivity is refused, names the step, and leaves the good file
// that was there before, with no temporary file beside it.
void ChangedConnectivity(const std::string& directory)
{
  const std::string path = directory + "/changing.dpk";
  for (int kind = 0; kind < 2; ++kind)
  {
    const std::string label = kind == 0 ? "changed cells" : "changed point count";
    {
      vtkNew<WavingSheetSource> good;
      vtkNew<vtkDynapackWriter> writer;
      writer->SetInputConnection(good->GetOutputPort());
      writer->SetFileName(path.c_str());
      MessageLog quiet(writer);
      CHECK(writer->Write() == 1, label << ": the good write failed: " << quiet.Errors);
    }
    const std::string goodBytes = ReadBytes(path);
    CHECK(!goodBytes.empty(), label);

    vtkNew<WavingSheetSource> changing;
    (kind == 0 ? changing->ChangeCellsAtStep : changing->ChangePointsAtStep) = 5;
    vtkNew<vtkDynapackWriter> writer;
    MessageLog log(writer);
    writer->SetInputConnection(changing->GetOutputPort());
    writer->SetFileName(path.c_str());
    CHECK(writer->Write() == 0, label << ": the write did not fail");
    CHECK(log.Errors.find("time step 5") != std::string::npos,
      label << ": the error does not name the step: " << log.Errors);
    CHECK(ReadBytes(path) == goodBytes, label << ": the good file was changed");

    vtksys::Directory listing;
    listing.Load(directory);
    for (unsigned long i = 0; i < listing.GetNumberOfFiles(); ++i)
    {
      const std::string name = listing.GetFile(i);
      CHECK(name == "." || name == ".." || name == "changing.dpk",
        label << ": left behind " << name);
    }

    // The writer recovers: a good write after the failure works.
    vtkNew<WavingSheetSource> good;
    writer->SetInputConnection(good->GetOutputPort());
    CHECK(writer->Write() == 1, label << ": write after a failure: " << log.Errors);
  }
}

// A polydata without time steps is one frame.
void SingleFrame(const std::string& path)
{
  vtkNew<WavingSheetSource> source;
  source->UpdateTimeStep(StepTime(2));
  vtkNew<vtkPolyData> still;
  still->DeepCopy(source->GetOutput());
  still->GetInformation()->Remove(vtkDataObject::DATA_TIME_STEP());
  vtkNew<vtkDynapackWriter> writer;
  MessageLog log(writer);
  writer->SetInputData(still);
  writer->SetFileName(path.c_str());
  CHECK(writer->Write() == 1, "single frame: " << log.Errors);
  vtkNew<vtkDynapackReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  CHECK(reader->GetNumberOfTimeSteps() == 1, "single frame");
  CHECK(reader->GetOutput()->GetNumberOfPoints() == still->GetNumberOfPoints(), "single frame");
  CHECK(SameCells(reader->GetOutput()->GetPolys(), still->GetPolys()), "single frame");

  // Re-reading happens when the file changes on disk, not otherwise.
  const int opens = reader->GetNumberOfOpens();
  reader->Modified();
  reader->Update();
  CHECK(reader->GetNumberOfOpens() == opens, "re-opened an unchanged file");

  // A new file under the same name (at once, within the same second) is seen.
  vtkNew<WavingSheetSource> later;
  later->UpdateTimeStep(StepTime(7));
  still->DeepCopy(later->GetOutput());
  still->GetInformation()->Remove(vtkDataObject::DATA_TIME_STEP());
  CHECK(writer->Write() == 1, "rewrite: " << log.Errors);
  reader->Modified();  // what ParaView's Reload Files does
  reader->Update();
  CHECK(reader->GetNumberOfOpens() == opens + 1, "a changed file was not re-opened");
  double got[3], want[3];
  reader->GetOutput()->GetPoint(5, got);
  still->GetPoint(5, want);
  CHECK(std::fabs(got[0] - want[0]) <= reader->GetMaxError() + 1e-5 &&
      std::fabs(got[2] - want[2]) <= reader->GetMaxError() + 1e-5,
    "the re-opened file gave old points");
}
// Reads every step of `path` and calls check(step, got, want) with the
// source's step beside it.
template <typename Check>
void ForEachStep(const std::string& path, vtkDynapackReader* reader, Check check)
{
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  vtkNew<WavingSheetSource> expected;
  for (int s = 0; s < NumberOfSteps; ++s)
  {
    reader->UpdateTimeStep(StepTime(s));
    expected->UpdateTimeStep(StepTime(s));
    check(s, reader->GetOutput(), expected->GetOutput());
  }
}

double WorstError(vtkDataArray* a, vtkDataArray* b)
{
  double worst = 0;
  for (vtkIdType i = 0; i < a->GetNumberOfValues() && i < b->GetNumberOfValues(); ++i)
  {
    worst = std::max(worst,
      std::fabs(a->GetComponent(i / a->GetNumberOfComponents(), int(i % a->GetNumberOfComponents())) -
        b->GetComponent(i / b->GetNumberOfComponents(), int(i % b->GetNumberOfComponents()))));
  }
  return worst;
}

double RangeOverSteps(const char* name, bool cell)
{
  double lo = VTK_DOUBLE_MAX, hi = -VTK_DOUBLE_MAX;
  vtkNew<WavingSheetSource> source;
  for (int s = 0; s < NumberOfSteps; ++s)
  {
    source->UpdateTimeStep(StepTime(s));
    vtkDataArray* a = cell ? source->GetOutput()->GetCellData()->GetArray(name)
                           : source->GetOutput()->GetPointData()->GetArray(name);
    for (int k = 0; k < a->GetNumberOfComponents(); ++k)
    {
      double r[2];
      a->GetRange(r, k);
      lo = std::min(lo, r[0]);
      hi = std::max(hi, r[1]);
    }
  }
  return hi - lo;
}

// Lossless points, per-array tolerances (absolute, relative and "*"),
// integer arrays exact, the tolerances honoured value by value; a point
// array deselected in the reader is not in its output.
void Tolerances(const std::string& directory)
{
  const std::string path = directory + "/tolerances.dpk";
  vtkNew<WavingSheetSource> source;
  vtkNew<vtkDynapackWriter> writer;
  MessageLog log(writer);
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->LosslessOn();
  writer->SetArrayTolerances("Temperature=0.05; *=rel:1e-3");
  CHECK(writer->Write() == 1, "tolerances: " << log.Errors);
  const double velocityBound = 1e-3 * RangeOverSteps("Velocity", false);
  const double pressureBound = 1e-3 * RangeOverSteps("Pressure", true);

  vtkNew<vtkDynapackReader> reader;
  ForEachStep(path, reader, [&](int s, vtkPolyData* got, vtkPolyData* want) {
    const std::string where = "tolerances, step " + std::to_string(s);
    vtkDataArray* gotPoints = got->GetPoints()->GetData();
    vtkDataArray* wantPoints = want->GetPoints()->GetData();
    CHECK(gotPoints->GetDataType() == wantPoints->GetDataType() &&
        std::memcmp(gotPoints->GetVoidPointer(0), wantPoints->GetVoidPointer(0),
          size_t(wantPoints->GetNumberOfValues()) * 4) == 0,
      where << ": lossless points differ");
    CHECK(reader->GetMaxError() == 0, where << ": a lossless file reports a bound");
    auto point = [&](vtkPolyData* d, const char* name) { return d->GetPointData()->GetArray(name); };
    auto cell = [&](vtkPolyData* d, const char* name) { return d->GetCellData()->GetArray(name); };
    CHECK(WorstError(point(got, "Temperature"), point(want, "Temperature")) <= 0.05,
      where << ": Temperature");
    CHECK(WorstError(point(got, "Velocity"), point(want, "Velocity")) <= velocityBound,
      where << ": Velocity");
    CHECK(WorstError(cell(got, "Pressure"), cell(want, "Pressure")) <= pressureBound,
      where << ": Pressure");
    CHECK(WorstError(point(got, "Label"), point(want, "Label")) == 0, where << ": Label not exact");
    CHECK(WorstError(cell(got, "CellIds"), cell(want, "CellIds")) == 0, where << ": CellIds not exact");
    CHECK(got->GetPointData()->GetScalars() &&
        std::string(got->GetPointData()->GetScalars()->GetName()) == "Temperature",
      where << ": active scalars");
  });
  // The quantized file is smaller than the lossless default.
  vtkNew<vtkDynapackWriter> exact;
  exact->SetInputConnection(source->GetOutputPort());
  const std::string exactPath = directory + "/exact.dpk";
  exact->SetFileName(exactPath.c_str());
  exact->LosslessOn();
  CHECK(exact->Write() == 1, "lossless write");
  CHECK(writer->GetFileSize() < exact->GetFileSize(),
    "tolerances give " << writer->GetFileSize() << " bytes, lossless " << exact->GetFileSize());

  // Selection: Velocity and Pressure off; the rest still there.
  CHECK(reader->GetNumberOfPointArrays() == 3 && reader->GetNumberOfCellArrays() == 2,
    "selection lists " << reader->GetNumberOfPointArrays() << " point and "
                       << reader->GetNumberOfCellArrays() << " cell arrays");
  reader->SetPointArrayStatus("Velocity", 0);
  reader->SetCellArrayStatus("Pressure", 0);
  reader->UpdateTimeStep(StepTime(3));
  vtkPolyData* selected = reader->GetOutput();
  CHECK(!selected->GetPointData()->GetArray("Velocity") && !selected->GetCellData()->GetArray("Pressure"),
    "deselected arrays were read");
  CHECK(selected->GetPointData()->GetArray("Temperature") && selected->GetCellData()->GetArray("CellIds"),
    "selected arrays missing");
  reader->SetPointArrayStatus("Velocity", 1);
  reader->UpdateTimeStep(StepTime(4));
  vtkNew<WavingSheetSource> step4;
  step4->UpdateTimeStep(StepTime(4));
  CHECK(reader->GetOutput()->GetPointData()->GetArray("Velocity") &&
      WorstError(reader->GetOutput()->GetPointData()->GetArray("Velocity"),
        step4->GetOutput()->GetPointData()->GetArray("Velocity")) <= velocityBound,
    "a re-selected array came back wrong");

  // Bad tolerance strings fail with a message naming them, and write nothing.
  for (const char* bad : { "Temperature=abc", "Nope=0.1", "=0.1", "Temperature" })
  {
    const std::string badPath = directory + "/bad.dpk";
    vtkNew<vtkDynapackWriter> refused;
    MessageLog refusedLog(refused);
    refused->SetInputConnection(source->GetOutputPort());
    refused->SetFileName(badPath.c_str());
    refused->SetArrayTolerances(bad);
    CHECK(refused->Write() == 0, "'" << bad << "' was accepted");
    const std::string named = std::string(bad) == "Nope=0.1" ? "Nope" : bad;
    CHECK(refusedLog.Errors.find(named) != std::string::npos,
      "'" << bad << "': the error does not name it: " << refusedLog.Errors);
    CHECK(!vtksys::SystemTools::FileExists(badPath), "'" << bad << "' left a file");
  }
}

// A multiblock of unstructured grids (as simulation readers give) is written
// as its outer surface, the block index kept as the cell array BlockId and
// the point fields carried over.
void CompositeInput(const std::string& directory)
{
  vtkNew<vtkMultiBlockDataSet> blocks;
  for (int b = 0; b < 2; ++b)
  {
    vtkNew<vtkUnstructuredGrid> grid;
    vtkNew<vtkPoints> points;
    vtkNew<vtkFloatArray> heat;
    heat->SetName("heat");
    for (int k = 0; k < 2; ++k)
      for (int j = 0; j < 2; ++j)
        for (int i = 0; i < 2; ++i)
        {
          points->InsertNextPoint(i + 2.0 * b, j, k);
          heat->InsertNextValue(float(i + 10 * b));
        }
    grid->SetPoints(points);
    const vtkIdType hexahedron[8] = { 0, 1, 3, 2, 4, 5, 7, 6 };
    grid->InsertNextCell(VTK_HEXAHEDRON, 8, hexahedron);
    grid->GetPointData()->SetScalars(heat);
    blocks->SetBlock(b, grid);
  }
  const std::string path = directory + "/blocks.dpk";
  vtkNew<vtkDynapackWriter> writer;
  MessageLog log(writer);
  writer->SetInputData(blocks);
  writer->SetFileName(path.c_str());
  CHECK(writer->Write() == 1, "multiblock: " << log.Errors);
  vtkNew<vtkDynapackReader> reader;
  reader->SetFileName(path.c_str());
  reader->Update();
  vtkPolyData* surface = reader->GetOutput();
  CHECK(surface->GetNumberOfPoints() == 16 && surface->GetNumberOfCells() == 12,
    "multiblock: " << surface->GetNumberOfPoints() << " points, " << surface->GetNumberOfCells()
                   << " cells");
  vtkDataArray* block = surface->GetCellData()->GetArray("BlockId");
  CHECK(block && block->GetRange()[0] == 0 && block->GetRange()[1] == 1, "multiblock: BlockId");
  vtkDataArray* heat = surface->GetPointData()->GetArray("heat");
  CHECK(heat && heat->GetRange()[1] == 11, "multiblock: point field lost");
}
// Every cell of `data` as its point ids, numbered verts, lines, polys, strips.
std::vector<std::vector<vtkIdType>> CellList(vtkPolyData* data)
{
  std::vector<std::vector<vtkIdType>> cells;
  for (vtkCellArray* kind :
    { data->GetVerts(), data->GetLines(), data->GetPolys(), data->GetStrips() })
  {
    vtkIdType count = 0;
    const vtkIdType* ids = nullptr;
    for (kind->InitTraversal(); kind->GetNextCell(count, ids);)
    {
      cells.emplace_back(ids, ids + count);
    }
  }
  return cells;
}

// Tuple `from` of every array of `want` against tuple `at` of the same-named
// array of `got`; false at the first difference, naming it in `why`.
bool SameTuples(
  vtkFieldData* want, vtkIdType from, vtkFieldData* got, vtkIdType at, std::string* why)
{
  for (int i = 0; i < want->GetNumberOfArrays(); ++i)
  {
    vtkDataArray* a = want->GetArray(i);
    vtkDataArray* b = a ? got->GetArray(a->GetName()) : nullptr;
    if (!a)
    {
      continue;
    }
    if (!b)
    {
      *why = std::string("array ") + a->GetName() + " missing";
      return false;
    }
    for (int k = 0; k < a->GetNumberOfComponents(); ++k)
    {
      if (a->GetComponent(from, k) != b->GetComponent(at, k))
      {
        *why = std::string("array ") + a->GetName() + " differs";
        return false;
      }
    }
  }
  return true;
}

// A file of 4 pieces read whole and by 2, 3 and 6 requesters: each gets a
// contiguous share of the pieces, together every cell once, every point and
// cell as the whole read has it (by DynapackPointIds and DynapackCellIds); a
// requester without pieces an empty output with the arrays; in-order steps
// decode each frame once a piece; a file of one piece goes whole to
// requester 0.
void Pieces(const std::string& directory, const std::string& onePiece)
{
  const std::string path = directory + "/pieces.dpk";
  vtkNew<WavingSheetSource> source;
  vtkNew<vtkDynapackWriter> writer;
  MessageLog writerLog(writer);
  writer->SetInputConnection(source->GetOutputPort());
  writer->SetFileName(path.c_str());
  writer->SetMaxError(1e-3);
  writer->SetNumberOfPieces(4);
  writer->SetNumberOfThreads(2);
  CHECK(writer->Write() == 1, "pieces: write failed: " << writerLog.Errors);

  vtkNew<vtkDynapackReader> whole;
  whole->SetFileName(path.c_str());
  whole->UpdateInformation();
  CHECK(whole->GetNumberOfPiecesInFile() == 4, "pieces: " << whole->GetNumberOfPiecesInFile());
  for (int requesters : { 2, 3, 6 })
  {
    std::vector<vtkSmartPointer<vtkDynapackReader>> readers;
    for (int r = 0; r < requesters; ++r)
    {
      readers.push_back(vtkSmartPointer<vtkDynapackReader>::New());
      readers.back()->SetFileName(path.c_str());
    }
    for (int s : { 0, 5, 6, 7 })
    {
      whole->UpdateTimeStep(StepTime(s));
      vtkPolyData* want = whole->GetOutput();
      const std::vector<std::vector<vtkIdType>> wantCells = CellList(want);
      std::vector<int> seen(wantCells.size(), 0);
      const std::string label =
        "pieces, step " + std::to_string(s) + ", " + std::to_string(requesters) + " requesters";
      for (int r = 0; r < requesters; ++r)
      {
        vtkDynapackReader* reader = readers[size_t(r)];
        const vtkIdType before = reader->GetNumberOfFramesDecoded();
        reader->UpdateTimeStep(StepTime(s), r, requesters);
        vtkPolyData* got = reader->GetOutput();
        const std::string who = label + ", requester " + std::to_string(r);
        // Shares ceil(r P / N): with 6 requesters, 2 and 5 get no piece.
        auto share = [requesters](int q) { return (4 * q + requesters - 1) / requesters; };
        const int pieces = share(r + 1) - share(r);
        CHECK((got->GetNumberOfCells() > 0) == (pieces > 0),
          who << ": " << got->GetNumberOfCells() << " cells");
        CHECK(got->GetPointData()->GetArray("Temperature") &&
            got->GetCellData()->GetArray("Pressure"),
          who << ": arrays missing");
        CHECK((got->GetFieldData()->GetArray("SheetVersion") != nullptr) == (r == 0),
          who << ": field data only with piece 0");
        if (s == 6 && pieces > 0)
        {
          CHECK(reader->GetNumberOfFramesDecoded() - before == pieces,
            who << ": " << reader->GetNumberOfFramesDecoded() - before
                << " frames decoded for the next step");
        }
        auto* pointIds = vtkIdTypeArray::SafeDownCast(got->GetPointData()->GetGlobalIds());
        auto* cellIds = vtkIdTypeArray::SafeDownCast(got->GetCellData()->GetGlobalIds());
        if (!pointIds || !cellIds)
        {
          CHECK(false, who << ": no global ids");
          continue;
        }
        std::string why;
        for (vtkIdType p = 0; p < got->GetNumberOfPoints() && why.empty(); ++p)
        {
          const vtkIdType global = pointIds->GetValue(p);
          double a[3], b[3];
          want->GetPoint(global, a);
          got->GetPoint(p, b);
          if (a[0] != b[0] || a[1] != b[1] || a[2] != b[2])
          {
            why = "point " + std::to_string(global) + " differs";
          }
          SameTuples(want->GetPointData(), global, got->GetPointData(), p, &why);
        }
        const std::vector<std::vector<vtkIdType>> gotCells = CellList(got);
        vtkIdType previous = -1;
        for (size_t c = 0; c < gotCells.size() && why.empty(); ++c)
        {
          const vtkIdType global = cellIds->GetValue(vtkIdType(c));
          std::vector<vtkIdType> points;
          for (vtkIdType p : gotCells[c])
          {
            points.push_back(pointIds->GetValue(p));
          }
          if (global <= previous || points != wantCells[size_t(global)])
          {
            why = "cell " + std::to_string(global) + " out of order or with other points";
          }
          previous = global;
          ++seen[size_t(global)];
          SameTuples(want->GetCellData(), global, got->GetCellData(), vtkIdType(c), &why);
        }
        CHECK(why.empty(), who << ": " << why);
      }
      CHECK(std::all_of(seen.begin(), seen.end(), [](int n) { return n == 1; }),
        label << ": the requesters do not hold every cell once");
    }
  }

  // One piece: requester 0 of 2 reads the whole file, as piece 0 of 1 does.
  vtkNew<vtkDynapackReader> first, second;
  whole->SetFileName(onePiece.c_str());
  whole->UpdateTimeStep(StepTime(3));
  for (vtkDynapackReader* reader : { first.Get(), second.Get() })
  {
    reader->SetFileName(onePiece.c_str());
    reader->UpdateTimeStep(StepTime(3), reader == first ? 0 : 1, 2);
  }
  CHECK(first->GetOutput()->GetNumberOfPoints() == whole->GetOutput()->GetNumberOfPoints() &&
      !first->GetOutput()->GetPointData()->GetGlobalIds() &&
      CellList(first->GetOutput()) == CellList(whole->GetOutput()),
    "one piece: requester 0 of 2 does not read the whole file as it is");
  CHECK(second->GetOutput()->GetNumberOfPoints() == 0 &&
      second->GetOutput()->GetPointData()->GetArray("Temperature"),
    "one piece: requester 1 of 2 is not empty with the arrays");
}
} // namespace

// A finished file damaged at frame 3 of 8: the reader reports it as an
// error and keeps the 3 frames before it.
void DamagedFile(const std::string& path)
{
  vtkNew<vtkDynapackReader> reader;
  MessageLog log(reader);
  reader->SetFileName(path.c_str());
  reader->UpdateInformation();
  CHECK(log.Errors.find("frame 3 of 8 is damaged") != std::string::npos &&
      log.Errors.find("frames 3..7 are lost") != std::string::npos,
    "damaged file: error '" << log.Errors << "'");
  vtkInformation* outInfo = reader->GetOutputInformation(0);
  CHECK(outInfo->Length(vtkStreamingDemandDrivenPipeline::TIME_STEPS()) == 3, "damaged file: steps");
  reader->UpdateTimeStep(outInfo->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS())[2]);
  CHECK(reader->GetOutput()->GetNumberOfPoints() > 0, "damaged file: last intact step");
}

int main(int argc, char* argv[])
{
  std::string directory;
  if (!dynapack_test::FreshWorkDirectory(argc, argv, &directory))
  {
    return EXIT_FAILURE;
  }

  RoundTrip(directory + "/float.dpk", false, 0, 12);
  RoundTrip(directory + "/double.dpk", true, 0, 10);
  RoundTrip(directory + "/bound.dpk", true, 1e-3, 12);
  RoundTrip(directory + "/float-bound.dpk", false, 2e-3, 12);
  RoundTrip(directory + "/late-arrays.dpk", false, 0, 12, /*arraysFromSecondStep=*/true);
  SingleFrame(directory + "/single.dpk");
  Tolerances(directory);
  CompositeInput(directory);
  Pieces(directory, directory + "/float.dpk");
  const std::string changing = directory + "/changing";
  vtksys::SystemTools::MakeDirectory(changing);
  ChangedConnectivity(changing);
  if (argc > 2)
  {
    DamagedFile(argv[2]);
  }

  return dynapack_test::Verdict();
}
