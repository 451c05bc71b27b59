# ekf_node for the late-measurement rostest: wheel odometry (vx, vyaw) and a pose input (x, y),
# robot_localization's defaults otherwise (no smooth_lagged_data).
frequency: 30
sensor_timeout: 1.0  # longer than the test ticks the clock past the last measurement
two_d_mode: true
world_frame: odom
publish_tf: false

odom0: wheel/odom
odom0_config: [false, false, false, false, false, false,
               true,  true,  false, false, false, true,
               false, false, false]

pose0: pose
pose0_config: [true, true, false, false, false, false,
               false, false, false, false, false, false,
               false, false, false]

process_noise_covariance: [0.05, 0.05, 0.06, 0.03, 0.03, 0.06, 0.025, 0.025, 0.04, 0.01, 0.01, 0.02, 0.01, 0.01, 0.015]
initial_estimate_covariance: [1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9, 1e-9]
