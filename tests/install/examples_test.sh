#!/usr/bin/env bash
# The installed package as an outside user sees it (README "Install"): install the build tree into
# a temporary prefix, build examples/ against that prefix only (find_package, no build tree), and
# run them: the stair example on a rendered pair (checked against the scene's truth), the servo
# example, and the calibration example on OpenCV's chessboard pairs.
#   examples_test.sh SOURCE_DIR BUILD_DIR WORK_DIR
set -euo pipefail
src=$1 build=$2 work=$3
prefix=$work/prefix
rm -rf "$work" && mkdir -p "$work"

cmake --install "$build" --prefix "$prefix" > "$work/install.log"
# Only public headers: nothing from src/ (internal) may be installed.
if find "$prefix/include" -name '*.hpp' | sed "s|$prefix/include/||" | while read -r h; do
     [ -f "$src/include/$h" ] || [ "$h" = stereoguide/version.hpp ] || echo "$h"; done | grep .; then
  echo "FAIL: installed headers that are not public" >&2; exit 1
fi
libdir=$(dirname "$(find "$prefix" -name 'libstereoguide_core.so*' -print -quit)")
[ -n "$libdir" ] || { echo "FAIL: no libstereoguide_core.so installed" >&2; exit 1; }
soname=$(objdump -p "$libdir/libstereoguide_core.so" | awk '/SONAME/ {print $2}')
echo "SONAME $soname"
[[ $soname == libstereoguide_core.so.* ]] || { echo "FAIL: no SONAME" >&2; exit 1; }
# Nothing test-only in the exported usage requirements.
if grep -n 'SG_SOURCE_DIR\|SG_TEST_DATA_DIR\|GTest\|CLI11' "$libdir"/cmake/stereoguide/*.cmake; then
  echo "FAIL: test-only or CLI-only settings exported" >&2; exit 1
fi
PKG_CONFIG_PATH=$libdir/pkgconfig pkg-config --modversion stereoguide

# Configure with the prefix only; the package registry is off so the build tree cannot be found.
cmake -S "$src/examples" -B "$work/examples" -DCMAKE_BUILD_TYPE=Release \
  -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_FIND_USE_PACKAGE_REGISTRY=OFF \
  ${CMAKE_CXX_COMPILER_LAUNCHER:+-DCMAKE_CXX_COMPILER_LAUNCHER=$CMAKE_CXX_COMPILER_LAUNCHER} \
  > "$work/configure.log"
found=$(grep -o 'stereoguide [0-9.]* from .*' "$work/configure.log")
echo "$found"
[[ $found == *" from $prefix/"* ]] || { echo "FAIL: stereoguide not found in the prefix" >&2; exit 1; }
cmake --build "$work/examples" -j 2 > "$work/build.log" || { cat "$work/build.log"; exit 1; }

# The installed CLI renders a stair pair with its rig and truth; the example measures it.
"$prefix/bin/stereoguide" sim render --scene "$src/scenes/default_stairs.yaml" --out "$work/pair" 2> /dev/null
"$work/examples/measure_stair" "$work/pair/rig.yaml" "$work/pair/left.png" "$work/pair/right.png" \
  | tee "$work/stair.txt"
/usr/bin/python3 - "$work/stair.txt" "$work/pair/truth.json" <<'PY'
import json, sys
measured = dict(line.split()[:2] for line in open(sys.argv[1]) if line.split()[0].endswith(("_m", "_deg")))
truth = json.load(open(sys.argv[2]))["stairs"][0]["measurement"]
# Tolerances: what a usable measurement at 2 m must meet; this pair measured 0.1 mm, 0.005 deg, 0.1 mm.
for key, tol in (("distance_m", 0.02), ("yaw_deg", 1.0), ("step_height_m", 0.01)):
    error = abs(float(measured[key]) - truth[key])
    print(f"{key}: measured {float(measured[key]):.4f} truth {truth[key]:.4f} error {error:.4f} (tolerance {tol})")
    assert error <= tol, key
PY

"$work/examples/servo_my_arm"
"$work/examples/calibrate_rig" "$src/tests/data/opencv-samples/left0[1-5].jpg" \
  "$src/tests/data/opencv-samples/right0[1-5].jpg" "$work/rig.yaml" 2> /dev/null
[ -s "$work/rig.yaml" ]
"$work/examples/track_ball" "$work/pair/rig.yaml" "$work/pair/left.png" "$work/pair/right.png"
# The installed Python module, imported from outside the repository (README "Python"): it must be
# the prefix's copy, measure the rendered stair as the installed CLI does, and run the notebook
# example.
pydir=$(dirname "$(dirname "$(find "$prefix" -name __init__.py -path '*stereoguide*' -print -quit)")")
[ -f "$pydir/stereoguide/__init__.pyi" ] || { echo "FAIL: no type stub installed" >&2; exit 1; }
"$prefix/bin/stereoguide" stairs --rig "$work/pair/rig.yaml" --left "$work/pair/left.png" \
  --right "$work/pair/right.png" --json "$work/stair_cli.json" 2> /dev/null
(cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 - "$prefix" <<'PY'
import json, sys
import cv2
import stereoguide as sg
print("python", sg.__file__)
assert sg.__file__.startswith(sys.argv[1] + "/"), "not the installed module"
rig = sg.read_rig("pair/rig.yaml")
stair = sg.detect_stairs(rig, cv2.imread("pair/left.png"), cv2.imread("pair/right.png")).to_dict()
cli = json.load(open("stair_cli.json"))
stair.pop("timing_ms"), cli.pop("timing_ms")
assert stair == cli, "installed module and CLI differ"
print("python detect_stairs == CLI:", stair["distance_m"], stair["yaw_deg"])
PY
)
(cd "$work" && PYTHONPATH=$pydir /usr/bin/python3 "$src/examples/python/stairs_notebook.py") \
  | tee "$work/notebook.txt"
grep -q '^distance ' "$work/notebook.txt" || { echo "FAIL: the notebook example measured no stair" >&2; exit 1; }
echo PASS
