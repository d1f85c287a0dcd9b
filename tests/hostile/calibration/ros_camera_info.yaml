image_width: 160
image_height: 120
camera_name: clip
camera_matrix:
  rows: 3
  cols: 3
  data: [120, 0, 79.5, 0, 120, 59.5, 0, 0, 1]
distortion_model: plumb_bob
distortion_coefficients:
  rows: 1
  cols: 5
  data: [-0.05, 0.01, 0, 0, 0]
rectification_matrix:
  rows: 3
  cols: 3
  data: [1, 0, 0, 0, 1, 0, 0, 0, 1]
