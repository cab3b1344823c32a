#!/usr/bin/env python3
"""Compare `balsim run DECK --integrator legacy --physics listing1983` with the compiled 1983
listing (validation/listing1983/balsim1983.f), quantity by quantity (docs/legacy.md §7).

Usage: listing1983_compare.py LISTING_OUTPUT BALSIM_DIR DECK [--tol 1e-9] [--json FILE]
       listing1983_compare.py --prepare DECK COPY [DECK COPY ...]

LISTING_OUTPUT is the listing's printout with all six OUTPU tables (NCOUT = 6, imperial units)
in E24.16; BALSIM_DIR the output directory of balsim (trajectory.csv, summary.json, or
case1/ … caseN/ for a deck with NFIN > 1). Every listing value is converted to SI with exact
factors (1 ft = 0.3048 m, 1 lb = 0.45359237 kg, 1 lbf = 4.4482216152605 N); the listing prints
its angles as radians × CNVRG = 57.296 (its own constant), so a printed angle is divided by
57.296 and then expressed in degrees exactly.

Relative difference of a quantity at a row: |balsim − listing| / max(|listing|, floor), with
floor = 1e-3 × the largest |listing| of that quantity over the shot (a quantity that crosses
zero — the cross range, a rate, the height at the end — is compared against a thousandth of its
own scale there, i.e. to 1e-12 of its scale absolutely, not against its momentary value); a quantity whose largest |listing| is below
1e-12 (SI) is identically zero in the listing and is compared absolutely. The rates q and r
are held against max(|(q, r)|, floor): they are the two components of the lateral rate on axes
that roll with the body (PAIRS below).
Exit status 0 when every difference is ≤ tol, 1 otherwise, 2 on bad input.
"""
import csv
import json
import math
import os
import re
import sys

FT = 0.3048
LBM = 0.45359237
LBF = 4.4482216152605
PSF = LBF / FT**2
LBFFT = LBF * FT
SLUGFT2 = LBF * FT  # 1 slug·ft² = 1 lbf·s²·ft
CNVRG = 57.296      # the listing's DATA value (deg per rad as printed)
GRVO = 32.174       # the listing's weight -> mass divisor [ft/s²]
DEG = 180.0 / math.pi

ANGLES = ("phi", "psi")
FLOOR = 1e-3  # near zero a quantity is compared against 1e-3 × its largest |value| in the shot
# q and r are the components of one vector, the lateral rate, on axes that roll with the body (a
# spinning deck turns them through 360° every second): a roll angle that differs by δφ (round-off
# accumulated over hundreds of radians of roll) moves each by |(q, r)|·δφ whatever its momentary
# value, so each is compared against the magnitude |(q, r)| of the listing's row at least.
PAIRS = {"q": ("q", "r"), "r": ("q", "r")}
E_NUM = re.compile(r"^[-+]?\d\.\d{16}E[-+]\d{2,3}$")
WIDTH = {1: 10, 2: 10, 3: 11, 4: 13, 5: 10, 6: 11}


def die(msg):
    print(f"listing1983_compare: {msg}", file=sys.stderr)
    sys.exit(2)


