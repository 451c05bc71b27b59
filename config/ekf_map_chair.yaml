# robot_localization ekf_localization_node format plus the wheelchair options; loaded by launch/outdoor.launch.
# The map-frame filter: the same plus GPS; publishes map -> odom.
frequency: 30
sensor_timeout: 0.1
two_d_mode: false
transform_time_offset: 0.0
transform_timeout: 0.0
print_diagnostics: true
publish_tf: true
map_frame: map
odom_frame: odom
base_link_frame: base_link
world_frame: map

# Wheel odometry: forward speed, vertical speed (zero: the chair cannot jump) and yaw rate.
odom0: wheel/odom
odom0_config: [false, false, false,
               false, false, false,
               true,  false, true,
               false, false, true,
               false, false, false]
odom0_queue_size: 10
odom0_differential: false
odom0_relative: false

# Orientus: absolute roll, pitch, yaw and the angular rates. The thesis also set
# vx, vy, vz for the IMU; an Imu message carries no velocity, so (as in
# robot_localization) those flags have no effect and are kept only to match it.
imu0: imu/data
imu0_config: [false, false, false,
              true,  true,  true,
              true,  true,  true,
              true,  true,  true,
              false, false, false]
imu0_queue_size: 50
imu0_differential: false
imu0_relative: false
imu0_remove_gravitational_acceleration: true

# GPS through navsat_transform_node: x and y in the map frame.
odom1: odometry/gps
odom1_config: [true,  true,  false,
               false, false, false,
               false, false, false,
               false, false, false,
               false, false, false]
odom1_queue_size: 10
odom1_differential: false
odom1_relative: false

# The GPS' Doppler velocity (ENU, from RMC/VTG): with chair_gps_velocity_sensor below it is never
# fused as a body twist; its ground speed teaches the odometry scale.
twist0: gps/vel
twist0_config: [false, false, false,
                false, false, false,
                true,  true,  false,
                false, false, false,
                false, false, false]
twist0_queue_size: 10

# The wheelchair model (ekf_node options beyond robot_localization; see docs/wheelchair_model.md).
diff_drive_constraint: true
diff_drive_lateral_velocity_variance: 0.0001
prefer_gyro_yaw_rate: true
zero_velocity_updates: true
zero_velocity_window: 0.5
gyro_bias_estimation: true
magnetic_disturbance_rejection: true
magnetic_disturbance_window: 5.0
magnetic_disturbance_recovery: 30.0
compass_correlation_time: 5.0
disturbed_yaw_std: 0.0
chair_odometry_sensor: odom0
chair_imu_sensor: imu0
gps_bias_estimation: true
gps_bias_time_constant: 300.0
gps_bias_std: 2.0
gps_white_noise_std: 0.5
gps_innovation_gate: 4.0
# A fix that steps off the dead reckoning by metres (multipath) is held out until it comes back, 30 s at most.
gps_jump_gate: 4.0
gps_jump_max_hold: 30.0
# navsat_transform (no `datum`) puts the map's origin at the first fix: the fixes' error is relative to it
# (the bias states then have sqrt(2) gps_bias_std over 2 gps_bias_time_constant; false with a surveyed datum).
gps_datum_at_first_fix: true
chair_gps_sensor: odom1
odometry_scale_estimation: true
chair_gps_velocity_sensor: twist0
# The biases are filter states, as in the odom filter: the GPS error a Gauss-Markov state whose wander
# rate is learnt from the fixes against the dead reckoning (gps_bias_std and gps_bias_time_constant are
# where it starts, and it never goes below them), the Doppler velocity's noise learnt from its spread
# across the chair's heading.
compass_correlation_length: 2.0
# The compass' constant offset as a state, as in the odom filter (1 deg: mounting aligned by eye, the
# declination model's error, the AHRS's lag behind a gyro bias it has not learnt). Beside the GPS it is
# learnt, from the Doppler velocity across the chair's heading (a chair does not slip sideways) rather than
# from the fixes' slow wander; without it the map filter takes the compass for truer than any is mounted and
# is several times overconfident (docs/results.md, 2026-12-18: worlds whose AHRS is up to 2 deg off).
compass_offset_std: 0.0175
doppler_course_measurement: true

# A chair moves by its velocities: little noise on the pose itself, so the gyro and the wheels
# carry it between absolute fixes (robot_localization's default lets yaw wander 14 deg/sqrt(s)).
# Yaw, 1e-5 rad^2/s: what the gyro does not measure is its scale error (Orientus datasheet: < 0.5%),
# k^2 * turn angle * turn rate per turn (a quarter circle at 0.5-1 rad/s: 2-4e-5 rad^2/s while
# turning), over a route that turns about a quarter of the time; its noise density (0.004 deg/s/sqrt(Hz),
# 5e-9 rad^2/s) is negligible beside it. See docs/defaults.md.
process_noise_covariance: [0.0001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0.0001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0.001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0.03, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0.03, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0.00001, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0.025, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0.025, 0, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0.04, 0, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.02, 0, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.01, 0,
                           0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0.015]

# The chair's heading is not known before the compass speaks: its initial variance is that of a
# heading uniform on the circle, pi^2 / 3 = 3.29 rad^2 (robot_localization's 1e-9 would declare the
# filter's start, yaw 0, the truth, and the compass could then barely move it). Position and
# velocities start known: the world frame starts where the chair does, and it starts still.
initial_estimate_covariance: [1e-09, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 1e-09, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 1e-09, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 1e-09, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 1e-09, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 3.29, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09, 0,
                             0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1e-09]
