// Frame files in the formats VTK reads (vtp, vtu, ply, stl, legacy vtk), .pvd
// collections and .vtp output, for builds with VTK (DYNAPACK_HAVE_VTK_IO).
#include "frame_files.h"

#include <vtkAlgorithm.h>
#include <vtkCell.h>
#include <vtkBitArray.h>
#include <vtkCellData.h>
#include <vtkDataSetSurfaceFilter.h>
#include <vtkFieldData.h>
#include <vtkPointData.h>
#include <vtkStringArray.h>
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
#include <cstring>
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

// The codec's type of a VTK data type (bit arrays as a byte a value).
bool ValueTypeOf(int vtk_type, ValueType* type) {
  switch (vtk_type) {
    case VTK_BIT: case VTK_UNSIGNED_CHAR: *type = ValueType::kUInt8; return true;
    case VTK_CHAR: case VTK_SIGNED_CHAR: *type = ValueType::kInt8; return true;
    case VTK_SHORT: *type = ValueType::kInt16; return true;
    case VTK_UNSIGNED_SHORT: *type = ValueType::kUInt16; return true;
    case VTK_INT: *type = ValueType::kInt32; return true;
    case VTK_UNSIGNED_INT: *type = ValueType::kUInt32; return true;
    case VTK_LONG: case VTK_LONG_LONG: case VTK_ID_TYPE: *type = ValueType::kInt64; return true;
    case VTK_UNSIGNED_LONG: case VTK_UNSIGNED_LONG_LONG: *type = ValueType::kUInt64; return true;
    case VTK_FLOAT: *type = ValueType::kFloat32; return true;
    case VTK_DOUBLE: *type = ValueType::kFloat64; return true;
    default: return false;
  }
}

// Every array of `data` that can be stored; `order` (cell data, may be
// null) lists the tuples in the order the cells are kept.
void AppendArrays(vtkFieldData* data, Association association, const std::vector<vtkIdType>* order,
                  std::vector<LooseArray>* out) {
  auto* attributes = vtkDataSetAttributes::SafeDownCast(data);
  for (int i = 0; data && i < data->GetNumberOfArrays(); ++i) {
    vtkAbstractArray* array = data->GetAbstractArray(i);
    LooseArray a;
    a.name = array->GetName() ? array->GetName() : "";
    if (association == Association::kField &&
        (a.name == "DynapackQuantizationStep" || a.name == "DynapackMaxError"))
      continue;  // the reader's report, not data
    a.association = association;
    a.components = uint32_t(std::max(1, array->GetNumberOfComponents()));
    a.role = attributes ? attributes->IsArrayAnAttribute(i) : -1;
    a.app_type = uint32_t(array->GetDataType());
    const vtkIdType tuples = array->GetNumberOfTuples();
    a.tuples = uint64_t(tuples);
    auto tuple = [&](vtkIdType t) { return order ? (*order)[size_t(t)] : t; };
    if (auto* strings = vtkStringArray::SafeDownCast(array)) {
      a.type = ValueType::kString;
      for (vtkIdType t = 0; t < tuples; ++t)
        for (uint32_t k = 0; k < a.components; ++k)
          a.strings.push_back(strings->GetValue(tuple(t) * a.components + k));
      out->push_back(std::move(a));
      continue;
    }
    auto* numbers = vtkDataArray::SafeDownCast(array);
    if (!numbers || !ValueTypeOf(numbers->GetDataType(), &a.type)) continue;
    const size_t size = ValueTypeSize(a.type);
    a.values.resize(size_t(tuples) * a.components * size);
    auto* bits = vtkBitArray::SafeDownCast(numbers);
    for (vtkIdType t = 0; t < tuples; ++t)
      for (uint32_t k = 0; k < a.components; ++k) {
        const vtkIdType from = tuple(t) * a.components + k;
        uint8_t* to = a.values.data() + (size_t(t) * a.components + k) * size;
        if (bits) *to = uint8_t(bits->GetValue(from));
        else std::memcpy(to, static_cast<const uint8_t*>(numbers->GetVoidPointer(0)) + size_t(from) * size, size);
      }
    out->push_back(std::move(a));
  }
}

void AppendCellArray(vtkCellArray* cells, CellArray* out) {
  if (!cells || cells->GetNumberOfCells() == 0) return;
  auto iter = vtk::TakeSmartPointer(cells->NewIterator());
  for (iter->GoToFirstCell(); !iter->IsDoneWithTraversal(); iter->GoToNextCell()) {
    vtkIdType size;
    const vtkIdType* ids;
    iter->GetCurrentCell(size, ids);
    if (out->offsets.empty()) out->offsets.push_back(0);
    for (vtkIdType i = 0; i < size; ++i) out->connectivity.push_back(uint32_t(ids[i]));
    out->offsets.push_back(out->connectivity.size());
  }
}

