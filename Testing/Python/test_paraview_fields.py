"""pvpython test of point and cell fields through the Dynapack plugin.

Made with ParaView's own sources and filters: a Wavelet clipped into two
unstructured blocks (GroupDatasets: a multiblock, as simulation readers
give), time steps from GenerateTimeSteps and a time-varying field from a
ProgrammableFilter. SaveData writes it to .dpk (the writer surfaces the
blocks and keeps BlockId); OpenDataFile reads it back: every array with its
name, type, components and role, the lossless ones bit-exact, a tolerance
honoured value by value, array selection, and a bad ArrayTolerances string
refused with a message.

  pvpython --force-offscreen-rendering test_paraview_fields.py \
      --plugin Dynapack.so --work DIR
"""
import argparse
import os
import sys

import numpy as np

from paraview import servermanager  # noqa: E402
from paraview.simple import (  # noqa: E402
    Clip, GenerateTimeSteps, GroupDatasets, LoadPlugin, OpenDataFile, ProgrammableFilter,
    SaveData, Wavelet)
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkFiltersCore import vtkAppendFilter  # noqa: E402
from vtkmodules.vtkFiltersGeometry import vtkDataSetSurfaceFilter  # noqa: E402

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAILED: " + message, flush=True)


TIMES = [0.0, 0.25, 0.5, 0.75, 1.0, 1.25]
WAVE_SCRIPT = """
import numpy as np
from vtkmodules.vtkCommonExecutionModel import vtkStreamingDemandDrivenPipeline as sddp
t = self.GetOutputInformation(0).Get(sddp.UPDATE_TIME_STEP()) or 0.0
rt = inputs[0].PointData["RTData"]
output.PointData.append((rt * np.sin(1.0 + t)).astype(np.float32), "wave")
pts = inputs[0].Points
output.PointData.append(np.array(pts) * np.cos(t), "flow")
blocks = self.GetOutput().NewIterator()
blocks.InitTraversal()
while not blocks.IsDoneWithTraversal():
    blocks.GetCurrentDataObject().GetPointData().SetActiveVectors("flow")
    blocks.GoToNextItem()
"""


def make_source():
    """Two clipped halves of a Wavelet, grouped, with time and fields."""
    wavelet = Wavelet(WholeExtent=[0, 10, 0, 10, 0, 10])
    left = Clip(Input=wavelet)
    left.ClipType.Normal = [1, 0, 0]
    right = Clip(Input=wavelet)
    right.ClipType.Normal = [-1, 0, 0]
    right.Invert = 0
    group = GroupDatasets(Input=[left, right])
    timed = GenerateTimeSteps(Input=group, TimeStepValues=TIMES)
    wave = ProgrammableFilter(Input=timed)
    wave.Script = WAVE_SCRIPT
    wave.CopyArrays = 1
    return wave


def surface_of(source, time):
    """What the writer documents it stores: the blocks appended in order
    (points not merged), their outer surface as vtkDataSetSurfaceFilter
    takes it."""
    source.UpdatePipeline(time)
    blocks = servermanager.Fetch(source)
    append = vtkAppendFilter()
    append.MergePointsOff()
    leaves = blocks.NewIterator()
    leaves.InitTraversal()
    while not leaves.IsDoneWithTraversal():
        append.AddInputData(leaves.GetCurrentDataObject())
        leaves.GoToNextItem()
    surface = vtkDataSetSurfaceFilter()
    surface.SetInputConnection(append.GetOutputPort())
    surface.Update()
    return surface.GetOutput()


