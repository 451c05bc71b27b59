"""Randomized worlds: the seed split, the draw's ranges and reproducibility, the start pose and
standstill, and the turn-on gyro bias the IMU emulator gains for them."""
import math

import numpy as np
import pytest

from wheelchair_localization.sim import error_models, randomized_world
from wheelchair_localization.sim.chair_motion import TruePose
from wheelchair_localization.sim.chair_simulator import ChairSimulator
from wheelchair_localization.sim.device_emulators import OrientusEmulator
from wheelchair_localization.sim.routes import RouteError, parse_route

WORLDS = [randomized_world.draw_world(seed) for seed in randomized_world.development_seeds(400)]


def test_development_and_held_out_seeds_never_meet():
    development = set(randomized_world.development_seeds(50))
    held_out = set(randomized_world.held_out_seeds(50))
    assert not development & held_out
    assert not any(randomized_world.is_held_out(s) for s in development)
    assert all(randomized_world.is_held_out(s) for s in held_out)
    assert randomized_world.draw_world(held_out.pop()).held_out
    with pytest.raises(ValueError, match='development seeds'):
        randomized_world.development_seeds(10, first=randomized_world.HELD_OUT_FIRST_SEED - 5)
    with pytest.raises(ValueError, match='seed'):
        randomized_world.draw_world(-1)


def test_a_seed_always_draws_the_same_world_and_seeds_differ():
    assert randomized_world.draw_world(17) == randomized_world.draw_world(17)
    assert randomized_world.draw_world(17).gps_errors != randomized_world.draw_world(18).gps_errors


def spread(values):
    return min(values), max(values)


@pytest.mark.parametrize('group, field, low, high', [
    ('wheel_errors', 'wheel_base_ratio', 0.97, 1.03),
    ('wheel_errors', 'turn_scrub_std', 0.0, 0.03),
    ('imu_errors', 'gyro_turn_on_bias_radps', 0.0, math.radians(0.3)),
    ('imu_errors', 'indoor_disturbance_amplitude_rad', 0.0, math.radians(15.0)),
    ('imu_errors', 'outdoor_disturbance_amplitude_rad', 0.0, math.radians(5.0)),
    ('imu_errors', 'disturbance_wavelength_m', 2.0, 20.0),
    ('imu_errors', 'compass_mount_offset_rad', -math.radians(2.0), math.radians(2.0)),
    ('gps_errors', 'correlated_std_m', 0.5, 5.0),
    ('gps_errors', 'correlated_time_constant_s', 30.0, 900.0),
    ('gps_errors', 'velocity_noise_std_mps', 0.05, 0.3),
])
def test_each_parameter_spans_its_stated_range(group, field, low, high):
    values = [getattr(getattr(world, group), field) for world in WORLDS]
    lowest, highest = spread(values)
    assert low <= lowest and highest <= high
    width = high - low
    assert lowest < low + 0.05 * width and highest > high - 0.05 * width  # 400 draws reach both ends


def test_the_ranges_are_wider_than_the_defaults_the_filter_was_tuned_beside():
    # The fixed world's defaults lie inside the randomized ranges (its Doppler noise, 0.05 m/s, is the
    # range's lower end: the real capture shows more).
    for group, defaults in (('wheel_errors', error_models.DEFAULT_WHEEL_ERRORS),
                            ('imu_errors', error_models.DEFAULT_IMU_ERRORS),
                            ('gps_errors', error_models.DEFAULT_GPS_ERRORS)):
        for field in ('correlated_std_m', 'correlated_time_constant_s', 'indoor_disturbance_amplitude_rad',
                      'wheel_base_ratio', 'white_std_m', 'gyro_noise_std_radps'):
            if field not in defaults._fields:
                continue
            lowest, highest = spread([getattr(getattr(world, group), field) for world in WORLDS])
            assert lowest < getattr(defaults, field) < highest, field


def test_the_compass_mount_offset_takes_either_sign_and_leaves_the_other_draws_as_they_were():
    offsets = [w.imu_errors.compass_mount_offset_rad for w in WORLDS]
    assert sum(o < 0 for o in offsets) > 150 and sum(o > 0 for o in offsets) > 150
    # Draws of 917f94b, before the offset was drawn (from its own stream): the same worlds otherwise.
    for seed, base_ratio, turn_on_bias, gps_std, start_x in (
            (3, 0.9992424523604737, 0.000997219950253733, 2.6324165773232773, -16.762238543756496),
            (1000000, 1.027779139145223, 0.003942643153403195, 4.598713184491254, -2.100343146191385)):
        world = randomized_world.draw_world(seed)
        assert world.wheel_errors.wheel_base_ratio == base_ratio
        assert world.imu_errors.gyro_turn_on_bias_radps == turn_on_bias
        assert world.gps_errors.correlated_std_m == gps_std
        assert world.start.x_m == start_x and world.starts_still


def test_scale_and_left_right_difference_make_the_two_wheel_diameters():
    scales = [0.5 * (w.wheel_errors.left_diameter_ratio + w.wheel_errors.right_diameter_ratio) for w in WORLDS]
    differences = [w.wheel_errors.left_diameter_ratio - w.wheel_errors.right_diameter_ratio for w in WORLDS]
    assert 0.98 <= min(scales) and max(scales) <= 1.02
    assert max(abs(d) for d in differences) <= 0.006 * 1.02 + 1e-12
    assert min(differences) < 0 < max(differences)


