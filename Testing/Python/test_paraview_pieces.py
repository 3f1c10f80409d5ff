"""Pieces under MPI: the reader's share of a pieced file on each process, a
pvserver of 2 processes feeding a client, and the writer coding each
process's part as one piece of one file.

  pvpython test_paraview_pieces.py make --plugin P --input chicken.dpk --work W
      (serial) W/pieces4.dpk: the chicken with a point and a cell array, in 4
      pieces; W/reference-K.vtp: its serial read at step K.
  mpiexec -n 2 pvbatch --sym test_paraview_pieces.py read --plugin P --work W
      every process holds part of W/pieces4.dpk; together they hold each cell
      once, and every point and cell equals the serial read at every step.
  pvpython test_paraview_pieces.py client --plugin P --work W --mpiexec M --pvserver S
      the same file through `M -n 2 S`: both server processes hold data
      (ProcessIdScalars), and steps fetched to the client equal the serial read.
  mpiexec -n 2 pvbatch --sym test_paraview_pieces.py write --plugin P --work W
      a sphere growing in time, redistributed over the processes
      (RedistributeDataSet), saved in parallel: the file has one piece a
      process, and its serial read matches the input within the bound.
"""
import argparse
import os
import socket
import subprocess
import sys
import time

import numpy as np
from vtkmodules.util.numpy_support import numpy_to_vtk, vtk_to_numpy

REFERENCE_STEPS = (0, 7, 21)  # the steps kept as serial reads (clamped to the file's)


def cell_lists(polydata):
    """Every cell's point ids, numbered verts, lines, polys, strips."""
    cells = []
    for array in (polydata.GetVerts(), polydata.GetLines(), polydata.GetPolys(),
                  polydata.GetStrips()):
        if array is None or array.GetNumberOfCells() == 0:
            continue
        offsets = vtk_to_numpy(array.GetOffsetsArray())
        ids = vtk_to_numpy(array.GetConnectivityArray())
        cells.extend(tuple(ids[offsets[i]:offsets[i + 1]]) for i in range(len(offsets) - 1))
    return cells


def array_of(data, name):
    array = data.GetArray(name)
    return None if array is None else vtk_to_numpy(array)


def compare_share(share, reference, what):
    """Failures of a share of the file (with DynapackPointIds/CellIds) against
    the serial read: points, arrays and cells per global number."""
    failures = []
    pids = array_of(share.GetPointData(), "DynapackPointIds")
    cids = array_of(share.GetCellData(), "DynapackCellIds")
    if share.GetNumberOfPoints() > 0 and (pids is None or cids is None):
        return ["%s: no DynapackPointIds/DynapackCellIds" % what]
    if share.GetNumberOfPoints() == 0:
        return failures
    want_points = vtk_to_numpy(reference.GetPoints().GetData())
    got_points = vtk_to_numpy(share.GetPoints().GetData())
    if not np.array_equal(got_points, want_points[pids]):
        failures.append("%s: points differ from the serial read's (max %g)" % (
            what, float(np.abs(got_points.astype(float) - want_points[pids]).max())))
    for association, ids in (("point", pids), ("cell", cids)):
        want_data = reference.GetPointData() if association == "point" else reference.GetCellData()
        got_data = share.GetPointData() if association == "point" else share.GetCellData()
        for i in range(want_data.GetNumberOfArrays()):
            name = want_data.GetArrayName(i)
            got = array_of(got_data, name)
            if got is None:
                failures.append("%s: %s array %s missing" % (what, association, name))
            elif not np.array_equal(got, vtk_to_numpy(want_data.GetArray(i))[ids]):
                failures.append("%s: %s array %s differs" % (what, association, name))
    want_cells = cell_lists(reference)
    for local, cell in enumerate(cell_lists(share)):
        if tuple(pids[list(cell)]) != tuple(want_cells[cids[local]]):
            failures.append("%s: cell %d (file's %d) has other points" % (what, local, cids[local]))
            break
    return failures


def info(proxy, name):
    """An information property of the reader (its class is not wrapped in Python)."""
    proxy.UpdatePropertyInformation()
    return proxy.GetPropertyValue(name)


def reference_steps(count):
    return sorted({min(k, count - 1) for k in REFERENCE_STEPS})


def read_vtp(path):
    from vtkmodules.vtkIOXML import vtkXMLPolyDataReader
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(path)
    reader.Update()
    return reader.GetOutput()


