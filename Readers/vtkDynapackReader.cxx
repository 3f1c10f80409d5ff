#include "vtkDynapackReader.h"

#include "vtkCellArray.h"
#include "vtkDoubleArray.h"
#include "vtkDynapackLayout.h"
#include "vtkFieldData.h"
#include "vtkFloatArray.h"
#include "vtkIdTypeArray.h"
#include "vtkInformation.h"
#include "vtkInformationVector.h"
#include "vtkNew.h"
#include "vtkObjectFactory.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkSmartPointer.h"
#include "vtkStreamingDemandDrivenPipeline.h"

#include <vtksys/SystemTools.hxx>

#include <dynapack/dynapack.h>

#include <algorithm>
#include <iterator>
#include <map>
#include <memory>
#include <string>
#include <vector>

vtkStandardNewMacro(vtkDynapackReader);

struct vtkDynapackReader::vtkInternals
{
  std::unique_ptr<dynapack::Decoder> Decoder;
  std::string OpenFileName;
  std::string OpenFileStamp;  // see FileStamp

  // Built once per open and shared by every step's output.
  vtkNew<vtkCellArray> Verts, Lines, Polys, Strips;
  vtkDynapackLayout::ArrayDecoder Arrays;
  vtkNew<vtkDoubleArray> StepArray, MaxErrorArray;

  // Decoded frames by index (see Points) and the last frame the decoder
  // produced, from which it continues without a keyframe.
  std::map<uint32_t, vtkSmartPointer<vtkPoints>> Frames;
  long LastDecoded = -1;

  void Close()
  {
    this->Decoder.reset();
    this->OpenFileName.clear();
    this->Frames.clear();
    this->LastDecoded = -1;
  }

  // The points of `frame`: cached, or decoded from the nearest place the
  // decoder can start from (the frame after the last one decoded, or the
  // keyframe before `frame`). Every frame decoded on the way is cached, so
  // stepping back through them later costs nothing.
  dynapack::Status Points(uint32_t frame, size_t cacheBytes, vtkSmartPointer<vtkPoints>* points)
  {
    const dynapack::FileInfo& info = this->Decoder->info();
    const size_t frameBytes = size_t(info.num_vertices) * 3 *
      (info.point_type == dynapack::PointType::kFloat64 ? sizeof(double) : sizeof(float));
    const size_t maxFrames = std::max<size_t>(1, cacheBytes / std::max<size_t>(frameBytes, 1));
    this->Evict(frame, maxFrames);  // the cache size may have been lowered
    auto cached = this->Frames.find(frame);
    if (cached != this->Frames.end())
    {
      *points = cached->second;
      return dynapack::Status::Ok();
    }
    const uint32_t interval = info.keyframe_interval;
    uint32_t from = interval ? frame - frame % interval : 0;
    if (this->LastDecoded >= long(from) && this->LastDecoded < long(frame))
    {
      from = uint32_t(this->LastDecoded + 1);
    }
    for (uint32_t f = from; f <= frame; ++f)
    {
      vtkNew<vtkPoints> decoded;
      const dynapack::Status status = this->Decode(f, decoded);
      if (!status.ok())
      {
        this->LastDecoded = -1;
        return status;
      }
      this->LastDecoded = f;
      // A frame decoded again only to reach `frame` keeps its first object.
      this->Frames.emplace(f, decoded.Get());
      this->Evict(frame, maxFrames);
    }
    *points = this->Frames[frame];
    return dynapack::Status::Ok();
  }

