# A Dynapack file in pvpython (docs/VTK.md). Run where chicken.dpk is:
#   PV_PLUGIN_PATH=<build>/lib/paraview-5.11/plugins/Dynapack \
#     pvpython --force-offscreen-rendering pvpython_session.py
from paraview.simple import *

reader = OpenDataFile("chicken.dpk")  # the plugin's reader, by extension
times = reader.TimestepValues
print(len(times), "time steps from", times[0], "to", times[-1])

for t in times:  # play forward: one frame decoded per step
    reader.UpdatePipeline(t)
data = servermanager.Fetch(reader)
print(data.GetNumberOfPoints(), "points, error bound",
      data.GetFieldData().GetArray("DynapackMaxError").GetValue(0))

# File > Save Data: the writer's properties as keywords.
SaveData("chicken-1mm.dpk", proxy=reader,
         Predictor="Replica", MaxError=0.001, KeyframeInterval=32)

view = GetActiveViewOrCreate("RenderView")
view.ViewTime = times[len(times) // 2]
Show(reader, view)
ResetCamera(view)
SaveScreenshot("chicken.png", view, ImageResolution=[800, 600])
