// A Dynapack file in a C++ VTK pipeline (docs/VTK.md): read every time step,
// smooth-shade it into a new file with normals as point data, then check it.
//   vtk_pipeline IN.dpk OUT.dpk
#include <vtkDynapackReader.h>
#include <vtkDynapackWriter.h>
#include <vtkInformation.h>
#include <vtkNew.h>
#include <vtkPointData.h>
#include <vtkPolyData.h>
#include <vtkPolyDataNormals.h>
#include <vtkStreamingDemandDrivenPipeline.h>

#include <iostream>

int main(int argc, char* argv[])
{
  if (argc != 3)
  {
    std::cerr << "usage: vtk_pipeline IN.dpk OUT.dpk\n";
    return 1;
  }
  vtkNew<vtkDynapackReader> reader;
  reader->SetFileName(argv[1]);

  vtkNew<vtkPolyDataNormals> normals;  // any filter: time flows through
  normals->SetInputConnection(reader->GetOutputPort());
  normals->SplittingOff();  // same points in every step

  vtkNew<vtkDynapackWriter> writer;  // every time step, one pass
  writer->SetInputConnection(normals->GetOutputPort());
  writer->SetFileName(argv[2]);
  writer->SetPredictor(vtkDynapackWriter::ELP);
  writer->SetQuantizationBits(14);
  writer->SetKeyframeInterval(32);
  if (!writer->Write())
  {
    return 1;
  }

  vtkNew<vtkDynapackReader> check;
  check->SetFileName(argv[2]);
  check->UpdateInformation();
  const int steps = check->GetNumberOfTimeSteps();
  const double* times =
    check->GetOutputInformation(0)->Get(vtkStreamingDemandDrivenPipeline::TIME_STEPS());
  check->UpdateTimeStep(times[steps / 2]);
  vtkPolyData* mesh = check->GetOutput();
  std::cout << argv[2] << ": " << steps << " steps, " << mesh->GetNumberOfPoints()
            << " points, normals " << (mesh->GetPointData()->GetNormals() ? "kept" : "lost")
            << ", error bound " << check->GetMaxError() << "\n";
  return mesh->GetPointData()->GetNormals() ? 0 : 1;
}
