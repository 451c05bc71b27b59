# robot_localization navsat_transform_node format.
frequency: 10
delay: 0.0
# The simulated and the real driver report yaw in ENU already (0 = east), so no offset.
magnetic_declination_radians: 0.0
yaw_offset: 0.0
zero_altitude: true
broadcast_utm_transform: false
broadcast_utm_transform_as_parent_frame: false
publish_filtered_gps: true
use_odometry_yaw: false
wait_for_datum: false
