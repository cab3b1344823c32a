#!/usr/bin/python3
"""Markdown tables of a `balsim converge` study, for validation/convergence.md.

Usage: scripts/convergence_tables.py DIR/convergence.json [--heading "### robot9: ..."]

Prints, from the study's JSON (nothing is recomputed): the reference line, one row per run
(steps, RHS evaluations, CPU time; max|dr|, max|dv| with their observed orders; range, apogee and
flight time errors), the estimator checks, the notes and, for the legacy loop, the successive
differences |Q(dt) - Q(dt/2)| of range and apogee. An error at or below twice the reference's own
estimated error is shown as "<x" with the bound x, as `balsim converge` prints it.
Regenerate the whole of validation/convergence.md's tables with scripts/convergence-report.sh.
"""
import argparse
import json
import math


def sig(x, digits=4):
    return f"{x:.{digits}g}"


def err(q):
    if q is None or q.get("error") is None:
        return "–"
    if q.get("below_reference_error"):
        return f"<{q['error_bound']:.1e}"
    return f"{q['error']:.2e}"


def order(q):
    o = None if q is None else q.get("order")
    return "–" if o is None else f"{o:.2f}"


def failure_text(message):
    if "US1976 atmosphere" in message and "outside the model's range" in message:
        return "solver_failure: unstable, altitude left the US 1976 range"
    return "solver_failure: " + message


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("--heading", default=None)
    a = ap.parse_args()
    d = json.load(open(a.json))
    out = []
    if a.heading:
        out += [a.heading, ""]
    ref, rerr = d["reference"], d["reference_error"]
    out.append(
        f"Reference CVODE rtol {sig(ref['rtol'])} / atol {sig(ref['atol'])}: {ref['steps']} steps, "
        f"{ref['rhs_evals']} RHS evaluations; its estimated error (vs rtol {sig(d['settings']['reference_check_rtol'])}): "
        f"max|dr| {rerr['trajectory_position_m']:.1e} m, max|dv| {rerr['trajectory_velocity_mps']:.1e} m/s, "
        f"range {rerr['range_m']:.1e} m, apogee {rerr['apogee_m']:.1e} m, apogee time {rerr['apogee_time_s']:.1e} s, "
        f"flight time {rerr['flight_time_s']:.1e} s.")
    out.append("")
    out.append("| method | dt_burn / rtol | dt_coast | steps | RHS evals | CPU ms | max\\|dr\\| [m] | p | "
               "max\\|dv\\| [m/s] | p | range [m] | apogee [m] | flight time [s] |")
    out.append("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    legacy = []
    for r in d["runs"]:
        if r.get("role", "run") != "run":
            continue
        cvode = r["integrator"] in ("cvode", "erk")  # tolerance sweeps
        step = sig(r["rtol"]) if cvode else sig(r["dt_burn_s"])
        coast = "" if cvode else sig(r["dt_coast_s"], 3)
        cpu = f"{r['cpu_time_s'] * 1e3:.1f}"
        if r["status"] == "solver_failure":
            out.append(f"| {r['method']} | {step} | {coast} | {r['steps']} | {r['rhs_evals']} | {cpu} | "
                       f"{failure_text(r['message'])} | | | | | | |")
            continue
        q = r["quantities"]
        out.append(f"| {r['method']} | {step} | {coast} | {r['steps']} | {r['rhs_evals']} | {cpu} | "
                   f"{err(q['trajectory_position_m'])} | {order(q['trajectory_position_m'])} | "
                   f"{err(q['trajectory_velocity_mps'])} | {order(q['trajectory_velocity_mps'])} | "
                   f"{err(q['range_m'])} | {err(q['apogee_m'])} | {err(q['flight_time_s'])} |")
        if r["method"] == "legacy":
            legacy.append((r["dt_burn_s"], q["range_m"]["value"], q["apogee_m"]["value"]))
    out.append("")
    by_method = {}
    for c in d["estimator_check"]["checks"]:
        by_method.setdefault(c["method"], []).append(c["ratio"])
    for m, ratios in sorted(by_method.items()):
        s = sorted(ratios)
        n = len(s)
        med = s[n // 2] if n % 2 else 0.5 * (s[n // 2 - 1] + s[n // 2])
        below = sum(1 for x in s if x < 0.5)
        out.append(f"- estimator check {m}: n={n}, estimate/true min {s[0]:.2f}, median {med:.2f}, "
                   f"max {s[-1]:.2f}, below half: {below}")
    for n in d["notes"]:
        if n.startswith("plots not written"):
            continue
        out.append(f"- note: {n}")
    if len(legacy) > 1:
        out += ["", "legacy, successive differences |Q(dt) − Q(dt/2)| (range, apogee; m):", "", "```"]
        for (h0, r0, a0), (h1, r1, a1) in zip(legacy, legacy[1:]):
            out.append(f"{sig(h0)}->{sig(h1)}: range {abs(r0 - r1):.3e} apogee {abs(a0 - a1):.3e}")
        out.append("```")
    print("\n".join(out))


if __name__ == "__main__":
    main()