def make(args, simple):
    """Serial: the 4-piece file and the serial reads it is checked against."""
    chicken = simple.OpenDataFile(args.input)
    calculator = simple.Calculator(Input=chicken, ResultArrayName="Height",
                                   Function="coordsZ*coordsZ+coordsX")
    cells = simple.PointDatatoCellData(Input=calculator, PassPointData=1)
    path = os.path.join(args.work, "pieces4.dpk")
    simple.SaveData(path, proxy=cells, NumberOfPieces=4, MaxError=0.001)
    pieces = simple.OpenDataFile(path)
    pieces.UpdatePipelineInformation()
    reader = pieces.GetClientSideObject()
    times = list(pieces.TimestepValues)
    if info(pieces, "NumberOfPiecesInFile") != 4:
        return ["%s has %d pieces, not 4" % (path, info(pieces, "NumberOfPiecesInFile"))]
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
    writer = vtkXMLPolyDataWriter()
    for step in range(len(times)):
        reader.UpdateTimeStep(times[step], 0, 1)
        serial = reader.GetOutputDataObject(0)
        if serial.GetCellData().GetArray("Height") is None:
            return ["the serial read has no cell array Height"]
        if step in reference_steps(len(times)):
            writer.SetInputData(serial)
            writer.SetFileName(os.path.join(args.work, "reference-%d.vtp" % step))
            writer.Write()
    print("made %s: %d steps, %d points, 4 pieces" % (path, len(times), serial.GetNumberOfPoints()))
    return []


def gather_ints(controller, values):
    """Process 0: every process's values (in process order); others: None."""
    from vtkmodules.vtkCommonCore import vtkIdTypeArray
    send, received = vtkIdTypeArray(), vtkIdTypeArray()
    for v in values:
        send.InsertNextValue(int(v))
    controller.GatherV(send, received, 0)
    return vtk_to_numpy(received) if controller.GetLocalProcessId() == 0 else None


def read(args, simple, controller):
    """pvbatch: each process's share of the 4-piece file against serial reads."""
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    failures = [] if ranks == 2 else ["run with %d processes, not 2" % ranks]
    reader = simple.OpenDataFile(os.path.join(args.work, "pieces4.dpk"))
    times = list(reader.TimestepValues)
    for step in reference_steps(len(times)):
        reference = read_vtp(os.path.join(args.work, "reference-%d.vtp" % step))
        reader.UpdatePipeline(times[step])
        share = reader.GetClientSideObject().GetOutputDataObject(0)
        what = "process %d, step %d" % (rank, step)
        if share.GetNumberOfCells() == 0:
            failures.append("%s: no cells" % what)
        failures += compare_share(share, reference, what)
        cids = array_of(share.GetCellData(), "DynapackCellIds")
        everyone = gather_ints(controller, [] if cids is None else cids)
        counts = gather_ints(controller, [share.GetNumberOfCells(), share.GetNumberOfPoints()])
        if rank == 0:
            print("step %d: cells per process %s (file %d), points per process %s (file %d)" % (
                step, list(counts[0::2]), reference.GetNumberOfCells(), list(counts[1::2]),
                reference.GetNumberOfPoints()))
            if sorted(everyone) != list(range(reference.GetNumberOfCells())):
                failures.append("step %d: the processes' cells are not each of the file's once" % step)
    # Playing forward decodes each step once per piece.
    before = info(reader, "NumberOfFramesDecoded")
    last = reference_steps(len(times))[-1]
    for step in range(last + 1, min(last + 6, len(times))):
        reader.UpdatePipeline(times[step])
    decoded = info(reader, "NumberOfFramesDecoded") - before
    played = min(last + 6, len(times)) - last - 1
    if decoded != 2 * played:
        failures.append("process %d: %d frames decoded for %d steps of 2 pieces" % (rank, decoded, played))
    return failures


def free_port():
    with socket.socket() as s:
        s.bind(("localhost", 0))
        return s.getsockname()[1]


