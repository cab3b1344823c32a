#!/usr/bin/env bash
# Flies the shipped vehicles with two balsim binaries (cvode adams/bdf, rk4 aligned/unaligned)
# and compares trajectory.csv, events.csv and summary.json (without its wall_time_s) byte for
# byte. Usage: scripts/same-outputs.sh OLD_BINARY NEW_BINARY [WORKDIR]. Exit 1 on any difference.
set -u
old=$1 new=$2 work=${3:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
status=0
for v in robot9 mk66 crv7_bats; do
  for cfg in "adams:" "bdf:--method bdf" "rk4:--integrator rk4" "rk4u:--integrator rk4 --no-align"; do
    name=${cfg%%:*} args=${cfg#*:}
    for which in old new; do
      bin=$old; [ "$which" = new ] && bin=$new
      out="$work/$which/$v-$name"
      # shellcheck disable=SC2086
      "$bin" run "$root/vehicles/$v.yaml" $args --output-dir "$out" -q >/dev/null 2>&1
      grep -v wall_time_s "$out/summary.json" > "$out/summary.nowall"
    done
    for f in trajectory.csv events.csv summary.nowall; do
      if ! cmp -s "$work/old/$v-$name/$f" "$work/new/$v-$name/$f"; then
        echo "DIFFERENT: $v $name $f"
        status=1
      fi
    done
  done
done
[ $status = 0 ] && echo "same outputs (12 flights)"
exit $status
