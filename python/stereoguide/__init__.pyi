# Type stub of the stereoguide extension (python/src/*.cpp). Arrays are numpy: images H x W x 3
# uint8 BGR, points and matrices float64, metres, frames of docs/conventions.md.
import os
from typing import Any, Literal, Sequence, overload

import numpy as np
import numpy.typing as npt

__version__: str

Image = npt.NDArray[np.uint8]
Array = npt.NDArray[np.float64]
PathLike = str | os.PathLike[str]

class Error(ValueError):
    problem: str
    where: str

class StereoRig:
    @property
    def baseline_m(self) -> float: ...
    @property
    def K_left(self) -> Array: ...
    @property
    def D_left(self) -> Array: ...
    @property
    def K_right(self) -> Array: ...
    @property
    def D_right(self) -> Array: ...
    @property
    def R(self) -> Array: ...
    @property
    def T(self) -> Array: ...
    @property
    def image_size(self) -> tuple[int, int]: ...
    ground_plane: Array | None

def read_rig(path: PathLike) -> StereoRig: ...
def write_rig(path: PathLike, rig: StereoRig) -> None: ...

class StairResult:
    found: bool
    reason: str
    partial: bool
    warnings: list[str]
    distance_m: float | None
    yaw_deg: float | None
    step_height_m: float | None
    endpoints_m: Array | None
    uncertainty: dict[str, float | None] | None
    def to_dict(self) -> dict[str, Any]: ...

def detect_stairs(
    rig: StereoRig,
    left: Image,
    right: Image,
    *,
    hsv_low: tuple[float, float, float] = ...,
    hsv_high: tuple[float, float, float] = ...,
    require_off_plane: bool = ...,
    min_blob_area_px: int = ...,
    min_step_height_m: float = ...,
    max_step_height_m: float = ...,
    max_baseline_height_m: float = ...,
    border_margin_px: float = ...,
    peak_detector: Literal["enhanced", "nms"] = ...,
) -> StairResult: ...

class BallFrame:
    frame: int
    time_s: float
    found: bool
    status: str
    position_m: Array | None
    radius_m: float | None
    filtered_position_m: Array | None
    velocity_mps: Array | None
    predicted_position_m: Array | None
    def to_dict(self) -> dict[str, Any]: ...

class BallTracker:
    def __init__(
        self,
        rig: StereoRig,
        *,
        min_depth_m: float = ...,
        max_depth_m: float = ...,
        hue_min_deg: float = ...,
        hue_max_deg: float = ...,
        sat_min: float = ...,
        val_min: float = ...,
        hue_histogram_bins: int | None = ...,
        max_coast_frames: int = ...,
    ) -> None: ...
    def update(self, left: Image, right: Image, t: float) -> BallFrame: ...
    @property
    def last_process_s(self) -> float: ...
    def reset(self) -> None: ...

@overload
def render_scene(scene: PathLike | dict[str, Any], return_rig: Literal[False] = ...) -> tuple[Image, Image, dict[str, Any]]: ...
@overload
def render_scene(scene: PathLike | dict[str, Any], return_rig: Literal[True]) -> tuple[Image, Image, dict[str, Any], StereoRig]: ...

class Calibration:
    rig: StereoRig
    method: str
    rms_left_px: float
    rms_right_px: float
    rms_stereo_px: float
    baseline_m: float
    pairs_used: int
    pairs_skipped: list[dict[str, str]]
    ekf_converged: bool
    def to_dict(self, rig_path: str = "") -> dict[str, Any]: ...

def calibrate(
    left_paths: Sequence[PathLike],
    right_paths: Sequence[PathLike],
    board: tuple[int, int] = (9, 6),
    square_m: float = 0.025,
    method: Literal["opencv", "ekf"] = "opencv",
) -> Calibration: ...

class ObstacleResult:
    count: int
    threshold: float
    regions: list[dict[str, Any]]
    def to_dict(self) -> dict[str, Any]: ...

def detect_obstacles(
    rig: StereoRig,
    left: Image,
    right: Image,
    *,
    min_area_px: int = ...,
    threshold_factor: float = ...,
    min_threshold: float = ...,
) -> ObstacleResult: ...

# Hand-eye servo loop with Python implementations of the robot interfaces.
class ArmRefusal:
    outside_workspace: ArmRefusal
    fault: ArmRefusal

class GripperState:
    open: GripperState
    closed: GripperState
    moving: GripperState

class HeadCamera:
    left: HeadCamera
    right: HeadCamera

class PanTilt:
    pan_rad: float
    tilt_rad: float
    def __init__(self, pan_rad: float = 0.0, tilt_rad: float = 0.0) -> None: ...

