#!/usr/bin/env bash
# Instructions per SixDof::rhs call, counted by callgrind (repeatable on a loaded machine,
# unlike nanoseconds): the states of the rhs benchmark (every rhs call of the vehicle's CVODE
# flight at rtol 1e-10) replayed once inside bench_balsim's replay_rhs.
# Usage: scripts/rhs-instructions.sh [BENCH_BINARY] [VEHICLE]   (defaults: build/bench/bench_balsim robot9)
set -eu
bench=${1:-build/bench/bench_balsim} vehicle=${2:-robot9}
out=$(mktemp)
trap 'rm -f "$out"' EXIT
calls=$(valgrind --tool=callgrind --callgrind-out-file="$out" --toggle-collect='*replay_rhs*' \
          "$bench" --rhs-replay="$vehicle" 2>/dev/null | sed -n 's/.*rhs calls \([0-9]*\).*/\1/p')
ir=$(callgrind_annotate "$out" 2>/dev/null | sed -n 's/^ *\([0-9,]*\) .*PROGRAM TOTALS.*/\1/p' | tr -d ,)
echo "$vehicle: $ir instructions / $calls rhs calls = $(( ir / calls )) per rhs"
