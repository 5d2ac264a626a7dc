#!/usr/bin/python3
"""Plots a mission recorded by the mission_monitor component.

usage: tools/plot_mission.py MISSION.csv SCENARIO.yaml OUT.png

Top view with the scenario's obstacles, the reference and the actual (ground-truth) path,
and x / y / z versus time with the reference (like the paper's Fig. 12).
"""
import csv
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib.patches import Circle, Rectangle  # noqa: E402

try:
    import yaml  # python3-yaml comes with matplotlib's Debian dependencies on most systems
except ImportError:  # pragma: no cover
    yaml = None


def load_rows(path):
    rows = []
    with open(path, newline="") as f:
        for r in csv.DictReader(f):
            rows.append({k: (r[k] if k == "state" else float(r[k])) for k in r})
    return rows


def draw_scenario(ax, path):
    if yaml is None or not path:
        return
    with open(path) as f:
        s = yaml.safe_load(f) or {}
    for b in s.get("boxes", []) or []:
        if "min_m" in b:
            lo, hi = b["min_m"], b["max_m"]
        elif "center_m" in b:
            c, size = b["center_m"], b["size_m"]
            lo = [c[i] - size[i] / 2 for i in range(3)]
            hi = [c[i] + size[i] / 2 for i in range(3)]
        else:
            continue
        tall = hi[2] > 1.0
        ax.add_patch(Rectangle((lo[0], lo[1]), hi[0] - lo[0], hi[1] - lo[1],
                               color="0.35" if tall else "0.7", alpha=0.8, zorder=1))
    for c in s.get("cylinders", []) or []:
        center = c.get("center_xy_m")
        if center is None:
            continue
        tall = c.get("z_max_m", 1.0) > 1.0
        ax.add_patch(Circle((center[0], center[1]), c.get("radius_m", 0.1),
                            color="0.35" if tall else "0.7", zorder=1))
    for g in s.get("goals_m", []) or []:
        ax.plot(g[0], g[1], marker="*", markersize=14, color="tab:green", zorder=5)


def main(argv):
    if len(argv) != 4 or argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0 if len(argv) > 1 and argv[1] in ("-h", "--help") else 2
    rows = load_rows(argv[1])
    if not rows:
        print(f"plot_mission: {argv[1]} has no rows", file=sys.stderr)
        return 1
    t = [r["t_s"] for r in rows]
    fig = plt.figure(figsize=(12, 8))
    top = fig.add_subplot(1, 2, 1)
    draw_scenario(top, argv[2])
    # The reference only where a tracker follows it (not during morphing, take-off, landing).
    for r in rows:
        if not r["tracking"]:
            r["ref_x"] = r["ref_y"] = r["ref_z"] = math.nan
    ref = [(r["ref_x"], r["ref_y"]) for r in rows if not math.isnan(r["ref_x"])]
    if ref:
        top.plot([r["ref_x"] for r in rows], [r["ref_y"] for r in rows], "--", color="tab:red",
                 label="reference (tracked)", zorder=2)
    top.plot([r["x"] for r in rows], [r["y"] for r in rows], color="tab:blue", label="actual", zorder=3)
    air = [r for r in rows if r["z"] > 0.2]
    if air:
        top.scatter([r["x"] for r in air], [r["y"] for r in air], s=4, color="tab:orange", label="airborne", zorder=4)
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title("top view")
    top.legend(loc="best")
    for i, axis in enumerate(("x", "y", "z")):
        ax = fig.add_subplot(3, 2, 2 * (i + 1))
        ax.plot(t, [r[axis] for r in rows], color="tab:blue", label="actual")
        ax.plot(t, [r["ref_" + axis] for r in rows], "--", color="tab:red", label="reference")
        ax.set_ylabel(f"{axis} [m]")
        if i == 2:
            ax.set_xlabel("t [s]")
        if i == 0:
            ax.legend(loc="best")
    fig.tight_layout()
    fig.savefig(argv[3], dpi=110)
    print(f"wrote {argv[3]}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
