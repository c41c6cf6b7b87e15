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
    with pytest.raises(sg.Error) as e:
        sg.ServoLoop(fine_probe_m=-0.01)  # the library's check, named as a keyword
    assert e.value.where == "ServoLoop:fine_probe_m"


def rotation_z(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, -s, 0], [s, c, 0], [0, 0, 1]])


def rotation_y(a):
    c, s = np.cos(a), np.sin(a)
    return np.array([[c, 0, s], [0, 1, 0], [-s, 0, c]])


class PythonNeck(sg.PanTiltHead):
    """A user's pan/tilt neck: the left camera 0.1 m above the joints, which sit 1.2 m up.

    Camera axes (OpenCV: x right, y down, z forward) in the base frame (x forward, y left, z up)
    at (0, 0); pan turns about base z, then tilt about the panned y axis (positive looks up)."""

    CAMERA_IN_BASE = np.array([[0.0, 0.0, 1.0], [-1.0, 0.0, 0.0], [0.0, -1.0, 0.0]])

    def __init__(self):
        super().__init__()
        self.q = sg.PanTilt()
        self.rate = sg.PanTiltRate()

    def command_rate(self, rate):
        self.rate = rate

    def command_target(self, target):
        self.q = self.limits().clamp(target)

    def joint_angles(self):
        return self.q

    def T_base_left(self, joints):
        R = rotation_z(joints.pan_rad) @ rotation_y(-joints.tilt_rad)
        T = np.eye(4)
        T[:3, :3] = R @ self.CAMERA_IN_BASE
        T[:3, 3] = np.array([0, 0, 1.2]) + R @ np.array([0, 0, 0.1])
        return T

    def advance(self, dt_s):
        self.q = self.limits().clamp(sg.PanTilt(self.q.pan_rad + dt_s * self.rate.pan_radps,
                                                self.q.tilt_rad + dt_s * self.rate.tilt_radps))


def test_python_pan_tilt_head_is_driven_through_the_cpp_interface():
    neck = PythonNeck()
    target = np.array([1.5, 0.4, 0.3])
    # The C++ aim_left_camera_at calls the Python T_base_left and limits().
    q = sg.aim_left_camera_at(neck, target)
    T = neck.T_base_left(q)
    p_left = np.linalg.inv(T) @ np.append(target, 1.0)
    assert p_left[2] > 0
    assert abs(p_left[0] / p_left[2]) < 1e-6 and abs(p_left[1] / p_left[2]) < 1e-6
    assert q.pan_rad > 0 and q.tilt_rad < 0  # left of the head, below it
    # Limits are honoured: a point far above asks for more tilt than the neck has.
    limits = neck.limits()
    high = sg.aim_left_camera_at(neck, np.array([0.2, 0.0, 5.0]))
    assert high.tilt_rad == limits.max_tilt_rad
    neck.command_rate(sg.PanTiltRate(0.5, 0.0))
    neck.advance(0.2)
    assert neck.joint_angles().pan_rad == pytest.approx(0.1)

    class NoPose(sg.PanTiltHead):
        pass

    with pytest.raises((sg.Error, RuntimeError), match="T_base_left"):
        sg.aim_left_camera_at(NoPose(), target)

    class BadPose(PythonNeck):
        def T_base_left(self, joints):
            return np.eye(3)

    with pytest.raises(sg.Error, match="4x4"):
        sg.aim_left_camera_at(BadPose(), target)


class GrippingArm(InstantArm):
    """InstantArm with a gripper that closes at once and the default limits."""

    def __init__(self, start):
        super().__init__(start)
        self.state = sg.GripperState.open

    def close_gripper(self):
        self.state = sg.GripperState.closed

    def open_gripper(self):
        self.state = sg.GripperState.open

    def gripper(self):
        return self.state


def test_grasp_controller_drives_a_python_neck_and_arm_to_a_still_ball():
    neck, arm = PythonNeck(), GrippingArm([0.3, -0.3, 0.4])
    ball = np.array([0.7, 0.15, 0.25])  # base frame, in reach of the default workspace
    controller = sg.GraspController(neck, arm)
    dt = 1 / 30
    errors = []
    for k in range(90):
        t = k * dt
        q = neck.joint_angles()
        T = neck.T_base_left(q)
        p_left = (np.linalg.inv(T) @ np.append(ball, 1.0))[:3]  # what the tracker would measure
        step = controller.update(t, q, p_left)
        if step.image_error_rad is not None:
            errors.append(np.hypot(*step.image_error_rad))
        neck.advance(dt)
        if step.phase == "closed":
            break
    assert controller.phase == "closed", step
    assert np.linalg.norm(arm.position - ball) < 0.008  # close_tolerance_m
    # The head turned toward the ball through the Python neck: the pan/tilt rate law -k atan(x/z)
    # (k = head_gain_per_s = 12/s, a still ball: no feed-forward) shrinks the image error by about
    # 1 - k dt = 0.6 a frame (measured 0.61, 0.61, 0.61 from 1.0 rad).
    assert len(errors) >= 3 and errors[0] > 0.5
    for before, after in zip(errors, errors[1:]):
        assert 0.5 < after / before < 0.7, errors
    with pytest.raises(sg.Error) as e:
        sg.GraspController(neck, arm, close_tolerance_m=0)
    assert e.value.where == "GraspController:close_tolerance_m"
