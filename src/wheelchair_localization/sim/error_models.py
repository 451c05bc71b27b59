"""Error models of the simulated chair's sensors, each with its parameters in
one namedtuple (defaults chosen for a C300 with the thesis' sensors) and a
seeded numpy Generator, so a run is reproducible from its seed. ROS-free.
"""
import math
from collections import namedtuple

import numpy as np

WheelErrors = namedtuple('WheelErrors', [
    'left_diameter_ratio',        # effective / nominal skate-wheel diameter, left (UMBmark type B); both
                                  # about 1% large: the tyres' rolling radius under load (odometry scale)
    'right_diameter_ratio',
    'wheel_base_ratio',           # true / nominal wheelbase (UMBmark type A)
    'noise_variance_per_m',       # per-wheel random travel error, m^2 per metre rolled (smooth floor)
    'turn_scrub_std',             # per turn on the spot: relative error of both wheels' travel (tyre scrub)
    'rough_ground_factor',        # noise variance multiplier on brick paving
])
DEFAULT_WHEEL_ERRORS = WheelErrors(1.0105, 1.0097, 1.01, 2e-5, 0.01, 6.0)

ImuErrors = namedtuple('ImuErrors', [
    'gyro_noise_std_radps',       # white, per sample
    'gyro_bias_std_radps',        # initial bias per axis, drawn once per run
    'gyro_bias_walk_radps_per_sqrt_s',  # 2e-6: a few deg/h over a run, the Orientus' bias stability
    'accel_noise_std_mps2',       # smooth ground
    'vibration_std_mps2',         # extra on brick paving
    'heading_noise_std_rad',      # the AHRS's own heading jitter
    'indoor_disturbance_amplitude_rad',  # heading error near steel, varying with position
    'outdoor_disturbance_amplitude_rad',
    'disturbance_wavelength_m',
    'ahrs_time_constant_s',       # how fast the device's heading follows a disturbance
    'dropout_rate_per_s',         # over-range events per second on brick (0 disables)
    'dropout_duration_s',         # (min, max) of one event
    'gyro_turn_on_bias_radps',    # added to the drawn bias: this magnitude with a random sign per axis
    # 1: the device's heading is its own filter of its gyro and magnetometer (it integrates its gyro and is
    # pulled to the magnetic heading over ahrs_time_constant_s), so its error carries the gyro's bias and
    # noise as a real AHRS's does; 0: the disturbance low-passed over that time, independent of the gyro.
    'ahrs_gyro_coupling',
    # 1: steel adds a field of its own, a smooth function of position in each of north, east and down
    # (amplitudes relative to the horizontal field, the disturbance amplitude above): the heading error
    # follows from it, and where it is large the field's magnitude and dip change too, as near a real
    # beam; 0: the disturbance turns the field's heading only.
    'field_disturbance_vector',
    # The device turned about its vertical against the chair (mounted by eye): its heading and the field it
    # sees are turned by this everywhere. 0 in the fixed world; randomized worlds draw it (randomized_world.py).
    'compass_mount_offset_rad',
], defaults=(0.0,))
DEFAULT_IMU_ERRORS = ImuErrors(0.0035, 0.002, 2e-6, 0.05, 1.5, math.radians(0.2), math.radians(6.0),
                               math.radians(1.0), 9.0, 1.0, 0.0, (0.5, 2.5), 0.0, 0, 0)

GpsErrors = namedtuple('GpsErrors', [
    'correlated_std_m',           # first-order Gauss-Markov per horizontal axis
    'correlated_time_constant_s',
    'white_std_m',
    'vertical_factor',            # vertical error / horizontal
    'hdop_open', 'hdop_obstructed',
    'outage_rate_per_s',          # under obstruction: outages start at this rate
    'outage_duration_s',          # (min, max)
    'multipath_rate_per_s',       # jumps (more under obstruction: x4)
    'multipath_jump_m',           # (min, max) size
    'multipath_duration_s',       # (min, max)
    'velocity_noise_std_mps',     # Doppler velocity, per horizontal axis (the BU-353 is specified to 0.1 m/s)
    # SiRF static navigation: while the chair is slower than this, the receiver holds its position and
    # its course (the real capture's course stays frozen at 181.39 deg while its speed wanders up to
    # 0.6 m/s); 0 turns it off.
    'static_speed_threshold_mps',
    'static_zero_speed_probability',  # of those slow epochs, the share reported at speed 0.00 (8 of 25 there)
])
DEFAULT_GPS_ERRORS = GpsErrors(2.0, 300.0, 0.5, 1.8, 0.9, 2.2, 1.0 / 40.0, (4.0, 12.0), 1.0 / 300.0, (4.0, 10.0),
                               (3.0, 12.0), 0.05, 0.0, 0.0)


def merge(defaults, overrides, where):
    """Defaults with the given fields replaced; unknown names are an error."""
    unknown = set(overrides) - set(defaults._fields)
    if unknown:
        raise ValueError('%s: unknown error-model parameters %s (known: %s)' % (
            where, ', '.join(sorted(unknown)), ', '.join(defaults._fields)))
    return defaults._replace(**{k: (tuple(v) if isinstance(v, list) else v) for k, v in overrides.items()})


