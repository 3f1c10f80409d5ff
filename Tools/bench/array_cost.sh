#!/usr/bin/env bash
# Issue 10's speed target, by instructions and by time: what one array
# value costs to decode beside one position coordinate, on the same
# values. The small cloth (1,600 points, 30 frames) is copied twice: with
# only a point array "coords" equal to the points, and with no array. Both
# are coded at the positions' bound of its rel 1e-3 run (printed), the
# positions by the frame codec (--predictor elp) or the attribute codec
# (auto). Valgrind counts the instructions of `decode --format null
# --threads 1` over frames 0-29 less frame 0 alone, per value of frames
# 1-29:
#   ELP coordinate       = none-elp / values
#   auto coordinate      = none-auto / values
#   array value          = (only-elp - none-elp) / values
# (A copy with auto positions is not a fair third row: the kinematic rule
# of 2.14 then predicts the positions from the array, which they equal.)
# The second table is the same in nanoseconds: dynapack-decode-speed's
# median time of frames 1-29 in one process, caches warm, files in turns.
# With --tiny the cloth is the 256-point one (40 frames; frames 1-39), whose
# array frames are small enough for one stream (format 2.10).
#   Tools/bench/array_cost.sh [BUILD_DIR] [--tiny]   (a VTK build: it reads .pvd)
# Needs valgrind and pvpython (Debian: paraview, python3-paraview).
set -euo pipefail
here=$(cd "$(dirname "$0")/../.." && pwd)
build=${1:-$here/build}
size=--small
[ "${2:-}" = --tiny ] && size=--tiny
dynapack=$build/Tools/dynapack
bench=$build/Tools/bench/dynapack-fields-bench
timer=$build/Tools/dynapack-decode-speed
for tool in "$dynapack" "$bench" "$timer"; do [ -x "$tool" ] || { echo "no $tool: build first" >&2; exit 1; }; done
command -v valgrind > /dev/null || { echo "needs valgrind" >&2; exit 1; }
work=$(mktemp -d "${TMPDIR:-/tmp}/dynapack-array-cost-XXXXXX")
trap 'rm -rf "$work"' EXIT

"$bench" $size --cases cloth --modes rel:1e-3 --write-pvd "$work/cloth" > /dev/null
pvd=$(ls "$work"/cloth/*/*.pvd | head -1)
cat > "$work/copy.py" << 'EOF'
# Two copies of the series: "only" with a point array "coords" equal to the
# points and no other array, "none" with no array at all.
import os, re, sys
from vtkmodules.vtkIOXML import vtkXMLPolyDataReader, vtkXMLPolyDataWriter
from vtkmodules.util.numpy_support import vtk_to_numpy, numpy_to_vtk
import numpy as np
src, work = sys.argv[1], sys.argv[2]
text = open(src).read()
for copy in ("only", "none"):
    out = os.path.join(work, copy)
    os.makedirs(out, exist_ok=True)
    for name in re.findall(r'file="([^"]+)"', text):
        reader = vtkXMLPolyDataReader()
        reader.SetFileName(os.path.join(os.path.dirname(src), name))
        reader.Update()
        mesh = reader.GetOutput()
        for data in (mesh.GetPointData(), mesh.GetCellData()):
            while data.GetNumberOfArrays():
                data.RemoveArray(0)
        if copy == "only":
            coords = numpy_to_vtk(vtk_to_numpy(mesh.GetPoints().GetData()).astype(np.float32).copy(), deep=1)
            coords.SetName("coords")
            mesh.GetPointData().AddArray(coords)
        writer = vtkXMLPolyDataWriter()
        writer.SetFileName(os.path.join(out, name))
        writer.SetInputData(mesh)
        writer.SetDataModeToBinary()
        writer.Write()
    open(os.path.join(out, "case.pvd"), "w").write(text)
# The positions' bound of the bench's rel 1e-3 run: 1e-3 x the largest
# extent of the points' box over all frames.
low, high = None, None
for name in re.findall(r'file="([^"]+)"', text):
    reader = vtkXMLPolyDataReader()
    reader.SetFileName(os.path.join(os.path.dirname(src), name))
    reader.Update()
    points = vtk_to_numpy(reader.GetOutput().GetPoints().GetData()).astype(np.float64)
    low = points.min(axis=0) if low is None else np.minimum(low, points.min(axis=0))
    high = points.max(axis=0) if high is None else np.maximum(high, points.max(axis=0))
open(os.path.join(work, "bound"), "w").write("%.17g" % (1e-3 * float((high - low).max())))
EOF
pvpython "$work/copy.py" "$pvd" "$work" > /dev/null
bound=$(cat "$work/bound")
"$dynapack" encode -q "$work/none/case.pvd" -o "$work/none-elp.dpk" --max-error $bound --predictor elp
"$dynapack" encode -q "$work/none/case.pvd" -o "$work/none-auto.dpk" --max-error $bound --predictor auto
"$dynapack" encode -q "$work/only/case.pvd" -o "$work/only-elp.dpk" --max-error $bound --predictor elp \
  --array-tolerance coords=$bound

count() {  # count FILE FRAMES: instructions of one decode
  valgrind --tool=cachegrind --cache-sim=no --cachegrind-out-file=/dev/null \
    "$dynapack" decode -q "$1" --format null --threads 1 --frames "$2" 2>&1 |
    awk '/I *refs/ {gsub(",", "", $NF); print $NF}'
}
info() { "$dynapack" info "$work/none-elp.dpk" | awk -v key="$1" '$1 == key {print $2}'; }
frames=$(info frames:)
points=$(info vertices:)
label="cloth-$points, frames 1-$((frames - 1))"
span() { echo $(( $(count "$1" 0:$frames) - $(count "$1" 0:1) )); }
values=$((points * 3 * (frames - 1)))
elp=$(span "$work/none-elp.dpk")
auto=$(span "$work/none-auto.dpk")
array=$(( $(span "$work/only-elp.dpk") - elp ))
echo "positions' bound: $bound"
awk -v e="$elp" -v a="$auto" -v r="$array" -v n="$values" -v label="$label" 'BEGIN {
  printf "| instructions per value | ELP coordinate | auto coordinate | array value | array / ELP | array / auto |\n"
  printf "|---|---:|---:|---:|---:|---:|\n"
  printf "| %s | %.2f | %.2f | %.2f | %.3fx | %.3fx |\n", label, e / n, a / n, r / n, r / e, r / a }'
"$timer" "$work/none-elp.dpk" "$work/only-elp.dpk" "$work/none-auto.dpk" --runs 201 |
  awk -F'|' -v n="$values" -v label="$label" 'NR > 2 {gsub(/ /, "", $5); t[NR - 2] = $5 * 1000}
    END {
      printf "\n| ns per value, median | ELP coordinate | auto coordinate | array value | array / ELP | array / auto |\n"
      printf "|---|---:|---:|---:|---:|---:|\n"
      e = t[1] / n; a = t[3] / n; r = (t[2] - t[1]) / n
      printf "| %s | %.2f | %.2f | %.2f | %.3fx | %.3fx |\n", label, e, a, r, r / e, r / a }'
