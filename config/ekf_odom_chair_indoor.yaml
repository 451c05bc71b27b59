# Loaded after ekf_odom_chair.yaml indoors (indoor.launch, and the benchmarks' corridors).
# The Orientus reports its clean-field heading accuracy (about half a degree); a building's
# steel bends the field by several degrees where the chair starts, standing still, so the
# disturbance check (compass against gyro) cannot see it. Fused with at least 0.15 rad
# (8.6 degrees), the indoor heading's covariance covers that offset; the gyro carries the
# heading's changes either way. The chair model only: robot_localization's configuration
# (ekf_odom.yaml) has no use for it.
compass_std_floor: 0.15
