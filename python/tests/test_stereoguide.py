"""The Python module against the library's own contract: the CLI's numbers, its errors, its files."""
import json
import threading

import cv2
import numpy as np
import pytest

import stereoguide as sg
from conftest import SOURCE_DIR, run_cli


def read_pair(pair):
    return cv2.imread(str(pair / "left.png")), cv2.imread(str(pair / "right.png"))


def test_error_is_a_value_error_naming_file_and_key(tmp_path):
    assert issubclass(sg.Error, ValueError)
    with pytest.raises(sg.Error) as e:
        sg.read_rig(tmp_path / "missing.yaml")
    assert "missing.yaml" in str(e.value) and "missing.yaml" in e.value.where
    bad = tmp_path / "bad.yaml"
    bad.write_text("%YAML:1.0\n---\nimage_width: 640\nimage_height: 480\n")
    with pytest.raises(sg.Error) as e:
        sg.read_rig(bad)
    assert e.value.where.startswith(str(bad) + ":")


def test_rig_attributes_and_round_trip(stair_pair, tmp_path):
    rig = sg.read_rig(stair_pair / "rig.yaml")
    assert rig.K_left.shape == (3, 3) and rig.R.shape == (3, 3) and rig.T.shape == (3,)
    assert rig.D_left.shape[0] in (4, 5, 8)
    assert rig.baseline_m == pytest.approx(np.linalg.norm(rig.T), abs=1e-15)
    np.testing.assert_allclose(rig.R @ rig.R.T, np.eye(3), atol=1e-9)
    plane = rig.ground_plane
    assert plane is not None and np.linalg.norm(plane[:3]) == pytest.approx(1, abs=1e-9)
    sg.write_rig(tmp_path / "copy.yaml", rig)
    again = sg.read_rig(tmp_path / "copy.yaml")
    for name in ("K_left", "D_left", "K_right", "D_right", "R", "T", "ground_plane"):
        np.testing.assert_allclose(getattr(again, name), getattr(rig, name), rtol=1e-12, atol=1e-15)
    with pytest.raises(sg.Error):
        rig.ground_plane = [0, 0, 2, 1]  # not a unit normal: the rig-file check
    rig.ground_plane = None
    assert rig.ground_plane is None


def test_detect_stairs_gives_the_cli_numbers_to_the_last_digit(stair_pair, tmp_path):
    cli = json.loads(run_cli("stairs", "--rig", stair_pair / "rig.yaml", "--left", stair_pair / "left.png",
                             "--right", stair_pair / "right.png"))
    left, right = read_pair(stair_pair)
    stair = sg.detect_stairs(sg.read_rig(stair_pair / "rig.yaml"), left, right)
    mine = stair.to_dict()
    assert set(mine) == set(cli)
    cli.pop("timing_ms"), mine.pop("timing_ms")  # wall-clock times differ run to run
    assert mine == cli  # floats compared exactly
    assert stair.found and cli["found"]
    assert stair.distance_m == cli["distance_m"] and stair.yaw_deg == cli["yaw_deg"]
    assert stair.step_height_m == cli["step_height_m"]
    np.testing.assert_array_equal(stair.endpoints_m, np.array(cli["endpoints_m"]))
    assert stair.uncertainty == cli["uncertainty"]
    truth = json.load(open(stair_pair / "truth.json"))["stairs"][0]["measurement"]
    assert abs(stair.distance_m - truth["distance_m"]) < 0.02


def test_detect_stairs_not_found_and_bad_input(stair_pair):
    rig = sg.read_rig(stair_pair / "rig.yaml")
    left, right = read_pair(stair_pair)
    # A blue stair colour: nothing of that colour in view is an answer, not an error.
    blue = sg.detect_stairs(rig, left, right, hsv_low=(100, 70, 30), hsv_high=(130, 255, 255))
    assert not blue.found and blue.reason and blue.distance_m is None and blue.endpoints_m is None
    assert blue.to_dict()["distance_m"] is None
    with pytest.raises(sg.Error, match="unknown option"):
        sg.detect_stairs(rig, left, right, hsv_lo=(1, 2, 3))
    with pytest.raises(sg.Error, match="uint8"):
        sg.detect_stairs(rig, left.astype(np.float32), right)
    with pytest.raises(sg.Error):
        sg.detect_stairs(rig, left[:100], right[:100])  # not the rig's size
    with pytest.raises(sg.Error, match="swapped"):
        sg.detect_stairs(rig, left, right, hsv_low=(90, 70, 30), hsv_high=(35, 255, 255))
    rig.ground_plane = None
    with pytest.raises(sg.Error, match="ground"):
        sg.detect_stairs(rig, left, right)


def test_strided_arrays_are_accepted(stair_pair):
    rig = sg.read_rig(stair_pair / "rig.yaml")
    left, right = read_pair(stair_pair)
    padded = np.zeros((left.shape[0], left.shape[1] + 8, 3), np.uint8)
    padded[:, : left.shape[1]] = left
    view = padded[:, : left.shape[1]]  # a strided view with the same pixels
    assert not view.flags["C_CONTIGUOUS"]
    a = sg.detect_stairs(rig, view, right).to_dict()
    b = sg.detect_stairs(rig, left, right).to_dict()
    a.pop("timing_ms"), b.pop("timing_ms")
    assert a == b


