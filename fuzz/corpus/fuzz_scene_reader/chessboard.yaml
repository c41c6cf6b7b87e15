%YAML:1.0
---
# A 9x6 chessboard (25 mm squares) 0.7 m in front of an ideal parallel stereo rig, tilted 20
# degrees; no floor. The rig is given inline with plain lists (rig-file keys, docs/scene-format.md).
#   stereoguide sim render --scene scenes/chessboard.yaml --out board/
rig:
  image_width: 640
  image_height: 480
  M1: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]
  D1: [-0.05, 0.01, 0.0, 0.0, 0.0]
  M2: [600, 0, 319.5, 0, 600, 239.5, 0, 0, 1]
  D2: [-0.05, 0.01, 0.0, 0.0, 0.0]
  R: [1, 0, 0, 0, 1, 0, 0, 0, 1]
  T: [-0.09, 0, 0]                      # X_right = R X_left + T (OpenCV)
camera:
  position_m: [0.0, 0.0, 1.0]
  look_at_m: [0.7, 0.0, 1.0]
render: { supersample: 4, noise_sigma: 0.5, blur_sigma_px: 0.7, seed: 0 }
lighting: { direction_to_light: [-1.0, 0.2, 0.5], ambient: 0.75, diffuse: 0.25 }
background_rgb: [0.5, 0.5, 0.5]
floor: { enabled: 0 }
chessboards:
  # Board frame = OpenCV object points: inner corner (0,0) at the origin, x along the 9 columns,
  # y along the 6 rows, z into the board (the printed face looks along -z). Here the board faces
  # the camera (-x world): board x -> world -y, board y -> world -z, board z -> world +x, then a
  # 20 degree turn about the vertical.
  - position_m: [0.7, 0.1, 1.0625]
    rpy_deg: [-90.0, 0.0, -70.0]
    cols: 9
    rows: 6
    square_m: 0.025
    margin_m: 0.03
