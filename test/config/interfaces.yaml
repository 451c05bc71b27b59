# ekf_node for the interface rostest: wheel odometry twist, an IMU mounted
# turned 90 degrees left (imu_link), and a pose input.
frequency: 30
sensor_timeout: 0.2
two_d_mode: false
world_frame: odom
publish_acceleration: true

odom0: wheel/odom
odom0_config: [false, false, false, false, false, false,
               true,  true,  false, false, false, true,
               false, false, false]

imu0: imu/data
imu0_config: [false, false, false, true, true, true,
              false, false, false, true, true, true,
              false, false, false]

pose0: pose
pose0_config: [true, true, false, false, false, false,
               false, false, false, false, false, false,
               false, false, false]
pose0_rejection_threshold: 1000.0

process_noise_covariance: [0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04, 0.01, 0.01, 0.02, 0.01, 0.01, 0.015]
initial_estimate_covariance: [1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0]
