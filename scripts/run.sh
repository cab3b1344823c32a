#!/usr/bin/env bash
# Set up (install missing Debian packages, build) and fly the default vehicle (ROBOT-9).
# Extra arguments go to `balsim run`, e.g. scripts/run.sh --integrator rk4
set -euo pipefail
cd "$(dirname "$0")/.."
bash scripts/setup.sh
build/balsim run vehicles/robot9.yaml "$@"
