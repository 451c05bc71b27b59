# UMBmark calibration that indoor.launch and outdoor.launch give encoder_odometry
# (~calibration_file). These are the uncalibrated values; `rosrun
# wheelchair_localization umbmark ... --install` replaces this file with the
# chair's own (see docs/calibration.md).
c_L: 1.0
c_R: 1.0
E_b: 1.0
left_variance_per_m: 0.0001
right_variance_per_m: 0.0001
