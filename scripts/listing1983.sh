#!/usr/bin/env bash
# The 1983 listing, compiled, against `balsim run --integrator legacy --physics listing1983`
# (docs/legacy.md §7).
#
#   scripts/listing1983.sh DECK.dat [OUTDIR]     compile, fly DECK in both, compare (≤ 1e-9)
#   scripts/listing1983.sh --build [EXE]         only compile the listing (default build/balsim1983)
#   scripts/listing1983.sh --hint DECK.dat...    the listing as listed against the listing with
#                                                INTPL's search hint reset (INIG(I) = 1 before
#                                                every call): exit 0 when every printout is the
#                                                same byte for byte, 1 when one differs
#                                                (decks after a `--differ` must differ)
#
# The listing is validation/listing1983/balsim1983.f (DRES SM 1081, Appendix 1, A1.5, with the
# OCR repairs marked "C REPAIR:"), compiled with Debian's gfortran in IEEE double with static,
# zero-initialised storage (the IBM 3033 with AUTODBL). Both programs fly the same copy of the
# deck (OUTDIR/deck.dat, made by scripts/listing1983_compare.py --prepare: NCOUT = 6 for all six
# tables in imperial units, THETO = 45° when NFIN = 1 — the listing's INPUS sets shot 1 to 45° —
# and DELPT widened to fit the listing's 200-row array). Exit 0 when every summary quantity and
# every comparable trajectory column agrees to 1e-9 relative, 1 when not, 2 on bad input.
# Environment: BALSIM (the balsim executable, default build/balsim), FC (default gfortran),
# TOL (default 1e-9).
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/.." && pwd)"
SRC="$ROOT/validation/listing1983/balsim1983.f"
FC="${FC:-gfortran}"
FFLAGS=(-O2 -fdefault-real-8 -fdefault-double-8 -fno-automatic -finit-local-zero
        -ffp-contract=off -std=legacy -Wno-align-commons)

build() {  # build EXE: recompile when the source is newer
  local exe="$1"
  if [[ ! -x "$exe" || "$SRC" -nt "$exe" ]]; then
    command -v "$FC" >/dev/null || { echo "listing1983.sh: $FC not found (Debian package gfortran)" >&2; exit 2; }
    mkdir -p "$(dirname "$exe")"
    "$FC" "${FFLAGS[@]}" "$SRC" -o "$exe.tmp.$$" && mv "$exe.tmp.$$" "$exe"
  fi
}

if [[ "${1:-}" == "--build" ]]; then
  build "${2:-$ROOT/build/balsim1983}"; exit 0
fi
if [[ "${1:-}" == "--hint" ]]; then  # docs/legacy.md §7, "INTPL's search hint"
  shift
  [[ $# -ge 1 ]] || { sed -n '2,12p' "$0" >&2; exit 2; }
  EXE="${LISTING_EXE:-$ROOT/build/balsim1983}"
  build "$EXE"
  TMP="$(mktemp -d)"; trap 'rm -rf "$TMP"' EXIT
  # The same source with one statement added before the only call of INTPL (statement 304's block).
  sed 's/^      CALL INTPL (TTHR(1, K), TTHRT(1, K), THR, T, INIG(I), L)$/      INIG(I) = 1\n&/' "$SRC" > "$TMP/nohint.f"
  [[ "$(grep -c '^      INIG(I) = 1$' "$TMP/nohint.f")" == 2 ]] || { echo "listing1983.sh: the INTPL call was not found in $SRC" >&2; exit 2; }
  "$FC" "${FFLAGS[@]}" "$TMP/nohint.f" -o "$TMP/nohint"
  pairs=() n=0
  for DECK in "$@"; do
    [[ "$DECK" == "--differ" ]] && continue
    [[ -f "$DECK" ]] || { echo "listing1983.sh: $DECK: no such file" >&2; exit 2; }
    pairs+=("$DECK" "$TMP/deck$n.dat"); n=$((n + 1))
  done
  python3 "$ROOT/scripts/listing1983_compare.py" --prepare "${pairs[@]}"
  rc=0 expect=same n=0
  for DECK in "$@"; do
    if [[ "$DECK" == "--differ" ]]; then expect=differ; continue; fi  # the decks after it must differ
    "$EXE" < "$TMP/deck$n.dat" > "$TMP/hint.out" 2>&1 || true
    "$TMP/nohint" < "$TMP/deck$n.dat" > "$TMP/nohint.out" 2>&1 || true
    n=$((n + 1))
    if cmp -s "$TMP/hint.out" "$TMP/nohint.out"; then got=same; echo "$(basename "$DECK"): the same printout with and without INIG"
    else got=differ; echo "$(basename "$DECK"): the printouts differ (INIG acts)"; fi
    [[ "$got" == "$expect" ]] || { echo "  expected: $expect"; rc=1; }
  done
  exit $rc
fi
[[ $# -ge 1 && $# -le 2 ]] || { sed -n '2,8p' "$0" >&2; exit 2; }
DECK="$1"
[[ -f "$DECK" ]] || { echo "listing1983.sh: $DECK: no such file" >&2; exit 2; }
OUT="${2:-out/listing1983/$(basename "$DECK" .dat)}"
BALSIM="${BALSIM:-$ROOT/build/balsim}"
EXE="${LISTING_EXE:-$ROOT/build/balsim1983}"
build "$EXE"
mkdir -p "$OUT"
python3 "$ROOT/scripts/listing1983_compare.py" --prepare "$DECK" "$OUT/deck.dat"
"$EXE" < "$OUT/deck.dat" > "$OUT/listing.out"
rm -rf "$OUT/balsim"
"$BALSIM" run "$OUT/deck.dat" --integrator legacy --physics listing1983 --output-dir "$OUT/balsim" -q
python3 "$ROOT/scripts/listing1983_compare.py" "$OUT/listing.out" "$OUT/balsim" "$OUT/deck.dat" \
  --tol "${TOL:-1e-9}" --json "$OUT/parity.json"