def arrays(data):
    out = {}
    for kind, attributes in (("point", data.GetPointData()), ("cell", data.GetCellData())):
        for i in range(attributes.GetNumberOfArrays()):
            array = attributes.GetArray(i)
            if array is not None:
                out[(kind, array.GetName())] = array
    return out


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--work", required=True)
    args = parser.parse_args()
    os.makedirs(args.work, exist_ok=True)
    LoadPlugin(args.plugin)
    source = make_source()

    # Lossless (the default): every array bit-exact; a relative tolerance on
    # "wave" and an absolute one on "flow".
    exact_path = os.path.join(args.work, "fields-exact.dpk")
    tolerant_path = os.path.join(args.work, "fields-tolerant.dpk")
    SaveData(exact_path, proxy=source, WriteAllTimeSteps=1)
    SaveData(tolerant_path, proxy=source, WriteAllTimeSteps=1, ArrayTolerances="wave=rel:1e-3;flow=0.01")
    check(os.path.getsize(tolerant_path) < os.path.getsize(exact_path),
          "tolerances did not make the file smaller")

    wave_range = [np.inf, -np.inf]
    for time in TIMES:
        values = vtk_to_numpy(surface_of(source, time).GetPointData().GetArray("wave"))
        wave_range = [float(np.minimum(wave_range[0], np.min(values))), float(np.maximum(wave_range[1], np.max(values)))]
    wave_bound = 1e-3 * (wave_range[1] - wave_range[0])

    for path, exact in ((exact_path, True), (tolerant_path, False)):
        reader = OpenDataFile(path)
        check(list(reader.TimestepValues) == TIMES, "%s: times %s" % (path, reader.TimestepValues))
        for time in TIMES:
            reader.UpdatePipeline(time)
            got = reader.GetClientSideObject().GetOutputDataObject(0)
            want = surface_of(source, time)
            label = "%s t=%g" % (os.path.basename(path), time)
            check(got.GetNumberOfPoints() == want.GetNumberOfPoints(),
                  "%s: %d points, not %d" % (label, got.GetNumberOfPoints(), want.GetNumberOfPoints()))
            got_arrays, want_arrays = arrays(got), arrays(want)
            for key, want_array in want_arrays.items():
                got_array = got_arrays.get(key)
                check(got_array is not None, "%s: %s array %s missing" % (label, key[0], key[1]))
                if got_array is None:
                    continue
                check(got_array.GetDataType() == want_array.GetDataType() and
                      got_array.GetNumberOfComponents() == want_array.GetNumberOfComponents(),
                      "%s: %s changed type or components" % (label, key[1]))
                a, b = vtk_to_numpy(got_array), vtk_to_numpy(want_array)
                if exact or key[1] not in ("wave", "flow"):
                    check(a.tobytes() == b.tobytes(), "%s: %s not bit-exact" % (label, key[1]))
                else:
                    bound = wave_bound if key[1] == "wave" else 0.01
                    worst = float(np.max(np.abs(a.astype(np.float64) - b)))
                    check(worst <= bound, "%s: %s off by %g > %g" % (label, key[1], worst, bound))
            check(("cell", "BlockId") in got_arrays, "%s: BlockId missing" % label)
            vectors = got.GetPointData().GetVectors()
            check(vectors is not None and vectors.GetName() == "flow", "%s: active vectors lost" % label)
            xyz = vtk_to_numpy(got.GetPoints().GetData())
            want_xyz = vtk_to_numpy(want.GetPoints().GetData())
            bound = got.GetFieldData().GetArray("DynapackMaxError").GetValue(0)
            check(float(np.max(np.abs(xyz - want_xyz))) <= bound + 1e-5, "%s: points off" % label)

        # Selection: "flow" off is not in the output; the others are.
        check("flow" in reader.PointData.keys(), "flow not listed")
        reader.PointArrayStatus = [name for name in reader.PointArrayStatus if name != "flow"]
        reader.UpdatePipeline(TIMES[2])
        got = reader.GetClientSideObject().GetOutputDataObject(0)
        check(got.GetPointData().GetArray("flow") is None, "a deselected array was read")
        check(got.GetPointData().GetArray("wave") is not None, "a selected array is missing")

    # A malformed ArrayTolerances is refused, naming the entry.
    bad_path = os.path.join(args.work, "fields-bad.dpk")
    try:
        SaveData(bad_path, proxy=source, WriteAllTimeSteps=1, ArrayTolerances="wave=lots")
    except Exception as error:  # ParaView may raise; the file must not appear
        print("SaveData raised:", error)
    check(not os.path.exists(bad_path), "a bad ArrayTolerances still wrote a file")

    if failures:
        print("%d failures" % len(failures))
        return 1
    print("fields: all checks passed")
    return 0


if __name__ == "__main__":
    sys.exit(main())
