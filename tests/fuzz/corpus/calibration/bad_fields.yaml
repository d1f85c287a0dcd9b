%YAML:1.0
---
image_width: -5
image_height: 480
camera_matrix: !!opencv-matrix
   rows: 2
   cols: 3
   dt: d
   data: [ 600., 0., 319.5, 0., .nan, 239.5 ]
distortion_coefficients: !!opencv-matrix
   rows: 1
   cols: 3
   dt: 2d
   data: [ 1, 2, 3, 4, 5, 6 ]
