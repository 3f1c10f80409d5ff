"""The chicken animation as NumPy arrays and as a .pvd of zlib .vtp files.

Shared by the pvpython test and the scrubbing benchmark. Needs only NumPy and
the vtkmodules that come with pvpython.
"""
import glob
import os
import re
import tarfile

import numpy as np


def unpack(archive, directory):
    """Unpacks a .tar.xz of numbered OBJ frames once; returns them in order."""
    frames = _numbered_objs(directory)
    if not frames:
        os.makedirs(directory, exist_ok=True)
        with tarfile.open(archive) as tar:
            tar.extractall(directory)
        frames = _numbered_objs(directory)
    if not frames:
        raise RuntimeError("no numbered .obj frames in %s" % archive)
    return frames


def _numbered_objs(directory):
    paths = glob.glob(os.path.join(directory, "**", "*.obj"), recursive=True)
    numbered = [p for p in paths if re.fullmatch(r"\d+", os.path.basename(p)[:-4])]
    return sorted(numbered, key=lambda p: int(os.path.basename(p)[:-4]))


def read_obj(path, want_faces):
    """Vertex positions (float64, N x 3) and, when asked, triangles (M x 3)."""
    vertices, faces = [], []
    with open(path) as obj:
        for line in obj:
            if line.startswith("v "):
                vertices.append(line.split()[1:4])
            elif want_faces and line.startswith("f "):
                # "f a b c" or "f a/t/n ...": 1-based vertex indices
                corners = [int(c.split("/")[0]) - 1 for c in line.split()[1:]]
                for i in range(1, len(corners) - 1):
                    faces.append((corners[0], corners[i], corners[i + 1]))
    xyz = np.array(vertices, dtype=np.float64)
    return xyz, (np.array(faces, dtype=np.int64) if want_faces else None)


def read_animation(frame_paths):
    """All frames (F x N x 3 float64) and the first frame's triangles."""
    first, triangles = read_obj(frame_paths[0], True)
    frames = np.empty((len(frame_paths),) + first.shape)
    frames[0] = first
    for i, path in enumerate(frame_paths[1:], start=1):
        frames[i] = read_obj(path, False)[0]
    return frames, triangles


def frame_times(count):
    """Times of the frames: 24 frames per second, so not integers."""
    return [i / 24.0 for i in range(count)]


def polydata(xyz, triangles):
    """A vtkPolyData of float points (as ParaView readers give OBJ frames)."""
    from vtkmodules.util.numpy_support import numpy_to_vtk, numpy_to_vtkIdTypeArray
    from vtkmodules.vtkCommonCore import vtkPoints
    from vtkmodules.vtkCommonDataModel import vtkCellArray, vtkPolyData

    points = vtkPoints()
    points.SetData(numpy_to_vtk(np.ascontiguousarray(xyz, dtype=np.float32), deep=True))
    offsets = np.arange(0, 3 * len(triangles) + 1, 3, dtype=np.int64)
    cells = vtkCellArray()
    cells.SetData(numpy_to_vtkIdTypeArray(offsets, deep=True),
                  numpy_to_vtkIdTypeArray(triangles.astype(np.int64).ravel(), deep=True))
    mesh = vtkPolyData()
    mesh.SetPoints(points)
    mesh.SetPolys(cells)
    return mesh


def write_pvd(frames, triangles, times, directory, name="chicken"):
    """Writes one zlib-compressed .vtp per frame and a .pvd listing them.

    Returns the .pvd path and the total bytes of the .pvd and .vtp files.
    """
    from vtkmodules.vtkIOXML import vtkXMLPolyDataWriter

    os.makedirs(directory, exist_ok=True)
    writer = vtkXMLPolyDataWriter()
    writer.SetDataModeToAppended()
    writer.SetCompressorTypeToZLib()
    entries, total = [], 0
    for i, (xyz, time) in enumerate(zip(frames, times)):
        file_name = "%s_%04d.vtp" % (name, i)
        writer.SetInputData(polydata(xyz, triangles))
        writer.SetFileName(os.path.join(directory, file_name))
        if writer.Write() != 1:
            raise RuntimeError("cannot write " + file_name)
        total += os.path.getsize(os.path.join(directory, file_name))
        entries.append('    <DataSet timestep="%r" part="0" file="%s"/>' % (time, file_name))
    pvd = os.path.join(directory, name + ".pvd")
    with open(pvd, "w") as out:
        out.write('<?xml version="1.0"?>\n<VTKFile type="Collection" version="0.1">\n'
                  "  <Collection>\n%s\n  </Collection>\n</VTKFile>\n" % "\n".join(entries))
    return pvd, total + os.path.getsize(pvd)
