cam0:
  cam_overlaps: [1]
  camera_model: pinhole
  distortion_coeffs: [-0.28, 0.09, 0.0012, -0.0008]
  distortion_model: radtan
  intrinsics: [600.5, 601.2, 319.7, 240.3]
  resolution: [640, 480]
  rostopic: /cam0/image_raw
cam1:
  T_cn_cnm1:
  - [0.9997783834816436, -0.0015418835827859581, -0.02099539277671969, -0.1198]
  - [0.0014578867974867485, 0.999990875349216, -0.00401544323760721, 0.0012]
  - [0.021001392547098208, 0.003983944443120007, 0.9997715087447515, -0.0009]
  - [0.0, 0.0, 0.0, 1.0]
  cam_overlaps: [0]
  camera_model: pinhole
  distortion_coeffs: [-0.27, 0.085, -0.0005, 0.0011]
  distortion_model: radtan
  intrinsics: [598.9, 599.4, 322.1, 238.6]
  resolution: [640, 480]
  rostopic: /cam1/image_raw
