#!/usr/bin/env bash
# Regenerates validation/REPORT.md and validation/*.png: configures and builds balsim's
# validation programs, runs them as ctest tests (label `validation`), then draws the figures and
# fills validation/report_template.md with validation/make_report.py (Debian's /usr/bin/python3
# with python3-matplotlib). BUILD=dir chooses the build directory (default: build/).
# Exit status: that of the validation tests (the report is written either way).
set -euo pipefail
cd "$(dirname "$0")/.."
BUILD="${BUILD:-build}"
cmake -S . -B "$BUILD" -DCMAKE_BUILD_TYPE=Release
cmake --build "$BUILD" -j"$(nproc 2>/dev/null || echo 2)" --target nesc_check epicyclic_check mk66_check
rm -rf "$BUILD/validation/out"
status=0
ctest --test-dir "$BUILD" -L validation --output-on-failure || status=$?
/usr/bin/python3 validation/make_report.py --results "$BUILD/validation/out" --out validation
exit "$status"
