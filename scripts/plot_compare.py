#!/usr/bin/python3
"""Plot compare.csv of `balsim compare` (position and velocity deviations of the legacy loop
and of classic RK4 at the same steps from the CVODE reference) to a PNG.

Usage: plot_compare.py COMPARE.csv OUT.png TITLE
Exit 0 written; 3 matplotlib is missing (the caller says so); 1 any other failure.
The PNG is written to a temporary file in the same directory and renamed (atomic)."""
import csv
import math
import os
import sys
import tempfile


def main(argv):
    if len(argv) != 4:
        print(__doc__, file=sys.stderr)
        return 1
    src, out, title = argv[1], argv[2], argv[3]
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("python3-matplotlib is missing", file=sys.stderr)
        return 3
    with open(src, newline="") as f:
        rows = list(csv.DictReader(f))
    def col(name):
        return [float(r[name]) if r[name] != "" else math.nan for r in rows]
    def floor(v):  # log axes: exact zeros (e.g. on the rail) drawn at a tiny value
        return [x if x > 0 else math.nan for x in v]
    t = col("t [s]")
    fig, ax = plt.subplots(2, 1, sharex=True, figsize=(9, 7))
    ax[0].semilogy(t, floor(col("legacy |dr| [m]")), label="legacy loop")
    ax[0].semilogy(t, floor(col("classic_unaligned |dr| [m]")), label="classic RK4, same steps (unaligned)")
    ax[0].set_ylabel("|position - reference| [m]")
    ax[1].semilogy(t, floor(col("legacy |dv| [m/s]")), label="legacy loop")
    ax[1].semilogy(t, floor(col("classic_unaligned |dv| [m/s]")), label="classic RK4, same steps (unaligned)")
    ax[1].set_ylabel("|velocity - reference| [m/s]")
    ax[1].set_xlabel("t [s]")
    for a in ax:
        a.grid(True, which="both", alpha=0.3)
        a.legend()
    fig.suptitle(title)
    fig.tight_layout()
    d = os.path.dirname(os.path.abspath(out))
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=d)
    os.close(fd)
    try:
        fig.savefig(tmp, dpi=110)
        os.replace(tmp, out)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))
