# robot_localization ekf_localization_node format plus the wheelchair options; loaded by launch/include/ekf_odom.launch (indoor.launch and outdoor.launch).
# The odom-frame filter: wheel odometry + IMU, continuous, no GPS.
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
world_frame: odom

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
# The field's local deviations belong to places: objects a metre or two across (street furniture, cars,
# manhole covers, rebar) a few metres away bend it over a couple of metres of travel.
compass_correlation_length: 2.0
# A constant offset of the compass (mounting aligned by eye, the declination model's error, the AHRS's
# lag behind a gyro bias it has not learnt): a state of 1 deg, which driving never averages away.
compass_offset_std: 0.0175
disturbed_yaw_std: 0.0
chair_odometry_sensor: odom0
chair_imu_sensor: imu0
# The gyro bias, the odometry scale and (with a GPS) its bias are states of the filter, with their
# cross-covariance (docs: the wheelchair model). The scale is carried without a GPS too: unobserved,
# it makes the position's covariance grow with the distance driven, as a scale error does the error.
odometry_scale_estimation: true

# A chair moves by its velocities: little noise on the pose itself, so the gyro and the wheels
# carry it between absolute fixes (robot_localization's default lets yaw wander 14 deg/sqrt(s)).
# Yaw, 1e-5 rad^2/s: what the gyro does not measure is its scale error (Orientus datasheet: < 0.5%),
# k^2 * turn angle * turn rate per turn (a quarter circle at 0.5-1 rad/s: 2-4e-5 rad^2/s while
# turning), over a route that turns about a quarter of the time; its noise density (0.004 deg/s/sqrt(Hz),
# 5e-9 rad^2/s) is negligible beside it. See docs/defaults.md.
process_noise_covariance: [0.001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
                           0, 0.001, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0,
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

