"""Routes drawn per seed, so that a benchmark's runs differ in where they go as well as in their
errors: legs of random length joined by turns on the spot and by bends, S-bends, doorways, ramps up
and down in pairs, carpet or brick and stretches under trees, a short stop after most legs, and a
closing leg back to the start facing the way the chair set off (a closed loop, for the loop-closure
error: the start is met to about 10 um, the height to a few centimetres where a turn on a cross-slope
leaves the plane's rise under the next leg). Families: indoor (about 40-150 m), outdoor (150-500 m),
outdoor_long (1-2 km), the closing leg included. ROS-free.

The route is built as the YAML document the shipped routes are, and read by routes.parse_route, so
a drawn route is held to the same rules.
"""
import math

import numpy as np

from wheelchair_localization.kinematics.angles import wrap_angle_rad
from wheelchair_localization.sim.chair_motion import ChairMotion
from wheelchair_localization.sim.routes import parse_route

ROUTE_STREAM = 0x2047E  # the spawn key that separates the route's draw from the world's and the run's
FAMILIES = {
    # environment, length before the closing leg (m), leg length (m), cruise speed (m/s), surfaces
    'indoor': ('indoor', (30.0, 70.0), (3.0, 15.0), (0.8, 1.2), ('smooth', 'carpet')),
    'outdoor': ('outdoor', (120.0, 250.0), (8.0, 45.0), (1.0, 1.6), ('smooth', 'brick')),
    'outdoor_long': ('outdoor', (800.0, 1200.0), (30.0, 200.0), (1.2, 1.8), ('smooth', 'brick')),
}
RAMP_GRADE_PCT = 100.0 / 12.0  # a 1:12 ramp


def _leg(rng, family, length_m):
    environment, _, _, _, surfaces = FAMILIES[family]
    segment = {'forward_m': round(float(length_m), 3), 'surface': str(rng.choice(surfaces))}
    if environment == 'outdoor' and rng.random() < 0.25:
        segment['gps'] = 'obstructed'
    if environment == 'outdoor' and rng.random() < 0.2:
        segment['cross_slope_pct'] = round(float(rng.uniform(-3.0, 3.0)), 2)
    return segment


def _corner(rng, environment):
    """A change of heading: on the spot, or on a bend (or an S-bend, which changes none)."""
    turn = float(rng.choice((-1.0, 1.0)) * rng.uniform(30.0, 150.0))
    kind = rng.random()
    if kind < 0.4:
        return [{'turn_deg': round(turn, 2)}]
    radius = float(rng.uniform(1.0, 3.0) if environment == 'indoor' else rng.uniform(3.0, 15.0))
    if kind < 0.85:
        return [{'arc_m': round(radius * math.radians(abs(turn)), 4), 'turn_deg': round(turn, 2)}]
    swing = float(rng.uniform(20.0, 60.0))
    arc = round(radius * math.radians(swing), 4)
    sign = float(rng.choice((-1.0, 1.0)))
    return [{'arc_m': arc, 'turn_deg': round(sign * swing, 2)}, {'arc_m': arc, 'turn_deg': round(-sign * swing, 2)}]


def _end_pose(document):
    motion = ChairMotion(parse_route(document))
    while not motion.finished:
        motion.step(0.02)
    return motion.pose


def generate_route(family, seed):
    """A closed route of `family` drawn from `seed` (a Route, as routes.parse_route gives)."""
    if family not in FAMILIES:
        raise ValueError('route family must be one of %s, got %r' % (', '.join(sorted(FAMILIES)), family))
    environment, total_range, leg_range, speed_range, _ = FAMILIES[family]
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(ROUTE_STREAM,)))
    segments = [{'pause_s': 3.0}]
    total, ramp_up_pending = float(rng.uniform(*total_range)), None
    while _rolled_m(segments) < total:
        length = float(rng.uniform(*leg_range))
        if environment == 'indoor' and rng.random() < 0.3:  # a doorway in the leg
            before = round(0.5 * length, 3)
            segments += [_leg(rng, family, before), {'forward_m': 1.0, 'speed_mps': 0.4}]
            length -= before
        segments.append(_leg(rng, family, length))
        if ramp_up_pending is None and rng.random() < 0.15:  # a ramp up, and later the same ramp down
            ramp_up_pending = round(float(rng.uniform(4.0, 12.0)), 3)
            segments.append({'forward_m': ramp_up_pending, 'grade_pct': RAMP_GRADE_PCT})
        elif ramp_up_pending is not None and rng.random() < 0.5:
            segments.append({'forward_m': ramp_up_pending, 'grade_pct': -RAMP_GRADE_PCT})
            ramp_up_pending = None
        if rng.random() < 0.6:
            segments.append({'pause_s': 1.0})  # a rider's moment at a junction
        segments += _corner(rng, environment)
    if ramp_up_pending is not None:
        segments.append({'forward_m': ramp_up_pending, 'grade_pct': -RAMP_GRADE_PCT})
    segments.append({'forward_m': 1.0})  # onto the flat (the attitude eases over 0.6 m) before heading home
    document = {'name': '%s_seed_%d' % (family, seed), 'environment': environment,
                'cruise_speed_mps': round(float(rng.uniform(*speed_range)), 3), 'turn_rate_dps': 40.0,
                'segments': segments}
    # Back to the start: face it, drive there on the flat, turn to the heading the chair set off with.
    end = _end_pose(document)
    home = math.atan2(-end.y_m, -end.x_m)
    distance = math.hypot(end.x_m, end.y_m)
    segments += [{'turn_deg': math.degrees(wrap_angle_rad(home - end.yaw_rad))}]
    if distance > 1e-6:
        segments.append({'forward_m': distance})
    segments += [{'turn_deg': math.degrees(wrap_angle_rad(-home))}, {'pause_s': 2.0}]
    return parse_route(document)


def _rolled_m(segments):
    return sum(abs(segment.get('forward_m', 0.0)) + abs(segment.get('arc_m', 0.0)) for segment in segments)
