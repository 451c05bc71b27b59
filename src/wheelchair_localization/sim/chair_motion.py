"""The simulated C300's true motion along a route: a differential-drive body
that accelerates and brakes within limits, drives each segment's distance or
turns each segment's angle (or both, along an arc), and stops between
segments, as a driver on a joystick would. ROS-free.

Each segment follows a trapezoidal (or, when short, triangular) speed profile;
straights and arcs in the same direction are driven through without stopping
(the chair slows only as far as the next one's speed needs). The step that
ends a segment is cut so the segment's distance or angle is met exactly: the
square closes to rounding error, so any loop-closure error in an estimate is
the estimate's.
"""
import math
from collections import namedtuple

from wheelchair_localization.kinematics.angles import wrap_angle_rad
from wheelchair_localization.sim import terrain

ChairLimits = namedtuple('ChairLimits', 'max_speed_mps linear_acceleration_mps2 angular_acceleration_radps2')
# The C300 is limited to 7 km/h; a comfortable seated ride accelerates gently.
DEFAULT_LIMITS = ChairLimits(7.0 / 3.6, 0.5, 1.0)

# Roll, pitch and height come from the ground's slope (sim/terrain.py); 0 on the flat.
TruePose = namedtuple('TruePose', 'x_m y_m yaw_rad z_m roll_rad pitch_rad', defaults=(0.0, 0.0, 0.0))
# body_rates_radps: the body's (FLU) angular velocity, roll and pitch rates included (None: yaw rate only).
MotionSample = namedtuple('MotionSample', 'pose linear_velocity_mps angular_velocity_radps '
                                          'linear_acceleration_mps2 distance_m heading_change_rad segment '
                                          'body_rates_radps', defaults=(None,))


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
        self._ground = terrain.SlopeTransition()
        self._entered_index = -1
        self._profiles = {}
        self._enter_segment()
        self.pose = self._on_ground(self.pose.x_m, self.pose.y_m, self.pose.yaw_rad, self.pose.z_m)

    @property
    def finished(self):
        return self.segment_index >= len(self.route.segments)

    @property
    def segment(self):
        return None if self.finished else self.route.segments[self.segment_index]

    def _limits_of(self, segment):
        """(cruise rate, acceleration) of a moving segment: m/s and m/s^2, or rad/s and rad/s^2 on the spot."""
        if segment.kind == 'turn':
            return self.route.turn_rate_radps, self.limits.angular_acceleration_radps2
        cruise = self.route.cruise_speed_mps
        if segment.speed_mps:  # a doorway
            cruise = min(cruise, segment.speed_mps)
        if segment.kind == 'arc':  # the yaw rate of a bend stays within the route's turn rate, as a rider's would
            cruise = min(cruise, self.route.turn_rate_radps / abs(segment.curvature_per_m))
        return cruise, self.limits.linear_acceleration_mps2

    def _rolls_on(self, index):
        """Whether the chair keeps rolling from segment `index` into the next (straights and arcs in the
        same direction: a rider does not stop between a straight and the bend after it)."""
        segments = self.route.segments
        if index + 1 >= len(segments):
            return False
        here, after = segments[index], segments[index + 1]
        rolling = ('forward', 'arc')
        return here.kind in rolling and after.kind in rolling and (here.amount >= 0) == (after.amount >= 0)

    def _exit_rate(self, index):
        """The fastest speed at which segment `index` may end, so that every later limit can still be met."""
        limit, chain = 0.0, []
        while self._rolls_on(index + len(chain)):
            chain.append(index + len(chain) + 1)
        for later in reversed(chain):  # from the end of the chain, where the chair stops
            cruise, acceleration = self._limits_of(self.route.segments[later])
            limit = min(cruise, math.sqrt(limit * limit + 2.0 * acceleration * abs(self.route.segments[later].amount)))
        return limit

    def _profile_of(self, index):
        """(cruise rate, acceleration, exit rate) of segment `index`: the route is fixed, so once per segment
        (the exit rate looks along the whole chain of segments the chair rolls through)."""
        profile = self._profiles.get(index)
        if profile is None:
            profile = self._profiles[index] = self._limits_of(self.route.segments[index]) + (self._exit_rate(index),)
        return profile

    def _enter_segment(self):
        """A straight or an arc starts: the ground ahead is its plane, from the heading it starts with."""
        if self.finished or self._entered_index == self.segment_index:
            return
        self._entered_index = self.segment_index
        segment = self.segment
        if segment.kind in ('forward', 'arc'):
            self._ground.enter(terrain.world_gradient(segment.grade, segment.cross_slope, self.pose.yaw_rad))

    def _on_ground(self, x_m, y_m, yaw_rad, z_m):
        roll, pitch = terrain.attitude(self._ground.current(), yaw_rad)
        return TruePose(x_m, y_m, yaw_rad, z_m, roll, pitch)

    def step(self, dt_s):
        """Advance dt_s seconds; returns the MotionSample of the step (speeds at its end)."""
        before = self.pose
        sample = self._step(dt_s)
        if before.roll_rad == 0.0 and before.pitch_rad == 0.0 and self.pose.roll_rad == 0.0 and \
                self.pose.pitch_rad == 0.0:
            return sample  # on the flat the body turns about its vertical only: the yaw rate says it all
        rates = terrain.body_rates(self.pose.roll_rad, self.pose.pitch_rad,
                                   (self.pose.roll_rad - before.roll_rad) / dt_s,
                                   (self.pose.pitch_rad - before.pitch_rad) / dt_s, sample.angular_velocity_radps)
        return sample._replace(body_rates_radps=rates)

    def _step(self, dt_s):
        self._enter_segment()
        segment = self.segment
        if segment is None:
            return MotionSample(self.pose, 0.0, 0.0, 0.0, 0.0, 0.0, None)
        if segment.kind == 'pause':
            self._done_in_segment += dt_s
            if self._done_in_segment >= segment.amount - 1e-12:
                self.segment_index += 1
                self._done_in_segment = 0.0
            return MotionSample(self.pose, 0.0, 0.0, 0.0, 0.0, 0.0, segment)
        cruise, acceleration, exit_rate = self._profile_of(self.segment_index)
        total = abs(segment.amount)
        remaining = total - self._done_in_segment
        # Fastest rate from which the chair can still slow to the exit rate within what remains.
        stoppable = math.sqrt(max(0.0, exit_rate * exit_rate + 2.0 * acceleration * remaining))
        target = min(cruise, stoppable)
        previous_rate = self._rate
        if target > self._rate:
            self._rate = min(target, self._rate + acceleration * dt_s)
        else:
            self._rate = max(target, self._rate - acceleration * dt_s)
        # Never stall a few millimetres short: keep a crawl until the segment is met.
        rate = max(self._rate, min(0.02 * cruise, remaining / dt_s))
        wanted = 0.5 * (previous_rate + rate) * dt_s
        progress = min(remaining, wanted)
        if progress <= 0.0:
            progress = min(remaining, rate * dt_s)
        sign = 1.0 if segment.amount >= 0 else -1.0
        moves = segment.kind in ('forward', 'arc')
        linear_acceleration = sign * (self._rate - previous_rate) / dt_s if moves else 0.0
        distance, heading_change = self._advance(segment, progress)
        self._done_in_segment += progress
        if self._done_in_segment >= total - 1e-12:
            rolls_on = self._rolls_on(self.segment_index)
            self.segment_index += 1
            self._done_in_segment = 0.0
            if rolls_on:  # the rest of the step's travel is made on the next segment
                self._enter_segment()
                segment = self.segment
                carried = min(wanted - progress, abs(segment.amount))
                more_distance, more_heading = self._advance(segment, carried)
                self._done_in_segment = carried
                distance += more_distance
                heading_change += more_heading
            else:
                self._rate = 0.0
        curvature = segment.curvature_per_m if segment.kind == 'arc' else 0.0
        linear_velocity = sign * self._rate if moves else 0.0
        angular_velocity = sign * self._rate if segment.kind == 'turn' else curvature * self._rate
        return MotionSample(self.pose, linear_velocity, angular_velocity, linear_acceleration, distance,
                            heading_change, segment)

    def _advance(self, segment, progress):
        """Moves the pose by `progress` (m or rad) along a segment; returns (distance_m, heading_change_rad)."""
        sign = 1.0 if segment.amount >= 0 else -1.0
        if segment.kind == 'turn':
            distance, heading_change = 0.0, sign * progress
        else:  # an arc turns by its curvature per metre rolled, in the same sense forwards and in reverse
            distance = sign * progress
            heading_change = segment.curvature_per_m * progress if segment.kind == 'arc' else 0.0
        self._integrate(distance, heading_change)
        self.distance_travelled_m += abs(distance)
        return distance, heading_change

    def _integrate(self, distance_m, heading_change_rad):
        x, y, yaw, z = self.pose.x_m, self.pose.y_m, self.pose.yaw_rad, self.pose.z_m
        # Along a chord of the step's circle (exact for straights, turns on the spot and arcs alike), on
        # the slope: what the wheels roll is along the ground, its horizontal part moves the chair on the map.
        chord_yaw = yaw + 0.5 * heading_change_rad
        half = 0.5 * heading_change_rad
        chord_m = distance_m * (math.sin(half) / half if abs(half) > 1e-9 else 1.0)
        if distance_m:
            chord_m, rise_m = terrain.horizontal_and_rise(chord_m, self._ground.current(), chord_yaw)
            z += rise_m
            self._ground.advance(distance_m)
        x += chord_m * math.cos(chord_yaw)
        y += chord_m * math.sin(chord_yaw)
        yaw = wrap_angle_rad(yaw + heading_change_rad)
        self.pose = self._on_ground(x, y, yaw, z)
