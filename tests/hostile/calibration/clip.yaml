%YAML:1.0
---
image_width: 160
image_height: 120
camera_matrix: !!opencv-matrix
   rows: 3
   cols: 3
   dt: d
   data: [ 120., 0., 7.9500000000000000e+01, 0., 120.,
       5.9500000000000000e+01, 0., 0., 1. ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 5
   dt: d
   data: [ -5.0000000000000003e-02, 1.0000000000000000e-02, 0., 0., 0. ]