// The cells of a surface grid in polydata's kinds, and the grid cell of
// each in that order (cell data follows it).
Status GridCells(vtkUnstructuredGrid* grid, const std::string& path, Cells* cells,
                 std::vector<vtkIdType>* order) {
  std::vector<vtkIdType> kinds[4];  // verts, lines, polys, strips
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c) {
    switch (grid->GetCellType(c)) {
      case VTK_VERTEX: case VTK_POLY_VERTEX: kinds[0].push_back(c); break;
      case VTK_LINE: case VTK_POLY_LINE: kinds[1].push_back(c); break;
      case VTK_TRIANGLE: case VTK_QUAD: case VTK_POLYGON: case VTK_PIXEL: kinds[2].push_back(c); break;
      case VTK_TRIANGLE_STRIP: kinds[3].push_back(c); break;
      case VTK_EMPTY_CELL: break;
      default:
        return Status(StatusCode::kUnsupported, path + ": cell " + std::to_string(c) + " is of type " +
                                                    std::to_string(grid->GetCellType(c)));
    }
  }
  CellArray* out[4] = {&cells->verts, &cells->lines, &cells->polys, &cells->strips};
  for (int k = 0; k < 4; ++k)
    for (vtkIdType c : kinds[k]) {
      vtkIdType size;
      const vtkIdType* ids;
      grid->GetCellPoints(c, size, ids);
      if (out[k]->offsets.empty()) out[k]->offsets.push_back(0);
      if (grid->GetCellType(c) == VTK_PIXEL) {  // raster order to around the square
        for (vtkIdType i : {ids[0], ids[1], ids[3], ids[2]}) out[k]->connectivity.push_back(uint32_t(i));
      } else {
        for (vtkIdType i = 0; i < size; ++i) out[k]->connectivity.push_back(uint32_t(ids[i]));
      }
      out[k]->offsets.push_back(out[k]->connectivity.size());
      order->push_back(c);
    }
  return Status::Ok();
}

bool HasVolumeCells(vtkUnstructuredGrid* grid) {
  for (vtkIdType c = 0; c < grid->GetNumberOfCells(); ++c)
    if (grid->GetCell(c)->GetCellDimension() == 3) return true;
  return false;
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
  // A volume mesh: its outer surface, as the VTK writer takes it.
  if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data); grid && HasVolumeCells(grid)) {
    vtkNew<vtkDataSetSurfaceFilter> surface;
    surface->SetInputData(grid);
    surface->Update();
    data = surface->GetOutput();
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

  std::vector<vtkIdType> cell_order;
  bool reordered = false;
  if (want_triangles) {
    frame.cells.emplace();
    if (auto* poly = vtkPolyData::SafeDownCast(data)) {
      AppendCells(poly->GetPolys(), /*strips=*/false, &frame.triangles);
      AppendCells(poly->GetStrips(), /*strips=*/true, &frame.triangles);
      AppendCellArray(poly->GetVerts(), &frame.cells->verts);
      AppendCellArray(poly->GetLines(), &frame.cells->lines);
      AppendCellArray(poly->GetPolys(), &frame.cells->polys);
      AppendCellArray(poly->GetStrips(), &frame.cells->strips);
    } else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) {
      Status status = AppendGridTriangles(grid, path, &frame.triangles);
      if (!status.ok()) return status;
      if (!(status = GridCells(grid, path, &*frame.cells, &cell_order)).ok()) return status;
      reordered = true;
    } else {
      return Status(StatusCode::kUnsupported,
                    path + ": a " + data->GetClassName() + " is not a surface mesh");
    }
    if (frame.triangles.empty()) {
      return Status(StatusCode::kInvalidArgument, path + ": no triangles or polygons");
    }
  } else if (auto* grid = vtkUnstructuredGrid::SafeDownCast(data)) {
    Cells unused;
    Status status = GridCells(grid, path, &unused, &cell_order);
    if (!status.ok()) return status;
    reordered = true;
  }
  auto* set = vtkDataSet::SafeDownCast(data);
  AppendArrays(set->GetPointData(), Association::kPoint, nullptr, &frame.arrays);
  AppendArrays(set->GetCellData(), Association::kCell, reordered ? &cell_order : nullptr, &frame.arrays);
  AppendArrays(data->GetFieldData(), Association::kField, nullptr, &frame.arrays);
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

