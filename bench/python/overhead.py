"""Python overhead of the bindings, measured against the C++ time of the same calls in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/overhead.py [--results-doc docs/results.md]

detect_stairs: wall time of the Python call vs the detector's own timing_ms.total (measured inside
the C++ call); target: overhead <= 5 % of the C++ call. BallTracker.update: wall time vs
last_process_s (the C++ process() call); target: <= 20 us per frame. Medians, so that a busy
machine's occasional preemption does not count as overhead. With --results-doc the numbers also
go into that document's "python overhead" section (replaced in place).
"""
import argparse
import os
import pathlib
import platform
import statistics
import tempfile
import time

import stereoguide as sg

parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
parser.add_argument("--results-doc", type=pathlib.Path, help="also write the results into this Markdown file")
parser.add_argument("--stair-calls", type=int, default=30)
parser.add_argument("--ball-frames", type=int, default=200)
args = parser.parse_args()

scene = pathlib.Path(__file__).resolve().parents[2] / "scenes" / "default_stairs.yaml"
left, right, _, rig = sg.render_scene(scene, return_rig=True)
pair = f"{left.shape[1]}x{left.shape[0]}"

cpp_ms, overhead_ms, ratios = [], [], []
for _ in range(args.stair_calls):
    start = time.perf_counter()
    stair = sg.detect_stairs(rig, left, right)
    wall_ms = 1e3 * (time.perf_counter() - start)
    inside_ms = stair.to_dict()["timing_ms"]["total"]
    cpp_ms.append(inside_ms)
    overhead_ms.append(wall_ms - inside_ms)
    ratios.append((wall_ms - inside_ms) / inside_ms)
stair_line = (f"detect_stairs ({pair} pair): C++ call median {statistics.median(cpp_ms):.3f} ms, Python "
              f"overhead median {statistics.median(overhead_ms):.4f} ms = "
              f"{100 * statistics.median(ratios):.2f} % of the C++ call (target <= 5 %)")

tracker = sg.BallTracker(rig)
ball_cpp_ms, ball_us, found = [], [], 0
for k in range(args.ball_frames):
    start = time.perf_counter()
    frame = tracker.update(left, right, k / 30)
    wall_s = time.perf_counter() - start
    ball_cpp_ms.append(1e3 * tracker.last_process_s)
    ball_us.append(1e6 * (wall_s - tracker.last_process_s))
    found += frame.found
ball_line = (f"BallTracker.update ({pair} pair, ball found in {found} of {args.ball_frames} frames): C++ "
             f"process() median {statistics.median(ball_cpp_ms):.3f} ms, Python overhead median "
             f"{statistics.median(ball_us):.1f} us per frame (target <= 20 us)")
print(stair_line)
print(ball_line)

if args.results_doc:
    command = "PYTHONPATH=build/python /usr/bin/python3 bench/python/overhead.py --results-doc docs/results.md"
    section = "python overhead"
    block = (f"<!-- BEGIN {section} -->\n### Python binding overhead against the C++ calls, same run\n\n"
             f"    {command}\n\n"
             f"{args.stair_calls} detect_stairs calls and {args.ball_frames} BallTracker.update frames on the "
             f"default stair scene's rendered pair, Python {platform.python_version()}, "
             f"{os.cpu_count()} cores (shared). Overhead = wall time of the Python call − the time measured "
             f"inside the C++ call (image views, argument conversion, GIL release, result object).\n\n"
             f"- {stair_line}\n- {ball_line}\n<!-- END {section} -->")
    text = args.results_doc.read_text() if args.results_doc.exists() else "# Results\n"
    begin, end = f"<!-- BEGIN {section} -->", f"<!-- END {section} -->"
    b = text.find(begin)
    e = text.find(end, b) if b >= 0 else -1
    text = text[:b] + block + text[e + len(end):] if b >= 0 and e >= 0 else text.rstrip("\n") + "\n\n" + block + "\n"
    # Written next to the document, then renamed over it: never a half-written document.
    with tempfile.NamedTemporaryFile("w", dir=args.results_doc.parent, delete=False, suffix=".tmp") as out:
        out.write(text)
    os.replace(out.name, args.results_doc)
