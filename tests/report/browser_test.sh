#!/usr/bin/env bash
# The demo report in a real browser (issue 8): `stereoguide demo --quick` writes the report, headless
# Chromium opens index.html from disk (offline), and the page must say every chart rendered and
# every image loaded with no script or console errors; a screenshot is kept beside the report.
# usage: browser_test.sh STEREOGUIDE_BINARY WORK_DIR
set -euo pipefail
cli=$1
work=$2
out="$work/report"
rm -rf "$work"
mkdir -p "$work"

browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
  echo "FAIL: chromium not installed (scripts/install-deps.sh installs it)" >&2
  exit 1
fi

"$cli" demo --quick --out "$out" > "$work/demo.log" 2>&1 || { cat "$work/demo.log" >&2; echo "FAIL: demo exited non-zero" >&2; exit 1; }
cat "$work/demo.log"
[ -f "$out/index.html" ] || { echo "FAIL: no index.html" >&2; exit 1; }
# The scene file the report offers renders again through `sim render`, as its panel says.
"$cli" sim render --scene "$out/scene/scene.yaml" --out "$work/again" > /dev/null \
  || { echo "FAIL: the report's scene.yaml does not render again" >&2; exit 1; }

flags=(--headless=new --no-sandbox --disable-gpu --hide-scrollbars --user-data-dir="$work/profile"
       --virtual-time-budget=30000 --enable-logging=stderr --v=0)
url="file://$(cd "$out" && pwd)/index.html"
"$browser" "${flags[@]}" --dump-dom "$url" > "$work/dom.html" 2> "$work/console.log" || true
"$browser" "${flags[@]}" --window-size=1400,6000 --screenshot="$work/screenshot.png" "$url" \
  > /dev/null 2>> "$work/console.log" || true

body=$(grep -o '<body[^>]*>' "$work/dom.html" | head -1 || true)
echo "body: $body"
status=$(sed -n 's/.*data-report-status="\([a-z]*\)".*/\1/p' <<< "$body")
total=$(sed -n 's/.*data-charts-total="\([0-9]*\)".*/\1/p' <<< "$body")
rendered=$(sed -n 's/.*data-charts-rendered="\([0-9]*\)".*/\1/p' <<< "$body")
images=$(sed -n 's/.*data-images-total="\([0-9]*\)".*/\1/p' <<< "$body")
fail=0
if [ "$status" != "ok" ]; then
  echo "FAIL: report status '$status'" >&2
  sed -n '/id="report-errors"/,/<\/pre>/p' "$work/dom.html" >&2
  fail=1
fi
# Calibration, stairs (Fig. 12), approach, grasp and the two hand-eye panels show charts; scene,
# calibration, stairs, approach and grasp show images.
if [ -z "$total" ] || [ "$total" -lt 5 ] || [ "$rendered" != "$total" ]; then
  echo "FAIL: charts rendered ${rendered:-?} of ${total:-?} (expected all, at least 5)" >&2
  fail=1
fi
if [ -z "$images" ] || [ "$images" -lt 5 ]; then
  echo "FAIL: ${images:-?} images on the page (expected at least 5)" >&2
  fail=1
fi
# Chromium logs console messages as: [...:INFO:CONSOLE:1] "message", source: file:///... (1)
if grep -E 'CONSOLE[^]]*\] ".*(Uncaught|Error|error).*", source: ' "$work/console.log" >&2; then
  echo "FAIL: console errors (above)" >&2
  fail=1
fi
size=$(stat -c %s "$work/screenshot.png" 2>/dev/null || echo 0)
if [ "$size" -lt 50000 ]; then
  echo "FAIL: screenshot missing or blank ($size bytes)" >&2
  fail=1
fi
[ $fail -eq 0 ] && echo "ok: $rendered charts, $images images, screenshot $work/screenshot.png ($size bytes)"
exit $fail