namespace {

void SetCellArray(const CellArray& cells, vtkCellArray* out) {
  if (cells.num_cells() == 0) return;
  vtkNew<vtkIdTypeArray> offsets, ids;
  offsets->SetNumberOfValues(vtkIdType(cells.offsets.size()));
  std::copy(cells.offsets.begin(), cells.offsets.end(), offsets->GetPointer(0));
  ids->SetNumberOfValues(vtkIdType(cells.connectivity.size()));
  std::copy(cells.connectivity.begin(), cells.connectivity.end(), ids->GetPointer(0));
  out->SetData(offsets, ids);
}

vtkSmartPointer<vtkAbstractArray> VtkArrayOf(const LooseArray& a) {
  vtkSmartPointer<vtkAbstractArray> array;
  if (a.type == ValueType::kString) {
    auto strings = vtkSmartPointer<vtkStringArray>::New();
    strings->SetNumberOfComponents(int(a.components));
    strings->SetNumberOfValues(vtkIdType(a.strings.size()));
    for (size_t i = 0; i < a.strings.size(); ++i) strings->SetValue(vtkIdType(i), a.strings[i]);
    array = strings;
  } else {
    ValueType same;
    vtkSmartPointer<vtkDataArray> numbers =
        vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(int(a.app_type)));
    if (!numbers || !ValueTypeOf(int(a.app_type), &same) || same != a.type) {
      static const int usual[] = {VTK_SIGNED_CHAR, VTK_UNSIGNED_CHAR, VTK_SHORT, VTK_UNSIGNED_SHORT, VTK_INT,
                                  VTK_UNSIGNED_INT, VTK_LONG_LONG, VTK_UNSIGNED_LONG_LONG, VTK_FLOAT, VTK_DOUBLE};
      numbers = vtk::TakeSmartPointer(vtkDataArray::CreateDataArray(usual[size_t(a.type)]));
    }
    numbers->SetNumberOfComponents(int(a.components));
    numbers->SetNumberOfTuples(vtkIdType(a.tuples));
    if (auto* bits = vtkBitArray::SafeDownCast(numbers)) {
      for (vtkIdType i = 0; i < bits->GetNumberOfValues(); ++i) bits->SetValue(i, a.values[size_t(i)]);
    } else {
      std::memcpy(numbers->GetVoidPointer(0), a.values.data(), a.values.size());
    }
    array = numbers;
  }
  array->SetName(a.name.c_str());
  return array;
}

}  // namespace

Status WriteVtp(const std::string& path, const double* xyz, uint32_t num_vertices, const Cells& cells,
                const std::vector<LooseArray>& arrays, bool as_double, VtpCompressor compressor) {
  vtkNew<vtkPoints> points;
  points->SetDataType(as_double ? VTK_DOUBLE : VTK_FLOAT);
  points->SetNumberOfPoints(num_vertices);
  for (uint32_t i = 0; i < num_vertices; ++i) points->SetPoint(i, xyz + 3 * size_t(i));
  vtkNew<vtkPolyData> mesh;
  mesh->SetPoints(points);
  vtkNew<vtkCellArray> verts, lines, polys, strips;
  SetCellArray(cells.verts, verts);
  SetCellArray(cells.lines, lines);
  SetCellArray(cells.polys, polys);
  SetCellArray(cells.strips, strips);
  mesh->SetVerts(verts);
  mesh->SetLines(lines);
  mesh->SetPolys(polys);
  mesh->SetStrips(strips);
  for (const LooseArray& a : arrays) {
    vtkSmartPointer<vtkAbstractArray> array = VtkArrayOf(a);
    if (a.association == Association::kField) {
      mesh->GetFieldData()->AddArray(array);
      continue;
    }
    vtkDataSetAttributes* data = a.association == Association::kPoint
                                     ? static_cast<vtkDataSetAttributes*>(mesh->GetPointData())
                                     : static_cast<vtkDataSetAttributes*>(mesh->GetCellData());
    if (a.role >= 0 && a.role < vtkDataSetAttributes::NUM_ATTRIBUTES && vtkDataArray::SafeDownCast(array))
      data->SetAttribute(array, a.role);
    else
      data->AddArray(array);
  }
  vtkNew<vtkXMLPolyDataWriter> writer;
  writer->SetFileName(path.c_str());
  writer->SetInputData(mesh);
  writer->SetDataModeToAppended();
  if (compressor == VtpCompressor::kLzma) writer->SetCompressorTypeToLZMA();
  else writer->SetCompressorTypeToZLib();
  if (writer->Write() != 1) {
    return Status(StatusCode::kIoError, path + ": VTK could not write the file");
  }
  return Status::Ok();
}

Status WriteVtp(const std::string& path, const double* xyz, uint32_t num_vertices,
                const std::vector<uint32_t>& triangles, bool as_double) {
  Cells cells;
  cells.polys.connectivity = triangles;
  for (size_t t = 0; t <= triangles.size() / 3 && !triangles.empty(); ++t) cells.polys.offsets.push_back(3 * t);
  return WriteVtp(path, xyz, num_vertices, cells, {}, as_double);
}

}  // namespace dynapack::io
