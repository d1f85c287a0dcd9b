this is: [not, a calibration
