#!/usr/bin/python3
"""Plots of balsim's dispersion studies (docs/dispersion.md). Debian's python3 + matplotlib.

  plot_footprint.py montecarlo DIR          DIR/samples.csv, stats.json [, linear.json]
                                            -> DIR/footprint.png, DIR/histograms.png
  plot_footprint.py envelope DIR [MCDIR]    DIR/envelope.json [, MCDIR/samples.csv, stats.json]
                                            -> DIR/envelope.png
Every file is written to a temporary name and renamed (a reader never sees half a file).
"""
import csv
import json
import math
import os
import sys

try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:  # exit 3: the CLI says python3-matplotlib is missing
    sys.exit(3)


def save(fig, path):
    tmp = path + ".tmp.%d.png" % os.getpid()
    fig.savefig(tmp, dpi=110)
    plt.close(fig)
    os.replace(tmp, path)


def read_samples(d):
    with open(os.path.join(d, "samples.csv"), newline="") as f:
        rows = list(csv.DictReader(f))
    fail_cols = [c for c in rows[0].keys() if c.endswith(".no_ignition") or c.endswith(".burn_fraction")] if rows else []

    def failed(r):
        return any((float(r[c]) != 1.0) if c.endswith(".burn_fraction") else (float(r[c]) != 0.0) for c in fail_cols)
    ok = [r for r in rows if r["status"] == "ok"]
    perf = [r for r in ok if not failed(r)]
    fm = [r for r in ok if failed(r)]
    return perf, fm, len(rows) - len(ok)


def ellipse_xy(cx, cy, a, b, ang_deg, n=200):
    t = math.radians(ang_deg)
    xs, ys = [], []
    for k in range(n + 1):
        u = 2 * math.pi * k / n
        x, y = a * math.cos(u), b * math.sin(u)
        xs.append(cx + x * math.cos(t) - y * math.sin(t))
        ys.append(cy + x * math.sin(t) + y * math.cos(t))
    return xs, ys


def draw_footprint(ax, d, st, perf, fm, lin=None):
    # Ground plane F_I: x downrange (north-like axis of the launcher), y to the right; plotted
    # with y to the right (horizontal) and x up, as a map seen from above.
    ax.scatter([float(r["impact_y [m]"]) for r in perf], [float(r["impact_x [m]"]) for r in perf], s=3,
               c="tab:blue", alpha=0.4, label="impacts (%d)" % len(perf))
    if fm:
        ax.scatter([float(r["impact_y [m]"]) for r in fm], [float(r["impact_x [m]"]) for r in fm], s=14,
                   marker="x", c="tab:red", label="with a failure mode (%d)" % len(fm))
    im = st.get("impact", {})
    colors = ["tab:green", "tab:orange", "tab:purple", "k"]
    for e, col in zip(im.get("ellipses", []), colors):
        xs, ys = ellipse_xy(im["mean_m"][0], im["mean_m"][1], e["semi_major_m"], e["semi_minor_m"], e["angle_deg"])
        ax.plot(ys, xs, color=col, lw=1.2,
                label="MC %.2f %% ellipse (%.1f %% inside)" % (100 * e["probability"], 100 * e["inside"]))
    if lin:
        c = lin["center"]
        for e, col in zip(lin["ellipses"], colors):
            xs, ys = ellipse_xy(c["impact_x_m"], c["impact_y_m"], e["semi_major_m"], e["semi_minor_m"], e["angle_deg"])
            ax.plot(ys, xs, color=col, lw=1.0, ls="--",
                    label="linear %.2f %% ellipse" % (100 * e["probability"]))
    n = st["nominal"]
    ax.plot([n["impact_y_m"]], [n["impact_x_m"]], "k*", ms=12, label="nominal impact")
    ax.plot([0], [0], "r^", ms=10, label="launcher")
    ax.set_xlabel("y_I, cross axis [m]")
    ax.set_ylabel("x_I, down axis [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7, loc="best")


def montecarlo(d):
    with open(os.path.join(d, "stats.json")) as f:
        st = json.load(f)
    lin = None
    if os.path.exists(os.path.join(d, "linear.json")):
        with open(os.path.join(d, "linear.json")) as f:
            lin = json.load(f)
    perf, fm, excluded = read_samples(d)
    fig, ax = plt.subplots(figsize=(8, 8))
    draw_footprint(ax, d, st, perf, fm, lin)
    ax.set_title("Impact footprint: %d samples, seed %d (%d excluded)" % (st["samples"], st["seed"], excluded))
    fig.tight_layout()
    save(fig, os.path.join(d, "footprint.png"))

    fig, axs = plt.subplots(1, 3, figsize=(14, 4.5))
    n = st["nominal"]
    for ax, (col, nom, lab) in zip(axs, [("downrange [m]", n["downrange_m"], "range along the launch azimuth [m]"),
                                         ("crossrange [m]", n["crossrange_m"], "cross range [m]"),
                                         ("apogee [m]", n["apogee_m"], "apogee above sea level [m]")]):
        ax.hist([float(r[col]) for r in perf], bins=60, color="tab:blue", alpha=0.7, label="samples")
        ax.axvline(nom, color="k", ls="--", label="nominal")
        ax.set_xlabel(lab)
        ax.set_ylabel("samples")
        ax.legend(fontsize=8)
    fig.suptitle("Samples without a failure mode (%d)" % len(perf))
    fig.tight_layout()
    save(fig, os.path.join(d, "histograms.png"))


def envelope(d, mcdir=None):
    with open(os.path.join(d, "envelope.json")) as f:
        env = json.load(f)
    fig, ax = plt.subplots(figsize=(8, 8))
    if mcdir:
        with open(os.path.join(mcdir, "stats.json")) as f:
            st = json.load(f)
        perf, fm, _ = read_samples(mcdir)
        draw_footprint(ax, mcdir, st, perf, fm)
    for c in env["failure_modes"]:
        if c["status"] == "ok":
            ax.plot([c["impact_y_m"]], [c["impact_x_m"]], "s", ms=6)
            ax.annotate(c["name"], (c["impact_y_m"], c["impact_x_m"]), fontsize=6)
    m = env["max_range"]
    ax.plot([m["impact_y_m"]], [m["impact_x_m"]], "rD", ms=9,
            label="max range %.0f m (elevation %.2f deg)" % (m["ground_range_m"], m["elevation_deg"]))
    if not mcdir:  # the footprint already marks them
        n = env["nominal"]
        ax.plot([n["impact_y_m"]], [n["impact_x_m"]], "k*", ms=12, label="nominal impact")
        ax.plot([0], [0], "r^", ms=10, label="launcher")
    r = m["ground_range_m"]
    ax.plot([r * math.sin(2 * math.pi * k / 360) for k in range(361)],
            [r * math.cos(2 * math.pi * k / 360) for k in range(361)], "r:", lw=0.8, label="max ground range")
    ax.set_xlabel("y_I, cross axis [m]")
    ax.set_ylabel("x_I, down axis [m]")
    ax.set_aspect("equal", adjustable="datalim")
    ax.grid(True, alpha=0.3)
    ax.legend(fontsize=7)
    ax.set_title("Safety envelope: failure modes alone and the maximum range")
    fig.tight_layout()
    save(fig, os.path.join(d, "envelope.png"))


if __name__ == "__main__":
    if len(sys.argv) >= 3 and sys.argv[1] == "montecarlo":
        montecarlo(sys.argv[2])
    elif len(sys.argv) >= 3 and sys.argv[1] == "envelope":
        envelope(sys.argv[2], sys.argv[3] if len(sys.argv) > 3 else None)
    else:
        sys.exit(__doc__)
