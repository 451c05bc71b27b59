"""The simulated C300's true motion along a route: a differential-drive body
that accelerates and brakes within limits, drives each segment's distance or
turns each segment's angle, and stops between segments, as a driver on a
joystick would. ROS-free.

Each segment follows a trapezoidal (or, when short, triangular) speed profile,
and the step that ends a segment is cut so the segment's distance or angle is
met exactly: the square closes to rounding error, so any loop-closure error in
an estimate is the estimate's.
"""
import math
from collections import namedtuple

ChairLimits = namedtuple('ChairLimits', 'max_speed_mps linear_acceleration_mps2 angular_acceleration_radps2')
# The C300 is limited to 7 km/h; a comfortable seated ride accelerates gently.
DEFAULT_LIMITS = ChairLimits(7.0 / 3.6, 0.5, 1.0)

TruePose = namedtuple('TruePose', 'x_m y_m yaw_rad')
MotionSample = namedtuple('MotionSample', 'pose linear_velocity_mps angular_velocity_radps '
                                          'linear_acceleration_mps2 distance_m heading_change_rad segment')


class ChairMotion(object):
    def __init__(self, route, limits=DEFAULT_LIMITS, start=TruePose(0.0, 0.0, 0.0)):
        if route.cruise_speed_mps > limits.max_speed_mps:
            raise ValueError('route cruise speed %.2f m/s exceeds the chair limit %.2f m/s'
                             % (route.cruise_speed_mps, limits.max_speed_mps))
        self.route = route
        self.limits = limits
        self.pose = start
        self.segment_index = 0
        self._done_in_segment = 0.0  # metres or radians of the current segment
        self._rate = 0.0  # current speed along the segment (m/s or rad/s, non-negative)
        self.distance_travelled_m = 0.0

    @property
    def finished(self):
        return self.segment_index >= len(self.route.segments)

    @property
    def segment(self):
        return None if self.finished else self.route.segments[self.segment_index]

    def step(self, dt_s):
        """Advance dt_s seconds; returns the MotionSample of the step (speeds at its end)."""
        segment = self.segment
        if segment is None:
            return MotionSample(self.pose, 0.0, 0.0, 0.0, 0.0, 0.0, None)
        if segment.kind == 'pause':
            self._done_in_segment += dt_s
            if self._done_in_segment >= segment.amount - 1e-12:
                self.segment_index += 1
                self._done_in_segment = 0.0
            return MotionSample(self.pose, 0.0, 0.0, 0.0, 0.0, 0.0, segment)
        if segment.kind == 'forward':
            cruise, acceleration = self.route.cruise_speed_mps, self.limits.linear_acceleration_mps2
        else:
            cruise, acceleration = self.route.turn_rate_radps, self.limits.angular_acceleration_radps2
        total = abs(segment.amount)
        remaining = total - self._done_in_segment
        # Fastest rate from which the chair can still stop within what remains.
        stoppable = math.sqrt(max(0.0, 2.0 * acceleration * remaining))
        target = min(cruise, stoppable)
        previous_rate = self._rate
        if target > self._rate:
            self._rate = min(target, self._rate + acceleration * dt_s)
        else:
            self._rate = max(target, self._rate - acceleration * dt_s)
        # Never stall a few millimetres short: keep a crawl until the segment is met.
        rate = max(self._rate, min(0.02 * cruise, remaining / dt_s))
        progress = min(remaining, 0.5 * (previous_rate + rate) * dt_s)
        if progress <= 0.0:
            progress = min(remaining, rate * dt_s)
        self._done_in_segment += progress
        sign = 1.0 if segment.amount >= 0 else -1.0
        distance = sign * progress if segment.kind == 'forward' else 0.0
        heading_change = sign * progress if segment.kind == 'turn' else 0.0
        self._integrate(distance, heading_change)
        self.distance_travelled_m += abs(distance)
        linear_velocity = sign * self._rate if segment.kind == 'forward' else 0.0
        angular_velocity = sign * self._rate if segment.kind == 'turn' else 0.0
        linear_acceleration = sign * (self._rate - previous_rate) / dt_s if segment.kind == 'forward' else 0.0
        if self._done_in_segment >= total - 1e-12:
            self.segment_index += 1
            self._done_in_segment = 0.0
            self._rate = 0.0
            linear_velocity = angular_velocity = 0.0
        return MotionSample(self.pose, linear_velocity, angular_velocity, linear_acceleration, distance,
                            heading_change, segment)

    def _integrate(self, distance_m, heading_change_rad):
        x, y, yaw = self.pose
        # Segments are either straight or on the spot, so the motion of one step is exact.
        x += distance_m * math.cos(yaw)
        y += distance_m * math.sin(yaw)
        yaw = math.atan2(math.sin(yaw + heading_change_rad), math.cos(yaw + heading_change_rad))
        self.pose = TruePose(x, y, yaw)
