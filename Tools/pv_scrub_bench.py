"""Scrubbing speed in pvpython: a .dpk against a .pvd of zlib .vtp files.

Saves the chicken animation both ways (the .dpk through the plugin's writer,
from the .pvd), then, in the same run, times stepping through every frame
with UpdatePipeline(t) on a fresh reader of each, forward and backward, and
prints time and size for both. Best of --repeat runs.

  pvpython Tools/pv_scrub_bench.py --plugin <build>/lib/paraview-5.11/plugins/Dynapack/Dynapack.so \
      [--archive ../shared/data/chicken-crossing-obj.tar.xz] [--work /tmp/dpk-bench]
"""
import argparse
import os
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "Testing", "Python"))
import chicken_frames  # noqa: E402

from paraview.simple import Delete, LoadPlugin, OpenDataFile, SaveData  # noqa: E402


def scrub_seconds(path, times, order, repeat):
    """Best time to UpdatePipeline at every time, in `order`, on a new reader."""
    best = float("inf")
    for _ in range(repeat):
        reader = OpenDataFile(path)
        reader.UpdatePipelineInformation()
        start = time.perf_counter()
        for index in order:
            reader.UpdatePipeline(times[index])
        best = min(best, time.perf_counter() - start)
        Delete(reader)
    return best


def main():
    parser = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    parser.add_argument("--plugin", required=True, help="Dynapack.so of the ParaView plugin")
    parser.add_argument("--archive", default=os.path.join(
        HERE, "..", "..", "shared", "data", "chicken-crossing-obj.tar.xz"))
    parser.add_argument("--work", default="/tmp/dpk-scrub-bench")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--bits", type=int, default=12)
    parser.add_argument("--keyframe-interval", type=int, default=0)
    args = parser.parse_args()

    LoadPlugin(args.plugin, remote=False, ns=globals())
    paths = chicken_frames.unpack(args.archive, os.path.join(args.work, "obj"))
    frames, triangles = chicken_frames.read_animation(paths)
    times = chicken_frames.frame_times(len(frames))
    pvd, pvd_bytes = chicken_frames.write_pvd(frames, triangles, times,
                                              os.path.join(args.work, "pvd"))
    dpk = os.path.join(args.work, "chicken.dpk")
    series = OpenDataFile(pvd)
    SaveData(dpk, proxy=series, QuantizationBits=args.bits,
             KeyframeInterval=args.keyframe_interval)
    Delete(series)
    dpk_bytes = os.path.getsize(dpk)

    forward = list(range(len(times)))
    backward = forward[::-1]
    results = {}
    for name, path in (("pvd", pvd), ("dpk", dpk)):
        results[name] = (scrub_seconds(path, times, forward, args.repeat),
                         scrub_seconds(path, times, backward, args.repeat))

    print("chicken: %d frames, %d vertices, %d triangles; .dpk at %d bits, keyframe interval %d"
          % (len(frames), frames.shape[1], len(triangles), args.bits, args.keyframe_interval))
    print("%-28s %12s %14s %14s" % ("", "bytes", "forward s", "backward s"))
    for name, label, size in (("pvd", ".pvd + zlib .vtp", pvd_bytes), ("dpk", ".dpk", dpk_bytes)):
        fwd, bwd = results[name]
        print("%-28s %12d %14.3f %14.3f" % (label, size, fwd, bwd))
    print("dpk vs pvd: %.1fx smaller, %.2fx faster forward, %.2fx faster backward"
          % (pvd_bytes / dpk_bytes, results["pvd"][0] / results["dpk"][0],
             results["pvd"][1] / results["dpk"][1]))


if __name__ == "__main__":
    main()
