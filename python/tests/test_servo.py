"""ServoLoop driven by Python implementations of the arm, the head and the corner measurements."""
import numpy as np
import pytest

import stereoguide as sg

# Two affine "cameras" q = c + K p (pixels; p in metres), as tests/handeye/servo_loop_test.cpp.
C = np.array([383.5, 287.5])
KL = np.array([[200.0, -2000.0, 30.0], [10.0, 40.0, -2000.0]])
KR = np.array([[900.0, -1800.0, 20.0], [-12.0, 35.0, -2010.0]])


class InstantArm(sg.Arm):
    """An arm that is where it is told at once (a user's driver would talk to its controller)."""

    def __init__(self, start, reach=None):
        super().__init__()
        self.position = np.array(start, float)
        self.reach = reach
        self.moves = 0

    def move_to(self, p):
        if self.reach is not None and not (np.all(p >= self.reach[0]) and np.all(p <= self.reach[1])):
            return sg.ArmRefusal.outside_workspace
        self.position = np.array(p, float)
        self.moves += 1
        return None

    def commanded_position(self):
        return self.position

    def reported_position(self):
        return self.position

    def motion_done(self):
        return True

    def advance(self, dt_s):
        pass


class FixedHead(sg.ActiveStereoHead):
    def __init__(self):
        super().__init__()
        self.focal = 25.0
        self.joints = {}

    def capture(self):
        return np.zeros((576, 768, 3), np.uint8), np.zeros((576, 768, 3), np.uint8)

    def set_pan_tilt(self, camera, q):
        self.joints[camera] = q

    def pan_tilt(self, camera):
        return self.joints.get(camera, sg.PanTilt())

    def set_focal_mm(self, focal_mm):
        self.focal = focal_mm

    def focal_mm(self):
        return self.focal

    def zoom_range(self):
        return sg.ZoomRange(25, 45)

    def sensor(self):
        return sg.SensorSpec()


class LinearCorners(sg.CornerSource):
    def __init__(self, arm, target):
        super().__init__()
        self.arm, self.target = arm, np.array(target)

    def measure(self, point_set):
        def pixel(p):
            return sg.StereoPixel(C + KL @ p, C + KR @ p)
        return sg.StereoMeasurement(target=pixel(self.target), reference=pixel(self.arm.position))


def test_servo_loop_converges_with_python_arm_and_head():
    target = np.array([0.6, 0.02, 0.25])
    arm = InstantArm(target + [0.08, -0.1, 0.12])
    result = sg.ServoLoop().run(arm, FixedHead(), LinearCorners(arm, target))
    assert result.status == "converged", result.reason
    assert np.linalg.norm(arm.position - target) < 1e-5  # the C++ test's tolerance
    assert result.moves == arm.moves > 3
    assert result.final_move_base_m[2] == pytest.approx(-0.02, abs=1e-4)  # the offset removed


def test_servo_loop_refusal_and_missing_methods():
    target = np.array([0.6, 0.02, 0.25])
    reach = (np.array([0.5, -0.5, 0.3]), np.array([1.0, 0.5, 1.0]))  # the target is below z = 0.3
    arm = InstantArm(target + [0.08, -0.1, 0.12], reach)
    result = sg.ServoLoop().run(arm, FixedHead(), LinearCorners(arm, target))
    assert result.status == "outside_workspace"

    class Incomplete(sg.Arm):
        pass

    with pytest.raises(RuntimeError, match="move_to|commanded_position|reported_position"):
        sg.ServoLoop().run(Incomplete(), FixedHead(), LinearCorners(arm, target))
    with pytest.raises(sg.Error, match="unknown option"):
        sg.ServoLoop(max_iteration=3)
