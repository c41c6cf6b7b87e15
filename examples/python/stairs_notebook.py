# %% [markdown]
# # stereoguide from Python, notebook style
# Each `# %%` cell runs on its own in Jupyter / VS Code, or run the whole file:
#   PYTHONPATH=build/python /usr/bin/python3 examples/python/stairs_notebook.py
# (after `make install`, `import stereoguide` works without PYTHONPATH; README "Python").

# %% Make test data: render the default stair scene with its rig and exact truth.
import pathlib

import numpy as np
import stereoguide as sg

scenes = pathlib.Path(__file__).resolve().parents[2] / "scenes"
left, right, truth, rig = sg.render_scene(scenes / "default_stairs.yaml", return_rig=True)
print(rig, left.shape, left.dtype)  # images are H x W x 3 uint8 BGR, as cv2.imread gives

# %% Measure the stair. Options are keywords (help(sg.detect_stairs) lists them).
stair = sg.detect_stairs(rig, left, right)
if stair.found:
    t = truth["stairs"][0]["measurement"]
    print(f"distance {stair.distance_m:.4f} m (truth {t['distance_m']:.4f})")
    print(f"yaw      {stair.yaw_deg:.3f} deg (truth {t['yaw_deg']:.3f})")
    print(f"step     {stair.step_height_m:.4f} m, 1-sigma {stair.uncertainty['step_height_m']:.4f}")
    print("baseline end points (left camera frame, m):\n", np.round(stair.endpoints_m, 4))
else:
    print("no stair:", stair.reason)

# %% The same record the command line prints, as a dict (e.g. for pandas or json.dump).
record = stair.to_dict()
print(sorted(record))

# %% Follow the red ball in the same frame; a stream calls update() once per frame.
tracker = sg.BallTracker(rig)
frame = tracker.update(left, right, 0.0)
print(frame.status, frame.position_m)

# %% Errors are stereoguide.Error, a ValueError that names the file and key.
try:
    sg.read_rig("no_such_rig.yaml")
except sg.Error as e:
    print("error:", e.problem, "@", e.where)
