"""Runs inside the ParaView GUI (paraview --script=this --exit), in its Python
shell, on a .dpk with the plugin loaded from PV_PLUGIN_PATH: what a user does
with File > Open, the render view and File > Save Data.

A --script file gets no arguments, its print() goes to the GUI's shell and
the GUI exits with 0 after a traceback: paraview_gui_test.cmake passes the
environment below and reads RESULT, which says OK only if every check passed.

  DYNAPACK_GUI_INPUT   the .dpk to open
  DYNAPACK_GUI_STEPS   its number of time steps (from `dynapack info`)
  DYNAPACK_GUI_POINTS  its number of points
  DYNAPACK_GUI_WORK    a folder for the screenshot and the saved copy
  DYNAPACK_GUI_RESULT  the result file
"""
import os
import traceback

from paraview import servermanager
from paraview.simple import (
    GetActiveViewOrCreate, GetAnimationScene, GetTimeKeeper, OpenDataFile, Render, ResetCamera,
    SaveData, SaveScreenshot, Show)

log = []
failures = []


def check(condition, message):
    if not condition:
        failures.append(message)
        log.append("FAILED: " + message)
    return condition


def filters_have_dpk(file_types):
    """Whether a Qt file-dialog filter string ("A (*.x *.y);;B (*.z)") names *.dpk."""
    return "*.dpk" in (file_types or "").replace("(", " ").replace(")", " ").split()


def image_drawn(path):
    """The fraction of pixels that differ from the corner's (the background)."""
    import numpy as np
    from vtkmodules.util.numpy_support import vtk_to_numpy
    from vtkmodules.vtkIOImage import vtkPNGReader
    png = vtkPNGReader()
    png.SetFileName(path)
    png.Update()
    scalars = png.GetOutput().GetPointData().GetScalars()
    if scalars is None:
        return 0.0
    pixels = vtk_to_numpy(scalars)[:, :3]
    return float(np.any(pixels != pixels[0], axis=1).mean())


def run():
    path = os.environ["DYNAPACK_GUI_INPUT"]
    steps = int(os.environ["DYNAPACK_GUI_STEPS"])
    points = int(os.environ["DYNAPACK_GUI_POINTS"])
    work = os.environ["DYNAPACK_GUI_WORK"]
    session = servermanager.ActiveConnection.Session
    pxm = servermanager.vtkSMProxyManager.GetProxyManager()

    # File > Open builds its filters from the reader factory (pqLoadDataReaction).
    check(filters_have_dpk(pxm.GetReaderFactory().GetSupportedFileTypes(session)),
          "File > Open's filters have no *.dpk (plugin not loaded?)")
    if failures:
        return  # nothing below can work without the reader

    reader = OpenDataFile(path)
    if not check(reader is not None, "OpenDataFile gave no reader for " + path):
        return
    check(reader.GetXMLName() == "DynapackReader", "OpenDataFile used " + reader.GetXMLName())
    times = list(reader.TimestepValues)
    check(len(times) == steps, "%d time steps, not %d" % (len(times), steps))
    if not times:
        return
    log.append("opened %s: %d time steps, %g to %g" % (
        os.path.basename(path), len(times), times[0], times[-1]))

    # The GUI's own view, at the last step: the animation scene and time
    # keeper take the reader's times as the toolbar's Last Frame would.
    view = GetActiveViewOrCreate("RenderView")
    view.OrientationAxesVisibility = 0  # only the mesh counts as drawn
    Show(reader, view)
    scene = GetAnimationScene()
    scene.UpdateAnimationUsingDataTimeSteps()
    check(len(GetTimeKeeper().TimestepValues) == steps, "the time keeper has %d steps"
          % len(GetTimeKeeper().TimestepValues))
    scene.AnimationTime = times[-1]
    check(view.ViewTime == times[-1], "the view is at time %r, not %r" % (view.ViewTime, times[-1]))
    ResetCamera(view)
    Render(view)
    info = reader.GetDataInformation()
    check(info.GetNumberOfPoints() == points, "%d points, not %d" % (info.GetNumberOfPoints(), points))
    png = os.path.join(work, "gui.png")
    SaveScreenshot(png, view, ImageResolution=[400, 300])
    drawn = image_drawn(png) if os.path.exists(png) else 0.0
    check(drawn > 0.005, "the screenshot is blank (%.4f of pixels drawn)" % drawn)
    log.append("rendered: %.1f%% of pixels drawn" % (100 * drawn))

    # File > Save Data offers the writers the writer factory has for the output.
    check(filters_have_dpk(pxm.GetWriterFactory().GetSupportedFileTypes(reader.SMProxy, 0)),
          "File > Save Data's filters have no *.dpk")
    copy = os.path.join(work, "gui-copy.dpk")
    SaveData(copy, proxy=reader)
    if not check(os.path.exists(copy), "SaveData wrote no " + copy):
        return
    reread = OpenDataFile(copy)
    check(reread.GetXMLName() == "DynapackReader", "the copy opened with " + reread.GetXMLName())
    copy_times = list(reread.TimestepValues)
    check(copy_times == times, "the copy has times %r, not %r" % (copy_times, times))
    reread.UpdatePipeline(times[-1])
    copy_points = reread.GetDataInformation().GetNumberOfPoints()
    check(copy_points == points, "the copy has %d points, not %d" % (copy_points, points))
    log.append("saved %s: %d bytes, %d time steps, %d points" % (
        os.path.basename(copy), os.path.getsize(copy), len(copy_times), copy_points))


try:
    run()
except Exception:  # noqa: BLE001 - the GUI would swallow it: report it instead
    failures.append("exception")
    log.append(traceback.format_exc())
with open(os.environ["DYNAPACK_GUI_RESULT"], "w") as result:
    result.write(("OK" if not failures else "FAILED") + "\n" + "\n".join(log) + "\n")
