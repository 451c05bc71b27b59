"""Randomized worlds: each seed draws its own sensor error parameters from stated ranges, wider than
any default of the filter or the drivers, so that accuracy is judged over many chairs, floors and
skies rather than over the one world the defaults describe. ROS-free.

Seeds are split here, once, into a development set (what anyone may look at while changing the
code) and a held-out set (what benchmarks report beside it and no tuning looks at): a model that
only does well on the development seeds is a model of those seeds.

The draw uses its own random stream (the seed and WORLD_STREAM), so a world's parameters do not
depend on how many numbers the simulator's noise streams use, and the noise of a run does not
depend on whether its world was randomized.
"""
import math
from collections import namedtuple

import numpy as np

from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.routes import StartPose

# Development seeds are 1 .. HELD_OUT_FIRST_SEED - 1; held-out seeds start at HELD_OUT_FIRST_SEED.
HELD_OUT_FIRST_SEED = 1000000
WORLD_STREAM = 0x5701D  # the spawn key that separates the world's draw from the run's noise


def is_held_out(seed):
    return seed >= HELD_OUT_FIRST_SEED


def development_seeds(count, first=1):
    if first < 1 or first + count > HELD_OUT_FIRST_SEED:
        raise ValueError('development seeds are 1 .. %d' % (HELD_OUT_FIRST_SEED - 1))
    return list(range(first, first + count))


def held_out_seeds(count):
    return list(range(HELD_OUT_FIRST_SEED, HELD_OUT_FIRST_SEED + count))


def _uniform(low, high):
    return lambda rng: float(rng.uniform(low, high))


def _log_uniform(low, high):
    return lambda rng: float(math.exp(rng.uniform(math.log(low), math.log(high))))


def _ordered_pair(low, high):
    def draw(rng):
        a, b = sorted(rng.uniform(low, high, 2))
        return (float(a), float(b))
    return draw


# Each range with why it is that wide. The defaults of error_models describe one plausible chair;
# these span what a user's chair, floor and sky may be.
WHEEL_RANGES = (
    # Common scale of both wheels (tyre pressure, load, wear): +-2%.
    ('scale', _uniform(0.98, 1.02)),
    # Left/right diameter difference (UMBmark type B): Borenstein and Feng found a few tenths of a
    # percent on carefully built platforms; a wheel-on-wheel encoder adds its own mounting.
    ('left_right_difference', _uniform(-0.006, 0.006)),
    # Effective wheelbase (UMBmark type A): the tyres' contact patches are 5-8 cm wide on a 0.56 m base.
    ('wheel_base_ratio', _uniform(0.97, 1.03)),
    ('noise_variance_per_m', _log_uniform(5e-6, 1e-4)),
    # Tyre scrub in turns on the spot: castors and soft tyres, 0 to 3% of the travel.
    ('turn_scrub_std', _uniform(0.0, 0.03)),
    ('rough_ground_factor', _uniform(2.0, 12.0)),
)

IMU_RANGES = (
    # White gyro noise per 200 Hz sample: the Orientus' 0.004-0.006 deg/s/sqrt(Hz) and a chair's vibration.
    ('gyro_noise_std_radps', _uniform(0.002, 0.008)),
    ('gyro_bias_std_radps', lambda rng: 0.0),  # replaced by the turn-on bias below
    # Turn-on bias 0 to 0.3 deg/s: a MEMS gyro that was not calibrated after its last power cycle.
    ('gyro_turn_on_bias_radps', _uniform(0.0, math.radians(0.3))),
    ('gyro_bias_walk_radps_per_sqrt_s', _log_uniform(5e-7, 2e-5)),
    ('accel_noise_std_mps2', _uniform(0.02, 0.1)),
    ('vibration_std_mps2', _uniform(0.5, 3.0)),
    ('heading_noise_std_rad', _uniform(math.radians(0.05), math.radians(0.5))),
    # Compass disturbance near steel: 0-15 deg indoors, 0-5 deg outdoors (kerbside cars, lamp posts).
    ('indoor_disturbance_amplitude_rad', _uniform(0.0, math.radians(15.0))),
    ('outdoor_disturbance_amplitude_rad', _uniform(0.0, math.radians(5.0))),
    ('disturbance_wavelength_m', _uniform(2.0, 20.0)),
    ('ahrs_time_constant_s', _uniform(0.3, 5.0)),
    # A real AHRS: its heading integrates its own gyro, so a gyro bias b leaves it b * time constant off.
    ('ahrs_gyro_coupling', lambda rng: 1),
    # Steel adds a field of its own: heading, magnitude and dip all change where it is near.
    ('field_disturbance_vector', lambda rng: 1),
    ('dropout_rate_per_s', _uniform(0.0, 1.0 / 30.0)),
    ('dropout_duration_s', _ordered_pair(0.2, 3.0)),
)

