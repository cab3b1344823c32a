#!/usr/bin/env bash
# Runs the dispersion studies with two balsim binaries and compares every file they write byte
# for byte: `balsim montecarlo` on robot9, mk66 and crv7_bats (vehicles/*_dispersion.yaml,
# vehicles/dispersions/crv7_bats.yaml) with 1 and 2 threads, robot9 with --method linear,
# robot9 with failure modes in most samples (a --dispersions file written here: early burnouts
# and no-ignitions every few samples), and `balsim envelope` on robot9 and crv7_bats.
# Usage: scripts/same-study-outputs.sh OLD_BINARY NEW_BINARY [WORKDIR] [SAMPLES]. Exit 1 on any
# difference. SAMPLES (default 200) per Monte Carlo run.
set -u
old=$1 new=$2 work=${3:-$(mktemp -d)} n=${4:-200}
root=$(cd "$(dirname "$0")/.." && pwd)
status=0 runs=0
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
# compare NAME COMMAND ARGS…: the command with each binary (--output-dir added), then every file.
compare() {
  local name=$1
  shift
  for which in old new; do
    bin=$old; [ "$which" = new ] && bin=$new
    rm -rf "$work/$which/$name"
    "$bin" "$@" --no-plots -q --output-dir "$work/$which/$name" >/dev/null 2>&1 || echo "FAILED: $which $name"
  done
  files() { (cd "$1" && find . -type f | sort); }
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
  runs=$((runs + 1))
}
v=$root/vehicles
for t in 1 2; do
  compare "robot9-t$t" montecarlo "$v/robot9_dispersion.yaml" -n "$n" --seed 1 --threads $t
  compare "mk66-t$t" montecarlo "$v/mk66_dispersion.yaml" -n "$n" --seed 1 --threads $t
  compare "crv7_bats-t$t" montecarlo "$v/crv7_bats.yaml" --dispersions "$v/dispersions/crv7_bats.yaml" \
    -n "$n" --seed 1 --threads $t
  compare "robot9-failures-t$t" montecarlo "$v/robot9_dispersion.yaml" --dispersions "$work/failures.yaml" \
    -n "$n" --seed 3 --threads $t
done
compare robot9-linear montecarlo "$v/robot9_dispersion.yaml" -n "$n" --seed 2 --threads 2 --method linear
compare robot9-envelope envelope "$v/robot9_dispersion.yaml"
compare crv7_bats-envelope envelope "$v/crv7_bats.yaml" --dispersions "$v/dispersions/crv7_bats.yaml"
[ $status = 0 ] && echo "same study outputs ($runs runs, $n samples each Monte Carlo run)"
exit $status
