#!/usr/bin/env bash
# Flies the shipped vehicles with two balsim binaries (cvode adams/bdf, rk4 aligned/unaligned,
# the legacy loop) and the 1983 deck fixtures (legacy loop, balsim and listing1983 physics, and
# at DEL1 = 5e-4 s, DEL2 = 1e-4 s) and compares trajectory.csv, events.csv, summary.json
# (without its wall_time_s), tables.txt and cases.csv — every file of the run, cases included —
# byte for byte. Then the dispersion studies: `balsim montecarlo` on robot9, mk66 and crv7_bats
# (vehicles/*_dispersion.yaml, vehicles/dispersions/crv7_bats.yaml) with 1 and 2 threads, robot9
# with failure modes in most samples (a --dispersions file written here), robot9 with
# --method linear, and `balsim envelope` on robot9 and crv7_bats: samples.csv, run.json,
# stats.json, linear.json, envelope.json byte for byte.
# Usage: scripts/same-outputs.sh OLD_BINARY NEW_BINARY [WORKDIR]. Exit 1 on any difference.
# SAMPLES=N (default 200) per Monte Carlo run; SAMPLES=0 leaves the studies out.
set -u
old=$1 new=$2 work=${3:-$(mktemp -d)} samples=${SAMPLES:-200}
root=$(cd "$(dirname "$0")/.." && pwd)
status=0 flights=0 studies=0
# same_files NAME: the old and new output directories of NAME hold the same files, byte for byte
# (summary.json through its copy without wall_time_s).
same_files() {
  local name=$1
  find "$work/old/$name" "$work/new/$name" -name summary.json | while read -r j; do
    grep -v wall_time_s "$j" > "${j%.json}.nowall"
  done
  files() { (cd "$1" && find . -type f ! -name summary.json ! -name .balsim-set | sort); }
  if [ "$(files "$work/old/$name")" != "$(files "$work/new/$name")" ]; then
    echo "DIFFERENT: $name (the set of files)"
    status=1
  fi
  for f in $(files "$work/old/$name"); do
    if ! cmp -s "$work/old/$name/$f" "$work/new/$name/$f"; then
      echo "DIFFERENT: $name $f"
      status=1
    fi
  done
}
# compare FILE NAME ARGS…: one flight with each binary, then every output file.
compare() {
  local file=$1 name=$2
  shift 2
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    "$bin" run "$file" "$@" --output-dir "$work/$which/$name" -q >/dev/null 2>&1
  done
  same_files "$name"
  flights=$((flights + 1))
}
# study NAME COMMAND ARGS…: a study with each binary (fresh output directories), then every file.
study() {
  local name=$1
  shift
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    rm -rf "$work/$which/$name"
    "$bin" "$@" --no-plots -q --output-dir "$work/$which/$name" >/dev/null 2>&1 || echo "FAILED: $which $name"
  done
  same_files "$name"
  studies=$((studies + 1))
}
for v in robot9 mk66 crv7_bats; do
  for cfg in "adams:" "bdf:--method bdf" "rk4:--integrator rk4" "rk4u:--integrator rk4 --no-align" \
             "legacy:--integrator legacy"; do
    name=${cfg%%:*} args=${cfg#*:}
    # shellcheck disable=SC2086
    compare "$root/vehicles/$v.yaml" "$v-$name" $args
  done
done
for d in single_stage two_stage wind_atmos multi_motor; do
  deck="$root/tests/fixtures/$d.dat"
  compare "$deck" "$d-legacy" --integrator legacy
  compare "$deck" "$d-listing" --integrator legacy --physics listing1983
  compare "$deck" "$d-legacy-fine" --integrator legacy --dt-coast 5e-4 --dt-burn 1e-4
done
if [ "$samples" -gt 0 ]; then
  mkdir -p "$work"
  cat > "$work/failures.yaml" <<'YAML'
dispersions:
  parameters:
    - {path: "motors[0].thrust_factor", normal: {sigma: 0.01}, apply: relative}
    - {path: "launch.elevation_deg", normal: {sigma: 0.1}}
  failures:
    - {stage: 1, no_ignition_probability: 0.1, early_burnout_probability: 0.5}
    - {stage: 2, no_ignition_probability: 0.1, early_burnout_probability: 0.5}
    - {stage: 3, no_ignition_probability: 0.1, early_burnout_probability: 0.5}
YAML
  v=$root/vehicles
  for t in 1 2; do
    study "robot9-mc-t$t" montecarlo "$v/robot9_dispersion.yaml" -n "$samples" --seed 1 --threads $t
    study "mk66-mc-t$t" montecarlo "$v/mk66_dispersion.yaml" -n "$samples" --seed 1 --threads $t
    study "crv7_bats-mc-t$t" montecarlo "$v/crv7_bats.yaml" --dispersions "$v/dispersions/crv7_bats.yaml" \
      -n "$samples" --seed 1 --threads $t
    study "robot9-failures-t$t" montecarlo "$v/robot9_dispersion.yaml" --dispersions "$work/failures.yaml" \
      -n "$samples" --seed 3 --threads $t
  done
  study robot9-linear montecarlo "$v/robot9_dispersion.yaml" -n "$samples" --seed 2 --threads 2 --method linear
  study robot9-envelope envelope "$v/robot9_dispersion.yaml"
  study crv7_bats-envelope envelope "$v/crv7_bats.yaml" --dispersions "$v/dispersions/crv7_bats.yaml"
fi
[ $status = 0 ] && echo "same outputs ($flights flights, $studies studies of $samples samples)"
exit $status
