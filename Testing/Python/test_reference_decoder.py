#!/usr/bin/env python3
"""The decoder written from docs/FORMAT.md alone against the C++ decoder.

For every golden file (Testing/Data, v1.0/ and v2.0/), and for files made
here, the integers of dpk_reference_decoder.py (the quantized positions of
every frame, or the lossless positions' codes; every attribute's integers
and values' bits), the triangles, the cells, the times and the loose arrays
must equal what dynapack-dump-integers (Tools/dump_integers.cc, the C++
decoder through its public API) prints.

    test_reference_decoder.py --dump-tool PATH [--dynapack PATH] [--data DIR] [--work DIR]

With --dynapack (the CLI) it also encodes small OBJ animations, looped so
that copy frames and the frames after them are covered (no golden file has
a copy frame), with every predictor, lossless and auto positions, a
reference window and keyframes; and it always builds a file as format 2.0's
VTK writer did (a CELL chunk, arrays in the frames' application bytes) from
v2.0/golden-elp.dpk.
"""

import argparse
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import dpk_reference_decoder as ref  # noqa: E402

GOLDEN = [
    "golden-space.dpk", "golden-time.dpk", "golden-elp.dpk", "golden-elp-w4.dpk",
    "golden-replica-k4.dpk", "golden-fields.dpk", "golden-fields-lossless.dpk",
    "golden-fields-pieces.dpk", "golden-fields-velocity.dpk", "golden-fields-velocity-lossless.dpk",
    "v2.1/golden-space.dpk", "v2.1/golden-time.dpk", "v2.1/golden-elp.dpk", "v2.1/golden-elp-w4.dpk",
    "v2.1/golden-replica-k4.dpk", "v2.1/golden-fields.dpk", "v2.1/golden-fields-lossless.dpk",
    "v2.2/golden-fields-pieces.dpk",
    "v2.3/golden-space.dpk", "v2.3/golden-time.dpk", "v2.3/golden-elp.dpk", "v2.3/golden-elp-w4.dpk",
    "v2.3/golden-replica-k4.dpk", "v2.3/golden-fields.dpk", "v2.3/golden-fields-lossless.dpk",
    "v2.3/golden-fields-pieces.dpk",
    "v2.4/golden-fields.dpk", "v2.4/golden-fields-lossless.dpk", "v2.4/golden-fields-pieces.dpk",
    "v2.5/golden-fields.dpk", "v2.5/golden-fields-lossless.dpk", "v2.5/golden-fields-pieces.dpk",
    "v2.6/golden-fields.dpk", "v2.6/golden-fields-lossless.dpk", "v2.6/golden-fields-pieces.dpk",
    "v2.7/golden-fields.dpk", "v2.7/golden-fields-lossless.dpk", "v2.7/golden-fields-pieces.dpk",
    "v2.8/golden-fields.dpk", "v2.8/golden-fields-lossless.dpk", "v2.8/golden-fields-pieces.dpk",
    "v2.8/golden-fields-velocity.dpk", "v2.8/golden-fields-velocity-lossless.dpk",
    "v2.9/golden-fields.dpk", "v2.9/golden-fields-lossless.dpk", "v2.9/golden-fields-pieces.dpk",
    "v2.9/golden-fields-velocity.dpk", "v2.9/golden-fields-velocity-lossless.dpk",
    "v2.10/golden-fields.dpk", "v2.10/golden-fields-lossless.dpk", "v2.10/golden-fields-pieces.dpk",
    "v2.10/golden-fields-velocity.dpk", "v2.10/golden-fields-velocity-lossless.dpk",
    "v2.11/golden-fields.dpk", "v2.11/golden-fields-lossless.dpk", "v2.11/golden-fields-pieces.dpk",
    "v2.11/golden-fields-velocity.dpk", "v2.11/golden-fields-velocity-lossless.dpk",
    "v2.12/golden-fields.dpk", "v2.12/golden-fields-lossless.dpk", "v2.12/golden-fields-pieces.dpk",
    "v2.12/golden-fields-velocity.dpk", "v2.12/golden-fields-velocity-lossless.dpk",
    "v2.13/golden-fields.dpk", "v2.13/golden-fields-lossless.dpk", "v2.13/golden-fields-pieces.dpk",
    "v2.13/golden-fields-velocity.dpk", "v2.13/golden-fields-velocity-lossless.dpk",
    "v1.0/golden-space.dpk", "v1.0/golden-time.dpk", "v1.0/golden-elp.dpk", "v1.0/golden-replica-k4.dpk",
    "v2.0/golden-space.dpk", "v2.0/golden-time.dpk", "v2.0/golden-elp.dpk", "v2.0/golden-elp-w4.dpk",
    "v2.0/golden-replica-k4.dpk",
]


