#!/usr/bin/env python3
"""Rate-distortion plots of dynapack-bench rows (its --json output).

Writes rd_max_error.png (bpvf against max abs error) and rd_kg_error.png
(bpvf against KG error) into OUT_DIR: one curve per method, log scales.
Needs matplotlib (Debian: python3-matplotlib).

usage: plot_rd.py BENCH.json OUT_DIR [--title TEXT]
"""
import argparse
import json
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")  # no display on CI machines
import matplotlib.pyplot as plt  # noqa: E402


def curve_name(row):
    """The method, plus the delta order or Dynapack's reference window: order 1
    and order 2 are two curves, and so are windows 1 and 32."""
    variant = re.search(r"(order|window) \d+", row["setting"])
    return row["method"] + (" " + variant.group(0) if variant else "")


def curves(rows):
    """Rows grouped by curve, in first-seen order, each sorted by rate."""
    by_curve = {}
    for row in rows:
        if "failure" in row:
            continue
        by_curve.setdefault(curve_name(row), []).append(row)
    return {name: sorted(r, key=lambda row: row["bpvf"]) for name, r in by_curve.items()}


def colour(index):
    """20 distinct colours (more curves than the default cycle's 10): the dark
    half of tab20's pairs first, then the light half."""
    palette = plt.get_cmap("tab20").colors
    dark_first = palette[0::2] + palette[1::2]
    return dark_first[index % len(dark_first)]


def plot(rows, error_key, error_label, path, title):
    figure, axes = plt.subplots(figsize=(9, 6), dpi=110)
    for index, (method, points) in enumerate(curves(rows).items()):
        # Log scales cannot show an exact reconstruction (error 0).
        points = [p for p in points if p[error_key] and p[error_key] > 0]
        if not points:
            continue
        dynapack = method.startswith("dynapack-")
        axes.plot([p["bpvf"] for p in points], [p[error_key] for p in points],
                  marker="o" if dynapack else "s", markersize=4,
                  linewidth=2.0 if dynapack else 1.0,
                  linestyle="-" if dynapack else "--", color=colour(index), label=method)
    axes.set_xscale("log")
    axes.set_yscale("log")
    axes.set_xlabel("bits per vertex per frame (bpvf)")
    axes.set_ylabel(error_label)
    axes.set_title(title)
    axes.grid(True, which="both", alpha=0.3)
    axes.legend(fontsize=8, ncol=2)
    figure.tight_layout()
    figure.savefig(path)
    plt.close(figure)
    if not os.path.getsize(path):
        sys.exit(f"plot_rd.py: {path} is empty")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("json_path")
    parser.add_argument("out_dir")
    parser.add_argument("--title", default="dynapack-bench")
    args = parser.parse_args()
    with open(args.json_path) as f:
        rows = json.load(f)
    if not rows:
        sys.exit("plot_rd.py: no rows")
    os.makedirs(args.out_dir, exist_ok=True)
    plot(rows, "max_error", "max abs error", os.path.join(args.out_dir, "rd_max_error.png"),
         args.title)
    plot(rows, "kg_error", "KG error (%)", os.path.join(args.out_dir, "rd_kg_error.png"),
         args.title)


if __name__ == "__main__":
    main()