  dynapack::Status Decode(uint32_t frame, vtkPoints* points)
  {
    const dynapack::FileInfo& info = this->Decoder->info();
    if (info.point_type == dynapack::PointType::kFloat64)
    {
      vtkNew<vtkDoubleArray> xyz;
      xyz->SetNumberOfComponents(3);
      xyz->SetNumberOfTuples(info.num_vertices);
      points->SetData(xyz);
      return this->Decoder->DecodeFrame(frame, xyz->GetPointer(0));
    }
    vtkNew<vtkFloatArray> xyz;
    xyz->SetNumberOfComponents(3);
    xyz->SetNumberOfTuples(info.num_vertices);
    points->SetData(xyz);
    return this->Decoder->DecodeFrame(frame, xyz->GetPointer(0));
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
  this->Internals->StepArray->SetName(vtkDynapackLayout::QuantizationStepArrayName());
  this->Internals->MaxErrorArray->SetName(vtkDynapackLayout::MaxErrorArrayName());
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
  return dynapack::Decoder::OpenFile(fileName).ok() ? 1 : 0;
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

  auto opened = dynapack::Decoder::OpenFile(this->FileName);
  if (!opened.ok())
  {
    vtkErrorMacro("Cannot read " << this->FileName << ": " << opened.status().message());
    return false;
  }
  std::unique_ptr<dynapack::Decoder> decoder = opened.take();
  const dynapack::FileInfo& info = decoder->info();
  if (info.num_frames == 0)
  {
    vtkErrorMacro(<< this->FileName << " holds no complete frame.");
    return false;
  }

  // Cells: the original ones when the writer stored them, else the triangles.
  std::string error;
  const std::vector<uint8_t>* cellChunk = decoder->Chunk(vtkDynapackLayout::CellChunkTag);
  if (cellChunk)
  {
    if (!vtkDynapackLayout::RestoreCells(*cellChunk, decoder->triangles(), info.num_vertices,
          internals.Verts, internals.Lines, internals.Polys, internals.Strips, &error))
    {
      vtkErrorMacro("Cannot read " << this->FileName << ": " << error);
      return false;
    }
  }
  else
  {
    const std::vector<uint32_t>& triangles = decoder->triangles();
    vtkNew<vtkIdTypeArray> offsets, ids;
    offsets->SetNumberOfValues(vtkIdType(triangles.size() / 3 + 1));
    ids->SetNumberOfValues(vtkIdType(triangles.size()));
    for (size_t i = 0; i <= triangles.size() / 3; ++i)
    {
      offsets->SetValue(vtkIdType(i), vtkIdType(3 * i));
    }
    std::copy(triangles.begin(), triangles.end(), ids->GetPointer(0));
    internals.Polys->SetData(offsets, ids);
    internals.Verts->Initialize();
    internals.Lines->Initialize();
    internals.Strips->Initialize();
  }

  auto firstArrays = decoder->FrameExtra(0);
  if (!firstArrays.ok() || !internals.Arrays.SetFirstFrame(firstArrays.value(), &error))
  {
    vtkErrorMacro("Cannot read the arrays of "
      << this->FileName << ": " << (firstArrays.ok() ? error : firstArrays.status().message()));
    return false;
  }
  internals.StepArray->SetNumberOfValues(1);
  internals.StepArray->SetValue(0, info.step);
  internals.MaxErrorArray->SetNumberOfValues(1);
  internals.MaxErrorArray->SetValue(0, info.max_error);
  internals.StepArray->Modified();
  internals.MaxErrorArray->Modified();

  internals.Decoder = std::move(decoder);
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
  vtkSmartPointer<vtkPoints> points;
  const dynapack::Status status = internals.Points(
    frame, size_t(this->DecodedFrameCacheSize) << 20, &points);
  if (!status.ok())
  {
    vtkErrorMacro(
      "Cannot decode frame " << frame << " of " << this->FileName << ": " << status.message());
    return 0;
  }

  output->SetPoints(points);
  output->SetVerts(internals.Verts);
  output->SetLines(internals.Lines);
  output->SetPolys(internals.Polys);
  output->SetStrips(internals.Strips);

  if (frame == 0)
  {
    internals.Arrays.AddFirstFrame(output);
  }
  else
  {
    auto extra = internals.Decoder->FrameExtra(frame);
    std::string error;
    if (!extra.ok() || !internals.Arrays.Decode(extra.value(), output, &error))
    {
      vtkErrorMacro("Cannot read the arrays of frame "
        << frame << ": " << (extra.ok() ? error : extra.status().message()));
      return 0;
    }
  }
  output->GetFieldData()->AddArray(internals.StepArray);
  output->GetFieldData()->AddArray(internals.MaxErrorArray);

  output->GetInformation()->Set(
    vtkDataObject::DATA_TIME_STEP(), internals.Decoder->times()[frame]);
  return 1;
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
