"""BallTracker.update on frames a Python program reads from video files, against the CLI on the
same files: the same records, frame by frame."""
import json

import cv2
import numpy as np
import pytest
import yaml

import stereoguide as sg
from conftest import SOURCE_DIR, run_cli

FPS = 10.0


def ball_scene(x_m):
    """The default stair scene with the ball rolled to x_m, rendered without supersampling."""
    scene = yaml.safe_load((SOURCE_DIR / "scenes" / "default_stairs.yaml").read_text().split("---", 1)[1])
    scene["rig_file"] = str(SOURCE_DIR / "scenes" / scene["rig_file"])
    scene["render"]["supersample"] = 1
    scene["spheres"][0]["center_m"][0] = x_m
    return scene


@pytest.fixture(scope="module")
def ball_videos(tmp_path_factory):
    out = tmp_path_factory.mktemp("videos")
    size = None
    writers = {}
    for i, x in enumerate(np.linspace(1.5, 1.8, 4)):
        left, right, truth, rig = sg.render_scene(ball_scene(x), return_rig=True)
        for side, image in (("left", left), ("right", right)):
            if side not in writers:
                size = (image.shape[1], image.shape[0])
                writers[side] = cv2.VideoWriter(str(out / f"{side}.avi"), cv2.VideoWriter_fourcc(*"MJPG"),
                                                FPS, size)
            writers[side].write(image)
    for w in writers.values():
        w.release()
    sg.write_rig(out / "rig.yaml", rig)
    return out


def read_video(path):
    capture = cv2.VideoCapture(str(path))
    assert capture.isOpened()
    fps = capture.get(cv2.CAP_PROP_FPS)
    frames = []
    while True:
        ok, image = capture.read()
        if not ok:
            return frames, fps
        frames.append(image)


def test_ball_tracker_on_a_video_read_in_python_matches_the_cli(ball_videos):
    cli = [json.loads(line) for line in run_cli(
        "ball", "--rig", ball_videos / "rig.yaml", "--left", ball_videos / "left.avi",
        "--right", ball_videos / "right.avi").splitlines()]
    lefts, fps = read_video(ball_videos / "left.avi")
    rights, _ = read_video(ball_videos / "right.avi")
    assert len(lefts) == len(rights) == len(cli) == 4 and fps == FPS
    tracker = sg.BallTracker(sg.read_rig(ball_videos / "rig.yaml"))
    records = [tracker.update(l, r, i / fps) for i, (l, r) in enumerate(zip(lefts, rights))]
    assert [f.to_dict() for f in records] == cli
    assert all(f.found for f in records)
    # The ball rolled 0.3 m away from the head (about 0.26 m along the pitched optical axis) over
    # the four frames; the positions and the filter's velocity see it recede.
    depths = [f.position_m[2] for f in records]
    assert depths[-1] - depths[0] == pytest.approx(0.3 * np.cos(np.radians(28)), abs=0.05)
    assert records[-1].velocity_mps is not None and records[-1].velocity_mps[2] > 0
