#!/usr/bin/env bash
# Flies the shipped vehicles on the flat Earth and on the rotating WGS-84 Earth at one launch
# site and prints, as a markdown table, how far the impact point moves (docs/earth.md).
# Usage: scripts/earth-impact.sh [BALSIM] [LAT_DEG] [LON_DEG] [WORKDIR]
# Default site: 50.27 N, 111.18 W (Suffield, Alberta). The vehicle files' own launch altitude
# is used as the height above the ellipsoid.
set -eu
bin=${1:-build/balsim} lat=${2:-50.27} lon=${3:--111.18} work=${4:-$(mktemp -d)}
root=$(cd "$(dirname "$0")/.." && pwd)
mkdir -p "$work"
for v in robot9 mk66 crv7_bats; do
  # The same file with the WGS-84 keys inserted at the top of `launch:` and `environment:`.
  awk -v lat="$lat" -v lon="$lon" '
    { print }
    /^launch:/      { print "  latitude_deg: " lat; print "  longitude_deg: " lon }
    /^environment:/ { print "  earth: wgs84" }' "$root/vehicles/$v.yaml" > "$work/$v-wgs84.yaml"
  # thrust files are named relative to the vehicle file
  [ -d "$root/vehicles/data" ] && ln -sfn "$root/vehicles/data" "$work/data"
  "$bin" run "$root/vehicles/$v.yaml" --output-dir "$work/out-$v-flat" -q >/dev/null
  "$bin" run "$work/$v-wgs84.yaml" --output-dir "$work/out-$v-wgs84" -q >/dev/null
done
python3 - "$work" "$lat" "$lon" <<'PY'
import json, math, sys
work, lat, lon = sys.argv[1], sys.argv[2], sys.argv[3]
print(f"Launch site {lat} deg, {lon} deg (geodetic), CVODE defaults.\n")
print("| vehicle | flat: range, cross range [m] | WGS-84: range, cross range [m] | impact moves by [m] | flight time flat / WGS-84 [s] | apogee flat / WGS-84 [m] | WGS-84 geodesic range [m], azimuth [deg] |")
print("|---|---|---|---|---|---|---|")
for v in ["robot9", "mk66", "crv7_bats"]:
    f = json.load(open(f"{work}/out-{v}-flat/summary.json"))
    w = json.load(open(f"{work}/out-{v}-wgs84/summary.json"))
    d = math.hypot(w["range_m"] - f["range_m"], w["cross_range_m"] - f["cross_range_m"])
    print(f"| {v} | {f['range_m']:.1f}, {f['cross_range_m']:.1f} | {w['range_m']:.1f}, {w['cross_range_m']:.1f} | "
          f"{d:.1f} | {f['flight_time_s']:.2f} / {w['flight_time_s']:.2f} | {f['apogee_m']:.1f} / {w['apogee_m']:.1f} | "
          f"{w['geodesic_range_m']:.1f}, {w['geodesic_azimuth_deg']:.3f} |")
PY
