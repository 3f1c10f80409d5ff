"""pvpython test of the Dynapack ParaView plugin on the chicken animation.

Loads the plugin, saves the chicken (a .pvd of .vtp frames) with SaveData to
a .dpk, opens it with OpenDataFile, steps through every time comparing with
the original frames, round-trips it through SaveData with other writer
properties, and renders one frame offscreen to a PNG that must not be blank.

  pvpython --force-offscreen-rendering test_paraview_plugin.py \
      --plugin Dynapack.so --archive chicken-crossing-obj.tar.xz --work DIR
"""
import argparse
import os
import sys

import numpy as np

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import chicken_frames  # noqa: E402

from paraview import servermanager  # noqa: E402
from paraview.simple import (  # noqa: E402
    CreateWriter, Delete, GetActiveViewOrCreate, LoadPlugin, OpenDataFile, ResetCamera,
    SaveData, SaveScreenshot, Show)
from vtkmodules.util.numpy_support import vtk_to_numpy  # noqa: E402
from vtkmodules.vtkIOImage import vtkPNGReader  # noqa: E402

failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        print("FAILED: " + message, flush=True)


def reader_output(proxy, time):
    """The reader's output at `time` (builtin session: the server's object)."""
    proxy.UpdatePipeline(time)
    return proxy.GetClientSideObject().GetOutputDataObject(0)


def field_value(data, name):
    array = data.GetFieldData().GetArray(name)
    return array.GetValue(0) if array else None


def compare_animation(proxy, frames, triangles, times, label, extra_error=0.0):
    """Every time step of `proxy` against the original frames."""
    check(list(proxy.TimestepValues) == times, label + ": TimestepValues differ")
    shared_cells, bound = None, None
    worst = 0.0
    for i, time in enumerate(times):
        data = reader_output(proxy, time)
        loaded = data.GetInformation().Get(data.DATA_TIME_STEP())
        check(loaded == time, "%s: step %d loaded time %r, not %r" % (label, i, loaded, time))
        xyz = vtk_to_numpy(data.GetPoints().GetData())
        check(xyz.shape == frames[i].shape, "%s: step %d has %s points" % (label, i, xyz.shape))
        if xyz.shape != frames[i].shape:
            return
        if i == 0:
            bound = field_value(data, "DynapackMaxError")
            check(bound is not None and bound > 0, label + ": no DynapackMaxError field data")
            cells = vtk_to_numpy(data.GetPolys().GetConnectivityArray()).reshape(-1, 3)
            check(np.array_equal(cells, triangles), label + ": triangles differ")
            check(data.GetPoints().GetDataType() == 10, label + ": points are not float")
            shared_cells = (data.GetPolys(), data.GetPolys().GetMTime())
        else:
            check((data.GetPolys(), data.GetPolys().GetMTime()) == shared_cells,
                  "%s: step %d rebuilt the cells" % (label, i))
        worst = max(worst, float(np.abs(xyz.astype(np.float64) - frames[i]).max()))
    # Float points add their own rounding (the chicken is ~50 units wide).
    allowed = bound + extra_error + 1e-5
    check(worst <= allowed, "%s: error %g over the bound %g" % (label, worst, allowed))
    print("%s: %d steps, max error %.6g (bound %.6g)" % (label, len(times), worst, bound))
    return bound


def check_png_not_blank(path):
    png = vtkPNGReader()
    png.SetFileName(path)
    png.Update()
    image = png.GetOutput()
    check(image.GetNumberOfPoints() > 0, "screenshot unreadable")
    pixels = vtk_to_numpy(image.GetPointData().GetScalars()).astype(np.int64)[:, :3]
    background = pixels[0]
    differing = np.any(pixels != background, axis=1).mean()
    check(differing > 0.02, "screenshot is blank (%.4f of pixels drawn)" % differing)
    print("screenshot: %.1f%% of pixels drawn" % (100 * differing))


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--plugin", required=True)
    parser.add_argument("--archive", required=True)
    parser.add_argument("--work", required=True)
    parser.add_argument("--frames", type=int, default=0, help="first N frames only (0: all)")
    args = parser.parse_args()

    LoadPlugin(args.plugin, remote=False, ns=globals())

    paths = chicken_frames.unpack(args.archive, os.path.join(args.work, "obj"))
    if args.frames:
        paths = paths[:args.frames]
    frames, triangles = chicken_frames.read_animation(paths)
    times = chicken_frames.frame_times(len(frames))
    pvd_path, _ = chicken_frames.write_pvd(frames, triangles, times,
                                           os.path.join(args.work, "pvd"))

    # SaveData through the writer factory, properties as keywords.
    dpk = os.path.join(args.work, "chicken.dpk")
    if os.path.exists(dpk):
        os.remove(dpk)
    series = OpenDataFile(pvd_path)
    writer = CreateWriter(dpk, series)
    check(writer.GetXMLName() == "DynapackWriter", "the .dpk writer is " + writer.GetXMLName())
    check(writer.QuantizationBits == 12 and writer.Predictor == "Default" and writer.MaxError == 0
          and writer.KeyframeInterval == 0 and writer.ReferenceWindow == 1
          and writer.WriteAllTimeSteps == 1,
          "writer defaults differ")
    Delete(writer)
    SaveData(dpk, proxy=series, Predictor="ELP", QuantizationBits=12, KeyframeInterval=32,
             ReferenceWindow=8)
    check(os.path.exists(dpk), "SaveData wrote no file")
    print("chicken.dpk: %d bytes for %d frames" % (os.path.getsize(dpk), len(frames)))

    reader = OpenDataFile(dpk)
    check(reader.GetXMLName() == "DynapackReader", "OpenDataFile used " + reader.GetXMLName())
    bound = compare_animation(reader, frames, triangles, times, "chicken.dpk")

    # A jump back decodes at most a keyframe interval; the file is opened once.
    def info(name):
        reader.UpdatePropertyInformation()
        return reader.GetPropertyValue(name)

    before = info("NumberOfFramesDecoded")
    for time in reversed(times):
        reader_output(reader, time)
    check(info("NumberOfFramesDecoded") == before, "playing backward decoded frames again")
    reader.DecodedFrameCacheSize = 0
    reader_output(reader, times[-1])
    before = info("NumberOfFramesDecoded")
    reader_output(reader, times[len(times) // 3])
    jump = info("NumberOfFramesDecoded") - before
    check(0 < jump <= 32, "a jump decoded %d frames" % jump)
    check(info("NumberOfOpens") == 1, "the reader re-opened the file")
    check(info("MaxErrorInfo") == bound, "MaxErrorInfo differs from the field data")

    # SaveData round trip of the reader's output with other properties.
    copy = os.path.join(args.work, "chicken-copy.dpk")
    SaveData(copy, proxy=reader, Predictor="Replica", MaxError=0.01)
    reread = OpenDataFile(copy)
    copy_bound = compare_animation(reread, frames, triangles, times, "chicken-copy.dpk",
                                   extra_error=bound or 0)
    check(copy_bound is not None and copy_bound <= 0.01 * (1 + 1e-12),
          "MaxError=0.01 gave a bound of %r" % copy_bound)

    # One frame, offscreen, to a PNG.
    view = GetActiveViewOrCreate("RenderView")
    view.ViewTime = times[len(times) // 2]
    Show(reader, view)
    ResetCamera(view)
    png = os.path.join(args.work, "chicken.png")
    SaveScreenshot(png, view, ImageResolution=[400, 300])
    check_png_not_blank(png)

    if failures:
        print("%d check(s) failed" % len(failures))
        sys.exit(1)
    print("all checks passed")


if __name__ == "__main__":
    main()