def client(args, simple):
    """pvpython client of a 2-process pvserver: both hold data, Fetch equals serial."""
    from paraview import servermanager
    port = free_port()
    # pvpython is an MPI singleton: without its MPI variables, or mpiexec
    # takes itself for a child of it and stops at once.
    env = {k: v for k, v in os.environ.items() if not k.startswith(("OMPI_", "PMIX_", "OPAL_"))}
    env.update(OMPI_ALLOW_RUN_AS_ROOT="1", OMPI_ALLOW_RUN_AS_ROOT_CONFIRM="1")
    log_path = os.path.join(args.work, "pvserver.log")
    log = open(log_path, "w")
    server = subprocess.Popen(
        [args.mpiexec, "-n", "2", args.pvserver, "--server-port=%d" % port,
         "--force-offscreen-rendering"],
        stdout=log, stderr=subprocess.STDOUT, env=env)
    failures = []
    try:
        started = time.time()
        while "Accepting connection" not in open(log_path).read():
            if server.poll() is not None or time.time() - started > 30:
                return ["pvserver did not start within 30 s (status %s):\n%s" % (
                    server.poll(), open(log_path).read())]
            time.sleep(0.2)
        if not simple.Connect("localhost", port):
            return ["cannot connect to pvserver on port %d" % port]
        simple.LoadPlugin(args.plugin, remote=True, ns=globals())
        reader = simple.OpenDataFile(os.path.join(args.work, "pieces4.dpk"))
        times = list(reader.TimestepValues)
        for step in reference_steps(len(times))[1:]:
            forced = simple.ForceTime(Input=reader, ForcedTime=times[step], IgnorePipelineTime=1)
            ids = simple.ProcessIdScalars(Input=forced)
            fetched = servermanager.Fetch(ids)
            reference = read_vtp(os.path.join(args.work, "reference-%d.vtp" % step))
            processes = array_of(fetched.GetPointData(), "ProcessId")
            held = sorted(set(processes.tolist())) if processes is not None else []
            print("step %d fetched: %d points, %d cells, ProcessId values %s" % (
                step, fetched.GetNumberOfPoints(), fetched.GetNumberOfCells(), held))
            if held != [0, 1]:
                failures.append("step %d: ProcessId values %s, not [0, 1]" % (step, held))
            if fetched.GetNumberOfCells() != reference.GetNumberOfCells():
                failures.append("step %d: %d cells fetched, the file has %d" % (
                    step, fetched.GetNumberOfCells(), reference.GetNumberOfCells()))
            failures += compare_share(fetched, reference, "fetched step %d" % step)
            cids = array_of(fetched.GetCellData(), "DynapackCellIds")
            if cids is None or sorted(cids) != list(range(reference.GetNumberOfCells())):
                failures.append("step %d: the fetched cells are not each of the file's once" % step)
            simple.Delete(ids)
            simple.Delete(forced)
        simple.Disconnect()
    finally:
        server.terminate()
        try:
            server.wait(timeout=20)
        except subprocess.TimeoutExpired:
            server.kill()
            server.wait()
        log.close()
    return failures


STEPS, RESOLUTION, MAX_ERROR = 6, 40, 1e-3


