# ekf_node for the simulated-clock rostest: wheel odometry twist only.
frequency: 30
two_d_mode: true
world_frame: odom
odom0: wheel/odom
odom0_config: [false, false, false, false, false, false,
               true,  false, false, false, false, true,
               false, false, false]
