#!/usr/bin/env bash
# Behaviour check for refactors: runs every CLI command on the repository's test scenes and data,
# the demo report and the Monte-Carlo experiments at fixed seeds, once with each of two stereoguide
# binaries, and compares every JSON (and YAML / image) output byte for byte.
#
#   scripts/compare-outputs.sh BEFORE_BIN AFTER_BIN [--quick] [--keep DIR]
#
# Fields that measure wall or CPU time (`seconds`, `timing_ms`, latencies) differ from run to run;
# they are masked (value replaced by 0, every other byte kept) before the comparison, and the
# script lists which keys it masked. Exit 0 when every output is identical, 1 otherwise.
# --quick skips the rendered Monte-Carlo runs and the demo report (a few minutes on 2 cores
# instead of ≈ 15).
set -euo pipefail

usage() { echo "usage: $0 BEFORE_BIN AFTER_BIN [--quick] [--keep DIR]" >&2; exit 2; }
[[ $# -ge 2 ]] || usage
before=$(realpath "$1")
after=$(realpath "$2")
shift 2
quick=0
keep=""
while [[ $# -gt 0 ]]; do
  case "$1" in
    --quick) quick=1 ;;
    --keep) keep="$2"; shift ;;
    *) usage ;;
  esac
  shift
done
for b in "$before" "$after"; do
  [[ -x "$b" ]] || { echo "error: not an executable: $b" >&2; exit 2; }
done
repo=$(cd "$(dirname "$0")/.." && pwd)
if [[ -n "$keep" ]]; then
  work="$keep"
  rm -rf "$work"
  mkdir -p "$work"
else
  work=$(mktemp -d)
  trap 'rm -rf "$work"' EXIT
fi
threads=2

# Inputs shared by both runs: rendered with the BEFORE binary (the renders themselves are compared
# below, by rendering with both).
inputs="$work/inputs"
mkdir -p "$inputs"
"$before" sim render --scene "$repo/scenes/default_stairs.yaml" --out "$inputs/stairs" >/dev/null
"$before" sim render --scene "$repo/scenes/floppy_disks.yaml" --out "$inputs/floppy" >/dev/null
"$before" sim render --scene "$repo/scenes/chessboard.yaml" --out "$inputs/chessboard" >/dev/null

# Each case: a name and the arguments. It runs in its own output folder, so outputs are named
# relative to it (paths that end up in the JSON are then the same for both binaries).
cases=()
add() { cases+=("$*"); }
S="$inputs/stairs"
add "render_stairs|sim render --scene $repo/scenes/default_stairs.yaml --out render --seed 3"
add "rig|rig --rig $repo/scenes/humanoid_head_rig.yaml --json rig.json"
add "rig_rendered|rig --rig $S/rig.yaml --json rig.json"
add "stairs|stairs --rig $S/rig.yaml --left $S/left.png --right $S/right.png --json stairs.json --overlay overlay.png"
add "stairs_floppy|stairs --rig $inputs/floppy/rig.yaml --left $inputs/floppy/left.png --right $inputs/floppy/right.png --json stairs.json"
add "obstacles|obstacles --rig $S/rig.yaml --left $S/left.png --right $S/right.png --json obstacles.json --overlay overlay.png"
add "ball|ball --rig $S/rig.yaml --left $S/left.png --right $S/right.png --json ball.jsonl"
add "ground_pose|ground --rig $S/rig.yaml --height 1.6 --pitch-deg 28 -o rig.yaml --json ground.json"
add "ground_board|ground --rig $inputs/chessboard/rig.yaml --left $inputs/chessboard/left.png --right $inputs/chessboard/right.png --board 9x6 --square 0.025 -o rig.yaml --json ground.json"
add "calibrate_opencv|calibrate --board 9x6 --square 0.025 --left $repo/tests/data/opencv-samples/left*.jpg --right $repo/tests/data/opencv-samples/right*.jpg -o rig.yaml --json calib.json"
add "calibrate_ekf|calibrate --board 9x6 --square 0.025 --left $repo/tests/data/opencv-samples/left*.jpg --right $repo/tests/data/opencv-samples/right*.jpg -o rig.yaml --method ekf --json calib.json"
add "hand_eye_study|calibrate-arm --hand-eye-study --trials 40 --poses 10 --seed 3 --json study.json"
add "sim_stairs_synthetic|sim stairs --trials 12 --seed 5 --perception synthetic --threads $threads --json out.json"
add "sim_stairs_synthetic_t1|sim stairs --trials 12 --seed 5 --perception synthetic --threads 1 --json out.json"
add "sim_grasp_synthetic|sim grasp --trials 12 --seed 5 --speed-mps 0.1,0.4 --prediction both --perception synthetic --threads $threads --json out.json"
add "sim_handeye_analytic|sim handeye --trials 6 --seed 5 --focal-mm 25,45 --mode both --corners analytic --threads $threads --json out.json"
add "sim_handeye_robust|sim handeye --robustness --trials 3 --seed 5 --focal-mm 45 --corners analytic --threads $threads --json out.json"
add "sim_stair_accuracy|sim stair-accuracy --detections 2 --seed 5 --distances 1.5 3 --threads $threads --json out.json"
if [[ $quick == 0 ]]; then
  add "sim_stairs_rendered|sim stairs --trials 2 --seed 5 --perception rendered --threads $threads --json out.json"
  add "sim_stairs_rendered_comb|sim stairs --trials 2 --seed 5 --perception rendered --source combined --strategy staged --threads $threads --json out.json"
  add "sim_grasp_rendered|sim grasp --trials 2 --seed 5 --speed-mps 0.3 --prediction both --perception rendered --threads $threads --json out.json"
  add "sim_handeye_rendered|sim handeye --trials 2 --seed 5 --focal-mm 45 --mode static --corners rendered --threads $threads --json out.json"
  add "demo|demo --quick --seed 1 --out report"
fi

run_all() {  # binary, output root
  local bin="$1" root="$2" c name args out rc
  for c in "${cases[@]}"; do
    name="${c%%|*}"
    args="${c#*|}"
    out="$root/$name"
    mkdir -p "$out"
    args="${args//$out}"
    echo "  $name" >&2
    set +e
    # shellcheck disable=SC2086  # the arguments are split on purpose; globs are quoted below
    (cd "$out" && set -f && "$bin" $args >"$out/stdout" 2>"$out/stderr")
    rc=$?
    set -e
    echo "$rc" >"$out/exit_code"
  done
}

echo "before: $before" >&2
run_all "$before" "$work/before"
echo "after: $after" >&2
run_all "$after" "$work/after"

# Mask the fields that measure time, keeping every other byte.
mask='
import re, sys
timing = re.compile(r"(\"(?:seconds|[a-z0-9_]*latency_ms|render_s|detect_s|total_ms|stage_seconds)\"\s*:\s*)(-?[0-9.eE+-]+)")
block = re.compile(r"(\"(?:timing_ms|mean_wall_ms)\"\s*:\s*)(\{[^{}]*\})")
masked = set()
for path in sys.argv[1:]:
    text = open(path, encoding="utf-8").read()
    def num(m):
        masked.add(m.group(1).split("\"")[1]); return m.group(1) + "0"
    def obj(m):
        masked.add(m.group(1).split("\"")[1])
        return m.group(1) + re.sub(r"(:\s*)-?[0-9.eE+-]+", r"\g<1>0", m.group(2))
    new = block.sub(obj, timing.sub(num, text))
    if new != text:
        open(path, "w", encoding="utf-8").write(new)
print(" ".join(sorted(masked)))
'
mapfile -t json_files < <(find "$work/before" "$work/after" -type f \( -name '*.json' -o -name '*.jsonl' -o -name stdout \))
masked_keys=$(/usr/bin/python3 -c "$mask" "${json_files[@]}")
[[ -z "$masked_keys" ]] || echo "timing keys masked: $masked_keys" >&2

status=0
for c in "${cases[@]}"; do
  name="${c%%|*}"
  b="$work/before/$name" a="$work/after/$name"
  excludes=(--exclude=stderr --exclude='*.html')
  # demo's stdout is its log for people (stage times); its results are the JSON files it writes.
  [[ $name == demo ]] && excludes+=(--exclude=stdout)
  diffs=$(diff -rq "${excludes[@]}" "$b" "$a" 2>&1 || true)
  if [[ -z "$diffs" ]]; then
    echo "same       $name (exit $(cat "$b/exit_code"))"
  else
    echo "DIFFERENT  $name"
    echo "$diffs" | sed 's/^/    /'
    status=1
  fi
done
# The report page carries stage times: compare it without them and without digits (the numbers
# it shows are those of the JSON compared above), as a check of its structure and text.
strip_times() { sed -E 's/\(stage time [^)]*\)//g; s/[0-9]//g' "$1"; }
if [[ $quick == 0 ]]; then
  if diff -q <(strip_times "$work/before/demo/report/index.html") \
             <(strip_times "$work/after/demo/report/index.html") >/dev/null; then
    echo "same       demo index.html (ignoring digits)"
  else
    echo "DIFFERENT  demo index.html (ignoring digits)"
    status=1
  fi
fi
exit $status