def sphere_step(step):
    """The input at a step: a sphere scaled by 2^step (exactly, so that the
    redistribution cuts the same cells every step), with arrays."""
    from vtkmodules.vtkFiltersSources import vtkSphereSource
    from vtkmodules.vtkCommonDataModel import vtkPolyData
    source = vtkSphereSource()
    source.SetThetaResolution(RESOLUTION)
    source.SetPhiResolution(RESOLUTION // 2)
    source.Update()
    data = vtkPolyData()
    data.DeepCopy(source.GetOutput())
    points = vtk_to_numpy(data.GetPoints().GetData())
    points *= 2.0 ** step
    data.GetPoints().Modified()
    for name, values, where in (
            ("Wave", np.sin(3 * points[:, 0] / 2.0 ** step + step).astype(np.float32), data.GetPointData()),
            ("InputPointId", np.arange(data.GetNumberOfPoints(), dtype=np.int32), data.GetPointData()),
            ("InputCellId", np.arange(data.GetNumberOfCells(), dtype=np.int32), data.GetCellData())):
        array = numpy_to_vtk(values, deep=1)
        array.SetName(name)
        where.AddArray(array)
    return data


def write(args, simple, controller):
    """pvbatch: a redistributed input saved in parallel, read back serially."""
    rank, ranks = controller.GetLocalProcessId(), controller.GetNumberOfProcesses()
    failures = [] if ranks == 2 else ["run with %d processes, not 2" % ranks]
    series = os.path.join(args.work, "sphere.pvd")
    output = os.path.join(args.work, "sphere-parallel.dpk")
    if rank == 0:
        from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter
        writer = vtkXMLPolyDataWriter()
        entries = []
        for step in range(STEPS):
            writer.SetInputData(sphere_step(step))
            writer.SetFileName(os.path.join(args.work, "sphere-%d.vtp" % step))
            writer.Write()
            entries.append('<DataSet timestep="%d" file="sphere-%d.vtp"/>' % (step, step))
        with open(series, "w") as f:
            f.write('<VTKFile type="Collection"><Collection>%s</Collection></VTKFile>\n' % "".join(entries))
        if os.path.exists(output):
            os.remove(output)
    controller.Barrier()
    source = simple.PVDReader(FileName=series)
    spread = simple.RedistributeDataSet(Input=source)
    # The file numbers process 0's cells first, then process 1's, each
    # process's as the surface of its part has them; the points likewise
    # (the writer's surface may number a part's points in another order).
    surface = simple.ExtractSurface(Input=spread)
    surface.UpdatePipeline(0)
    local = surface.GetClientSideObject().GetOutputDataObject(0)
    counts = gather_ints(controller, [local.GetNumberOfCells()])
    point_counts = gather_ints(controller, [local.GetNumberOfPoints()])
    order = {name: gather_ints(controller, array_of(data, name))
             for name, data in (("InputPointId", local.GetPointData()),
                                ("InputCellId", local.GetCellData()))}
    if rank == 0:
        print("redistributed cells per process: %s" % list(counts))
        if min(counts) == 0:
            failures.append("the redistributed input leaves a process empty: %s" % list(counts))
    simple.SaveData(output, proxy=spread, MaxError=MAX_ERROR)
    controller.Barrier()  # process 0 has committed the file
    copy = simple.OpenDataFile(output)
    copy.UpdatePipelineInformation()
    if rank != 0:
        return failures
    reader = copy.GetClientSideObject()
    pieces = info(copy, "NumberOfPiecesInFile")
    if pieces != ranks:
        failures.append("the file has %d pieces, not one a process" % pieces)
    worst = 0.0
    for step in range(STEPS):
        want = sphere_step(step)
        reader.UpdateTimeStep(float(step), 0, 1)
        got = reader.GetOutputDataObject(0)
        what = "step %d" % step
        pid = array_of(got.GetPointData(), "InputPointId")
        cid = array_of(got.GetCellData(), "InputCellId")
        if pid is None or cid is None:
            failures.append("%s: InputPointId or InputCellId missing" % what)
            break
        error = np.abs(vtk_to_numpy(got.GetPoints().GetData()).astype(float) -
                       vtk_to_numpy(want.GetPoints().GetData())[pid]).max()
        worst = max(worst, float(error))
        if error > MAX_ERROR * (1 + 1e-6):
            failures.append("%s: a point is off by %g (bound %g)" % (what, error, MAX_ERROR))
        if not np.array_equal(array_of(got.GetPointData(), "Wave"), array_of(want.GetPointData(), "Wave")[pid]):
            failures.append("%s: point array Wave differs" % what)
        if sorted(cid) != list(range(want.GetNumberOfCells())):
            failures.append("%s: the file's cells are not each input cell once" % what)
        blocks = np.cumsum(point_counts)[:-1]
        if not np.array_equal(cid, order["InputCellId"]) or not all(
                np.array_equal(np.sort(a), np.sort(b))
                for a, b in zip(np.split(pid, blocks), np.split(order["InputPointId"], blocks))):
            failures.append("%s: the file's points or cells are not process 0's, then process 1's" % what)
        want_cells = cell_lists(want)
        for c, cell in enumerate(cell_lists(got)):
            if tuple(pid[list(cell)]) != want_cells[cid[c]]:
                failures.append("%s: cell %d has other points than input cell %d" % (what, c, cid[c]))
                break
    print("parallel write: %d pieces, %d steps, %d points (input %d), max error %.3g (bound %g)" % (
        pieces, STEPS, got.GetNumberOfPoints(), want.GetNumberOfPoints(),
        worst, MAX_ERROR))
    return failures


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("mode", choices=("make", "read", "client", "write"))
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--input")
    parser.add_argument("--mpiexec")
    parser.add_argument("--pvserver")
    args = parser.parse_args()
    args.work = os.path.abspath(args.work)

    from paraview import simple
    controller = None
    if args.mode in ("read", "write"):
        from vtkmodules.vtkParallelCore import vtkMultiProcessController
        controller = vtkMultiProcessController.GetGlobalController()
    os.makedirs(args.work, exist_ok=True)
    if args.mode != "client":
        simple.LoadPlugin(args.plugin, remote=False, ns=globals())
    if args.mode == "make":
        failures = make(args, simple)
    elif args.mode == "read":
        failures = read(args, simple, controller)
    elif args.mode == "client":
        failures = client(args, simple)
    else:
        failures = write(args, simple, controller)
    rank = controller.GetLocalProcessId() if controller else 0
    for failure in failures:
        print("FAILED (process %d): %s" % (rank, failure))
    sys.stdout.flush()
    if failures:
        os._exit(1)  # mpiexec then fails; on success pvbatch finalizes MPI itself


if __name__ == "__main__":
    main()
