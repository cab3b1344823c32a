#!/usr/bin/python3
"""Plots of a `balsim converge` study (called by the command; runs on its own too).

Usage: plot_convergence.py CONVERGENCE_CSV OUTPUT_DIR

Writes OUTPUT_DIR/error_vs_step.png  (log-log error vs burn step dt for the fixed-step
methods, with reference slopes 1, 2 and 4; CVODE at its mean step flight_time/steps) and
OUTPUT_DIR/work_precision.png (error vs right-hand-side evaluations, every method).
Four panels each: max position error, max velocity error over the trajectory, range and
apogee error. Errors not above the reference's own estimated error (`*_below_floor` = 1)
are drawn as open markers at that bound; the reference's error is the dotted line.
Each PNG is written to a temporary file and renamed (atomic). Exit 0 on success.
Needs Debian's python3-matplotlib and python3-numpy (scripts/setup.sh installs them).
"""
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

PANELS = [
    ("trajectory_position_m", "max position error over the grid [m]"),
    ("trajectory_velocity_mps", "max velocity error over the grid [m/s]"),
    ("range_m", "range error [m]"),
    ("apogee_m", "apogee error [m]"),
]
STYLE = {
    "rk4": dict(color="tab:blue", marker="o"),
    "rk4-unaligned": dict(color="tab:orange", marker="s"),
    "legacy": dict(color="tab:green", marker="^"),
    "legacy-classic": dict(color="tab:purple", marker="v"),
    "cvode": dict(color="tab:red", marker="D"),
    "erk": dict(color="tab:gray", marker="P"),
}
ADAPTIVE = ("cvode", "erk")  # tolerance sweeps: plotted against their mean step
EXTRA = [dict(color=c, marker="x") for c in ("tab:brown", "tab:pink", "tab:olive", "tab:cyan")]


def methods_of(rows):
    """Methods in CSV order, each with a style."""
    out = []
    for r in rows:
        if r["role"] == "run" and r["method"] not in [m for m, _ in out]:
            style = STYLE.get(r["method"]) or EXTRA[len(out) % len(EXTRA)]
            out.append((r["method"], style))
    return out


def num(s):
    try:
        x = float(s)
    except (TypeError, ValueError):
        return math.nan
    return x


def load(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def series(rows, method, key, xfun):
    """(x, err, below) for the finished runs of one method with an error for `key`."""
    out = []
    for r in rows:
        if r["role"] != "run" or r["method"] != method or r["status"] not in ("ok", "time_limit"):
            continue
        x, e = xfun(r), num(r[key + "_err"])
        if math.isfinite(x) and x > 0 and math.isfinite(e) and e > 0:
            out.append((x, e, r[key + "_below_floor"] == "1"))
    return out


def mean_step(r):
    steps = num(r["steps"])
    t = num(r["flight_time_s"])
    return t / steps if steps > 0 else math.nan


def draw(ax, pts, label, style, slopes=False):
    if not pts:
        return
    xs = [p[0] for p in pts]
    es = [p[1] for p in pts]
    ax.plot(xs, es, linestyle="-", linewidth=1, color=style["color"], label=label)
    for x, e, below in pts:
        ax.plot([x], [e], linestyle="none", marker=style["marker"], color=style["color"],
                markerfacecolor="none" if below else style["color"], markersize=5)


def reference_slopes(ax, rows, key):
    pts = []
    for m in {r["method"] for r in rows if r["role"] == "run" and r["method"] not in ADAPTIVE}:
        pts += [p for p in series(rows, m, key, lambda r: num(r["dt_burn_s"])) if not p[2]]
    if not pts:
        return
    x0 = max(p[0] for p in pts)
    e0 = math.exp(sum(math.log(p[1]) for p in pts) / len(pts))
    xs = [min(p[0] for p in pts), x0]
    for k, ls in ((1, ":"), (2, "--"), (4, "-.")):
        ax.plot(xs, [e0 * (x / x0) ** k for x in xs], color="grey", linestyle=ls, linewidth=0.8,
                label=f"slope {k}")


def floor_line(ax, rows, key):
    for r in rows:
        if r["role"] == "reference":
            f = num(r[key + "_err"])
            if math.isfinite(f) and f > 0:
                ax.axhline(f, color="black", linestyle=":", linewidth=0.8, label="reference error")
            return


def figure(rows, title, xlabel, xfun_for, fname, outdir, slopes):
    fig, axes = plt.subplots(2, 2, figsize=(12, 9))
    for ax, (key, ylabel) in zip(axes.flat, PANELS):
        for m, style in methods_of(rows):
            xf = xfun_for(m)
            if xf is None:
                continue
            lab = m + (" (mean step)" if m in ADAPTIVE and slopes else "")
            draw(ax, series(rows, m, key, xf), lab, style)
        if slopes:
            reference_slopes(ax, rows, key)
        floor_line(ax, rows, key)
        ax.set_xscale("log")
        ax.set_yscale("log")
        ax.set_xlabel(xlabel)
        ax.set_ylabel(ylabel)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(title + "\nopen markers: not above the reference's estimated error (drawn at that bound)",
                 fontsize=10)
    fig.tight_layout()
    tmp = os.path.join(outdir, f".{fname}.tmp.{os.getpid()}.png")
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, os.path.join(outdir, fname))


def main(argv):
    if len(argv) != 3:
        print(__doc__, file=sys.stderr)
        return 2
    rows = load(argv[1])
    outdir = argv[2]
    os.makedirs(outdir, exist_ok=True)
    if not any(r["role"] == "run" for r in rows):
        print("plot_convergence: no runs in " + argv[1], file=sys.stderr)
        return 1
    figure(rows, "error vs step size (fixed-step: burn step dt; CVODE: mean step)", "step [s]",
           lambda m: mean_step if m in ADAPTIVE else (lambda r: num(r["dt_burn_s"])), "error_vs_step.png", outdir,
           True)
    figure(rows, "work-precision: error vs right-hand-side evaluations", "RHS evaluations",
           lambda m: (lambda r: num(r["rhs_evals"])), "work_precision.png", outdir, False)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