class WheelTravelModel(object):
    """True body motion -> the tyre-surface travel each encoder measures, and the
    counts it makes on a skate wheel of the given nominal diameter."""

    def __init__(self, errors, nominal_wheel_base_m, encoder_wheel_diameter_m, counts_per_revolution, rng):
        self.errors = errors
        self.true_wheel_base_m = nominal_wheel_base_m * errors.wheel_base_ratio
        circumference = math.pi * encoder_wheel_diameter_m
        self.counts_per_m = (counts_per_revolution / (circumference * errors.left_diameter_ratio),
                             counts_per_revolution / (circumference * errors.right_diameter_ratio))
        self.rng = rng
        self._turn_scale = 0.0
        self._segment = None

    def counts(self, distance_m, heading_change_rad, segment):
        """Real-valued count increments (left, right) for one step of true motion."""
        if segment is not self._segment:
            self._segment = segment
            self._turn_scale = self.rng.normal(0.0, self.errors.turn_scrub_std) if segment is not None \
                and segment.kind == 'turn' else 0.0
        half_turn = 0.5 * heading_change_rad * self.true_wheel_base_m
        # Plain floats: two-element arrays cost more than the arithmetic (the same IEEE operations either way).
        scale = 1.0 + self._turn_scale
        left, right = (distance_m - half_turn) * scale, (distance_m + half_turn) * scale
        variance_per_m = self.errors.noise_variance_per_m
        if segment is not None and segment.surface == 'brick':
            variance_per_m *= self.errors.rough_ground_factor
        noise_left, noise_right = self.rng.standard_normal(2).tolist()  # rng.normal(0, 1, 2)'s draws
        left += noise_left * math.sqrt(variance_per_m * abs(left))
        right += noise_right * math.sqrt(variance_per_m * abs(right))
        return left * self.counts_per_m[0], right * self.counts_per_m[1]


class GaussMarkov(object):
    """First-order Gauss-Markov process: stationary std dev `std`, correlation time `tau_s`. `value` is a
    numpy array of `size`; the process itself runs on plain floats, as it steps at every step of a run and
    numpy's per-call cost on a few elements was most of its time (the same draws, the same IEEE
    operations)."""

    def __init__(self, std, tau_s, rng, size=1):
        self.std, self.tau_s, self.rng, self.size = std, tau_s, rng, size
        self._values = rng.normal(0.0, std, size).tolist() if std > 0 else [0.0] * size
        self._step_s = self._phi = self._innovation_std = None

    @property
    def value(self):
        return np.array(self._values)

    def step(self, dt_s):
        if self.std > 0:
            self._advance(dt_s, self.rng.standard_normal(self.size).tolist())

    @staticmethod
    def step_all(processes, dt_s, rng):
        """Steps each process in turn as step() would, their draws from one call to the generator they share
        (the same draws, in the same order: one call per process cost more than the processes' arithmetic)."""
        active = [process for process in processes if process.std > 0]
        normals = rng.standard_normal(sum(process.size for process in active)).tolist()
        start = 0
        for process in active:
            process._advance(dt_s, normals[start:start + process.size])
            start += process.size

    def _advance(self, dt_s, standard_normals):
        if dt_s != self._step_s:  # the same step every time: exp and sqrt once
            self._step_s = dt_s
            self._phi = math.exp(-dt_s / self.tau_s)
            self._innovation_std = self.std * math.sqrt(1.0 - self._phi * self._phi)
        phi, innovation_std = self._phi, self._innovation_std
        self._values = [phi * v + innovation_std * z for v, z in zip(self._values, standard_normals)]


class MagneticDisturbance(object):
    """Heading error from steel (indoors: beams, radiators, lifts): a smooth,
    seeded function of position, so the same spot always misleads the compass
    the same way, as in a real building."""

    def __init__(self, amplitude_rad, wavelength_m, rng, components=3):
        self.amplitude_rad = amplitude_rad
        # Each wave: its direction as cosine and sine (evaluated at every step of a run), wavenumber, phase.
        self._terms = []
        for _ in range(components):
            direction = rng.uniform(0, 2 * math.pi)
            wavenumber = rng.uniform(0.6, 1.4) * 2 * math.pi / wavelength_m
            phase = rng.uniform(0, 2 * math.pi)
            self._terms.append((math.cos(direction), math.sin(direction), wavenumber, phase))
        self._normalisation = math.sqrt(components)

    def heading_error_rad(self, x_m, y_m):
        total = 0.0
        for cos_direction, sin_direction, wavenumber, phase in self._terms:
            total += math.sin(wavenumber * (x_m * cos_direction + y_m * sin_direction) + phase)
        return self.amplitude_rad * total / self._normalisation


class EventProcess(object):
    """Poisson-started events of random duration (IMU over-range, GPS outages,
    multipath). `step` returns the active event's value, or None."""

    def __init__(self, duration_range_s, rng, make_value=lambda rng: True):
        self.duration_range_s = duration_range_s
        self.rng = rng
        self.make_value = make_value
        self.remaining_s = 0.0
        self.value = None
        self.events = 0

    def step(self, dt_s, rate_per_s):
        if self.remaining_s > 0.0:
            self.remaining_s -= dt_s
            if self.remaining_s <= 0.0:
                self.value = None
        elif rate_per_s > 0.0 and self.rng.random() < rate_per_s * dt_s:
            self.remaining_s = self.rng.uniform(*self.duration_range_s)
            self.value = self.make_value(self.rng)
            self.events += 1
        return self.value
