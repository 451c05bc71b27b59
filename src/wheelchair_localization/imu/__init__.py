"""IMU samples in ROS conventions (ENU world, FLU body). No rospy here."""
