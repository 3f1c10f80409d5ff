// Frame files in the formats VTK reads (vtp, vtu, ply, stl, legacy vtk), .pvd
// collections and .vtp output, for builds with VTK (DYNAPACK_HAVE_VTK_IO).
#include "frame_files.h"

#include <vtkAlgorithm.h>
#include <vtkCellArray.h>
#include <vtkCellArrayIterator.h>
#include <vtkCellType.h>
#include <vtkDataSet.h>
#include <vtkDataSetReader.h>
#include <vtkDoubleArray.h>
#include <vtkFloatArray.h>
#include <vtkIdTypeArray.h>
#include <vtkNew.h>
#include <vtkPLYReader.h>
#include <vtkPointSet.h>
#include <vtkPoints.h>
#include <vtkPolyData.h>
#include <vtkSTLReader.h>
#include <vtkSmartPointer.h>
#include <vtkUnstructuredGrid.h>
#include <vtkXMLDataElement.h>
#include <vtkXMLDataParser.h>
#include <vtkXMLPolyDataReader.h>
#include <vtkXMLPolyDataWriter.h>
#include <vtkXMLUnstructuredGridReader.h>

#include <algorithm>
#include <cctype>
#include <cstdlib>
#include <sys/stat.h>

namespace dynapack::io {
namespace {

std::string LowerExtension(const std::string& path) {
  const size_t dot = path.find_last_of('.');
  const size_t slash = path.find_last_of('/');
  if (dot == std::string::npos || (slash != std::string::npos && dot < slash)) return "";
  std::string extension = path.substr(dot + 1);
  std::transform(extension.begin(), extension.end(), extension.begin(),
                 [](unsigned char c) { return char(std::tolower(c)); });
  return extension;
}

std::string DirectoryOf(const std::string& path) {
  const size_t slash = path.find_last_of('/');
  return slash == std::string::npos ? std::string() : path.substr(0, slash + 1);
}

bool FileExists(const std::string& path) {
  struct stat info;
  return stat(path.c_str(), &info) == 0 && S_ISREG(info.st_mode);
}

// Fans a polygon (ids in order) into triangles.
void AppendFan(const vtkIdType* ids, vtkIdType size, std::vector<uint32_t>* triangles) {
  for (vtkIdType i = 1; i + 1 < size; ++i) {
    triangles->push_back(uint32_t(ids[0]));
    triangles->push_back(uint32_t(ids[i]));
    triangles->push_back(uint32_t(ids[i + 1]));
  }
}

void AppendStrip(const vtkIdType* ids, vtkIdType size, std::vector<uint32_t>* triangles) {
  for (vtkIdType i = 0; i + 2 < size; ++i) {
    const bool even = i % 2 == 0;
    triangles->push_back(uint32_t(ids[even ? i : i + 1]));
    triangles->push_back(uint32_t(ids[even ? i + 1 : i]));
    triangles->push_back(uint32_t(ids[i + 2]));
  }
}

void AppendCells(vtkCellArray* cells, bool strips, std::vector<uint32_t>* triangles) {
  if (!cells) return;
  auto iter = vtk::TakeSmartPointer(cells->NewIterator());
  for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell()) {
    vtkIdType size;
    const vtkIdType* ids;
    iter->GetCurrentCell(size, ids);
    if (strips) {
      AppendStrip(ids, size, triangles);
    } else {
      AppendFan(ids, size, triangles);
    }
  }
}

// Surface cells of an unstructured grid; volume cells are refused.
Status AppendGridTriangles(vtkUnstructuredGrid* grid, const std::string& path,
                           std::vector<uint32_t>* triangles) {
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    vtkIdType size;
    const vtkIdType* ids;
    grid->GetCellPoints(c, size, ids);
    switch (grid->GetCellType(c)) {
      case VTK_TRIANGLE:
      case VTK_QUAD:
      case VTK_POLYGON:
        AppendFan(ids, size, triangles);
        break;
      case VTK_PIXEL: {  // corners in raster order, not around the square
        const vtkIdType around[4] = {ids[0], ids[1], ids[3], ids[2]};
        AppendFan(around, 4, triangles);
        break;
      }
      case VTK_TRIANGLE_STRIP:
        AppendStrip(ids, size, triangles);
        break;
      case VTK_VERTEX:
      case VTK_POLY_VERTEX:
      case VTK_LINE:
      case VTK_POLY_LINE:
      case VTK_EMPTY_CELL:
        break;  // no surface to code
      default:
        return Status(StatusCode::kUnsupported,
                      path + ": cell " + std::to_string(c) + " is a volume cell (type " +
                          std::to_string(grid->GetCellType(c)) +
                          "); only surface meshes can be coded");
    }
  }
  return Status::Ok();
}

