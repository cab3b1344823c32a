#!/usr/bin/python3
"""Writes validation/REPORT.md and the PNG plots from the validation programs' outputs.

    /usr/bin/python3 validation/make_report.py --results BUILD/validation/out --out validation

Reads RESULTS/{nesc_caseNN,epicyclic,mk66}.{md,json} (written by nesc_check, epicyclic_check,
mk66_check), fills validation/report_template.md ({{name}} = RESULTS/name.md, {{status}} =
the pass/fail summary) and draws the figures with matplotlib (Debian's python3-matplotlib).
Run through scripts/validation-report.sh, which builds and runs the programs first.
"""
import argparse
import json
import math
import os
import re
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

COLORS = {"01": "C0", "02": "C1", "03": "C2", "04": "C3", "05": "C4", "06": "C5"}
LABELS = {
    "altitudeMsl_ft": "altitude [ft]",
    "feVelocity_ft_s_Z": "down speed [ft/s]",
    "mach": "Mach",
    "airDensity_slug_ft3": "density [slug/ft³]",
    "bodyAngularRateWrtEi_deg_s_Roll": "p [deg/s]",
    "bodyAngularRateWrtEi_deg_s_Pitch": "q [deg/s]",
    "bodyAngularRateWrtEi_deg_s_Yaw": "r [deg/s]",
    "eulerAngle_deg_Roll": "roll φ [deg]",
    "eulerAngle_deg_Pitch": "pitch θ [deg]",
    "eulerAngle_deg_Yaw": "yaw ψ [deg]",
}
# Rows of each case's figure.
ROWS = {
    1: ["altitudeMsl_ft", "feVelocity_ft_s_Z", "mach"],
    2: ["altitudeMsl_ft", "bodyAngularRateWrtEi_deg_s_Roll", "bodyAngularRateWrtEi_deg_s_Pitch",
        "bodyAngularRateWrtEi_deg_s_Yaw", "eulerAngle_deg_Roll"],
    4: ["altitudeMsl_ft", "feVelocity_ft_s_Z", "bodyAngularRateWrtEi_deg_s_Yaw", "eulerAngle_deg_Yaw"],
    6: ["altitudeMsl_ft", "feVelocity_ft_s_Z", "mach"],
}


def wrap(d, angle):
    return (d + 180.0) % 360.0 - 180.0 if angle else d


def nesc_figure(j, path):
    case = j["case"]
    t = j["t"]
    rows = ROWS[case]
    fig, axes = plt.subplots(len(rows), 2, figsize=(10, 2.1 * len(rows)), sharex=True, squeeze=False)
    for i, name in enumerate(rows):
        c = j["columns"][name]
        angle = name.startswith("eulerAngle")
        med = c["median"]
        a_abs, a_diff = axes[i][0], axes[i][1]
        lim = 0.0
        for tool, vals in sorted(c["tools"].items()):
            excluded = tool in c["excluded"]
            style = ":" if excluded else "-"
            ok = [(tt, v, m) for tt, v, m in zip(t, vals, med) if v is not None and math.isfinite(v)]
            a_abs.plot([x[0] for x in ok], [x[1] for x in ok], style, color=COLORS.get(tool, "k"), lw=1,
                       label=f"SIM {tool}" + (" (outlier)" if excluded else ""))
            d = [wrap(x[1] - x[2], angle) for x in ok]
            a_diff.plot([x[0] for x in ok], d, style, color=COLORS.get(tool, "k"), lw=1)
            if not excluded and d:
                lim = max(lim, max(abs(x) for x in d))
        a_abs.plot(t, c["ours"], "k--", lw=1.5, label="balsim")
        dours = [wrap(o - m, angle) for o, m in zip(c["ours"], med)]
        a_diff.plot(t, dours, "k-", lw=2, label="balsim")
        lim = max(lim, max(abs(x) for x in dours))
        if lim > 0:
            a_diff.set_ylim(-1.15 * lim, 1.15 * lim)  # outliers may leave the frame
        a_abs.set_ylabel(LABELS[name], fontsize=8)
        a_diff.set_ylabel("− median", fontsize=8)
        for a in (a_abs, a_diff):
            a.grid(True, lw=0.3)
            a.tick_params(labelsize=7)
            a.yaxis.get_offset_text().set_fontsize(7)
        if i == 0:
            a_abs.legend(fontsize=6, ncol=2)
            a_abs.set_title(f"NESC case {case}: values", fontsize=9)
            a_diff.set_title("difference from the median of the non-outlier tools", fontsize=9)
    for a in axes[-1]:
        a.set_xlabel("t [s]", fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=72)
    plt.close(fig)


