%YAML:1.0
---
# Paper B's task (METHODS B3): two 3.5-inch floppy disks (90 x 94 mm, rounded corners) seen by a
# wide-baseline (0.94 m) verging stereo pair about 2 m away; dark disks on a light table.
#   stereoguide sim render --scene scenes/floppy_disks.yaml --out disks/
rig:
  image_width: 640
  image_height: 480
  M1: [1600, 0, 319.5, 0, 1600, 239.5, 0, 0, 1]   # a 25 mm lens on a 1/2-inch sensor, roughly
  D1: [0, 0, 0, 0, 0]
  M2: [1600, 0, 319.5, 0, 1600, 239.5, 0, 0, 1]
  D2: [0, 0, 0, 0, 0]
  # Both cameras verge 13 degrees toward each other (axes cross ~2.09 m from the cameras):
  # R = Ry(26 deg); the right centre is c = 0.94 (cos 13, 0, sin 13) in the left frame, T = -R c.
  R: [0.8987940463, 0, 0.4383711468, 0, 1, 0, -0.4383711468, 0, 0.8987940463]
  T: [-0.915915, 0, 0.211453]
camera:
  position_m: [0.0, 0.47, 1.2]
  look_at_m: [2.0, 0.0, 0.8]
render: { supersample: 3, noise_sigma: 1.0, blur_sigma_px: 0.6, seed: 0 }
floor: { enabled: 1, material: { albedo_rgb: [0.75, 0.72, 0.68], texture: noise, texture_scale_m: 0.05, texture_contrast: 0.2 } }
wall: { normal: [-1, 0, 0], offset_m: -3.0 }
plates:
  # Plate frame: origin at the bottom-left corner, x along the 90 mm width, y along the 94 mm
  # height, front face z = 0 with normal +z (toward the cameras here), thickness along -z.
  - position_m: [2.0, 0.05, 0.75]         # the target disk, standing, facing the cameras
    rpy_deg: [90.0, 0.0, -90.0]
    width_m: 0.090
    height_m: 0.094
    thickness_m: 0.003
    corner_radius_m: 0.003
  - position_m: [1.9, -0.1, 0.86]         # the reference disk (held by the arm)
    rpy_deg: [90.0, 0.0, -80.0]
    width_m: 0.090
    height_m: 0.094
    thickness_m: 0.003
    corner_radius_m: 0.003
    material: { albedo_rgb: [0.1, 0.12, 0.35], texture: solid }
