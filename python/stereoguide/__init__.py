"""stereoguide: stereo-vision guidance of robots, from Python.

Images are numpy arrays, H x W x 3 uint8 BGR (what cv2.imread gives); points and poses are numpy
arrays in metres, in the frames of docs/conventions.md. Results have attributes and a to_dict()
with exactly the keys of the command line's JSON. Bad files and arguments raise
stereoguide.Error (a ValueError) naming the file and key.

    import stereoguide as sg
    rig = sg.read_rig("rig.yaml")
    stair = sg.detect_stairs(rig, left, right)
    if stair.found:
        print(stair.distance_m, stair.yaw_deg, stair.step_height_m)
"""

from ._stereoguide import *  # noqa: F401,F403
from ._stereoguide import __version__  # noqa: F401