def test_ball_tracker_frames_are_the_cli_records(stair_pair):
    cli = [json.loads(line) for line in run_cli(
        "ball", "--rig", stair_pair / "rig.yaml", "--left", stair_pair / "left.png",
        "--right", stair_pair / "right.png").splitlines()]
    left, right = read_pair(stair_pair)
    tracker = sg.BallTracker(sg.read_rig(stair_pair / "rig.yaml"))
    frame = tracker.update(left, right, 0.0)
    assert frame.to_dict() == cli[0]
    assert frame.found == cli[0]["found"]
    if frame.found:
        np.testing.assert_array_equal(frame.position_m, cli[0]["position_m"])
        assert frame.velocity_mps is None  # a track's first frame has no velocity estimate
    with pytest.raises(sg.Error, match="increase") as e:
        tracker.update(left, right, 0.0)
    assert e.value.where == "BallTracker.update:t"
    with pytest.raises(sg.Error) as e:
        tracker.update(left, right[:100], 1.0)
    assert e.value.where == "BallTracker.update:right"
    tracker.reset()  # a new sequence may start again at t = 0
    again = tracker.update(left, right, 0.0).to_dict()
    assert again.pop("frame") == 1 and again == {k: v for k, v in cli[0].items() if k != "frame"}
    with pytest.raises(sg.Error) as e:
        sg.BallTracker(sg.read_rig(stair_pair / "rig.yaml"), min_depth_m=3, max_depth_m=2)
    assert e.value.where == "BallTracker:min_depth_m/max_depth_m"
    with pytest.raises(sg.Error, match="unknown option"):
        sg.BallTracker(sg.read_rig(stair_pair / "rig.yaml"), min_depth=0.1)


def test_render_scene_from_a_file_and_from_a_dict(stair_pair):
    scene = SOURCE_DIR / "scenes" / "default_stairs.yaml"
    left, right, truth, rig = sg.render_scene(scene, return_rig=True)
    assert left.shape == (rig.image_size[1], rig.image_size[0], 3) and left.dtype == np.uint8
    # The same pixels as the CLI's render of the same file.
    np.testing.assert_array_equal(left, cv2.imread(str(stair_pair / "left.png")))
    assert truth == json.load(open(stair_pair / "truth.json"))
    as_dict = {"rig_file": str(SOURCE_DIR / "scenes" / "humanoid_head_rig.yaml"),
               "camera": {"position_m": [0.0, 0.0, 1.2], "pitch_down_deg": 20.0},
               "floor": {"enabled": 1}}
    l2, r2, t2 = sg.render_scene(as_dict)
    assert l2.shape == left.shape and "stairs" in t2
    with pytest.raises(sg.Error) as e:
        sg.render_scene({**as_dict, "camera": {"position_m": [0, 0]}})
    assert e.value.where.startswith("scene")


def test_long_calls_release_the_gil():
    scene = SOURCE_DIR / "scenes" / "default_stairs.yaml"
    worker = threading.Thread(target=sg.render_scene, args=(scene,))
    count = 0
    worker.start()
    while worker.is_alive():  # runs only if render_scene let go of the GIL
        count += 1
    worker.join()
    assert count > 1000


def test_calibrate_matches_the_cli(tmp_path):
    data = SOURCE_DIR / "tests" / "data" / "opencv-samples"
    left = sorted(data.glob("left0[1-6].jpg"))
    right = sorted(data.glob("right0[1-6].jpg"))
    cal = sg.calibrate(left, right, board=(9, 6), square_m=0.025, method="opencv")
    cli = json.loads(run_cli("calibrate", "--board", "9x6", "--square", "0.025", "--left",
                             data / "left0[1-6].jpg", "--right", data / "right0[1-6].jpg",
                             "-o", tmp_path / "rig.yaml"))
    assert cal.baseline_m == cli["baseline_m"] and cal.rms_stereo_px == cli["rms_stereo_px"]
    assert cal.pairs_used == cli["pairs_used"]
    np.testing.assert_array_equal(cal.rig.T, cli["T_right_left_translation_m"])
    # to_dict() is the CLI's object: same keys, same values to the last digit.
    assert cal.to_dict(rig_path=str(tmp_path / "rig.yaml")) == cli
    assert cal.to_dict()["rig"] is None and set(cal.to_dict()) == set(cli)
    with pytest.raises(sg.Error, match="method"):
        sg.calibrate(left, right, method="zhang")
    with pytest.raises(sg.Error) as e:
        sg.calibrate(left, right, board=(1, 6))
    assert e.value.where == "calibrate:board"
    with pytest.raises(sg.Error) as e:
        sg.calibrate(left, right, square_m=-1)
    assert e.value.where == "calibrate:square_m"


def test_help_teaches():
    doc = sg.detect_stairs.__doc__
    for word in ("hsv_low", "ground plane", "StairResult", "stereoguide.Error"):
        assert word in doc
    assert sg.__version__.count(".") == 2


def test_detect_obstacles_gives_the_cli_record(stair_pair):
    cli = json.loads(run_cli("obstacles", "--rig", stair_pair / "rig.yaml", "--left", stair_pair / "left.png",
                             "--right", stair_pair / "right.png"))
    left, right = read_pair(stair_pair)
    found = sg.detect_obstacles(sg.read_rig(stair_pair / "rig.yaml"), left, right)
    assert found.to_dict() == cli
    assert found.count == cli["count"] >= 1  # the stair stands off the floor
    with pytest.raises(sg.Error, match="unknown option"):
        sg.detect_obstacles(sg.read_rig(stair_pair / "rig.yaml"), left, right, min_area=3)
    with pytest.raises(sg.Error) as e:
        sg.detect_obstacles(sg.read_rig(stair_pair / "rig.yaml"), left[:100], right)
    assert e.value.where == "detect_obstacles:left"
