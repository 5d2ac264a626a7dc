#!/usr/bin/python3
"""Plots the runs of one `hyfcq experiment` (written by the experiment itself).

usage: tools/plot_experiment.py tracking DIR TITLE
       tools/plot_experiment.py mission DIR SCENARIO.yaml TITLE

tracking: DIR/seed*.csv of tracking_recorder (circle / lemniscate). Writes DIR/top_view.png
  (reference vs ground truth, every seed) and DIR/errors.png (position and yaw error versus
  time; the shaded part is the lead-in / lead-out that the metrics do not judge).
mission: DIR/seed*.csv of mission_monitor (lateral-goal cell, wall, channels). Writes
  DIR/top_view.png (obstacles, reference where tracked, ground truth, airborne part) and
  DIR/errors.png (x-y position error versus time while a tracker follows the trajectory).
"""
import csv
import glob
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from plot_mission import draw_scenario  # noqa: E402


def seed_files(d):
    files = glob.glob(os.path.join(d, "seed*.csv"))
    return sorted(files, key=lambda f: int(re.sub(r"\D", "", os.path.basename(f)) or 0))


def load(path):
    with open(path, newline="") as f:
        return [{k: (v if k == "state" else float(v)) for k, v in r.items()} for r in csv.DictReader(f)]


def wrap(a):
    return math.atan2(math.sin(a), math.cos(a))


def tracking(d, title):
    files = seed_files(d)
    if not files:
        print(f"plot_experiment: no seed*.csv in {d}", file=sys.stderr)
        return 1
    fig, top = plt.subplots(figsize=(7, 6))
    fig2, (ep, ey) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    for i, f in enumerate(files):
        rows = load(f)
        if not rows:
            continue
        label = os.path.basename(f)[:-4]
        if i == 0:
            top.plot([r["ref_x"] for r in rows], [r["ref_y"] for r in rows], "--", color="tab:red",
                     label="reference", zorder=3)
        top.plot([r["x"] for r in rows], [r["y"] for r in rows], lw=0.8, alpha=0.8, label=label)
        t = [r["t_s"] for r in rows]
        ep.plot(t, [math.hypot(r["x"] - r["ref_x"], r["y"] - r["ref_y"]) for r in rows], lw=0.8)
        ey.plot(t, [abs(wrap(r["yaw"] - r["ref_yaw"])) for r in rows], lw=0.8)
        if i == 0 and "in_curve" in rows[0]:
            for ax in (ep, ey):
                for r0, r1 in zip(rows, rows[1:]):
                    if not r0["in_curve"]:
                        ax.axvspan(r0["t_s"], r1["t_s"], color="0.9", lw=0)
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(f"{title}: reference vs ground truth ({len(files)} runs)")
    top.legend(loc="best", fontsize=7)
    ep.set_ylabel("position error [m]")
    ey.set_ylabel("|yaw error| [rad]")
    ey.set_xlabel("t [s] (grey: lead-in / lead-out, not judged)")
    ep.set_title(f"{title}: errors against ground truth")
    for fg, name in ((fig, "top_view.png"), (fig2, "errors.png")):
        fg.tight_layout()
        fg.savefig(os.path.join(d, name), dpi=110)
        print(f"wrote {os.path.join(d, name)}")
    return 0


def mission(d, scenario, title):
    files = seed_files(d)
    if not files:
        print(f"plot_experiment: no seed*.csv in {d}", file=sys.stderr)
        return 1
    fig, top = plt.subplots(figsize=(8, 7))
    draw_scenario(top, scenario)
    fig2, ep = plt.subplots(figsize=(9, 4))
    for i, f in enumerate(files):
        rows = load(f)
        if not rows:
            continue
        label = os.path.basename(f)[:-4]
        ref = [(r["ref_x"], r["ref_y"]) if r["tracking"] else (math.nan, math.nan) for r in rows]
        top.plot([p[0] for p in ref], [p[1] for p in ref], "--", color="tab:red", lw=0.8,
                 label="reference (tracked)" if i == 0 else None, zorder=2)
        line, = top.plot([r["x"] for r in rows], [r["y"] for r in rows], lw=0.8, label=label, zorder=3)
        air = [r for r in rows if r["z"] > 0.2]
        if air:
            top.scatter([r["x"] for r in air], [r["y"] for r in air], s=2, color=line.get_color(), zorder=4)
        ep.plot([r["t_s"] for r in rows],
                [math.hypot(r["x"] - r["ref_x"], r["y"] - r["ref_y"]) if r["tracking"] else math.nan
                 for r in rows], lw=0.8, color=line.get_color())
    top.set_aspect("equal")
    top.set_xlabel("x [m]")
    top.set_ylabel("y [m]")
    top.set_title(f"{title}: top view ({len(files)} runs; dots: airborne)")
    top.legend(loc="best", fontsize=7)
    ep.set_xlabel("t [s]")
    ep.set_ylabel("x-y error [m]")
    ep.set_title(f"{title}: tracking error while a tracker follows the trajectory")
    for fg, name in ((fig, "top_view.png"), (fig2, "errors.png")):
        fg.tight_layout()
        fg.savefig(os.path.join(d, name), dpi=110)
        print(f"wrote {os.path.join(d, name)}")
    return 0


def main(argv):
    if len(argv) > 1 and argv[1] in ("-h", "--help"):
        print(__doc__.strip())
        return 0
    if len(argv) == 4 and argv[1] == "tracking":
        return tracking(argv[2], argv[3])
    if len(argv) == 5 and argv[1] == "mission":
        return mission(argv[2], argv[3], argv[4])
    print(__doc__.strip(), file=sys.stderr)
    return 2


if __name__ == "__main__":
    sys.exit(main(sys.argv))
