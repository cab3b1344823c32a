#!/usr/bin/python3
"""Plot one run of `balsim run` (its trajectory.csv and events.csv) to two PNGs.

Usage: plot_run.py OUTPUT_DIR
  OUTPUT_DIR/trajectory.png  altitude above sea level vs downrange (horizontal distance from the
                             launch point, sqrt(x^2 + y^2) in F_I) and the ground track (y vs x, F_I)
  OUTPUT_DIR/flight.png      speed and Mach, dynamic pressure, angle of attack and sideslip, body
                             rates p, q, r vs time; every event of events.csv marked
Exit 0 written; 3 matplotlib is missing (the caller says so); 1 any other failure.
Each PNG is written to a temporary file in the same directory and renamed (atomic), mode 0644
(less the umask)."""
import csv
import math
import os
import sys
import tempfile


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    def col(name):
        return [float(r[name]) if r[name] != "" else math.nan for r in rows]
    return rows, col


def save_atomic(fig, out):
    d = os.path.dirname(os.path.abspath(out))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        umask = os.umask(0)
        os.umask(umask)
        os.chmod(tmp, 0o666 & ~umask)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 1
    d = argv[1]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is missing", file=sys.stderr)
        return 3
    _, col = read_csv(os.path.join(d, "trajectory.csv"))
    events, _ = read_csv(os.path.join(d, "events.csv"))
    title = os.path.basename(os.path.abspath(d))
    summary = os.path.join(d, "summary.json")
    if os.path.exists(summary):
        import json
        with open(summary) as f:
            s = json.load(f)
        title = "%s (%s%s)" % (s.get("vehicle", title), s.get("integrator", "?"),
                               ", case " + s["case"] if "case" in s else "")
    t, x, y, alt = col("t [s]"), col("x [m]"), col("y [m]"), col("altitude [m]")
    down = [math.hypot(a, b) for a, b in zip(x, y)]

    fig, ax = plt.subplots(1, 2, figsize=(12, 5))
    ax[0].plot([v / 1000 for v in down], [v / 1000 for v in alt])
    ax[0].set_xlabel("downrange sqrt(x^2 + y^2) [km]")
    ax[0].set_ylabel("altitude above sea level [km]")
    ax[0].set_title("trajectory")
    ax[1].plot([v / 1000 for v in x], [v / 1000 for v in y])
    ax[1].plot([x[-1] / 1000], [y[-1] / 1000], "x", color="C3", label="end (x %.0f m, y %.0f m)" % (x[-1], y[-1]))
    ax[1].plot([0], [0], "o", color="k", label="launch")
    ax[1].set_xlabel("x (F_I) [km]")
    ax[1].set_ylabel("y (F_I) [km]")
    ax[1].set_title("ground track")
    ax[1].set_aspect("equal", adjustable="datalim")
    ax[1].legend()
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    save_atomic(fig, os.path.join(d, "trajectory.png"))
    plt.close(fig)

    fig, ax = plt.subplots(4, 1, sharex=True, figsize=(10, 11))
    ax[0].plot(t, col("speed [m/s]"), label="ground speed")
    ax[0].plot(t, col("airspeed [m/s]"), "--", label="airspeed")
    ax[0].set_ylabel("speed [m/s]")
    ax[0].legend(loc="upper right")
    mach = ax[0].twinx()
    mach.plot(t, col("mach [-]"), color="C2", alpha=0.6)
    mach.set_ylabel("Mach [-]", color="C2")
    ax[1].plot(t, [v / 1000 for v in col("qbar [Pa]")])
    ax[1].set_ylabel("dynamic pressure [kPa]")
    ax[2].plot(t, col("alpha [deg]"), label="alpha")
    ax[2].plot(t, col("beta [deg]"), label="beta")
    ax[2].set_ylabel("angle [deg]")
    ax[2].legend(loc="upper right")
    for n in ("p", "q", "r"):
        ax[3].plot(t, col(n + " [deg/s]"), label=n)
    ax[3].set_ylabel("body rate [deg/s]")
    ax[3].set_xlabel("t [s]")
    ax[3].legend(loc="upper right")
    shown = set()
    for e in events:
        name, te = e["event"], float(e["t [s]"])
        kind = name.split(":")[0]
        if kind in ("max_mach", "max_qbar"):
            continue
        for a in ax:
            a.axvline(te, color="0.5", lw=0.7, ls=":")
        ax[0].annotate(name, (te, 1.0), xycoords=("data", "axes fraction"), rotation=90,
                       fontsize=7, va="top", ha="right", color="0.3")
        shown.add(kind)
    for a in ax:
        a.grid(True, alpha=0.3)
    fig.suptitle(title + ": events dotted")
    fig.tight_layout()
    save_atomic(fig, os.path.join(d, "flight.png"))
    plt.close(fig)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
