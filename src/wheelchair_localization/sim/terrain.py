"""The ground the simulated chair drives on: a plane given by its gradient in the world (rise per
metre east and north), and the attitude a chair standing on it with a given heading takes. Ramps
and cross-slopes are segments' planes; between them the chair's attitude changes over
TRANSITION_M of travel, as its castors and drive wheels reach the new plane one after the other.
ROS-free.

Conventions of REP-103: roll about the body's forward axis (left side up positive), pitch about
its left axis (nose down positive), yaw from east; Euler angles as Rz(yaw) Ry(pitch) Rx(roll).
"""
import math

import numpy as np

# About the C300's castor-to-drive-wheel distance: the length over which its attitude changes.
TRANSITION_M = 0.6
FLAT = (0.0, 0.0)


def world_gradient(grade, cross_slope, yaw_rad):
    """A plane rising by `grade` per metre ahead and `cross_slope` per metre to the left of a chair
    heading yaw_rad, as (rise per metre east, rise per metre north)."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return (grade * c - cross_slope * s, grade * s + cross_slope * c)


def slopes_at(gradient, yaw_rad):
    """(rise per metre ahead, rise per metre to the left) of a plane under a chair heading yaw_rad."""
    c, s = math.cos(yaw_rad), math.sin(yaw_rad)
    return (gradient[0] * c + gradient[1] * s, -gradient[0] * s + gradient[1] * c)


def attitude(gradient, yaw_rad):
    """(roll, pitch) of a chair on the plane, heading yaw_rad: its forward axis and its left axis in
    the plane. pitch = -atan(ahead); tan(roll) = left / sqrt(1 + ahead^2)."""
    ahead, left = slopes_at(gradient, yaw_rad)
    return math.atan(left / math.sqrt(1.0 + ahead * ahead)), -math.atan(ahead)


def horizontal_and_rise(distance_m, gradient, yaw_rad):
    """Travel of distance_m along the plane heading yaw_rad -> (horizontal distance, height gained)."""
    ahead = slopes_at(gradient, yaw_rad)[0]
    scale = 1.0 / math.sqrt(1.0 + ahead * ahead)
    return distance_m * scale, distance_m * ahead * scale


def body_rates(roll_rad, pitch_rad, roll_rate, pitch_rate, yaw_rate):
    """Body-frame (FLU) angular velocity from Euler angles and their rates (ZYX)."""
    sr, cr = math.sin(roll_rad), math.cos(roll_rad)
    sp, cp = math.sin(pitch_rad), math.cos(pitch_rad)
    return (roll_rate - sp * yaw_rate,
            cr * pitch_rate + sr * cp * yaw_rate,
            -sr * pitch_rate + cr * cp * yaw_rate)


def gravity_in_body(roll_rad, pitch_rad, gravity_mps2):
    """The specific force a resting accelerometer reads (FLU), the reaction to gravity: R^T (0, 0, g)."""
    sr, cr = math.sin(roll_rad), math.cos(roll_rad)
    sp, cp = math.sin(pitch_rad), math.cos(pitch_rad)
    return (-gravity_mps2 * sp, gravity_mps2 * cp * sr, gravity_mps2 * cp * cr)


def body_to_world(roll_rad, pitch_rad, yaw_rad):
    """The rotation Rz(yaw) Ry(pitch) Rx(roll) taking FLU body vectors into the world (ENU)."""
    sr, cr = math.sin(roll_rad), math.cos(roll_rad)
    sp, cp = math.sin(pitch_rad), math.cos(pitch_rad)
    sy, cy = math.sin(yaw_rad), math.cos(yaw_rad)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


class SlopeTransition(object):
    """The plane under the chair, blending from the last plane to the next over TRANSITION_M of travel."""

    def __init__(self):
        self.start = FLAT
        self.target = FLAT
        self.travelled_m = TRANSITION_M

    def enter(self, target):
        if target != self.target:
            self.start = self.current()
            self.target = target
            self.travelled_m = 0.0 if self.start != target else TRANSITION_M

    def advance(self, distance_m):
        self.travelled_m = min(TRANSITION_M, self.travelled_m + abs(distance_m))

    def current(self):
        if self.travelled_m >= TRANSITION_M:
            return self.target
        f = self.travelled_m / TRANSITION_M
        return tuple(start + f * (target - start) for start, target in zip(self.start, self.target))
