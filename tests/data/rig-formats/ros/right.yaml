image_width: 640
image_height: 480
camera_name: narrow_stereo/right
camera_matrix:
  rows: 3
  cols: 3
  data: [598.90000,   0.00000, 322.10000,   0.00000, 599.40000, 238.60000,   0.00000,   0.00000,   1.00000]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.270000,  0.085000, -0.000500,  0.001100, -0.010000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 0.999922, -0.010016,  0.007512,  0.010000,  0.999948,  0.002093, -0.007533, -0.002018,  0.999970]
projection_matrix:
  rows: 3
  cols: 4
  data: [579.44661,   0.00000, 324.07590, -69.42315,   0.00000, 579.44661, 239.78534,   0.00000,   0.00000,   0.00000,   1.00000,   0.00000]
