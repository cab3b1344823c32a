#!/usr/bin/env bash
# Set up (install missing Debian packages, build) and run the whole test suite with ctest, then
# the hardening checks (sanitizer build + fuzz smoke run).
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
ctest --test-dir build --output-on-failure -j"$(nproc 2>/dev/null || echo 2)" "$@"
# The sanitizer build (a subset of the tests under ASan + UBSan) and a fuzz smoke run of every
# fuzz target (docs/hardening.md). BALSIM_SKIP_HARDENING=1 skips them (e.g. a quick local run).
if [ "${BALSIM_SKIP_HARDENING:-0}" != 1 ]; then
  bash scripts/sanitize-and-fuzz.sh
fi
