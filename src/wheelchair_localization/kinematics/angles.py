"""Angles: the one place an angle is wrapped. ROS-free."""
import math


def wrap_angle_rad(angle_rad):
    """The same angle in (-pi, pi]."""
    return math.atan2(math.sin(angle_rad), math.cos(angle_rad))


def wrap_angles_rad(angles_rad):
    """The same angles (any array shape) in (-pi, pi]."""
    import numpy as np  # here: the drivers, which use wrap_angle_rad, run without numpy (drivers/lean_imports.py)
    return np.angle(np.exp(1j * np.asarray(angles_rad, dtype=float)))