// Runs `reader` on `path`; VTK readers report errors through the output
// window, so success is judged by the error code and the output.
template <typename Reader>
vtkSmartPointer<vtkDataObject> RunReader(Reader* reader, const std::string& path) {
  reader->SetFileName(path.c_str());
  reader->Update();
  if (reader->GetErrorCode() != 0) return nullptr;
  return reader->GetOutputDataObject(0);
}

}  // namespace

bool IsVtkFrameFile(const std::string& path) {
  const std::string extension = LowerExtension(path);
  return extension == "vtp" || extension == "vtu" || extension == "ply" || extension == "stl" ||
         extension == "vtk";
}

Result<MeshFrame> ReadVtkFrame(const std::string& path, bool want_triangles) {
  if (!FileExists(path)) {
    return Status(StatusCode::kIoError, path + ": no such file");
  }
  const std::string extension = LowerExtension(path);
  vtkSmartPointer<vtkDataObject> data;
  if (extension == "vtp") {
    vtkNew<vtkXMLPolyDataReader> reader;
    data = RunReader(reader.Get(), path);
  } else if (extension == "vtu") {
    vtkNew<vtkXMLUnstructuredGridReader> reader;
    data = RunReader(reader.Get(), path);
  } else if (extension == "ply") {
    vtkNew<vtkPLYReader> reader;
    data = RunReader(reader.Get(), path);
  } else if (extension == "stl") {
    // STL repeats each corner; the reader merges coincident points (its
    // default) to give back a shared-vertex mesh.
    vtkNew<vtkSTLReader> reader;
    data = RunReader(reader.Get(), path);
  } else if (extension == "vtk") {
    vtkNew<vtkDataSetReader> reader;
    data = RunReader(reader.Get(), path);
  } else {
    return Status(StatusCode::kInvalidArgument, path + ": not a VTK mesh file");
  }
  vtkPointSet* points_set = vtkPointSet::SafeDownCast(data);
  if (!points_set || !points_set->GetPoints() || points_set->GetNumberOfPoints() == 0) {
    return Status(StatusCode::kCorruptData, path + ": VTK could not read a mesh with points");
  }

  MeshFrame frame;
  vtkPoints* points = points_set->GetPoints();
  frame.is_double = points->GetDataType() == VTK_DOUBLE;
  const vtkIdType count = points->GetNumberOfPoints();
  frame.xyz.resize(3 * size_t(count));
  for (vtkIdType i = 0; i < count; ++i) points->GetPoint(i, &frame.xyz[3 * size_t(i)]);

  if (want_triangles) {
    if (auto* poly = vtkPolyData::SafeDownCast(data)) {
      AppendCells(poly->GetPolys(), /*strips=*/false, &frame.triangles);
      AppendCells(poly->GetStrips(), /*strips=*/true, &frame.triangles);
    } else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) {
      Status status = AppendGridTriangles(grid, path, &frame.triangles);
      if (!status.ok()) return status;
    } else {
      return Status(StatusCode::kUnsupported,
                    path + ": a " + data->GetClassName() + " is not a surface mesh");
    }
    if (frame.triangles.empty()) {
      return Status(StatusCode::kInvalidArgument, path + ": no triangles or polygons");
    }
  }
  return frame;
}

