"""Arcs in routes: parsing, the chair's motion along circles and through chained bends, and the
wheels' counts along them (decoded with the drivers' own odometry)."""
import math

import numpy as np
import pytest

from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.chair_motion import ChairMotion
from wheelchair_localization.sim.chair_simulator import ChairSimulator
from wheelchair_localization.sim.routes import RouteError, parse_route, route_length_m

from dead_reckoning_support import decode_dead_reckoning

STEP_S = 0.005
PERFECT_WHEELS = error_models.DEFAULT_WHEEL_ERRORS._replace(
    left_diameter_ratio=1.0, right_diameter_ratio=1.0, wheel_base_ratio=1.0, noise_variance_per_m=0.0,
    turn_scrub_std=0.0)


def drive(route):
    motion, samples = ChairMotion(route), []
    while not motion.finished:
        samples.append(motion.step(STEP_S))
    return motion, samples


def test_a_full_circle_closes_on_its_radius():
    radius = 3.0
    circle = parse_route({'segments': [{'arc_m': 2 * math.pi * radius, 'turn_deg': 360}]})
    assert route_length_m(circle) == pytest.approx(2 * math.pi * radius)
    motion, samples = drive(circle)
    assert math.hypot(motion.pose.x_m, motion.pose.y_m) < 1e-6
    assert motion.pose.yaw_rad == pytest.approx(0.0, abs=1e-9)
    # Counter-clockwise from the origin facing +x: the centre is at (0, r), every pose r from it.
    distances = [math.hypot(s.pose.x_m, s.pose.y_m - radius) for s in samples]
    assert min(distances) == pytest.approx(radius, abs=1e-6) and max(distances) == pytest.approx(radius, abs=1e-6)
    assert max(s.pose.y_m for s in samples) == pytest.approx(2 * radius, abs=1e-3)


def test_the_speed_on_a_bend_keeps_the_yaw_rate_within_the_routes_turn_rate():
    tight = parse_route({'cruise_speed_mps': 1.5, 'turn_rate_dps': 40,
                         'segments': [{'arc_m': 2 * math.pi, 'turn_deg': 360}]})  # radius 1 m
    _, samples = drive(tight)
    assert max(abs(s.angular_velocity_radps) for s in samples) == pytest.approx(math.radians(40), rel=1e-6)
    assert max(s.linear_velocity_mps for s in samples) == pytest.approx(math.radians(40) * 1.0, rel=1e-6)


def test_a_figure_eight_is_driven_through_without_stopping_and_returns_to_the_start():
    radius = 4.0
    eight = parse_route({'cruise_speed_mps': 1.2, 'segments': [
        {'forward_m': 2.0}, {'arc_m': 2 * math.pi * radius, 'turn_deg': 360},
        {'arc_m': 2 * math.pi * radius, 'turn_deg': -360}, {'forward_m': 2.0}]})
    motion, samples = drive(eight)
    assert math.hypot(motion.pose.x_m - 4.0, motion.pose.y_m) < 1e-6
    fast = [i for i, s in enumerate(samples) if s.linear_velocity_mps > 1.0]
    moving = samples[fast[0]:fast[-1]]
    assert min(s.linear_velocity_mps for s in moving) > 1.0  # no stop between the straights and the bends
    assert {s.segment.kind for s in moving} == {'forward', 'arc'}
    # The yaw rate changes sign with the bend; the speed is continuous through every junction.
    speeds = np.array([s.linear_velocity_mps for s in samples[:-1]])  # the last step stops from a crawl
    assert np.max(np.abs(np.diff(speeds))) <= 0.5 * STEP_S + 1e-9  # within the acceleration limit
    assert {np.sign(round(s.angular_velocity_radps, 6)) for s in moving} == {-1.0, 0.0, 1.0}


def test_the_motion_is_consistent_with_its_velocities():
    s_bend = parse_route({'segments': [{'arc_m': 5.0, 'turn_deg': 60}, {'arc_m': 5.0, 'turn_deg': -60}]})
    _, samples = drive(s_bend)
    travelled = sum(s.distance_m for s in samples)
    assert travelled == pytest.approx(10.0, abs=1e-9)
    assert sum(s.heading_change_rad for s in samples) == pytest.approx(0.0, abs=1e-9)
    integrated = sum(s.linear_velocity_mps * STEP_S for s in samples)
    assert integrated == pytest.approx(travelled, rel=0.01)


def test_a_stop_separates_a_straight_from_a_turn_on_the_spot_as_before():
    route = parse_route({'segments': [{'forward_m': 2.0}, {'turn_deg': 90}, {'forward_m': 2.0}]})
    _, samples = drive(route)
    turning = [i for i, s in enumerate(samples) if s.segment.kind == 'turn']
    assert samples[turning[0] - 1].linear_velocity_mps == 0.0


@pytest.mark.parametrize('segment, message', [
    ({'arc_m': 1.0, 'turn_deg': 180}, 'radius'),  # 0.32 m: tighter than the chair turns about a point
    ({'arc_m': 0.0, 'turn_deg': 10}, 'arc_m'),
    ({'arc_m': 3.0, 'forward_m': 1.0}, 'exactly one'),
])
def test_bad_arcs_are_refused(segment, message):
    with pytest.raises(RouteError, match=message):
        parse_route({'segments': [segment]})


def test_perfect_wheels_dead_reckon_a_circle():
    circle = parse_route({'segments': [{'pause_s': 0.5}, {'arc_m': 2 * math.pi * 2.5, 'turn_deg': 360}]})
    simulator = ChairSimulator(circle, 1, PERFECT_WHEELS, error_models.DEFAULT_IMU_ERRORS,
                               error_models.DEFAULT_GPS_ERRORS, settle_s=0.5)
    odometry = decode_dead_reckoning(simulator)
    assert math.hypot(odometry.x_m, odometry.y_m) < 0.05  # quantisation of 128 counts per revolution


def test_a_doorway_caps_the_speed_and_the_chair_slows_before_it():
    route = parse_route({'cruise_speed_mps': 1.2, 'segments': [{'forward_m': 6.0}, {'forward_m': 1.0, 'speed_mps': 0.4},
                                                               {'forward_m': 6.0}]})
    _, samples = drive(route)
    through = [s.linear_velocity_mps for s in samples if s.segment.speed_mps]
    # Slowed before it (within the few 5 ms steps of braking the last one carries in), not in it.
    assert max(through) <= 0.4 + 3 * 0.5 * STEP_S and min(through) > 0.3
    assert max(s.linear_velocity_mps for s in samples) == pytest.approx(1.2)
    with pytest.raises(RouteError, match='speed_mps'):
        parse_route({'segments': [{'turn_deg': 90, 'speed_mps': 0.3}]})
