image_width: 640
image_height: 480
camera_name: narrow_stereo/left
camera_matrix:
  rows: 3
  cols: 3
  data: [600.50000,   0.00000, 319.70000,   0.00000, 601.20000, 240.30000,   0.00000,   0.00000,   1.00000]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.280000,  0.090000,  0.001200, -0.000800, -0.012000]
rectification_matrix:
  rows: 3
  cols: 3
  data: [ 0.999843, -0.011528, -0.013443,  0.011500,  0.999932, -0.002133,  0.013467,  0.001978,  0.999907]
projection_matrix:
  rows: 3
  cols: 4
  data: [579.44661,   0.00000, 324.07590,   0.00000,   0.00000, 579.44661, 239.78534,   0.00000,   0.00000,   0.00000,   1.00000,   0.00000]
