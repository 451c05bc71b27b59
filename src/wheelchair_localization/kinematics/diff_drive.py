"""Differential-drive odometry from wheel-on-wheel encoder counts.

The encoders ride on skate wheels pressed against the chair's tyres, so a count
is a fixed length of tyre surface: the skate wheel's circumference over the
counts per revolution, whatever the tyre's own size. UMBmark (Borenstein & Feng)
corrections scale each side's distance (c_L, c_R) and the wheelbase (E_b).

Pose integration follows the exact arc of constant curvature over each step, with
the midpoint rule when the heading change is too small to divide by. The pose
covariance grows with the distance each wheel rolled: a wheel that rolled |ds|
metres adds variance k * |ds| to its own travel (Chong & Kleeman's model), plus the
quantisation of the two count readings that bound the step. ROS-free.

The 3x3 and 2x2 algebra is plain Python on nested lists (rows): numpy costs a
driver some 15 MB of memory and, on matrices this small, more time per step than
it saves.
"""
import math
from collections import namedtuple

from wheelchair_localization.kinematics.angles import wrap_angle_rad

# Below this heading change (rad) the exact-arc formula loses precision; the
# midpoint rule is then exact to well below a micrometre per step.
_SMALL_TURN_RAD = 1e-6

MotionStep = namedtuple('MotionStep', 'left_m right_m distance_m heading_change_rad')


def _pose_step_propagated(covariance, a, b):
    """F P F^T for a pose step's Jacobian F = [[1, 0, a], [0, 1, b], [0, 0, 1]] (P symmetric, as rows)."""
    (p00, p01, p02), (_, p11, p12), (_, _, p22) = covariance
    q02 = p02 + a * p22
    q12 = p12 + b * p22
    return [[p00 + a * (p02 + q02), p01 + a * p12 + b * q02, q02],
            [p01 + a * p12 + b * q02, p11 + b * (p12 + q12), q12],
            [q02, q12, p22]]


def _spread(columns, variances, base=None):
    """J diag(variances) J^T from J's two columns, one per independent source (the two wheels), added to
    `base` where one is given (in one pass: the pose step's propagated covariance)."""
    (a, b), (va, vb) = columns, variances
    if base is None:
        return [[va * ai * aj + vb * bi * bj for aj, bj in zip(a, b)] for ai, bi in zip(a, b)]
    return [[p + (va * ai * aj + vb * bi * bj) for p, aj, bj in zip(row, a, b)] for row, ai, bi in zip(base, a, b)]


def _diagonal(values):
    return [[v if i == j else 0.0 for j in range(len(values))] for i, v in enumerate(values)]


class DiffDriveGeometry(object):
    """Wheel geometry with units; validated on construction."""

    def __init__(self, counts_per_revolution, encoder_wheel_diameter_m, wheel_base_m,
                 left_diameter_factor=1.0, right_diameter_factor=1.0, wheel_base_factor=1.0):
        for name, value in (('counts_per_revolution', counts_per_revolution),
                            ('encoder_wheel_diameter_m', encoder_wheel_diameter_m),
                            ('wheel_base_m', wheel_base_m),
                            ('left_diameter_factor', left_diameter_factor),
                            ('right_diameter_factor', right_diameter_factor),
                            ('wheel_base_factor', wheel_base_factor)):
            if not (value > 0 and math.isfinite(value)):
                raise ValueError('%s must be a positive number, got %r' % (name, value))
        self.counts_per_revolution = counts_per_revolution
        self.encoder_wheel_diameter_m = encoder_wheel_diameter_m
        self.wheel_base_m = wheel_base_m
        self.left_diameter_factor = left_diameter_factor
        self.right_diameter_factor = right_diameter_factor
        self.wheel_base_factor = wheel_base_factor

    @property
    def metres_per_count(self):
        return math.pi * self.encoder_wheel_diameter_m / self.counts_per_revolution

    @property
    def left_metres_per_count(self):
        return self.metres_per_count * self.left_diameter_factor

    @property
    def right_metres_per_count(self):
        return self.metres_per_count * self.right_diameter_factor

    @property
    def effective_wheel_base_m(self):
        return self.wheel_base_m * self.wheel_base_factor

    def step(self, left_counts, right_counts):
        left_m = left_counts * self.left_metres_per_count
        right_m = right_counts * self.right_metres_per_count
        return MotionStep(left_m, right_m, 0.5 * (left_m + right_m),
                          (right_m - left_m) / self.effective_wheel_base_m)


