"""A field animation made with ParaView's own sources and filters, for
dynapack-fields-bench: a Sphere source, an Elevation, a time-varying
Calculator wave warped onto the surface (WarpByScalar), surface normals
(GenerateSurfaceNormals, no splitting: the points stay), the wave's
gradient (Gradient) and the cells' areas (CellSize). Each step is written
with SaveData as a .vtp, and a .pvd lists them.

  pvpython make_paraview_case.py OUTDIR [--frames N] [--resolution R]
"""
import argparse
import os

from paraview.simple import (Calculator, CellSize, Elevation, GenerateSurfaceNormals, Gradient,
                             SaveData, Sphere, WarpByScalar)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("outdir")
    parser.add_argument("--frames", type=int, default=40)
    parser.add_argument("--resolution", type=int, default=256)
    args = parser.parse_args()
    os.makedirs(args.outdir, exist_ok=True)

    sphere = Sphere(ThetaResolution=args.resolution, PhiResolution=args.resolution)
    elevation = Elevation(Input=sphere, LowPoint=[0, 0, -0.5], HighPoint=[0, 0, 0.5])
    wave = Calculator(Input=elevation, ResultArrayName="wave")
    warp = WarpByScalar(Input=wave, Scalars=["POINTS", "wave"], ScaleFactor=0.05)
    normals = GenerateSurfaceNormals(Input=warp, Splitting=0)
    gradient = Gradient(Input=normals, ScalarArray=["POINTS", "wave"], ResultArrayName="wave_gradient")
    areas = CellSize(Input=gradient, ComputeVertexCount=0, ComputeLength=0, ComputeVolume=0,
                     ComputeSum=0)

    entries = []
    for i in range(args.frames):
        t = 0.05 * i
        wave.Function = "sin(10*coordsX + %r)*cos(8*coordsY - %r) + 0.3*Elevation" % (4 * t, 2 * t)
        name = "frame_%04d.vtp" % i
        SaveData(os.path.join(args.outdir, name), proxy=areas, DataMode="Appended",
                 CompressorType="ZLib")
        entries.append('<DataSet timestep="%r" file="%s"/>' % (t, name))
    with open(os.path.join(args.outdir, "paraview-wave.pvd"), "w") as pvd:
        pvd.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n<Collection>\n')
        pvd.write("\n".join(entries) + "\n</Collection>\n</VTKFile>\n")
    print("wrote %d frames to %s" % (args.frames, args.outdir))


if __name__ == "__main__":
    main()
