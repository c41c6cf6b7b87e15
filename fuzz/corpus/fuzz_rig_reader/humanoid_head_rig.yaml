%YAML:1.0
---
# stereoguide rig file (docs/rig-file.md). Left camera = reference; X_right = R X_left + T (metres);
# distortion in OpenCV order (k1 k2 p1 p2 k3 [k4 k5 k6]); ground_plane [nx ny nz d], n.X + d = 0 in the
# left camera frame, n toward the camera, d = camera height (m).
image_width: 640
image_height: 480
M1: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 600., 0., 3.1950000000000000e+02, 0., 600.,
       2.3950000000000000e+02, 0., 0., 1. ]
D1: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -5.0000000000000003e-02, 1.0000000000000000e-02,
       4.0000000000000002e-04, -2.9999999999999997e-04, 0. ]
M2: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 602., 0., 322., 0., 601., 238., 0., 0., 1. ]
D2: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -4.4999999999999998e-02, 8.0000000000000002e-03,
       -2.0000000000000001e-04, 2.9999999999999997e-04, 0. ]
R: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 9.9998476918159263e-01, 1.7453283658983090e-03,
       5.2359558565926419e-03, -1.7453044413689102e-03,
       9.9999847691328769e-01, -9.1384761977941821e-06,
       -5.2359638314195796e-03, -8.4703294725430034e-22,
       9.9998629224742674e-01 ]
T: !!opencv-matrix
   rows: 3
   cols: 1
   dt: d
   data: [ -8.9998629226343330e-02, 1.5707739972320193e-04,
       4.7123674482776217e-04 ]