GPS_RANGES = (
    # Gauss-Markov error: sigma 0.5-5 m, time constant 30-900 s (multipath that changes as the sky
    # does, and satellites rising and setting). The driver reports HDOP times its UERE, so the reported
    # accuracy over- or under-states the truth depending on the draw, as a real receiver's does.
    ('correlated_std_m', _uniform(0.5, 5.0)),
    ('correlated_time_constant_s', _log_uniform(30.0, 900.0)),
    ('white_std_m', _uniform(0.1, 1.5)),
    ('vertical_factor', _uniform(1.2, 2.5)),
    ('hdop_open', _uniform(0.7, 1.6)),
    ('hdop_obstructed', _uniform(1.6, 4.0)),
    ('outage_rate_per_s', _uniform(0.0, 1.0 / 20.0)),
    ('outage_duration_s', _ordered_pair(2.0, 20.0)),
    ('multipath_rate_per_s', _uniform(0.0, 1.0 / 60.0)),
    ('multipath_jump_m', _ordered_pair(2.0, 15.0)),
    ('multipath_duration_s', _ordered_pair(2.0, 20.0)),
    # Doppler velocity noise 0.05-0.3 m/s per axis (the BU-353 capture shows about 0.1 when still).
    ('velocity_noise_std_mps', _uniform(0.05, 0.3)),
    # Static navigation: off in a third of the worlds, else below 0.2-0.8 m/s (the capture holds its
    # course while its noisy speed reads up to 0.6 m/s).
    ('static_speed_threshold_mps', lambda rng: 0.0 if rng.random() < 1.0 / 3.0 else float(rng.uniform(0.2, 0.8))),
    ('static_zero_speed_probability', _uniform(0.0, 0.5)),
)

# Where the chair starts: anywhere within START_SPAN_M of the origin, facing any way (the filter's
# default start, the origin facing east, is then never the truth), and half the time without the
# standstill a route begins with (a rider who sets off at once gives the filter no still moment).
START_SPAN_M = 30.0
STANDSTILL_PROBABILITY = 0.5

# The AHRS turned against the chair's driving direction about the vertical, the same everywhere: bolted on by
# eye (a 0.1 m housing squared to a frame edge within about 2 mm is 1 deg), the frame against the wheels'
# rolling direction, and the declination the device applies against the site's true one (a field model is
# good to a few tenths of a degree at mid latitudes). Up to 2 deg either way, wider than the 1 deg the chair's
# odom filter allows it (compass_offset_std). Drawn from a stream of its own (MOUNT_STREAM), so that every
# other parameter of a world is the draw it was before the offset was drawn.
COMPASS_MOUNT_OFFSET_MAX_RAD = math.radians(2.0)
MOUNT_STREAM = 1

World = namedtuple('World', 'seed held_out wheel_errors imu_errors gps_errors start starts_still')


def _draw(ranges, rng):
    return {name: draw(rng) for name, draw in ranges}


def draw_world(seed):
    """The world of `seed`: its wheel, IMU and GPS error parameters (error_models' namedtuples)."""
    if not (isinstance(seed, int) and seed >= 0):
        raise ValueError('a world seed is a whole number >= 0, got %r' % (seed,))
    rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(WORLD_STREAM,)))
    wheel = _draw(WHEEL_RANGES, rng)
    scale, difference = wheel.pop('scale'), wheel.pop('left_right_difference')
    wheel['left_diameter_ratio'] = scale * (1.0 + 0.5 * difference)
    wheel['right_diameter_ratio'] = scale * (1.0 - 0.5 * difference)
    imu = _draw(IMU_RANGES, rng)
    mount_rng = np.random.default_rng(np.random.SeedSequence(seed, spawn_key=(WORLD_STREAM, MOUNT_STREAM)))
    imu['compass_mount_offset_rad'] = float(mount_rng.uniform(-COMPASS_MOUNT_OFFSET_MAX_RAD,
                                                              COMPASS_MOUNT_OFFSET_MAX_RAD))
    gps = _draw(GPS_RANGES, rng)
    start = StartPose(float(rng.uniform(-START_SPAN_M, START_SPAN_M)), float(rng.uniform(-START_SPAN_M, START_SPAN_M)),
                      float(rng.uniform(-math.pi, math.pi)))
    return World(seed, is_held_out(seed),
                 error_models.merge(error_models.DEFAULT_WHEEL_ERRORS, wheel, 'randomized world'),
                 error_models.merge(error_models.DEFAULT_IMU_ERRORS, imu, 'randomized world'),
                 error_models.merge(error_models.DEFAULT_GPS_ERRORS, gps, 'randomized world'),
                 start, bool(rng.random() < STANDSTILL_PROBABILITY))


def place(route, world):
    """The route as this world drives it: from the world's start pose, and without its leading
    standstill when the world's rider sets off at once."""
    segments = list(route.segments)
    if not world.starts_still:
        while len(segments) > 1 and segments[0].kind == 'pause':
            segments.pop(0)
    return route._replace(start=world.start, segments=tuple(segments))
