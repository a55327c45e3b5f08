#!/usr/bin/env bash
# The installed package as a user meets it: install BUILD_DIR into WORK_DIR/prefix, build the
# installed copy of examples/cantilever_tip_load against it with find_package(ancf), run it,
# run the installed `ancf` tool on the example's scene file, and compare the two tip
# displacements.
#
# Usage: install_example_test.sh BUILD_DIR SOURCE_DIR WORK_DIR
set -euo pipefail

if [ $# -ne 3 ]; then
  echo "usage: $0 BUILD_DIR SOURCE_DIR WORK_DIR" >&2
  exit 2
fi
BUILD_DIR=$1
SOURCE_DIR=$2  # the source tree (kept for symmetry with the other tests; the example is taken from the install)
WORK_DIR=$3
PREFIX=$WORK_DIR/prefix

fail() {
  echo "FAIL: $*" >&2
  exit 1
}

[ -d "$SOURCE_DIR/examples/cantilever_tip_load" ] || fail "no example in the source tree: $SOURCE_DIR/examples/cantilever_tip_load"

rm -rf "$WORK_DIR"
mkdir -p "$WORK_DIR"

echo "== cmake --install $BUILD_DIR --prefix $PREFIX"
cmake --install "$BUILD_DIR" --prefix "$PREFIX" > "$WORK_DIR/install.log" 2>&1 \
  || { cat "$WORK_DIR/install.log" >&2; fail "cmake --install failed"; }

for f in lib/cmake/ancf/ancfConfig.cmake include/ancf/ancf.h bin/ancf \
         share/ancf/examples/cantilever_tip_load/CMakeLists.txt; do
  [ -e "$PREFIX/$f" ] || fail "not installed: $PREFIX/$f"
done

EXAMPLE=$PREFIX/share/ancf/examples/cantilever_tip_load
SCENE=$EXAMPLE/cantilever_tip_load.json
[ -f "$SCENE" ] || fail "not installed: $SCENE"

echo "== configure and build the installed example against the prefix"
configure_args=(-S "$EXAMPLE" -B "$WORK_DIR/example-build" -DCMAKE_PREFIX_PATH="$PREFIX")
if [ -n "${CXX:-}" ]; then
  configure_args+=(-DCMAKE_CXX_COMPILER="$CXX")
fi
cmake "${configure_args[@]}" > "$WORK_DIR/example-configure.log" 2>&1 \
  || { cat "$WORK_DIR/example-configure.log" >&2; fail "configuring the installed example failed (find_package(ancf))"; }
cmake --build "$WORK_DIR/example-build" > "$WORK_DIR/example-build.log" 2>&1 \
  || { cat "$WORK_DIR/example-build.log" >&2; fail "building the installed example failed"; }

echo "== run the example"
example_status=0
example_output=$("$WORK_DIR/example-build/cantilever_tip_load" 2>&1) || example_status=$?
echo "$example_output"
[ "$example_status" -eq 0 ] || fail "cantilever_tip_load exited with $example_status"
tip_line=$(printf '%s\n' "$example_output" | grep '^tip displacement: ' || true)
[ -n "$tip_line" ] || fail "the example printed no 'tip displacement: <ux> <uy>' line"
read -r example_ux example_uy <<< "${tip_line#tip displacement: }"

echo "== ancf run $SCENE"
"$PREFIX/bin/ancf" run "$SCENE" -o "$WORK_DIR/cli" > "$WORK_DIR/cli.log" 2>&1 \
  || { cat "$WORK_DIR/cli.log" >&2; fail "ancf run failed"; }
[ -f "$WORK_DIR/cli/summary.json" ] || fail "ancf run wrote no $WORK_DIR/cli/summary.json"
read -r cli_ux cli_uy < <(python3 -c '
import json, sys
with open(sys.argv[1]) as f:
    d = json.load(f)["nodes"][0]["displacement"]
print(repr(float(d[0])), repr(float(d[1])))
' "$WORK_DIR/cli/summary.json") || fail "cannot read nodes[0].displacement from $WORK_DIR/cli/summary.json"

echo "example tip displacement: $example_ux $example_uy"
echo "CLI     tip displacement: $cli_ux $cli_uy"

# Same library, same model, same solver and options (Newton, 10 uniform load steps, default
# tolerance) on both sides: the two computations are the same floating-point operations, so
# they can differ only by the round-off of printing them (17 significant digits in the
# example, shortest round-trip digits in summary.json). 1e-12 relative to |u| leaves room
# for that and for nothing else: a different model (elements, formulation, load, steps)
# moves the tip by far more.
python3 -c '
import math, sys
ex = [float(sys.argv[1]), float(sys.argv[2])]
cli = [float(sys.argv[3]), float(sys.argv[4])]
scale = math.hypot(*cli)
if not all(math.isfinite(v) for v in ex + cli) or scale == 0:
    sys.exit("FAIL: tip displacements not finite or zero: example %r, CLI %r" % (ex, cli))
for name, a, b in zip(("ux", "uy"), ex, cli):
    if abs(a - b) > 1e-12 * scale:
        sys.exit("FAIL: %s differs: example %.17g, CLI %.17g (|diff| = %.3g, allowed %.3g)"
                 % (name, a, b, abs(a - b), 1e-12 * scale))
' "$example_ux" "$example_uy" "$cli_ux" "$cli_uy" || exit 1

# The installed Python package, when the build has one: importable from the prefix alone, the
# same tip as the CLI, and `ancf plot` of the installed tool finds it.
site=$(ls -d "$PREFIX"/lib/python3*/dist-packages 2>/dev/null | head -n1 || true)
if [ -n "$site" ] && [ -d "$site/ancf" ]; then
  echo "== the installed Python package ($site)"
  env -u PYTHONPATH PYTHONPATH="$site" /usr/bin/python3 -c '
import sys, ancf
u = ancf.run(sys.argv[1]).x[-1]
scene = ancf.load(sys.argv[1])
v = scene.model.raw_index(0, scene.model.beam_elements(0))
tip = u[v:v + 2] - scene.model.reference[v:v + 2]
cli = [float(sys.argv[2]), float(sys.argv[3])]
assert max(abs(tip[0] - cli[0]), abs(tip[1] - cli[1])) <= 1e-12 * max(map(abs, cli)), (tip, cli)
print("python tip displacement:", repr(tip[0]), repr(tip[1]))
' "$SCENE" "$cli_ux" "$cli_uy" || fail "the installed Python package disagrees or does not import"
  env -u PYTHONPATH "$PREFIX/bin/ancf" plot "$WORK_DIR/cli" > "$WORK_DIR/plot.log" 2>&1 \
    || { cat "$WORK_DIR/plot.log" >&2; fail "the installed ancf plot failed"; }
  [ -s "$WORK_DIR/cli/shape.png" ] || fail "the installed ancf plot wrote no shape.png"
fi

echo "installed example agrees with the CLI"
