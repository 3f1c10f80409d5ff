#include "vtkDynapackWriter.h"

#include "vtkAppendPolyData.h"
#include "vtkCommand.h"
#include "vtkCommunicator.h"
#include "vtkDataArray.h"
#include "vtkDynapackLayout.h"
#include "vtkErrorCode.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkMultiProcessController.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <dynapack/dynapack.h>

#include <memory>
#include <set>
#include <sstream>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDynapackWriter);

struct vtkDynapackWriter::vtkInternals
{
  std::vector<double> TimeSteps;  // of the input, from RequestInformation
  double CurrentTime = 0;         // of the step being written

  // The file being written, between the first and last step.
  std::unique_ptr<dynapack::FileSink> Sink;
  std::unique_ptr<dynapack::Encoder> Encoder;
  vtkDynapackLayout::Connectivity FirstConnectivity;
  vtkDynapackLayout::ArrayEncoder Arrays;
  bool FirstIsDouble = false;
  bool Failed = false;
  vtkSmartPointer<vtkPolyData> Whole;  // the step being written (process 0)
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
  info->Set(vtkAlgorithm::INPUT_REQUIRED_DATA_TYPE(), "vtkPolyData");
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
  vtkInformation* inInfo = inputVector[0]->GetInformationObject(0);
  vtkPolyData* input = vtkPolyData::GetData(inInfo);
  if (!input)
  {
    vtkErrorMacro("No vtkPolyData input.");
    this->SetErrorCode(vtkErrorCode::UnknownError);
    return 0;
  }
  const bool firstStep = this->CurrentTimeIndex == 0;
  if (firstStep)
  {
    this->SetErrorCode(vtkErrorCode::NoError);
    this->FileSize = 0;
    internals.Failed = false;
  }

  // The step's time: what the input says it holds, else the requested one.
  vtkInformation* dataInfo = input->GetInformation();
  if (dataInfo->Has(vtkDataObject::DATA_TIME_STEP()))
  {
    internals.CurrentTime = dataInfo->Get(vtkDataObject::DATA_TIME_STEP());
  }
  else if (this->WriteAllTimeSteps && this->CurrentTimeIndex < this->NumberOfTimeSteps)
  {
    internals.CurrentTime = internals.TimeSteps[this->CurrentTimeIndex];
  }
  else
  {
    internals.CurrentTime = 0;  // a lone frame without time
  }

  if (firstStep)
  {
    this->InvokeEvent(vtkCommand::StartEvent, nullptr);
  }
  internals.Whole = this->GatherPieces(input);
  if (internals.Whole)
  {
    this->WriteData();
  }
  internals.Whole = nullptr;

  // Every process runs the same loop: stop everywhere when one failed.
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (controller && controller->GetNumberOfProcesses() > 1)
  {
    const int ok = internals.Failed ? 0 : 1;
    int allOk = ok;
    controller->AllReduce(&ok, &allOk, 1, vtkCommunicator::MIN_OP);
    internals.Failed = allOk == 0;
  }

  const int stepsToWrite = this->WriteAllTimeSteps && this->NumberOfTimeSteps > 0
    ? this->NumberOfTimeSteps
    : 1;
  ++this->CurrentTimeIndex;
  if (!internals.Failed && this->CurrentTimeIndex < stepsToWrite)
  {
    this->UpdateProgress(double(this->CurrentTimeIndex) / stepsToWrite);
    request->Set(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING(), 1);
    return 1;
  }

  // Last step written, or a failure: finish (or drop) the file.
  request->Remove(vtkStreamingDemandDrivenPipeline::CONTINUE_EXECUTING());
  this->CurrentTimeIndex = 0;
  if (!internals.Failed && internals.Encoder)  // only process 0 has one
  {
    const dynapack::Status finished = internals.Encoder->Finish();
    if (finished.ok())
    {
      this->FileSize = internals.Encoder->bytes_written();
    }
    else
    {
      vtkErrorMacro("Cannot finish " << this->FileName << ": " << finished.message());
      this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
      internals.Failed = true;
    }
  }
  this->Abandon();  // releases the encoder; removes the temporary file on failure
  this->UpdateProgress(1.0);
  this->InvokeEvent(vtkCommand::EndEvent, nullptr);
  return internals.Failed ? 0 : 1;
}

