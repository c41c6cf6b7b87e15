#!/usr/bin/env bash
# Regenerates docs/results.md (and its figures in docs/results/) from the commands that measure.
# The commands write a results document only when asked, so each one here names it with
# --results-doc. Run from the repository root after building:
#   scripts/refresh-results.sh [path/to/stereoguide]      (default: build/bin/stereoguide)
# The rendered runs take tens of minutes on two cores; pass --quick to refresh only the synthetic
# and analytic sections.
set -euo pipefail

cd "$(dirname "$0")/.."
quick=0
if [[ "${1:-}" == "--quick" ]]; then
  quick=1
  shift
fi
sg="${1:-build/bin/stereoguide}"
doc=docs/results.md
[[ -x "$sg" ]] || { echo "error: no stereoguide binary at $sg (build first)" >&2; exit 1; }
[[ -f "$doc" ]] || { echo "error: $doc not found (run from a clone)" >&2; exit 1; }

run() {
  echo "+ $*" >&2
  "$sg" "$@" --results-doc "$doc" >/dev/null
}

run sim stairs --trials 20 --seed 1 --perception synthetic
run sim grasp --trials 100 --seed 1 --perception synthetic
run calibrate-arm --hand-eye-study --trials 100 --poses 10 --rotation-noise-deg 0.1 \
  --translation-noise-m 0.001 --seed 1
rig=$(mktemp -d)
trap 'rm -rf "$rig"' EXIT
run calibrate --board 9x6 --square 0.025 --left 'tests/data/opencv-samples/left*.jpg' \
  --right 'tests/data/opencv-samples/right*.jpg' -o "$rig/rig.yaml" --method opencv \
  --subpix-window fixed
# The Python binding's overhead against the same C++ calls (needs the module in build/python).
echo "+ bench/python/overhead.py" >&2
PYTHONPATH=build/python /usr/bin/python3 bench/python/overhead.py --results-doc "$doc" > /dev/null
if [[ $quick == 1 ]]; then exit 0; fi

run sim stair-accuracy --detections 9 --seed 1 --distances 1 1.5 2 2.5 3 3.5 4
run sim handeye --trials 50 --seed 1 --focal-mm 25,35,45 --mode both --baseline-m 0.94 \
  --depth-m 2.05 --corners rendered --ratio unity --update broyden --zoom-k image_size
run sim handeye --robustness --trials 20 --seed 1 --focal-mm 45 --corners rendered
run sim grasp --trials 20 --seed 1 --speed-mps 0.1,0.3,0.5 --perception rendered
run sim stairs --trials 20 --seed 1 --perception rendered
run sim stairs --trials 20 --seed 1 --perception rendered --source triangulation
run sim stairs --trials 20 --seed 1 --perception rendered --source combined
run sim stairs --trials 20 --seed 1 --perception rendered --strategy staged --filter paper,mean,variance
