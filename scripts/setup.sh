#!/usr/bin/env bash
# Installs every Debian 12 package balsim needs (idempotent: only missing ones are
# installed), then configures and builds the project in ./build (Release).
# Usage: scripts/setup.sh            (as root, or with sudo available)
set -euo pipefail
cd "$(dirname "$0")/.."

PKGS=(build-essential cmake pkg-config
      libsundials-dev libeigen3-dev libyaml-cpp-dev libboost-test-dev
      libcli11-dev nlohmann-json3-dev libfmt-dev libbenchmark-dev libgeographiclib-dev
      python3-matplotlib python3-numpy
      librandom123-dev libopenmpi-dev openmpi-bin
      python3-dev pybind11-dev python3-pytest
      gfortran                         # the 1983 listing compiled (scripts/listing1983.sh, ctest listing1983_parity)
      valgrind                         # ctest memcheck_flights (no read of uninitialised memory in a flight)
      clang libclang-rt-14-dev lld)   # sanitizer + libFuzzer build (scripts/sanitize-and-fuzz.sh)

missing=()
for p in "${PKGS[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
  echo "setup: installing ${missing[*]}"
  export DEBIAN_FRONTEND=noninteractive
  $SUDO apt-get update -qq
  $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

JOBS=$(nproc 2>/dev/null || echo 2)
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
cmake --build build -j"$JOBS"
