#!/usr/bin/env bash
# Runs every libFuzzer target for a bounded time from the committed seed corpus (fuzz/corpus/NAME)
# and prints each target's executions and coverage. A crash, leak, timeout or sanitizer finding
# fails the run and leaves the input in $WORK/NAME/ (make it a regression test: fuzz/README.md).
# Usage: fuzz/run.sh BIN_DIR SECONDS [TARGET...]
# FUZZ_SEED (default 1) fixes libFuzzer's random seed, so that CI's short runs explore the same way
# on every machine and a finding reproduces; FUZZ_SEED=0 lets libFuzzer pick one (exploration).
set -euo pipefail
bin=$(cd "${1:?bin dir}" && pwd)  # absolute: each target runs inside its scratch folder
seconds=${2:-30}
seed=${FUZZ_SEED:-1}
shift 2 || true
here=$(cd "$(dirname "$0")" && pwd)
targets=("$@")
if [ ${#targets[@]} -eq 0 ]; then
  targets=(fuzz_rig_reader fuzz_plain_yaml_rig fuzz_scene_reader fuzz_moves_reader fuzz_stairs_image
           fuzz_ball_frames fuzz_cli_args)
fi
work=${WORK:-$(mktemp -d /tmp/stereoguide-fuzz.XXXXXX)}
status=0
for t in "${targets[@]}"; do
  mkdir -p "$work/$t/corpus" "$work/$t/findings"
  log="$work/$t/log"
  # New inputs go to the scratch corpus; the committed seeds are read only.
  if (cd "$work/$t" && "$bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 \
        -print_final_stats=1 -seed="$seed" -artifact_prefix="$work/$t/findings/" \
        "$work/$t/corpus" "$here/corpus/$t") >"$log" 2>&1; then
    result=ok
  else
    result=FAILED
    status=1
  fi
  runs=$(grep -o 'stat::number_of_executed_units: *[0-9]*' "$log" | grep -o '[0-9]*$' || true)
  cov=$(grep -o 'cov: [0-9]*' "$log" | tail -1 | grep -o '[0-9]*' || true)
  echo "$t: $result, ${runs:-?} executions, coverage ${cov:-?} edges ($seconds s)"
  if [ "$result" = FAILED ]; then tail -40 "$log"; echo "inputs: $work/$t/findings/"; fi
done
exit $status
