"""The wrapped VTK modules from plain VTK Python (no ParaView).

  PYTHONPATH=<build>/<python site dir> python3 test_vtk_python.py WORK_DIR
"""
import math
import os
import sys

from vtkmodules.vtkFiltersSources import vtkSphereSource
from vtkmodules.vtkCommonDataModel import vtkPolyData
from vtkmodules.vtkCommonCore import vtkPoints

from dynapack_vtk import vtkDynapackReader, vtkDynapackWriter

work = sys.argv[1]
os.makedirs(work, exist_ok=True)
path = os.path.join(work, "sphere.dpk")

sphere = vtkSphereSource()
sphere.SetThetaResolution(24)
sphere.SetPhiResolution(16)
sphere.Update()
mesh = vtkPolyData()
mesh.DeepCopy(sphere.GetOutput())
# Stretch it so the test is not just the source's own output.
points = mesh.GetPoints()
for i in range(points.GetNumberOfPoints()):
    x, y, z = points.GetPoint(i)
    points.SetPoint(i, 2 * x, y, z + 0.1 * math.sin(5 * x))

writer = vtkDynapackWriter()
writer.SetInputData(mesh)
writer.SetFileName(path)
writer.SetMaxError(1e-4)
writer.SetPredictor(vtkDynapackWriter.REPLICA)
assert writer.Write() == 1, "write failed"

reader = vtkDynapackReader()
assert reader.CanReadFile(path) == 1
reader.SetFileName(path)
reader.Update()
out = reader.GetOutput()
assert reader.GetNumberOfTimeSteps() == 1
assert out.GetNumberOfPoints() == mesh.GetNumberOfPoints()
assert out.GetNumberOfCells() == mesh.GetNumberOfCells()
worst = max(abs(a - b) for i in range(mesh.GetNumberOfPoints())
            for a, b in zip(mesh.GetPoint(i), out.GetPoint(i)))
assert worst <= 1e-4 + 1e-6, "error %g over the bound" % worst
assert out.GetFieldData().GetArray("DynapackMaxError").GetValue(0) <= 1e-4
print("all checks passed (max error %.3g)" % worst)
