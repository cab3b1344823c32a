#!/usr/bin/python3
"""The "Accuracy presets" measurement table of docs/integrators.md, from bench_accuracy's CSVs.

Usage: scripts/accuracy_tables.py [docs/accuracy]      (reads robot9.csv, mk66.csv, crv7_bats.csv)

Regenerate the CSVs first (one run, on an idle machine if the CPU column matters):
    for v in robot9 mk66 crv7_bats; do build/bench/bench_accuracy $v > docs/accuracy/$v.csv; done
Prints one Markdown row per configuration listed in ROWS: per vehicle the impact-point error,
the largest position error on the 0.1-s output grid and the apogee error (all against CVODE at
rtol = atol = 1e-13), then steps, rhs evaluations and the median CPU time of 5 flights. Nothing
is recomputed; the numbers are the CSV's, rounded to three significant digits.
"""
import csv
import sys
from pathlib import Path

VEHICLES = ["robot9", "mk66", "crv7_bats"]
# (integrator, table, atol scheme, rtol): the rows the presets were chosen from.
ROWS = [
    ("cvode", "", "grp", "1e-05"),
    ("cvode", "", "grp", "1e-06"),
    ("cvode", "", "u100", "1e-10"),
    ("cvode", "", "grp", "1e-08"),
    ("cvode", "", "grp", "1e-11"),
    ("erk", "cash-karp-6-4-5", "grp", "1e-05"),
    ("erk", "dormand-prince-7-4-5", "grp", "1e-05"),
    ("erk", "cash-karp-6-4-5", "grp", "1e-04"),
    ("erk", "dormand-prince-7-4-5", "grp", "1e-09"),
    ("erk", "cash-karp-6-4-5", "grp", "1e-09"),
    ("erk", "dormand-prince-7-4-5", "grp", "1e-11"),
]
SHORT = {"": "", "cash-karp-6-4-5": " cash", "dormand-prince-7-4-5": " dormand"}
ATOL = {"grp": "rtol×G", "u100": "100·rtol"}


def g3(x: str) -> str:
    return f"{float(x):.3g}"


def main() -> None:
    folder = Path(sys.argv[1] if len(sys.argv) > 1 else "docs/accuracy")
    data = {}
    for v in VEHICLES:
        with open(folder / f"{v}.csv", newline="") as f:
            for r in csv.DictReader(f):
                data[(v, r["integrator"], r["table"], r["atol_scheme"], r["rtol"])] = r
    print("| integrator | rtol | atol | " + " | ".join(VEHICLES) + " |")
    print("|---|---|---|" + "---|" * len(VEHICLES))
    for integ, table, scheme, rtol in ROWS:
        cells = []
        for v in VEHICLES:
            r = data.get((v, integ, table, scheme, rtol))
            if r is None:
                sys.exit(f"accuracy_tables.py: {folder / (v + '.csv')}: no row {integ} {table} {scheme} {rtol}")
            cells.append(f"{g3(r['impact_err_m'])} / {g3(r['max_pos_err_m'])} / {g3(r['apogee_err_m'])} m, "
                         f"{r['steps']} st, {r['rhs_evals']} rhs, {float(r['cpu_ms']):.2f} ms")
        print(f"| {integ}{SHORT[table]} | {rtol} | {ATOL[scheme]} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
