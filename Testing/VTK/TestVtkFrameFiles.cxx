// The tools' VTK frame files (Tools/io/vtk_frames.cc): WriteVtp and
// ReadVtkFrame round trips for float and double points, polygons from .vtu,
// legacy .vtk, .ply and .stl files fanned into triangles, .pvd listing in
// time order.
#include "frame_files.h"

#include "vtkCellArray.h"
#include "vtkCellType.h"
#include "vtkNew.h"
#include "vtkPLYWriter.h"
#include "vtkPoints.h"
#include "vtkPolyData.h"
#include "vtkPolyDataWriter.h"
#include "vtkSTLWriter.h"
#include "vtkUnstructuredGrid.h"
#include "vtkXMLUnstructuredGridWriter.h"

#include <vtksys/SystemTools.hxx>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <string>
#include <vector>

#include "TestCheck.h"

namespace
{

// Two triangles and a quad on five points, as in a tiny mesh.
const std::vector<double> Xyz = { 0, 0, 0, 1, 0, 0.1, 1, 1, 0.2, 0, 1, 1.0 / 3, 2, 0.5, 0.7 };
const std::vector<uint32_t> Triangles = { 0, 1, 2, 0, 2, 3, 1, 4, 2 };

void VtpRoundTrip(const std::string& directory, bool asDouble)
{
  const std::string path = directory + (asDouble ? "/double.vtp" : "/float.vtp");
  const dynapack::Status written = dynapack::io::WriteVtp(path, Xyz.data(), 5, Triangles, asDouble);
  CHECK(written.ok(), written.message());
  auto frame = dynapack::io::ReadVtkFrame(path, /*want_triangles=*/true);
  CHECK(frame.ok(), frame.status().message());
  if (!frame.ok())
  {
    return;
  }
  CHECK(frame.value().is_double == asDouble, path);
  CHECK(frame.value().triangles == Triangles, path);
  CHECK(frame.value().xyz.size() == Xyz.size(), path);
  for (size_t i = 0; i < Xyz.size() && i < frame.value().xyz.size(); ++i)
  {
    const double expected = asDouble ? Xyz[i] : double(float(Xyz[i]));
    CHECK(frame.value().xyz[i] == expected, path << " coordinate " << i);
  }
  auto pointsOnly = dynapack::io::ReadVtkFrame(path, /*want_triangles=*/false);
  CHECK(pointsOnly.ok() && pointsOnly.value().triangles.empty(), path);
}

void PolygonsAreFanned(const std::string& directory)
{
  vtkNew<vtkPoints> points;
  for (size_t i = 0; i < Xyz.size(); i += 3)
  {
    points->InsertNextPoint(Xyz[i], Xyz[i + 1], Xyz[i + 2]);
  }
  const vtkIdType quad[4] = { 0, 1, 2, 3 };
  const vtkIdType triangle[3] = { 1, 4, 2 };
  const std::vector<uint32_t> fanned = { 0, 1, 2, 0, 2, 3, 1, 4, 2 };

  vtkNew<vtkUnstructuredGrid> grid;
  grid->SetPoints(points);
  grid->InsertNextCell(VTK_QUAD, 4, quad);
  grid->InsertNextCell(VTK_TRIANGLE, 3, triangle);
  vtkNew<vtkXMLUnstructuredGridWriter> gridWriter;
  gridWriter->SetInputData(grid);
  gridWriter->SetFileName((directory + "/grid.vtu").c_str());
  CHECK(gridWriter->Write() == 1, "grid.vtu");
  auto fromGrid = dynapack::io::ReadVtkFrame(directory + "/grid.vtu", true);
  CHECK(fromGrid.ok() && fromGrid.value().triangles == fanned,
    (fromGrid.ok() ? "wrong triangles" : fromGrid.status().message()));

  vtkNew<vtkPolyData> poly;
  poly->SetPoints(points);
  vtkNew<vtkCellArray> polys;
  polys->InsertNextCell(4, quad);
  polys->InsertNextCell(3, triangle);
  poly->SetPolys(polys);
  vtkNew<vtkPolyDataWriter> legacyWriter;
  legacyWriter->SetInputData(poly);
  legacyWriter->SetFileName((directory + "/legacy.vtk").c_str());
  CHECK(legacyWriter->Write() == 1, "legacy.vtk");
  auto fromLegacy = dynapack::io::ReadVtkFrame(directory + "/legacy.vtk", true);
  CHECK(fromLegacy.ok() && fromLegacy.value().triangles == fanned,
    (fromLegacy.ok() ? "wrong triangles" : fromLegacy.status().message()));
  CHECK(fromLegacy.ok() && fromLegacy.value().num_vertices() == 5, "legacy.vtk points");

  // PLY keeps the points as they are; STL repeats corners, which the reader
  // merges back into the five shared points.
  vtkNew<vtkPLYWriter> plyWriter;
  plyWriter->SetInputData(poly);
  plyWriter->SetFileName((directory + "/mesh.ply").c_str());
  CHECK(plyWriter->Write() == 1, "mesh.ply");
  auto fromPly = dynapack::io::ReadVtkFrame(directory + "/mesh.ply", true);
  CHECK(fromPly.ok() && fromPly.value().triangles == fanned && fromPly.value().num_vertices() == 5,
    (fromPly.ok() ? "wrong mesh" : fromPly.status().message()));

  vtkNew<vtkSTLWriter> stlWriter;
  stlWriter->SetInputData(poly);
  stlWriter->SetFileName((directory + "/mesh.stl").c_str());
  CHECK(stlWriter->Write() == 1, "mesh.stl");
  auto fromStl = dynapack::io::ReadVtkFrame(directory + "/mesh.stl", true);
  CHECK(fromStl.ok() && fromStl.value().num_vertices() == 5 &&
      fromStl.value().triangles.size() == fanned.size(),
    (fromStl.ok() ? "STL points not merged: " + std::to_string(fromStl.value().num_vertices())
                  : fromStl.status().message()));
}

void PvdListing(const std::string& directory)
{
  const std::string pvd = directory + "/series.pvd";
  std::ofstream(pvd) << "<?xml version=\"1.0\"?>\n"
                        "<VTKFile type=\"Collection\" version=\"0.1\">\n"
                        "  <Collection>\n"
                        "    <DataSet timestep=\"2.5\" part=\"0\" file=\"b.vtp\"/>\n"
                        "    <DataSet timestep=\"0.5\" part=\"0\" file=\"a.vtp\"/>\n"
                        "    <DataSet timestep=\"0.5\" part=\"1\" file=\"a1.vtp\"/>\n"
                        "    <DataSet timestep=\"4\" file=\"/abs/c.vtp\"/>\n"
                        "  </Collection>\n"
                        "</VTKFile>\n";
  auto frames = dynapack::io::ListPvdFrames(pvd);
  CHECK(frames.ok(), frames.status().message());
  if (!frames.ok())
  {
    return;
  }
  CHECK(frames.value().size() == 3, "frames listed: " << frames.value().size());
  if (frames.value().size() == 3)
  {
    CHECK(frames.value()[0].path == directory + "/a.vtp" && frames.value()[0].time == 0.5, "");
    CHECK(frames.value()[1].path == directory + "/b.vtp" && frames.value()[1].time == 2.5, "");
    CHECK(frames.value()[2].path == "/abs/c.vtp" && frames.value()[2].time == 4, "");
  }
  std::ofstream(directory + "/broken.pvd") << "<VTKFile><NoCollection/></VTKFile>";
  CHECK(!dynapack::io::ListPvdFrames(directory + "/broken.pvd").ok(), "broken pvd accepted");
}
} // namespace

int main(int argc, char* argv[])
{
  std::string directory;
  if (!dynapack_test::FreshWorkDirectory(argc, argv, &directory))
  {
    return EXIT_FAILURE;
  }

  CHECK(dynapack::io::IsVtkFrameFile("a/b.VTP") && dynapack::io::IsVtkFrameFile("x.stl") &&
      dynapack::io::IsVtkFrameFile("x.ply") && !dynapack::io::IsVtkFrameFile("x.obj") &&
      !dynapack::io::IsVtkFrameFile("vtp"),
    "IsVtkFrameFile");
  CHECK(!dynapack::io::ReadVtkFrame(directory + "/missing.vtp", true).ok(), "missing file read");
  VtpRoundTrip(directory, false);
  VtpRoundTrip(directory, true);
  PolygonsAreFanned(directory);
  PvdListing(directory);

  return dynapack_test::Verdict();
}
