%YAML:1.0
---
# A stair 3 m away seen with a 7.3 cm baseline: its outline moves ~1 px against the floor
# homography; the difference image missed it while its gain came from a spread dominated by the
# flat paint (stair_detector_test.cpp, FarStairsThatOnceFailed).
# Render: stereoguide sim render --scene tests/data/stairs/far_short_baseline.yaml --out out/
rig:
  image_width: 640
  image_height: 480
  M1: [529.28357, 0, 319.5, 0, 529.28357, 239.5, 0, 0, 1]
  D1: [-0.06047, 0.02, 0.0003, -0.0002, 0.0]
  M2: [530.87142, 0, 322, 0, 530.34214, 238, 0, 0, 1]
  D2: [-0.05442, 0.015, -0.0002, 0.0003, 0.0]
  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]
  T: [-0.07323, 0.0, 0.0]
camera:
  position_m: [0.0, 0.03661, 1.63837]
  yaw_deg: 0.0
  pitch_down_deg: 24.98804
render:
  supersample: 2
  noise_sigma: 1.5
  blur_sigma_px: 0.5
  seed: 13
floor:
  enabled: 1
  material: { albedo_rgb: [0.55, 0.5, 0.45], texture: noise, texture_scale_m: 0.03, texture_contrast: 0.5 }
stairs:
  - position_m: [3.09684, -0.39062, 0.0]
    rpy_deg: [0.0, 0.0, -23.96355]
    steps: 3
    rise_m: 0.09464
    tread_m: 0.25
    width_m: 0.8
    top_depth_m: 0.4
    material: { albedo_rgb: [0.15, 0.65, 0.2], texture: solid }
