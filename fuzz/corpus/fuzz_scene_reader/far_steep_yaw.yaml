%YAML:1.0
---
# A stair 2.8 m away turned 30 deg: its edges converge by ~4 deg in the image, which once split
# the baseline from its riser tops (stair_detector_test.cpp, FarStairsThatOnceFailed).
# Render: stereoguide sim render --scene tests/data/stairs/far_steep_yaw.yaml --out out/
rig:
  image_width: 640
  image_height: 480
  M1: [523.4649, 0, 319.5, 0, 523.4649, 239.5, 0, 0, 1]
  D1: [-0.05569, 0.02, 0.0003, -0.0002, 0.0]
  M2: [525.03529, 0, 322, 0, 524.51183, 238, 0, 0, 1]
  D2: [-0.05012, 0.015, -0.0002, 0.0003, 0.0]
  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]
  T: [-0.0617, 0.0, 0.0]
camera:
  position_m: [0.0, 0.03085, 1.65073]
  yaw_deg: 0.0
  pitch_down_deg: 26.49151
render:
  supersample: 2
  noise_sigma: 1.5
  blur_sigma_px: 0.5
  seed: 1
floor:
  enabled: 1
  material: { albedo_rgb: [0.55, 0.5, 0.45], texture: noise, texture_scale_m: 0.03, texture_contrast: 0.5 }
stairs:
  - position_m: [2.94552, -0.46453, 0.0]
    rpy_deg: [0.0, 0.0, -29.87364]
    steps: 3
    rise_m: 0.12454
    tread_m: 0.25
    width_m: 0.8
    top_depth_m: 0.4
    material: { albedo_rgb: [0.15, 0.65, 0.2], texture: solid }
