#!/usr/bin/env bash
# ctest `install`: balsim installed into a temporary prefix works outside the source and build
# trees. Usage: install_test.sh SOURCE_DIR BUILD_DIR
#   1. cmake --install BUILD --prefix TMP/prefix (the already-built tree; nothing is rebuilt);
#   2. the installed binary carries no source or build path (strings), `--version` works;
#   3. examples/cpp, copied to TMP/src, configured with find_package(balsim) against the prefix
#      only, built and run: its apogee equals the installed `balsim run`'s summary.json apogee_m;
#   4. the installed `balsim run` and `balsim plot` from TMP (scripts found under share/balsim);
#   5. the installed Python module (when built) imports and flies from TMP.
set -euo pipefail
src=$(cd "$1" && pwd); build=$(cd "$2" && pwd)
# A fixed place in the build tree (not mktemp): the example then compiles with the same paths each
# time, so ccache serves it.
tmp=$build/install-test
rm -rf "$tmp" && mkdir -p "$tmp"
trap 'rm -rf "$tmp"' EXIT
fail() { echo "install test: FAIL: $*" >&2; exit 1; }

cmake --install "$build" --prefix "$tmp/prefix" >"$tmp/install.log" || { cat "$tmp/install.log"; fail "cmake --install"; }
P=$tmp/prefix
for f in bin/balsim include/balsim/balsim.hpp share/balsim/scripts/plot_run.py share/balsim/vehicles/robot9.yaml \
         share/balsim/vehicles/data/crv7/crv7_class.eng; do
  [ -e "$P/$f" ] || fail "not installed: $f"
done
[ -n "$(find "$P" -name libbalsim.a)" ] || fail "libbalsim.a not installed"
[ -n "$(find "$P" -path '*/cmake/balsim/balsimConfig.cmake')" ] || fail "balsimConfig.cmake not installed"
[ ! -e "$P/include/balsim/cli" ] || fail "the CLI's private header was installed"
if strings "$P/bin/balsim" | grep -F -e "$src" -e "$build"; then fail "the installed binary names the source or build tree"; fi
"$P/bin/balsim" --version | grep -Eq '^balsim [0-9]+\.[0-9]+\.[0-9]+$' || fail "--version"

# 3. the example against the installed package only (no source tree on any path)
cp -r "$src/examples/cpp" "$tmp/src"
launcher=(); command -v ccache >/dev/null && launcher=(-DCMAKE_CXX_COMPILER_LAUNCHER=ccache)
cmake -S "$tmp/src" -B "$tmp/ex" -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$P" "${launcher[@]}" >"$tmp/ex.log" 2>&1 \
  || { cat "$tmp/ex.log"; fail "configure examples/cpp with find_package(balsim)"; }
cmake --build "$tmp/ex" >>"$tmp/ex.log" 2>&1 || { cat "$tmp/ex.log"; fail "build examples/cpp"; }

cd "$tmp"  # outside both trees from here on
"$tmp/ex/apogee" "$P/share/balsim/vehicles/robot9.yaml" >example.txt || fail "examples/cpp/apogee exited $?"
cat example.txt
"$P/bin/balsim" run "$P/share/balsim/vehicles/robot9.yaml" --output-dir run -q || fail "installed balsim run exited $?"
[ -s run/trajectory.csv ] && [ -s run/summary.json ] || fail "installed balsim run wrote no trajectory/summary"
# The example prints apogee_m with %.3f; the CLI's summary.json has the same flight (same defaults).
want=$(/usr/bin/python3 -c 'import json,sys; print("apogee %.3f m" % json.load(open("run/summary.json"))["apogee_m"])')
grep -qF "$want" example.txt || fail "example says '$(cat example.txt)', balsim run says '$want'"
# 4. plots through the installed scripts (skipped only if matplotlib is missing: then the message is checked)
if /usr/bin/python3 -c 'import matplotlib' 2>/dev/null; then
  "$P/bin/balsim" plot run >/dev/null || fail "installed balsim plot"
  [ -s run/trajectory.png ] && [ -s run/flight.png ] || fail "balsim plot wrote no PNGs"
else
  "$P/bin/balsim" plot run 2>&1 | grep -q "python3-matplotlib is missing" || fail "no clear matplotlib message"
fi
# 5. the installed Python module
if [ -n "$(find "$build/python" -maxdepth 1 -name "balsim*.so" 2>/dev/null)" ]; then
  PYTHONPATH="$P/lib/python3/dist-packages" /usr/bin/python3 - "$P" <<'PY' || fail "installed Python module"
import json, sys, balsim
P = sys.argv[1]
assert balsim.__file__.startswith(P), balsim.__file__
r = balsim.run(balsim.load(P + "/share/balsim/vehicles/robot9.yaml"))
cli = json.load(open("run/summary.json"))
assert r.summary["apogee_m"] == cli["apogee_m"], (r.summary["apogee_m"], cli["apogee_m"])
print("python module: apogee %.3f m" % r.summary["apogee_m"])
PY
fi
echo "install test: ok ($P)"
