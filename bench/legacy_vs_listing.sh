#!/usr/bin/env bash
# The compiled 1983 listing against `balsim run --integrator legacy` on the same deck, at
# DEL1 = 5e-4 s, DEL2 = 1e-4 s: CPU seconds and µs per integrator pass, from one run of this
# script (docs/performance.md, "The 1983 listing compiled").
#
#   bench/legacy_vs_listing.sh [DECK] [REPEATS]   (default tests/fixtures/single_stage.dat, 5)
#
# Both programs fly the deck copy of scripts/listing1983.sh (THETO 45°, NCOUT 6) with the two
# steps replaced; each is run REPEATS times and the least user+system CPU time is kept (the
# other runs are the machine's noise; CPU time, not wall time, so that other load counts less). The pass count is balsim's rhs_evals (summary.json): the
# listing makes the same passes, which the parity test shows (same TIME sequence, ≤ 1e-9).
# balsim is timed with --physics listing1983 and, separately, with balsim's own physics.
# Environment: BALSIM (default build/balsim), LISTING_EXE (default build/balsim1983); BALSIM_OLD,
# if set, is a second balsim timed in the same run (before/after figures from one run).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
DECK="${1:-$ROOT/tests/fixtures/single_stage.dat}"
REPEATS="${2:-5}"
BALSIM="${BALSIM:-$ROOT/build/balsim}"
EXE="${LISTING_EXE:-$ROOT/build/balsim1983}"
bash "$ROOT/scripts/listing1983.sh" --build "$EXE"
W="$(mktemp -d)"
trap 'rm -rf "$W"' EXIT
python3 "$ROOT/scripts/listing1983_compare.py" --prepare "$DECK" "$W/deck0.dat"
# card 2: DEL1, DEL2 in columns 1-20
awk 'NR == 2 { printf "%10s%10s%s\n", "0.0005", "0.0001", substr($0, 21); next } { print }' "$W/deck0.dat" > "$W/deck.dat"

cpu() {  # cpu CMD...: least user+system seconds over REPEATS runs (wait4's rusage, µs resolution)
  python3 - "$REPEATS" "$@" <<'PY'
import os, subprocess, sys
best = None
for _ in range(int(sys.argv[1])):
    p = subprocess.Popen(sys.argv[2:], stdout=subprocess.DEVNULL)
    _, status, ru = os.wait4(p.pid, 0)
    if status != 0:
        sys.exit(f"legacy_vs_listing.sh: {sys.argv[2]} failed ({status})")
    t = ru.ru_utime + ru.ru_stime
    best = t if best is None else min(best, t)
print(f"{best:.4f}")
PY
}
t_lis=$(cpu sh -c "'$EXE' < '$W/deck.dat'")
t_l83=$(cpu "$BALSIM" run "$W/deck.dat" --integrator legacy --physics listing1983 --output-dir "$W/b" -q)
t_bal=$(cpu "$BALSIM" run "$W/deck.dat" --integrator legacy --output-dir "$W/c" -q)
if [ -n "${BALSIM_OLD:-}" ]; then
  t_old83=$(cpu "$BALSIM_OLD" run "$W/deck.dat" --integrator legacy --physics listing1983 --output-dir "$W/d" -q)
  t_old=$(cpu "$BALSIM_OLD" run "$W/deck.dat" --integrator legacy --output-dir "$W/e" -q)
fi
passes=$(python3 -c "import json; print(json.load(open('$W/b/summary.json'))['solver_statistics']['rhs_evals'])")
steps=$(python3 -c "import json; print(json.load(open('$W/b/summary.json'))['solver_statistics']['steps'])")
passes_bal=$(python3 -c "import json; print(json.load(open('$W/c/summary.json'))['solver_statistics']['rhs_evals'])")
echo "deck $(basename "$DECK") (THETO 45°), DEL1 0.0005 s, DEL2 0.0001 s: $steps steps, $passes passes; least CPU of $REPEATS runs"
printf "%-44s %8s s  %8s us/pass\n" "compiled listing (gfortran -O2)" "$t_lis" \
  "$(awk -v t="$t_lis" -v n="$passes" 'BEGIN { printf "%.3f", 1e6 * t / n }')"
printf "%-44s %8s s  %8s us/pass\n" "balsim --integrator legacy --physics listing1983" "$t_l83" \
  "$(awk -v t="$t_l83" -v n="$passes" 'BEGIN { printf "%.3f", 1e6 * t / n }')"
printf "%-44s %8s s  %8s us/pass\n" "balsim --integrator legacy (balsim physics)" "$t_bal" \
  "$(awk -v t="$t_bal" -v n="$passes_bal" 'BEGIN { printf "%.3f", 1e6 * t / n }')"
if [ -n "${BALSIM_OLD:-}" ]; then
  printf "%-44s %8s s  %8s us/pass\n" "BALSIM_OLD --physics listing1983" "$t_old83" \
    "$(awk -v t="$t_old83" -v n="$passes" 'BEGIN { printf "%.3f", 1e6 * t / n }')"
  printf "%-44s %8s s  %8s us/pass\n" "BALSIM_OLD (balsim physics)" "$t_old" \
    "$(awk -v t="$t_old" -v n="$passes_bal" 'BEGIN { printf "%.3f", 1e6 * t / n }')"
  echo "ratio BALSIM_OLD listing1983 / compiled listing: $(awk -v a="$t_old83" -v b="$t_lis" 'BEGIN { printf "%.2f", a / b }')"
fi
echo "ratio balsim listing1983 / compiled listing: $(awk -v a="$t_l83" -v b="$t_lis" 'BEGIN { printf "%.2f", a / b }')"
echo "ratio balsim (balsim physics) / compiled listing: $(awk -v a="$t_bal" -v b="$t_lis" 'BEGIN { printf "%.2f", a / b }')"