class DiffDriveOdometry(object):
    """Dead-reckoned planar pose (x_m, y_m, heading_rad) with its 3x3 covariance.

    `left_variance_per_m`, `right_variance_per_m`: k of each wheel, the variance
    (m^2) of its travel per metre rolled.
    """

    def __init__(self, geometry, left_variance_per_m=1e-4, right_variance_per_m=1e-4):
        if left_variance_per_m < 0 or right_variance_per_m < 0:
            raise ValueError('variance coefficients must not be negative')
        self.geometry = geometry
        self.left_variance_per_m = left_variance_per_m
        self.right_variance_per_m = right_variance_per_m
        self.reset()

    def reset(self, x_m=0.0, y_m=0.0, heading_rad=0.0):
        self.x_m = x_m
        self.y_m = y_m
        self.heading_rad = heading_rad
        self.covariance = _diagonal([0.0, 0.0, 0.0])
        self.distance_m = 0.0
        self.linear_velocity_mps = 0.0
        self.angular_velocity_radps = 0.0
        self.velocity_covariance = _diagonal([self.quantisation_variance_m2(), self.quantisation_variance_m2()])

    def quantisation_variance_m2(self):
        # Each step is the difference of two readings, each uniform within one count.
        return self.geometry.metres_per_count ** 2 / 6.0

    def wheel_step_variances(self, step):
        """The (left, right) travel variances (m^2) of one step: independent, so the covariance is diagonal."""
        quantisation = self.quantisation_variance_m2()
        return (self.left_variance_per_m * abs(step.left_m) + quantisation,
                self.right_variance_per_m * abs(step.right_m) + quantisation)

    def update(self, left_counts, right_counts, dt_s):
        """Integrates one step of counts over dt_s seconds; returns the MotionStep."""
        step = self.geometry.step(left_counts, right_counts)
        base_m = self.geometry.effective_wheel_base_m
        heading = self.heading_rad
        ds, dtheta = step.distance_m, step.heading_change_rad
        mid = heading + 0.5 * dtheta
        if abs(dtheta) < _SMALL_TURN_RAD:
            dx, dy = ds * math.cos(mid), ds * math.sin(mid)
        else:
            radius_m = ds / dtheta
            dx = radius_m * (math.sin(heading + dtheta) - math.sin(heading))
            dy = -radius_m * (math.cos(heading + dtheta) - math.cos(heading))
        # Jacobians of the midpoint form, accurate to first order for either branch.
        cos_mid, sin_mid = math.cos(mid), math.sin(mid)
        wheel_variances = self.wheel_step_variances(step)
        # Each wheel's travel moves distance by 1/2 and heading by -+1/base: its column of the Jacobian.
        wheel_columns = [(cos_mid * 0.5 - 0.5 * ds * sin_mid * turn, sin_mid * 0.5 + 0.5 * ds * cos_mid * turn, turn)
                         for turn in (-1.0 / base_m, 1.0 / base_m)]
        self.covariance = _spread(wheel_columns, wheel_variances,
                                  _pose_step_propagated(self.covariance, -ds * sin_mid, ds * cos_mid))
        self.x_m += dx
        self.y_m += dy
        self.heading_rad = wrap_angle_rad(heading + dtheta)
        self.distance_m += abs(ds)
        if dt_s > 0:
            self.linear_velocity_mps = ds / dt_s
            self.angular_velocity_radps = dtheta / dt_s
            velocity_columns = [(0.5 / dt_s, turn / dt_s) for turn in (-1.0 / base_m, 1.0 / base_m)]
            self.velocity_covariance = _spread(velocity_columns, wheel_variances)
        return step
