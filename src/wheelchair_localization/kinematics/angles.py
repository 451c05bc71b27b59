"""Angles. ROS-free."""
import math


def wrap_angle_rad(angle_rad):
    """The same angle in (-pi, pi]."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))
