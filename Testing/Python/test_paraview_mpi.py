"""pvbatch under MPI (2 processes): the reader and the parallel writer.

  mpiexec -n 2 pvbatch --sym test_paraview_mpi.py --plugin Dynapack.so --input chicken.dpk

The reader gives the whole animation (a file of one piece) to process 0 and
nothing to the others; SaveData on every process codes each process's part
as a piece (here only process 0's has points), and process 0 writes the one
file. Process 0 then compares the copy with the input at every time. A
sphere split over the processes is saved too: the file holds every piece.
"""
import argparse
import os
import sys

import numpy as np
from paraview.simple import Delete, LoadPlugin, OpenDataFile, SaveData, Sphere
from vtkmodules.util.numpy_support import vtk_to_numpy
from vtkmodules.vtkCommonCore import vtkIntArray
from vtkmodules.vtkParallelCore import vtkCommunicator, vtkMultiProcessController


def local_output(proxy, time):
    proxy.UpdatePipeline(time)
    return proxy.GetClientSideObject().GetOutputDataObject(0)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--input", required=True)
    parser.add_argument("--output", default="chicken-mpi.dpk")
    args = parser.parse_args()

    controller = vtkMultiProcessController.GetGlobalController()
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    LoadPlugin(args.plugin, remote=False, ns=globals())
    failures = []
    if ranks < 2:
        failures.append("not run under MPI with 2 or more processes")

    reader = OpenDataFile(args.input)
    times = list(reader.TimestepValues)
    first = local_output(reader, times[0])
    if (first.GetNumberOfPoints() > 0) != (rank == 0):
        failures.append("process %d got %d points" % (rank, first.GetNumberOfPoints()))

    if rank == 0 and os.path.exists(args.output):
        os.remove(args.output)
    controller.Barrier()
    SaveData(args.output, proxy=reader, MaxError=0.01)
    controller.Barrier()  # process 0 has committed the file

    if rank == 0:
        copy = OpenDataFile(args.output)
        if list(copy.TimestepValues) != times:
            failures.append("the copy's times differ")
        worst = 0.0
        for time in times:
            want = vtk_to_numpy(local_output(reader, time).GetPoints().GetData())
            got_data = local_output(copy, time)
            got = vtk_to_numpy(got_data.GetPoints().GetData())
            if got.shape != want.shape:
                failures.append("%r: %s points, not %s" % (time, got.shape, want.shape))
                break
            worst = max(worst, float(np.abs(got.astype(float) - want).max()))
        if worst > 0.01 + 1e-5:
            failures.append("the copy is off by %g (bound 0.01)" % worst)
        cells = vtk_to_numpy(got_data.GetPolys().GetConnectivityArray())
        want_cells = vtk_to_numpy(first.GetPolys().GetConnectivityArray())
        if not np.array_equal(cells, want_cells):
            failures.append("the copy's cells differ")
        print("MPI copy of %d steps on %d processes: max error %.6g" % (len(times), ranks, worst))
        Delete(copy)

    # A source that is really distributed: one piece per process.
    sphere = Sphere(ThetaResolution=48, PhiResolution=24)
    local_points = local_output(sphere, 0).GetNumberOfPoints()
    if local_points == 0:
        failures.append("process %d got no piece of the sphere" % rank)
    send, total = vtkIntArray(), vtkIntArray()
    send.InsertNextValue(local_points)
    controller.AllReduce(send, total, vtkCommunicator.SUM_OP)
    SaveData("sphere-mpi.dpk", proxy=sphere, MaxError=1e-4)
    controller.Barrier()
    if rank == 0:
        # Read whole (piece 0 of 1): under pvbatch the proxy would give this
        # process its share of the file's pieces only.
        saved = OpenDataFile("sphere-mpi.dpk")
        saved.UpdatePipelineInformation()
        whole = saved.GetClientSideObject()
        whole.UpdateTimeStep(0, 0, 1)
        points = whole.GetOutputDataObject(0).GetNumberOfPoints()
        if points != total.GetValue(0):
            failures.append("sphere file has %d points, the pieces %d" % (points, total.GetValue(0)))
        print("MPI sphere: %d points from %d pieces" % (points, ranks))

    for failure in failures:
        print("FAILED (process %d): %s" % (rank, failure))
    if failures:
        sys.exit(1)  # mpiexec then fails; on success pvbatch must finalize MPI itself


if __name__ == "__main__":
    main()