def parse_listing(path):
    """shots: list of dict table -> rows; summary: list of 6-tuples per shot (OUTAB K = 1)."""
    text = open(path).read().split("\n")
    blocks, cur, summaries = [], None, []
    for i, line in enumerate(text):
        if "RESULTS SHOT NO." in line:
            cur = []
            blocks.append(cur)
            continue
        if "SUMMARY: NO, RANGE" in line:
            vals = text[i + 1].split()
            summaries.append([float(v) for v in vals[1:7]])
            cur = None
            continue
        toks = line.split()
        if cur is not None and toks and all(E_NUM.match(t) for t in toks):
            cur.append([float(t) for t in toks])
    tabled = [b for b in blocks if b]
    if len(tabled) % 6 or not tabled:
        die(f"{path}: expected six OUTPU tables per shot (NCOUT = 6), found {len(tabled)} tables")
    shots = []
    for s in range(len(tabled) // 6):
        t = {k + 1: tabled[6 * s + k] for k in range(6)}
        for k, rows in t.items():
            if any(len(r) != WIDTH[k] for r in rows):
                die(f"{path}: shot {s + 1} table {k}: rows of {WIDTH[k]} values expected")
        n = len(t[1])
        if any(len(rows) != n for rows in t.values()):
            die(f"{path}: shot {s + 1}: the six tables have different row counts")
        shots.append(t)
    if len(summaries) != len(shots):
        die(f"{path}: {len(shots)} shots but {len(summaries)} OUTAB summaries")
    return shots, summaries


def listing_rows(t, alto_ft):
    """One dict of SI quantities (balsim's column names) per listing row."""
    out = []
    for i in range(len(t[1])):
        t1, t2, t3, t4, t5, t6 = (t[k][i] for k in range(1, 7))
        if t1[0] == 0.0 and i > 0 and all(v == 0.0 for v in t1):
            continue  # row 199, skipped by statement 251 at the 200-row limit
        ang = lambda printed: printed / CNVRG * DEG  # printed deg -> exact deg
        speed = t1[4] * FT
        el, az = t1[5] / CNVRG, t1[6] / CNVRG
        theta, psi, phi = t2[1] / CNVRG, t2[2] / CNVRG, t2[3] / CNVRG
        vI = (speed * math.cos(el) * math.cos(az), speed * math.cos(el) * math.sin(az),
              -speed * math.sin(el))
        # v_B = A v_I with MAIN's A(I, J) (the F_I -> F_B direction cosines at label 4)
        sth, cth, sps, cps, sph, cph = (math.sin(theta), math.cos(theta), math.sin(psi),
                                        math.cos(psi), math.sin(phi), math.cos(phi))
        A = [[cth * cps, cth * sps, -sth],
             [sph * sth * cps - sps * cph, sps * sth * sph + cps * cph, sph * cth],
             [cps * cph * sth + sps * sph, sps * cph * sth - cps * sph, cph * cth]]
        vB = [sum(A[r][c] * vI[c] for c in range(3)) for r in range(3)]
        wB = (t3[8] * FT, t3[9] * FT, t3[10] * FT)
        air = math.sqrt(sum((vB[k] - wB[k]) ** 2 for k in range(3)))
        mach, qbar = t3[4], t3[3] * PSF
        row = {
            "t": t1[0], "x": t1[1] * FT, "y": t1[2] * FT, "z": -t1[3] * FT,
            "height": t1[3] * FT, "altitude": (t1[3] + alto_ft) * FT, "speed": speed,
            "vx": vI[0], "vy": vI[1], "vz": vI[2], "u": vB[0], "v": vB[1], "w": vB[2],
            "airspeed": air,
            "theta": ang(t2[1]), "psi": ang(t2[2]), "phi": ang(t2[3]),
            "p": ang(t2[4]), "q": ang(t2[5]), "r": ang(t2[6]),
            "alpha": ang(t3[1]), "beta": ang(t3[2]), "qbar": qbar, "mach": mach,
            "mass": t3[5] / GRVO * LBF / FT,  # XMASS = WGHT/GRVO slug "xcg": t3[6] * FT,
            "thrust": math.sqrt(t4[4] ** 2 + t4[5] ** 2 + t4[6] ** 2) * LBF,
            "drag": -t4[1] * LBF,
            "wind_x": t5[7] * FT, "wind_y": t5[8] * FT, "wind_z": t5[9] * FT,
            "ycg": t6[3] * FT, "zcg": t6[4] * FT,
            "ixx": t6[5] * SLUGFT2, "iyy": t6[6] * SLUGFT2, "izz": t6[7] * SLUGFT2,
        }
        if air > 0.0 and mach > 0.0:
            row["sound_speed"] = air / mach
            row["density"] = 2.0 * qbar / air**2
        out.append(row)
    return out


def balsim_rows(case_dir):
    path = os.path.join(case_dir, "trajectory.csv")
    try:
        f = open(path)
    except OSError as e:
        die(f"{path}: {e.strerror}")
    rd = csv.reader(f)
    head = [h.split(" [")[0] for h in next(rd)]
    rows = []
    for rec in rd:
        ev = rec[-1]
        if ev in ("", "start", "end"):  # the listing's rows: t = 0, every output row, the end row
            rows.append({h: float(v) for h, v in zip(head[:-1], rec[:-1])})
    return rows


def to_nonrolling(br, lr):
    """NOROL = 1: the listing integrates and prints F_B' (PHI is F_B''s roll angle, U…W, Q, R,
    ALPHA, BETA are F_B' components); balsim prints the body F_B. F_B is F_B' rolled by
    σ = φ_B − φ_B' about x; balsim's F_B components are turned into F_B' with that σ, taking
    φ_B' from the listing — so φ itself is not compared for these decks."""
    sg = math.radians(br["phi"]) - math.radians(lr["phi"])
    c, s = math.cos(sg), math.sin(sg)
    out = dict(br)
    for a, b in (("v", "w"), ("q", "r")):
        out[a], out[b] = c * br[a] - s * br[b], s * br[a] + c * br[b]
    th, ps, ph = (math.radians(br[k]) for k in ("theta", "psi", "phi"))
    sth, cth, sps, cps, sph, cph = (math.sin(th), math.cos(th), math.sin(ps), math.cos(ps),
                                    math.sin(ph), math.cos(ph))
    A = [[cth * cps, cth * sps, -sth],
         [sph * sth * cps - sps * cph, sps * sth * sph + cps * cph, sph * cth],
         [cps * cph * sth + sps * sph, sps * cph * sth - cps * sph, cph * cth]]
    wI = (br["wind_x"], br["wind_y"], br["wind_z"])
    ua, va, wa = (br[k] - sum(A[r][j] * wI[j] for j in range(3)) for r, k in enumerate("uvw"))
    va, wa = c * va - s * wa, s * va + c * wa
    out["alpha"] = math.degrees(math.atan2(wa, ua))
    out["beta"] = math.degrees(math.atan2(va, math.hypot(ua, wa)))
    del out["phi"]
    return out


def compare_shot(lrows, brows, summary, bsum, tol, norol, first_shot):
    """{quantity: (max rel, row time)} and the summary's."""
    if len(lrows) != len(brows):
        die(f"row count: listing {len(lrows)}, balsim {len(brows)}")
    if norol == 1:
        brows = [to_nonrolling(b, l) for b, l in zip(brows, lrows)]
    if first_shot:  # statement 913: the first pass of the run prints α = β = 0 (IPASS = 0);
        for k in ("alpha", "beta"):  # balsim's t = 0 row gives the state's angles
            lrows[0].pop(k, None)
    res = {}
    keys = [k for k in lrows[0] if k in brows[0]]
    for k in keys:
        vals = [r[k] for r in lrows if k in r]
        scale = max(abs(v) for v in vals)
        worst, at = 0.0, None
        for lr, br in zip(lrows, brows):
            if k not in lr:
                continue
            d = abs(br[k] - lr[k])
            if k in ANGLES:  # the same angle: balsim prints (-180, 180], AMOD gives [0, 360)
                d = abs(math.remainder(br[k] - lr[k], 360.0))
            if k == "alpha":  # ATAN(W/U) (912) is atan2 ± 180° when the airspeed's u < 0
                d = abs(math.remainder(br[k] - lr[k], 180.0))
            ref = math.hypot(*(lr[j] for j in PAIRS[k])) if k in PAIRS else abs(lr[k])
            rel = d if scale < 1e-12 else d / max(ref, FLOOR * scale)
            if rel > worst or at is None:
                worst, at = rel, lr["t"]
        res[k] = (worst, at)
    rng, fltim, apoge, tapog, xmmax, qbmax = summary
    lsum = {"range_m": rng * FT, "flight_time_s": fltim, "apogee_m": apoge * FT,
            "apogee_time_s": tapog, "max_mach": xmmax, "max_qbar_pa": qbmax * PSF}
    sres = {}
    for k, v in lsum.items():
        b = bsum[k]
        sres[k] = (abs(b - v) / abs(v) if v != 0.0 else abs(b), b, v)
    return res, sres


def field(card, col, width=10):
    """A card's F10.2 field starting at 1-based column col, as the listing reads it (a blank field
    is 0; without a decimal point the last two digits are decimals)."""
    txt = card[col - 1:col - 1 + width].strip()
    if not txt:
        return 0.0
    v = float(txt.replace("D", "E").replace("d", "e"))
    return v if any(c in txt for c in ".eEdD") else v / 100.0


def prepare(deck, out):
    """The deck copy both programs fly: NCOUT = 6 (all six OUTPU tables, imperial), THETO = 45
    punched when NFIN = 1 (INPUS sets shot 1 to 45 deg whatever the deck says; balsim flies an
    NFIN = 1 deck as punched), and DELPT widened when TSTOP/DELPT + 2 rows would pass the
    listing's 200-row array."""
    cards = open(deck).read().split("\n")
    while cards and not cards[-1].strip():
        cards.pop()
    cards = [c.ljust(80) for c in cards]
    nfin = int(cards[-1][0:2])
    cards[0] = cards[0][:2] + " 6" + cards[0][4:]
    tstop, delpt = field(cards[1], 21), field(cards[1], 41)
    if tstop / delpt + 2 > 198:
        delpt = next(d for d in (0.1, 0.2, 0.25, 0.5, 1.0, 2.0, 5.0) if tstop / d + 2 <= 198)
        cards[1] = cards[1][:40] + f"{delpt:10.2f}" + cards[1][50:]
    if nfin == 1:
        cards[5] = f"{45.0:10.2f}" + cards[5][10:]
    open(out, "w").write("\n".join(c.rstrip() for c in cards) + "\n")
    return 0


def main(argv):
    args = argv[1:]
    if args and args[0] == "--prepare":
        if len(args) < 3 or len(args) % 2 == 0:
            die("usage: listing1983_compare.py --prepare DECK COPY [DECK COPY ...]")
        for k in range(1, len(args), 2):
            prepare(args[k], args[k + 1])
        return 0
    tol, jpath = 1e-9, None
    if "--tol" in args:
        i = args.index("--tol"); tol = float(args[i + 1]); del args[i:i + 2]
    if "--json" in args:
        i = args.index("--json"); jpath = args[i + 1]; del args[i:i + 2]
    if len(args) != 3:
        die("usage: listing1983_compare.py LISTING_OUTPUT BALSIM_DIR DECK [--tol T] [--json F]")
    lpath, bdir = args[0], args[1]
    try:
        cards = [c.ljust(80) for c in open(args[2]).read().split("\n")]
        norol, alto = int(cards[0][0:2]), field(cards[3], 21)
    except (OSError, ValueError, IndexError) as e:
        die(f"{args[2]}: not a deck ({e})")
    shots, sums = parse_listing(lpath)
    cases = [bdir] if len(shots) == 1 else [os.path.join(bdir, f"case{i + 1}") for i in range(len(shots))]
    worst_all, report = 0.0, []
    for n, (t, s, cdir) in enumerate(zip(shots, sums, cases), start=1):
        bsum = json.load(open(os.path.join(cdir, "summary.json")))
        res, sres = compare_shot(listing_rows(t, alto), balsim_rows(cdir), s, bsum, tol, norol, n == 1)
        print(f"shot {n} ({len(t[1])} rows): max relative difference balsim vs listing")
        for k, (r, b, v) in sres.items():
            print(f"  summary {k:<15} {r:9.2e}   balsim {b:.16g}  listing {v:.16g}")
            worst_all = max(worst_all, r)
        for k, (r, at) in sorted(res.items(), key=lambda kv: -kv[1][0]):
            print(f"  column  {k:<15} {r:9.2e}   (worst at t = {at:.6g} s)")
            worst_all = max(worst_all, r)
        report.append({"shot": n, "summary": {k: v[0] for k, v in sres.items()},
                       "columns": {k: v[0] for k, v in res.items()}})
    if jpath:
        json.dump(report, open(jpath, "w"), indent=1)
    ok = worst_all <= tol
    print(f"largest relative difference {worst_all:.2e} (tolerance {tol:.0e}): {'PASS' if ok else 'FAIL'}")
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv))