def test_ordered_pairs_are_ordered():
    for world in WORLDS[:50]:
        for low, high in (world.gps_errors.outage_duration_s, world.gps_errors.multipath_jump_m,
                          world.imu_errors.dropout_duration_s):
            assert low <= high


def bias_of(errors, seed):
    imu = OrientusEmulator(errors, np.random.default_rng(seed), indoor=False)
    return imu.gyro_bias_frd.copy()


def test_the_turn_on_bias_has_its_magnitude_on_every_axis():
    quiet = error_models.DEFAULT_IMU_ERRORS._replace(gyro_bias_std_radps=0.0, gyro_turn_on_bias_radps=0.004)
    signs = set()
    for seed in range(20):
        bias = bias_of(quiet, seed)
        assert np.abs(bias) == pytest.approx([0.004] * 3)
        signs.update(np.sign(bias))
    assert signs == {-1.0, 1.0}


def test_without_a_turn_on_bias_the_emulator_draws_what_it_drew_before():
    # The default world's random stream is unchanged by the new parameter: fixed-world runs stay as they were.
    expected = np.random.default_rng(5).normal(0.0, error_models.DEFAULT_IMU_ERRORS.gyro_bias_std_radps, 3)
    assert bias_of(error_models.DEFAULT_IMU_ERRORS, 5) == pytest.approx(expected)


def test_a_randomized_world_drives_the_emulator():
    world = randomized_world.draw_world(3)
    imu = OrientusEmulator(world.imu_errors, np.random.default_rng(3), indoor=True)
    for _ in range(10):
        imu.update(0.005, TruePose(1.0, 2.0, 0.3), 0.5, 0.1, 0.0, 'smooth')
    assert imu._sample is not None and all(np.isfinite(imu._sample[3]))


def test_worlds_start_anywhere_facing_any_way_with_and_without_a_standstill():
    starts = [w.start for w in WORLDS]
    span = randomized_world.START_SPAN_M
    assert all(abs(p.x_m) <= span and abs(p.y_m) <= span for p in starts)
    assert min(p.yaw_rad for p in starts) < -3.0 and max(p.yaw_rad for p in starts) > 3.0
    still = sum(w.starts_still for w in WORLDS)
    assert 0.4 * len(WORLDS) < still < 0.6 * len(WORLDS)


def test_a_world_places_the_route_and_drops_its_leading_standstill_when_the_rider_sets_off_at_once():
    route = parse_route({'segments': [{'pause_s': 3.0}, {'forward_m': 2.0}, {'pause_s': 1.0}, {'turn_deg': 90}]})
    world = randomized_world.draw_world(5)
    moving_at_once = randomized_world.place(route, world._replace(starts_still=False))
    assert [s.kind for s in moving_at_once.segments] == ['forward', 'pause', 'turn']
    assert randomized_world.place(route, world._replace(starts_still=True)).segments == route.segments
    simulator = ChairSimulator(moving_at_once, 5, world.wheel_errors, world.imu_errors, world.gps_errors)
    assert tuple(simulator.motion.pose)[:3] == tuple(world.start)
    simulator.step()
    assert simulator.truth.linear_velocity_mps > 0.0  # moving from the first step


def test_a_route_may_say_where_the_chair_starts():
    route = parse_route({'start': {'x_m': 4.0, 'y_m': -2.0, 'yaw_deg': 90.0}, 'segments': [{'forward_m': 1.0}]})
    assert route.start == (4.0, -2.0, pytest.approx(math.pi / 2))
    assert parse_route({'segments': [{'forward_m': 1.0}]}).start == (0.0, 0.0, 0.0)
    with pytest.raises(RouteError, match='start'):
        parse_route({'start': {'x': 1.0}, 'segments': [{'forward_m': 1.0}]})


def steady_heading_error(coupling, bias_radps, time_constant_s=4.0, seconds=40.0):
    errors = error_models.DEFAULT_IMU_ERRORS._replace(
        gyro_noise_std_radps=0.0, gyro_bias_std_radps=0.0, gyro_bias_walk_radps_per_sqrt_s=0.0,
        gyro_turn_on_bias_radps=bias_radps, heading_noise_std_rad=0.0, outdoor_disturbance_amplitude_rad=0.0,
        ahrs_time_constant_s=time_constant_s, ahrs_gyro_coupling=coupling)
    imu = OrientusEmulator(errors, np.random.default_rng(2), indoor=False)
    for step in range(int(seconds / 0.005)):  # a slow turn on the spot, as a gyro bias shows in any motion
        imu.update(0.005, TruePose(0.0, 0.0, 0.1 * step * 0.005), 0.0, 0.1, 0.0, 'smooth')
    return imu.heading_error_rad, imu.gyro_bias_frd[2]


def test_a_coupled_ahrs_heading_carries_the_gyro_bias_times_its_time_constant():
    error, bias = steady_heading_error(1, math.radians(0.3))
    assert error == pytest.approx(bias * 4.0, rel=0.01)  # 1.2 deg at 0.3 deg/s and 4 s
    uncoupled, _ = steady_heading_error(0, math.radians(0.3))
    assert uncoupled == pytest.approx(0.0, abs=1e-12)
    assert all(w.imu_errors.ahrs_gyro_coupling == 1 for w in WORLDS[:20])