vtkSmartPointer<vtkPolyData> vtkDynapackWriter::GatherPieces(vtkPolyData* input)
{
  vtkMultiProcessController* controller = vtkMultiProcessController::GetGlobalController();
  if (!controller || controller->GetNumberOfProcesses() < 2)
  {
    return input;
  }
  std::vector<vtkSmartPointer<vtkDataObject>> pieces;
  controller->Gather(input, pieces, 0);
  if (controller->GetLocalProcessId() != 0)
  {
    return nullptr;
  }
  // Pieces in process order; a single non-empty piece (a serial reader under
  // MPI) is taken as it is, so its point order and cells stay exact.
  vtkNew<vtkAppendPolyData> append;
  vtkSmartPointer<vtkPolyData> only;
  int nonEmpty = 0;
  for (const auto& piece : pieces)
  {
    vtkPolyData* polyData = vtkPolyData::SafeDownCast(piece);
    if (polyData && polyData->GetNumberOfPoints() > 0)
    {
      append->AddInputData(polyData);
      only = polyData;
      ++nonEmpty;
    }
  }
  if (nonEmpty <= 1)
  {
    return only ? only : vtkSmartPointer<vtkPolyData>(input);
  }
  append->Update();
  return append->GetOutput();
}

void vtkDynapackWriter::WriteData()
{
  vtkInternals& internals = *this->Internals;
  vtkPolyData* input = internals.Whole;
  if (internals.Failed || !input)
  {
    return;
  }
  const bool ok = this->CurrentTimeIndex == 0 ? this->OpenFile(input) : true;
  if (!ok || !this->AppendFrame(input, internals.CurrentTime))
  {
    internals.Failed = true;
    if (this->GetErrorCode() == vtkErrorCode::NoError)
    {
      this->SetErrorCode(vtkErrorCode::UnknownError);
    }
  }
}

bool vtkDynapackWriter::OpenFile(vtkPolyData* input)
{
  vtkInternals& internals = *this->Internals;
  this->Abandon();
  if (!this->FileName || !*this->FileName)
  {
    vtkErrorMacro("No FileName set.");
    this->SetErrorCode(vtkErrorCode::NoFileNameError);
    return false;
  }

  std::string error;
  if (!vtkDynapackLayout::BuildConnectivity(input, &internals.FirstConnectivity, &error))
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << error);
    return false;
  }
  dynapack::Mesh mesh;
  mesh.num_vertices = internals.FirstConnectivity.NumberOfPoints;
  mesh.triangles = internals.FirstConnectivity.Triangles;

  dynapack::EncoderOptions options;
  options.predictor = static_cast<dynapack::Predictor>(this->Predictor);
  options.bits = this->QuantizationBits;
  options.step = this->MaxError > 0 ? 2 * this->MaxError : 0;
  options.keyframe_interval = static_cast<uint32_t>(this->KeyframeInterval);
  options.reference_window = static_cast<uint32_t>(this->ReferenceWindow);
  vtkPoints* points = input->GetPoints();
  internals.FirstIsDouble = points && points->GetDataType() == VTK_DOUBLE;
  options.point_type =
    internals.FirstIsDouble ? dynapack::PointType::kFloat64 : dynapack::PointType::kFloat32;
  if (points && points->GetDataType() != VTK_DOUBLE && points->GetDataType() != VTK_FLOAT)
  {
    vtkWarningMacro("Points of type " << points->GetData()->GetDataTypeAsString()
                                      << " are stored as float.");
  }

  // Atomic: the file appears under its name only once complete.
  auto sink = dynapack::FileSink::Open(this->FileName, /*atomic=*/true);
  if (!sink.ok())
  {
    vtkErrorMacro("Cannot open " << this->FileName << ": " << sink.status().message());
    this->SetErrorCode(vtkErrorCode::CannotOpenFileError);
    return false;
  }
  internals.Sink = sink.take();
  auto encoder = dynapack::Encoder::Open(internals.Sink.get(), mesh, options);
  if (!encoder.ok())
  {
    vtkErrorMacro("Cannot write " << this->FileName << ": " << encoder.status().message());
    this->Abandon();
    return false;
  }
  internals.Encoder = encoder.take();
  const dynapack::Status added = internals.Encoder->AddChunk(
    vtkDynapackLayout::CellChunkTag, internals.FirstConnectivity.CellChunk);
  if (!added.ok())
  {
    vtkErrorMacro("Cannot write the cells to " << this->FileName << ": " << added.message());
    this->Abandon();
    return false;
  }
  internals.Arrays = vtkDynapackLayout::ArrayEncoder();
  internals.WarnedArrays.clear();
  return true;
}

