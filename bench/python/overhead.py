"""Python overhead of the bindings, measured against the C++ time of the same calls in one run.

    PYTHONPATH=build/python /usr/bin/python3 bench/python/overhead.py

detect_stairs: wall time of the Python call vs the detector's own timing_ms.total (measured
inside the C++ call). BallTracker.update: wall time vs last_process_s (the C++ process() call).
"""
import pathlib
import statistics
import time

import stereoguide as sg

scene = pathlib.Path(__file__).resolve().parents[2] / "scenes" / "default_stairs.yaml"
left, right, _, rig = sg.render_scene(scene, return_rig=True)
print(f"pair {left.shape[1]}x{left.shape[0]}")

ratios, overheads = [], []
for _ in range(30):
    start = time.perf_counter()
    stair = sg.detect_stairs(rig, left, right)
    wall_ms = 1e3 * (time.perf_counter() - start)
    cpp_ms = stair.to_dict()["timing_ms"]["total"]
    overheads.append(wall_ms - cpp_ms)
    ratios.append((wall_ms - cpp_ms) / cpp_ms)
print(f"detect_stairs: C++ {cpp_ms:.2f} ms, Python overhead median {statistics.median(overheads):.3f} ms "
      f"= {100 * statistics.median(ratios):.2f} % of the C++ call")

tracker = sg.BallTracker(rig)
ball_us = []
for k in range(200):
    start = time.perf_counter()
    tracker.update(left, right, k / 30)
    wall_s = time.perf_counter() - start
    ball_us.append(1e6 * (wall_s - tracker.last_process_s))
print(f"BallTracker.update: C++ {1e3 * tracker.last_process_s:.2f} ms, Python overhead median "
      f"{statistics.median(ball_us):.1f} us per frame")
