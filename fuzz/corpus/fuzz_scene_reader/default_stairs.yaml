%YAML:1.0
---
# The embedded default scene (stereoguide/sim/default_scenes.hpp) as a file: paper A's humanoid
# head 1.6 m above the floor, pitched down 28 degrees, a green three-step stair 2 m ahead, a red
# ball to the right, a textured floor and a wall 8 m ahead.
#   stereoguide sim render --scene scenes/default_stairs.yaml --out out/
# Format: docs/scene-format.md. World: x forward, y left, z up, floor z = 0. SI units.
# rig_file is relative to this file
rig_file: humanoid_head_rig.yaml
camera:                                 # the LEFT camera's pose in the world
  position_m: [0.0, 0.045, 1.6]
  yaw_deg: 0.0
  pitch_down_deg: 28.0
render:
  supersample: 2                        # 2x2 samples per pixel
  noise_sigma: 1.0                      # grey levels
  blur_sigma_px: 0.5
  seed: 0
floor:
  enabled: 1
  material: { albedo_rgb: [0.55, 0.5, 0.45], texture: noise, texture_scale_m: 0.03, texture_contrast: 0.5 }
wall:
  normal: [-1.0, 0.0, 0.0]              # normal . p = offset_m  ->  the plane x = 8 m
  offset_m: -8.0
  material: { albedo_rgb: [0.7, 0.7, 0.72], texture: noise, texture_scale_m: 0.08, texture_contrast: 0.4 }
stairs:
  - position_m: [2.0, 0.0, 0.0]         # middle of the first riser's bottom edge
    rpy_deg: [0.0, 0.0, 0.0]            # yaw (3rd) turns the stair about the vertical
    steps: 3
    rise_m: 0.10
    tread_m: 0.25
    width_m: 0.80
    top_depth_m: 0.40
    material: { albedo_rgb: [0.15, 0.65, 0.2], texture: solid }
spheres:
  - center_m: [1.5, -0.55, 0.1]
    radius_m: 0.1
    material: { albedo_rgb: [0.8, 0.08, 0.06], texture: solid }