bool vtkDynapackWriter::AppendFrame(vtkPolyData* input, double time)
{
  vtkInternals& internals = *this->Internals;
  const int step = this->CurrentTimeIndex;
  std::string error;

  if (step > 0)
  {
    vtkDynapackLayout::Connectivity connectivity;
    if (!vtkDynapackLayout::BuildConnectivity(input, &connectivity, &error) ||
      connectivity != internals.FirstConnectivity)
    {
      std::ostringstream why;
      if (!error.empty())
      {
        why << error;
      }
      else if (connectivity.NumberOfPoints != internals.FirstConnectivity.NumberOfPoints)
      {
        why << connectivity.NumberOfPoints << " points instead of "
            << internals.FirstConnectivity.NumberOfPoints;
      }
      else
      {
        why << "the cells differ from the first step's";
      }
      vtkErrorMacro("Cannot write " << this->FileName << ": the connectivity of time step "
                                    << step << " (time " << time << ") changed: " << why.str()
                                    << ". Dynapack needs the same points and cells in every "
                                       "step; nothing was written.");
      this->Abandon();
      return false;
    }
  }

  std::vector<std::string> skipped;
  const std::vector<uint8_t> extra = internals.Arrays.Encode(input, &skipped);
  for (const std::string& name : skipped)
  {
    if (internals.WarnedArrays.insert(name).second)
    {
      vtkWarningMacro("Array '" << name
                                << "' is not numeric (string, bit or variant) and is not stored.");
    }
  }

  dynapack::Status pushed;
  vtkPoints* points = input->GetPoints();
  const vtkIdType count = input->GetNumberOfPoints();
  if (count == 0 || !points)
  {
    static const double none = 0;
    pushed = internals.Encoder->PushFrame(&none, time, extra);
  }
  else if (points->GetDataType() == VTK_FLOAT)
  {
    pushed = internals.Encoder->PushFrame(
      static_cast<const float*>(points->GetData()->GetVoidPointer(0)), time, extra);
  }
  else if (points->GetDataType() == VTK_DOUBLE)
  {
    pushed = internals.Encoder->PushFrame(
      static_cast<const double*>(points->GetData()->GetVoidPointer(0)), time, extra);
  }
  else
  {
    internals.Coordinates.resize(3 * size_t(count));
    for (vtkIdType i = 0; i < count; ++i)
    {
      points->GetPoint(i, &internals.Coordinates[3 * size_t(i)]);
    }
    pushed = internals.Encoder->PushFrame(internals.Coordinates.data(), time, extra);
  }
  if (!pushed.ok())
  {
    vtkErrorMacro("Cannot write time step " << step << " (time " << time << ") to "
                                            << this->FileName << ": " << pushed.message());
    this->Abandon();
    return false;
  }
  return true;
}

void vtkDynapackWriter::Abandon()
{
  // The encoder refers to the sink: release it first. A sink that was not
  // committed removes its temporary file, leaving any previous file alone.
  this->Internals->Encoder.reset();
  this->Internals->Sink.reset();
}

void vtkDynapackWriter::PrintSelf(ostream& os, vtkIndent indent)
{
  this->Superclass::PrintSelf(os, indent);
  os << indent << "FileName: " << (this->FileName ? this->FileName : "(none)") << "\n";
  os << indent << "Predictor: " << this->Predictor << "\n";
  os << indent << "QuantizationBits: " << this->QuantizationBits << "\n";
  os << indent << "MaxError: " << this->MaxError << "\n";
  os << indent << "KeyframeInterval: " << this->KeyframeInterval << "\n";
  os << indent << "ReferenceWindow: " << this->ReferenceWindow << "\n";
  os << indent << "WriteAllTimeSteps: " << this->WriteAllTimeSteps << "\n";
}
