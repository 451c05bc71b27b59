"""wheelchair_localization: drivers, kinematics, calibration and evaluation tools (ROS-free cores)."""