def epicyclic_figure(j, path):
    r = j["runs"][0]
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 4))
    a1.plot(r["beta_theory_deg"], r["alpha_theory_deg"], "C0-", lw=2.5, label="linear theory (closed form)")
    a1.plot(r["beta_nr_deg"], r["alpha_nr_deg"], "k--", lw=1, label="balsim 6-DOF")
    a1.set_xlabel("β, non-rolling frame [deg]", fontsize=8)
    a1.set_ylabel("α, non-rolling frame [deg]", fontsize=8)
    a1.set_aspect("equal", adjustable="datalim")
    a1.legend(fontsize=7)
    a1.set_title("epicycle, q0 disturbance", fontsize=9)
    for run in j["runs"]:
        err = [math.hypot(b - bt, a - at) for b, a, bt, at in
               zip(run["beta_nr_deg"], run["alpha_nr_deg"], run["beta_theory_deg"], run["alpha_theory_deg"])]
        a2.semilogy(run["t"], [max(e, 1e-12) for e in err], lw=1,
                    label=f"q0 × {run['scale']:g} (α_max {run['alpha_max_deg']:.2f}°)")
    a2.set_xlabel("t [s]", fontsize=8)
    a2.set_ylabel("|ζ_balsim − ζ_theory| [deg]", fontsize=8)
    a2.legend(fontsize=7)
    a2.set_title("difference from the closed form", fontsize=9)
    for a in (a1, a2):
        a.grid(True, lw=0.3)
        a.tick_params(labelsize=7)
    fig.tight_layout()
    fig.savefig(path, dpi=72)
    plt.close(fig)


def mk66_figure(j, path):
    scan = j["scan"]
    fig, a = plt.subplots(figsize=(7, 3.5))
    a.plot([s["elevation_deg"] for s in scan], [s["range_m"] / 1000 for s in scan], "ko-", ms=3, label="balsim")
    b = j["best"]
    a.plot([b["elevation_deg"]], [b["range_m"] / 1000], "r*", ms=10, label=f"maximum {b['range_m']/1000:.2f} km at {b['elevation_deg']:.1f}°")
    lo, hi = j["accepted"]["range_m"]
    a.axhspan(lo / 1000, hi / 1000, color="C0", alpha=0.15, label="accepted: about 7.5 km ± 10 %")
    a.axhline(7.5, color="C0", lw=1)
    a.set_xlabel("launch elevation [deg]", fontsize=8)
    a.set_ylabel("ground range [km]", fontsize=8)
    a.grid(True, lw=0.3)
    a.legend(fontsize=7)
    a.tick_params(labelsize=7)
    a.set_title("Mk 66 / M151, sea level, 2 m rail", fontsize=9)
    fig.tight_layout()
    fig.savefig(path, dpi=72)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--results", required=True)
    ap.add_argument("--out", required=True)
    args = ap.parse_args()
    res, out = args.results, args.out
    parts, status = {}, []
    for name in ["nesc_case01", "nesc_case02", "nesc_case04", "nesc_case06",
                 "nesc_case01_wgs84", "nesc_case02_wgs84", "nesc_case06_wgs84", "epicyclic", "mk66"]:
        md, js = os.path.join(res, name + ".md"), os.path.join(res, name + ".json")
        if not (os.path.exists(md) and os.path.exists(js)):
            sys.exit(f"make_report: {md} or {js} missing (run the validation programs first)")
        parts[name] = open(md, encoding="utf-8").read().rstrip() + "\n"
        j = json.load(open(js, encoding="utf-8"))
        status.append(f"| {name} | {'pass' if j['pass'] else '**FAIL**'} |")
        png = os.path.join(out, name + ".png")
        if name.endswith("_wgs84"):
            continue  # tables only: the figures of the flat-Earth emulations show the same motion
        if name.startswith("nesc"):
            nesc_figure(j, png)
        elif name == "epicyclic":
            epicyclic_figure(j, png)
        else:
            mk66_figure(j, png)
        if os.path.getsize(png) > 200_000:
            sys.exit(f"make_report: {png} is larger than 200 KB")
    parts["status"] = "| check | result |\n|---|---|\n" + "\n".join(status) + "\n"
    tpl = open(os.path.join(os.path.dirname(os.path.abspath(__file__)), "report_template.md"), encoding="utf-8").read()
    missing = set(re.findall(r"\{\{(\w+)\}\}", tpl)) - set(parts)
    if missing:
        sys.exit(f"make_report: template placeholders without content: {sorted(missing)}")
    text = re.sub(r"\{\{(\w+)\}\}", lambda m: parts[m.group(1)], tpl)
    with open(os.path.join(out, "REPORT.md"), "w", encoding="utf-8") as f:
        f.write(text)
    print(f"wrote {os.path.join(out, 'REPORT.md')}")


if __name__ == "__main__":
    main()