Result<std::vector<FrameSource>> ListPvdFrames(const std::string& pvd_path) {
  if (!FileExists(pvd_path)) {
    return Status(StatusCode::kIoError, pvd_path + ": no such file");
  }
  vtkNew<vtkXMLDataParser> parser;
  parser->SetFileName(pvd_path.c_str());
  if (!parser->Parse()) {
    return Status(StatusCode::kCorruptData, pvd_path + ": not a valid XML file");
  }
  vtkXMLDataElement* root = parser->GetRootElement();
  vtkXMLDataElement* collection = root ? root->FindNestedElementWithName("Collection") : nullptr;
  if (!root || std::string(root->GetName()) != "VTKFile" || !collection) {
    return Status(StatusCode::kCorruptData, pvd_path + ": no VTKFile Collection element");
  }
  const std::string directory = DirectoryOf(pvd_path);
  std::vector<FrameSource> frames;
  for (int i = 0; i < collection->GetNumberOfNestedElements(); ++i) {
    vtkXMLDataElement* dataset = collection->GetNestedElement(i);
    if (std::string(dataset->GetName()) != "DataSet") continue;
    // One frame per time: later parts of a partitioned step are not frames.
    const char* part = dataset->GetAttribute("part");
    if (part && std::atoi(part) != 0) continue;
    const char* file = dataset->GetAttribute("file");
    if (!file) {
      return Status(StatusCode::kCorruptData,
                    pvd_path + ": DataSet " + std::to_string(i) + " has no file attribute");
    }
    FrameSource frame;
    frame.path = file[0] == '/' ? std::string(file) : directory + file;
    double time = double(frames.size());
    dataset->GetScalarAttribute("timestep", time);
    frame.time = time;
    frames.push_back(frame);
  }
  if (frames.empty()) {
    return Status(StatusCode::kInvalidArgument, pvd_path + ": the collection lists no data set");
  }
  std::stable_sort(frames.begin(), frames.end(),
                   [](const FrameSource& a, const FrameSource& b) { return a.time < b.time; });
  return frames;
}

Status WriteVtp(const std::string& path, const double* xyz, uint32_t num_vertices,
                const std::vector<uint32_t>& triangles, bool as_double) {
  vtkNew<vtkPoints> points;
  if (as_double) {
    vtkNew<vtkDoubleArray> values;
    values->SetNumberOfComponents(3);
    values->SetNumberOfTuples(num_vertices);
    std::copy(xyz, xyz + 3 * size_t(num_vertices), values->GetPointer(0));
    points->SetData(values);
  } else {
    vtkNew<vtkFloatArray> values;
    values->SetNumberOfComponents(3);
    values->SetNumberOfTuples(num_vertices);
    std::copy(xyz, xyz + 3 * size_t(num_vertices), values->GetPointer(0));
    points->SetData(values);
  }
  vtkNew<vtkIdTypeArray> offsets, ids;
  const size_t triangle_count = triangles.size() / 3;
  offsets->SetNumberOfValues(vtkIdType(triangle_count + 1));
  for (size_t t = 0; t <= triangle_count; ++t) offsets->SetValue(vtkIdType(t), vtkIdType(3 * t));
  ids->SetNumberOfValues(vtkIdType(triangles.size()));
  std::copy(triangles.begin(), triangles.end(), ids->GetPointer(0));
  vtkNew<vtkCellArray> polys;
  polys->SetData(offsets, ids);

  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  mesh->SetPolys(polys);
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(mesh);
  writer->SetDataModeToAppended();
  writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) {
    return Status(StatusCode::kIoError, path + ": VTK could not write the file");
  }
  return Status::Ok();
}

}  // namespace dynapack::io