def cpp_dump(tool, path):
    out = subprocess.run([tool, path], check=True, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    return json.loads(out.stdout)


def compare(name, mine, theirs):
    """A list of what differs (empty when the decoders agree)."""
    bad = []

    def same(what, a, b):
        if a != b:
            where = ""
            if isinstance(a, list) and isinstance(b, list) and len(a) == len(b):
                i = next(i for i in range(len(a)) if a[i] != b[i])
                where = " (first at %d: %r != %r)" % (i, a[i], b[i])
            elif isinstance(a, list) and isinstance(b, list):
                where = " (%d values != %d)" % (len(a), len(b))
            bad.append("%s: %s differs%s" % (name, what, where))

    same("version", mine["version"], theirs["version"])
    same("lossless", mine["lossless"], theirs["lossless"])
    same("triangles", mine["triangles"], theirs["triangles"])
    same("times", mine["times"], theirs["times"])
    for kind in ("verts", "lines", "polys", "strips"):
        same("cells." + kind, mine["cells"][kind], theirs["cells"][kind])
    attrs = [{k: a[k] for k in ("name", "association", "type", "components", "step")} for a in mine["attributes"]]
    same("attributes", attrs, theirs["attributes"])
    same("frame count", len(mine["frames"]), len(theirs["frames"]))
    for g, (a, b) in enumerate(zip(mine["frames"], theirs["frames"])):
        same("frame %d positions" % g, a["positions"], b["positions"])
        same("frame %d attribute count" % g, len(a["attributes"]), len(b["attributes"]))
        for i, (x, y) in enumerate(zip(a["attributes"], b["attributes"])):
            same("frame %d attribute %d integers" % (g, i), x, y)
        for i, (x, y) in enumerate(zip(a["attribute_bits"], b["attribute_bits"])):
            same("frame %d attribute %d values" % (g, i), x, y)
        same("frame %d loose arrays" % g, a["loose"], b["loose"])
    return bad


# ---------------------------------------------------------------------------
# Files made here

def write_obj_frames(directory, vertices, triangles, frames):
    os.makedirs(directory, exist_ok=True)
    for n, xyz in enumerate(frames):
        with open(os.path.join(directory, "f%03d.obj" % n), "w") as f:
            for i in range(vertices):
                f.write("v %.9g %.9g %.9g\n" % tuple(xyz[3 * i:3 * i + 3]))
            for t in triangles:
                f.write("f %d %d %d\n" % (t[0] + 1, t[1] + 1, t[2] + 1))


def grid_mesh(nx, ny, shuffle=False):
    """A grid with a hole, a second component, a degenerate triangle, a
    non-manifold fan and a vertex no triangle uses."""
    pts = [(float(i), float(j)) for j in range(ny) for i in range(nx)]
    tris = []
    for j in range(ny - 1):
        for i in range(nx - 1):
            if (i, j) == (nx // 2, ny // 2):
                continue  # a hole: a border loop
            a = j * nx + i
            tris += [(a, a + 1, a + 1 + nx), (a, a + 1 + nx, a + nx)]
    base = len(pts)
    pts += [(nx + 2.0, 0.0), (nx + 3.0, 0.0), (nx + 2.0, 1.0)]  # a second component
    tris.append((base, base + 1, base + 2))
    tris.append((0, 0, nx + 1))  # degenerate
    tris.append((nx - 1, base, base + 2))  # touches the grid at a corner: a split vertex
    pts.append((50.0, 50.0))  # unused
    n = len(pts)
    if shuffle:  # a numbering unrelated to the triangles: walk-order maps win
        perm = list(range(n))
        seed = 12345
        for i in range(n - 1, 0, -1):
            seed = (seed * 1103515245 + 12345) & 0x7FFFFFFF
            k = seed % (i + 1)
            perm[i], perm[k] = perm[k], perm[i]
        inv = [0] * n
        for old, new in enumerate(perm):
            inv[new] = old
        pts = [pts[inv[v]] for v in range(n)]
        tris = [tuple(perm[v] for v in t) for t in tris]
    return n, pts, tris


def tiled_mesh(n, tile):
    """An n x n grid whose triangles go tile by tile: each tile's first lies
    a few rings from the last tile's last ones (CONN's rings, bit 9)."""
    pts = [(float(i), float(j)) for j in range(n + 1) for i in range(n + 1)]
    tris = []
    for ty in range(0, n, tile):
        for tx in range(0, n, tile):
            for y in range(ty, ty + tile):
                for x in range(tx, tx + tile):
                    a = y * (n + 1) + x
                    tris += [(a, a + 1, a + n + 2), (a, a + n + 2, a + n + 1)]
    return len(pts), pts, tris


def frames_of(pts, phases):
    out = []
    for t in phases:
        xyz = []
        for (x, y) in pts:
            xyz += [x + 0.05 * math.cos(y + t), y, 0.3 * math.sin(0.8 * x + 0.7 * t) + 0.01 * t]
        out.append(xyz)
    return out


def geometric_frames(pts, count):
    """Coordinates that grow geometrically across the grid (a*b/o is exact in
    real arithmetic): the ratio rule, attribute predictor 5, wins."""
    return [[v for (x, y) in pts for v in (math.exp(0.3 * x), math.exp(0.2 * y), math.exp(0.1 * (x + y) + 0.05 * f))]
            for f in range(count)]


def rotating_frames(pts, count):
    """A bent sheet turning rigidly: the Replica rule, attribute predictor 6,
    wins on lossless positions."""
    out = []
    for f in range(count):
        c, s = math.cos(0.3 * f), math.sin(0.3 * f)
        xyz = []
        for (x, y) in pts:
            z = 0.4 * math.sin(0.9 * x) + 0.3 * math.cos(0.7 * y)
            xyz += [c * x - s * z, y, s * x + c * z]
        out.append(xyz)
    return out


def noisy_frames(pts, count):
    out = []
    seed = 99
    for f in range(count):
        xyz = []
        for (x, y) in pts:
            for k, base in enumerate((x, y, 0.0)):
                seed = (seed * 1103515245 + 12345) & 0x7FFFFFFF
                xyz.append(base + (0.5, 0.3, 0.2)[k] * f + 0.2 * (seed / 2.0 ** 31 - 0.5))
        out.append(xyz)
    return out


def generated_cases(dynapack, work):
    """(name, path) of files encoded by the CLI."""
    loop = [0, 1, 2, 3, 0, 1, 2, 3, 1, 5, 6]  # copies 4..8, frame 9 fresh after a copy
    cases = [
        ("elp-loop", False, loop, []),
        ("space-loop", False, loop, ["--predictor", "space"]),
        ("time-k4", False, loop, ["--predictor", "time", "--keyframe-interval", "4"]),
        ("replica-shuffled", True, loop, ["--predictor", "replica"]),
        ("auto-loop", False, loop, ["--predictor", "auto"]),
        ("auto-shuffled-k3", True, loop, ["--predictor", "auto", "--keyframe-interval", "3"]),
        ("lossless-loop", False, loop, ["--lossless"]),
        ("elp-w4", False, [0, 1, 2, 3, 0.01, 1.01, 2.01, 3.01, 4], ["--reference-window", "4"]),
        ("lossless-w4", True, [0, 1, 2, 3, 0.01, 1.01, 2.01, 3.01, 4], ["--lossless", "--reference-window", "4"]),
        ("elp-bits20", True, [0, 0.5, 1, 7, 7.5], ["--bits", "20"]),
    ]
    # Auto positions on a noisy translation: the mean of the neighbours'
    # motion wins (attribute predictor 3).
    cases.append(("auto-noisy", False, "noisy", ["--predictor", "auto"]))
    # 10^4 vertices numbered at random: vertex deltas above 8192 take CONN's
    # Elias-gamma escape (walk-order maps).
    cases.append(("big-shuffled", True, "big", []))
    # Triangles tile by tile: order contexts and rings (2.4, feature bit 9).
    cases.append(("elp-tiled", False, "tiles", []))
    # Lossless positions that grow geometrically: the ratio rule (2.5, bit 11).
    cases.append(("lossless-geometric", False, "geometric", ["--lossless"]))
    # Lossless positions turning rigidly: the Replica rule on floats (2.6, bit 12).
    cases.append(("lossless-rotating", False, "rotating", ["--lossless"]))
    # Auto positions of a steady noisy translation, long enough for the
    # models to reach their finest rates: the encoder names rate cap 7 (2.7,
    # bit 13).
    cases.append(("auto-steady", False, "steady", ["--predictor", "auto"]))
    out = []
    for name, shuffle, phases, options in cases:
        if phases == "tiles":
            n, pts, tris = tiled_mesh(24, 6)
        else:
            n, pts, tris = (grid_mesh(100, 100, shuffle) if phases == "big" else
                            grid_mesh(40, 30, shuffle) if phases == "steady" else grid_mesh(7, 5, shuffle))
        if phases in ("noisy", "steady"):
            frames = noisy_frames(pts, 6 if phases == "noisy" else 8)
        elif phases == "geometric":
            frames = geometric_frames(pts, 4)
        elif phases == "rotating":
            frames = rotating_frames(pts, 4)
        else:
            frames = frames_of(pts, [0, 1] if phases in ("big", "tiles") else phases)
        directory = os.path.join(work, name)
        write_obj_frames(directory, n, tris, frames)
        path = os.path.join(work, name + ".dpk")
        subprocess.run([dynapack, "encode", directory, "-o", path, "-q"] + options, check=True,
                       stdout=subprocess.DEVNULL)
        out.append((name, path))
    return out


# The chunk and varint writers of the reference decoder (it builds piece
# views with them).
chunk = ref.chunk_bytes
varint = ref.varint_bytes


def legacy_file(source, path):
    """source (a 2.0 file of triangles) rewritten as 2.0's VTK writer would
    have: a CELL chunk (quads where two triangles make a fan, a two-point
    polygon, vertex and line cells; plain ids) and arrays in each frame's
    application bytes (a point float32 array in every frame, a field int32
    array stored in frame 0 and "the same" after)."""
    data = open(source, "rb").read()
    decoded = ref.decode(data)
    tris = [decoded["triangles"][3 * t:3 * t + 3] for t in range(len(decoded["triangles"]) // 3)]
    nv = decoded["header"]["vertices"]
    sizes = []
    t = 0
    while t < len(tris):
        if t + 1 < len(tris) and tris[t + 1][0] == tris[t][0] and tris[t + 1][1] == tris[t][2] and len(sizes) % 3:
            sizes.append(4)
            t += 2
        else:
            sizes.append(3)
            t += 1
    sizes.insert(5, 2)  # a polygon of two points, listed apart
    runs = []
    for s in sizes:
        if runs and runs[-1][0] == s:
            runs[-1][1] += 1
        else:
            runs.append([s, 1])

    def plain_list(cells):
        out = varint(len(cells))
        for c in cells:
            out += varint(len(c)) + b"".join(varint(v) for v in c)
        return out

    cell = b"\x01" + varint(len(runs)) + b"".join(varint(s) + varint(c) for s, c in runs)
    cell += plain_list([[3, 4]])  # the small polygon
    cell += plain_list([[0], [5, 9]])  # verts
    cell += plain_list([[1, 2, 3]])  # lines
    cell += plain_list([])  # strips

    def arrays(frame):
        out = b"\x01" + varint(2)
        values = b"".join(struct.pack("<f", 0.5 * frame + 0.25 * p) for p in range(nv))
        out += b"\x00\x00" + varint(4) + b"temp" + b"\x01" + varint(10) + varint(1) + varint(nv) + values
        if frame == 0:
            out += b"\x02\x00" + varint(3) + b"ids" + b"\x00" + varint(6) + varint(2) + varint(3)
            out += b"".join(struct.pack("<i", v) for v in (7, -8, 9, 10, -11, 12))
        else:
            out += b"\x02\x01" + varint(3) + b"ids" + b"\x00" + varint(6) + varint(2) + varint(3)
        return out

    out = bytearray(data[:16])
    offset = 16
    frames = []
    while True:
        tag, payload, nxt = ref.read_chunk(data, offset)
        if tag == "FRAM":
            break
        out += data[offset:nxt]
        offset = nxt
    out += chunk("CELL", cell)
    first = len(out)
    lengths = []
    while True:
        tag, payload, nxt = ref.read_chunk(data, offset)
        if tag != "FRAM":
            break
        r = ref.Bytes(payload)
        index, time_, flags = r.u32(), r.f64(), r.u8()
        head = payload[:13]
        if flags & 4:
            head = payload[:17]
            r.u32()
        r.take(r.u32())  # the old application bytes
        rest = payload[r.pos:]
        extra = arrays(index)
        new = chunk("FRAM", head + struct.pack("<I", len(extra)) + extra + rest)
        lengths.append(len(new))
        out += new
        offset = nxt
    # INDX: the times and copies as they were, the new lengths.
    r = ref.Bytes(payload)
    count, mode = r.u32(), r.u8()
    times = r.take(16 if mode == 1 else 8 * count)
    for _ in range(count):
        r.varint()
    copies = payload[r.pos:]
    index_at = len(out)
    out += chunk("INDX", struct.pack("<IB", count, mode) + times + b"".join(varint(n) for n in lengths) + copies)
    out += chunk("TAIL", struct.pack("<Q", index_at) + b"DPKINDEX")
    with open(path, "wb") as f:
        f.write(out)
    return path


# ---------------------------------------------------------------------------

def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--dump-tool", required=True, help="dynapack-dump-integers")
    parser.add_argument("--dynapack", help="the CLI, to encode the files with copy frames")
    parser.add_argument("--data", default=os.path.join(HERE, "..", "Data"))
    parser.add_argument("--work", help="directory for the files made here (default: a temporary one)")
    args = parser.parse_args()
    if args.work:
        os.makedirs(args.work, exist_ok=True)
        return run(args, args.work)
    with tempfile.TemporaryDirectory(prefix="dpk_reference_") as work:
        return run(args, work)


def run(args, work):

    cases = [(name, os.path.join(args.data, name)) for name in GOLDEN]
    cases.append(("legacy-vtk-2.0 (made from v2.0/golden-elp.dpk)",
                  legacy_file(os.path.join(args.data, "v2.0", "golden-elp.dpk"), os.path.join(work, "legacy.dpk"))))
    if args.dynapack:
        cases += generated_cases(args.dynapack, work)
    else:
        print("note: no --dynapack: copy frames are not covered (no golden file has one)")

    failures = []
    covered = {"copy frames": [], "frames after a copy": [], "reference frames": [], "layouts": set(),
               "predictors": set(), "features": set(), "attributes": 0, "loose arrays": 0}
    started = time.time()
    for name, path in cases:
        t0 = time.time()
        try:
            mine = ref.decode(open(path, "rb").read())
        except ref.FormatError as e:
            failures.append("%s: the reference decoder refuses it: %s" % (name, e))
            continue
        theirs = cpp_dump(args.dump_tool, path)
        bad = compare(name, mine, theirs)
        failures += bad
        h = mine["header"]
        copies = mine["copies"]
        if copies:
            covered["copy frames"].append(name)
        if any(str(int(g) + 1) not in copies and int(g) + 1 < len(mine["frames"]) for g in copies):
            covered["frames after a copy"].append(name)
        if mine["references"]:
            covered["reference frames"].append(name)
        f = h["features"]
        covered["layouts"].add("adjacent" if f & 32 else "input" if f & 2 else "walk")
        covered["predictors"].add(h["predictor"])
        covered["features"] |= {b for b in range(21) if f >> b & 1}
        covered["attributes"] += len(mine["attributes"])
        covered["loose arrays"] += sum(len(fr["loose"]) for fr in mine["frames"])
        print("%-50s %s  %2d frames, copies %-24s %.1f s" % (
            name, "ok  " if not bad else "FAIL", len(mine["frames"]),
            ",".join("%s<-%s" % (g, s) for g, s in copies.items()) or "none", time.time() - t0))
    print("covered: layouts %s; predictors %s; feature bits %s; %d attributes; %d loose arrays" % (
        sorted(covered["layouts"]), sorted(covered["predictors"]), sorted(covered["features"]),
        covered["attributes"], covered["loose arrays"]))
    print("attribute predictors: %s; the Replica rule on %s; rate caps %s; the velocity rule on %s; "
          "the trend rule on %s" % (
              sorted(ref.ATTRIBUTE_PREDICTORS_SEEN), sorted(str(v) for v in ref.REPLICA_VALUES_SEEN),
              sorted(ref.RATE_CAPS_SEEN), sorted(str(v) for v in ref.VELOCITY_TARGETS_SEEN),
              sorted(str(v) for v in ref.TRENDS_SEEN)))
    if args.dynapack and not {2, 3, 4, 5, 6} <= ref.ATTRIBUTE_PREDICTORS_SEEN:
        failures.append("attribute predictors %s are not all covered" % sorted({2, 3, 4, 5, 6} - ref.ATTRIBUTE_PREDICTORS_SEEN))
    if not {None, 32} <= ref.VELOCITY_TARGETS_SEEN:  # golden-fields-velocity{,-lossless}.dpk
        failures.append("the velocity rule (attribute predictor 7) did not predict both steps and floats")
    if not (None in ref.TRENDS_SEEN and ref.TRENDS_SEEN & {32, 64}):  # the 2.11 golden files
        failures.append("the trend rule (2.11) did not predict both steps and floats")
    print("value tables (2.12): %s" % sorted(ref.VALUE_TABLES_SEEN))
    print("attribute frames on shared streams (2.13): %d" % ref.SHARED_STREAMS_SEEN[0])
    if not ref.SHARED_STREAMS_SEEN[0]:  # the 2.13 golden files
        failures.append("no attribute was decoded from a frame's shared stream (2.13)")
    print("attribute frames by the kinematic rule (2.14): %d" % ref.KINEMATIC_SEEN[0])
    if not ref.KINEMATIC_SEEN[0]:  # golden-fields-velocity{,-lossless}.dpk
        failures.append("no attribute was decoded by the kinematic rule (2.14)")
    if not {t for t, _ in ref.VALUE_TABLES_SEEN} & {8, 9}:  # golden-fields-lossless.dpk's points
        failures.append("no frame of lossless floats was decoded on a value table (2.12)")
    if args.dynapack and not (None in ref.REPLICA_VALUES_SEEN and ref.REPLICA_VALUES_SEEN & {32, 64}):
        failures.append("the Replica rule did not read both floats and integers")
    if args.dynapack and not {5, 7} <= ref.RATE_CAPS_SEEN:
        failures.append("rate caps %s are not all covered" % sorted({5, 7} - ref.RATE_CAPS_SEEN))
    print("still blocks (2.9): %d still, %d coded" % (ref.STILL_BLOCKS_SEEN[1], ref.STILL_BLOCKS_SEEN[0]))
    if not (ref.STILL_BLOCKS_SEEN[1] and ref.STILL_BLOCKS_SEEN[0]):  # the 2.9 golden files have both
        failures.append("still blocks were not decoded both still and coded")
    print("copy frames in: %s" % (", ".join(covered["copy frames"]) or "none"))
    print("coded frames after a copy in: %s" % (", ".join(covered["frames after a copy"]) or "none"))
    print("reference frames in: %s" % (", ".join(covered["reference frames"]) or "none"))
    print("%.1f s in all" % (time.time() - started))
    for line in failures:
        print(line, file=sys.stderr)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
