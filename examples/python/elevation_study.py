#!/usr/bin/python3
"""Elevation study, notebook style: fly a vehicle at a sweep of launch elevations with the
balsim Python module and plot range, apogee and flight time against elevation.

    PYTHONPATH=build/python /usr/bin/python3 examples/python/elevation_study.py \
        [VEHICLE.yaml] [--from 30] [--to 85] [--step 5] [--out elevation_study.png] [--threads 2]

Defaults: vehicles/mk66.yaml, 20..85 deg by 5 deg, elevation_study.png and a table on stdout.
Each flight is the same as `balsim run VEHICLE` with launch.elevation_deg set (a `cases:` entry
overriding launch: {elevation_deg: E} gives identical numbers). Flights release the GIL, so
--threads N flies N at once."""
import argparse
import concurrent.futures
import os
import sys

import balsim

# %% settings
here = os.path.dirname(os.path.abspath(__file__))
p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
p.add_argument("vehicle", nargs="?", default=os.path.join(here, "..", "..", "vehicles", "mk66.yaml"))
p.add_argument("--from", dest="lo", type=float, default=20.0)
p.add_argument("--to", dest="hi", type=float, default=85.0)
p.add_argument("--step", type=float, default=5.0)
p.add_argument("--out", default="elevation_study.png")
p.add_argument("--threads", type=int, default=os.cpu_count() or 1)
args = p.parse_args()

# %% the sweep
base = balsim.load(args.vehicle)
n = int(round((args.hi - args.lo) / args.step)) + 1
elevations = [args.lo + i * args.step for i in range(n)]


def fly(elevation_deg):
    v = base.copy()
    v["launch.elevation_deg"] = elevation_deg
    return balsim.run(v)  # CVODE, rtol 1e-10 (the CLI's defaults)


with concurrent.futures.ThreadPoolExecutor(args.threads) as pool:
    results = list(pool.map(fly, elevations))

# %% table (SI; ground range = horizontal distance from the launch point)
print("%-9s %12s %12s %12s %10s  %s" % ("elev_deg", "range_m", "ground_m", "apogee_m", "t_flight_s", "status"))
for e, r in zip(elevations, results):
    s = r.summary
    print("%-9.2f %12.3f %12.3f %12.3f %10.3f  %s" % (e, s["range_m"], s["ground_range_m"], s["apogee_m"],
                                                    s["flight_time_s"], s["status"]))
best = max(zip(elevations, results), key=lambda er: er[1].summary["ground_range_m"])
print("largest ground range on this grid: %.3f m at %.2f deg" % (best[1].summary["ground_range_m"], best[0]))

# %% plot
try:
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
except ImportError:
    sys.exit("python3-matplotlib is missing (apt-get install python3-matplotlib): table only")
fig, ax = plt.subplots(1, 2, figsize=(11, 4.5))
ax[0].plot(elevations, [r.summary["ground_range_m"] / 1000 for r in results], "o-", label="ground range")
ax[0].plot(elevations, [r.summary["apogee_m"] / 1000 for r in results], "s--", label="apogee (ASL)")
ax[0].set_xlabel("launch elevation [deg]")
ax[0].set_ylabel("[km]")
ax[0].legend()
for e, r in zip(elevations[::max(1, n // 4)], results[::max(1, n // 4)]):
    ax[1].plot(r.trajectory["x"] / 1000, r.trajectory["altitude"] / 1000, label="%.0f deg" % e)
ax[1].set_xlabel("x (F_I) [km]")
ax[1].set_ylabel("altitude [km]")
ax[1].legend()
for a in ax:
    a.grid(True, alpha=0.3)
fig.suptitle("%s: elevation study" % base.name)
fig.tight_layout()
fig.savefig(args.out, dpi=110)
print("wrote", args.out)
