#!/usr/bin/python3
"""Plots the runs of one `hyfcq experiment` (written by the experiment itself).

usage: tools/plot_experiment.py tracking DIR TITLE
       tools/plot_experiment.py mission DIR SCENARIO.yaml TITLE

tracking: DIR/seed*.csv of tracking_recorder (circle / lemniscate / suite curves). Writes
  DIR/top_view.png (reference vs ground truth, every seed) and DIR/errors.png (position and yaw
  error versus time: every run faint, the median over runs and the band up to the p90; the
  shaded part is the lead-in / lead-out that the whole-run metrics include and the curve-only
  ones leave out).
mission: DIR/seed*.csv of mission_monitor (lateral-goal cell, ablation row, wall, channels,
  suite goals). Writes DIR/top_view.png (obstacles, reference where tracked, ground truth,
  airborne part) and DIR/errors.png (x-y position error versus time while a tracker follows the
  trajectory; every run faint, median and p90 over runs).
"""
import csv
import glob
import math
import os
import re
import sys

import matplotlib
import numpy as np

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


BIN_S = 0.05  # time bins of the spread across runs (sim_status comes at 20 Hz or faster)


def spread(ax, series, color):
    """Median and p90 over runs per time bin of [(t, e), ...] lists (NaN = not judged)."""
    bins = {}
    for pts in series:
        seen = set()
        for t, e in pts:
            k = int(round(t / BIN_S))
            if k in seen or not math.isfinite(e):
                continue
            seen.add(k)
            bins.setdefault(k, []).append(e)
    if not bins:
        return
    keys = sorted(k for k in bins if len(bins[k]) * 2 >= len(series))  # most runs still there
    if not keys:
        return
    t = np.array(keys) * BIN_S
    med = np.array([np.median(bins[k]) for k in keys])
    p90 = np.array([np.percentile(bins[k], 90) for k in keys])
    ax.fill_between(t, med, p90, color=color, alpha=0.25, lw=0, label="median to p90 over runs")
    ax.plot(t, med, color=color, lw=1.5, label="median over runs")


def label_top_view(ax, title):
    """Equal axes in metres, the title and the legend of a top view."""
    ax.set_aspect("equal")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.set_title(title)
    ax.legend(loc="best", fontsize=7)


def save(d, top_view, errors):
    """Writes the two figures of an experiment into d: top_view.png and errors.png."""
    for fg, name in ((top_view, "top_view.png"), (errors, "errors.png")):
        fg.tight_layout()
        fg.savefig(os.path.join(d, name), dpi=110)
        print(f"wrote {os.path.join(d, name)}")


def tracking(d, title):
    files = seed_files(d)
    if not files:
        print(f"plot_experiment: no seed*.csv in {d}", file=sys.stderr)
        return 1
    fig, top = plt.subplots(figsize=(7, 6))
    fig2, (ep, ey) = plt.subplots(2, 1, figsize=(9, 6), sharex=True)
    pos_runs, yaw_runs = [], []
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
        pos = [math.hypot(r["x"] - r["ref_x"], r["y"] - r["ref_y"]) for r in rows]
        yaw = [abs(wrap(r["yaw"] - r["ref_yaw"])) for r in rows]
        ep.plot(t, pos, lw=0.6, color="0.5", alpha=0.35)
        ey.plot(t, yaw, lw=0.6, color="0.5", alpha=0.35)
        pos_runs.append(list(zip(t, pos)))
        yaw_runs.append(list(zip(t, yaw)))
        if i == 0 and "in_curve" in rows[0]:
            for ax in (ep, ey):
                for r0, r1 in zip(rows, rows[1:]):
                    if not r0["in_curve"]:
                        ax.axvspan(r0["t_s"], r1["t_s"], color="0.9", lw=0)
    label_top_view(top, f"{title}: reference vs ground truth ({len(files)} runs)")
    spread(ep, pos_runs, "tab:blue")
    spread(ey, yaw_runs, "tab:blue")
    ep.legend(loc="upper right", fontsize=7)
    ep.set_ylabel("position error [m]")
    ey.set_ylabel("|yaw error| [rad]")
    ey.set_xlabel("t [s] (grey: lead-in / lead-out, in the whole-run metrics, not in the curve-only ones)")
    ep.set_title(f"{title}: errors against ground truth ({len(files)} runs, faint: each run)")
    save(d, fig, fig2)
    return 0


def mission(d, scenario, title):
    files = seed_files(d)
    if not files:
        print(f"plot_experiment: no seed*.csv in {d}", file=sys.stderr)
        return 1
    fig, top = plt.subplots(figsize=(8, 7))
    draw_scenario(top, scenario)
    fig2, ep = plt.subplots(figsize=(9, 4))
    err_runs = []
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
        t = [r["t_s"] for r in rows]
        err = [math.hypot(r["x"] - r["ref_x"], r["y"] - r["ref_y"]) if r["tracking"] else math.nan
               for r in rows]
        ep.plot(t, err, lw=0.6, color=line.get_color(), alpha=0.35)
        err_runs.append(list(zip(t, err)))
    label_top_view(top, f"{title}: top view ({len(files)} runs; dots: airborne)")
    spread(ep, err_runs, "black")
    ep.legend(loc="upper right", fontsize=7)
    ep.set_xlabel("t [s]")
    ep.set_ylabel("x-y error [m]")
    ep.set_title(f"{title}: tracking error while a tracker follows the trajectory")
    save(d, fig, fig2)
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