class ZoomRange:
    min_focal_mm: float
    max_focal_mm: float
    def __init__(self, min_focal_mm: float, max_focal_mm: float) -> None: ...

class SensorSpec:
    width_px: int
    height_px: int
    def __init__(self, width_mm: float = 8.8, height_mm: float = 6.6, width_px: int = 768, height_px: int = 576) -> None: ...

class ArmLimits:
    max_speed_mps: float
    max_accel_mps2: float
    latency_s: float

class ArmWorkspace:
    min_base_m: Array
    max_base_m: Array
    def __init__(self, min_base_m: Array, max_base_m: Array) -> None: ...

class Arm:
    def move_to(self, p_base: Array) -> ArmRefusal | None: ...
    def commanded_position(self) -> Array: ...
    def reported_position(self) -> Array: ...
    def motion_done(self) -> bool: ...
    def advance(self, dt_s: float) -> None: ...
    def limits(self) -> ArmLimits: ...
    def workspace(self) -> ArmWorkspace: ...

class ActiveStereoHead:
    def capture(self) -> tuple[Image, Image]: ...
    def set_pan_tilt(self, camera: HeadCamera, q: PanTilt) -> None: ...
    def pan_tilt(self, camera: HeadCamera) -> PanTilt: ...
    def set_focal_mm(self, focal_mm: float) -> None: ...
    def focal_mm(self) -> float: ...
    def zoom_range(self) -> ZoomRange: ...
    def sensor(self) -> SensorSpec: ...

class PanTiltRate:
    pan_radps: float
    tilt_radps: float
    def __init__(self, pan_radps: float = 0.0, tilt_radps: float = 0.0) -> None: ...

class PanTiltHeadLimits:
    min_pan_rad: float
    max_pan_rad: float
    min_tilt_rad: float
    max_tilt_rad: float
    max_rate_radps: float
    max_accel_radps2: float
    def __init__(self) -> None: ...
    def clamp(self, q: PanTilt) -> PanTilt: ...

class PanTiltHead:
    def command_rate(self, rate: PanTiltRate) -> None: ...
    def command_target(self, target: PanTilt) -> None: ...
    def joint_angles(self) -> PanTilt: ...
    def limits(self) -> PanTiltHeadLimits: ...
    def T_base_left(self, joints: PanTilt) -> Array: ...
    def advance(self, dt_s: float) -> None: ...

def aim_left_camera_at(head: PanTiltHead, p_base: Array, start: PanTilt = ...) -> PanTilt: ...

class StereoPixel:
    left_px: Array
    right_px: Array
    def __init__(self, left_px: Array, right_px: Array) -> None: ...

class StereoMeasurement:
    def __init__(self, target: StereoPixel, reference: StereoPixel) -> None: ...

class CornerSource:
    def measure(self, point_set: Literal["key", "with_auxiliary"]) -> StereoMeasurement | None: ...

class ServoResult:
    status: str
    reason: str
    iterations: int
    moves: int
    measurements: int
    final_residual_m: float
    final_move_base_m: Array
    residual_history_m: list[float]
    M: Array

class ServoLoop:
    def __init__(
        self,
        *,
        max_iterations: int = ...,
        vertical_offset_m: float = ...,
        coarse_probe_m: float = ...,
        fine_probe_m: float = ...,
        max_step_m: float = ...,
        fine_tolerance_m: float = ...,
        target_focal_mm: float | None = ...,
        fixate: bool = ...,
    ) -> None: ...
    def run(self, arm: Arm, head: ActiveStereoHead, corners: CornerSource) -> ServoResult: ...

# Paper A's ball grasp with Python implementations of the neck and the arm.
class GraspStep:
    phase: str
    ball_base: Array | None
    ball_velocity_base: Array | None
    arm_target_base: Array | None
    intercept_s: float | None
    image_error_rad: Array | None
    measurement_used: bool
    predicted_close_distance_m: float | None
    relative_speed_mps: float | None
    close_commanded: bool

class GraspController:
    def __init__(
        self,
        head: PanTiltHead,
        arm: Arm,
        *,
        use_prediction: bool = ...,
        head_gain_per_s: float = ...,
        head_feedforward: bool = ...,
        close_tolerance_m: float = ...,
        gripper_close_time_s: float = ...,
        max_intercept_horizon_s: float = ...,
        ride_along_radius_m: float = ...,
        lost_timeout_s: float = ...,
        horizontal_motion: bool = ...,
        ball_region: tuple[tuple[float, float], tuple[float, float]] | None = ...,
    ) -> None: ...
    def update(
        self,
        capture_time_s: float,
        joints_at_capture: PanTilt,
        p_left: Array | None = None,
        covariance_left: Array | None = None,
        now_s: float | None = None,
    ) -> GraspStep: ...
    @property
    def phase(self) -> str: ...
