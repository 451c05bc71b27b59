"""Steel's own field (field_disturbance_vector): the compass heading error follows from the disturbed
field, the magnetometer reads that field in the body, and where the heading is bent the magnitude and
dip change too, which a compass check can see while the chair stands still."""
import math

import numpy as np
import pytest

from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.chair_motion import TruePose
from wheelchair_localization.sim.device_emulators import OrientusEmulator

QUIET = error_models.DEFAULT_IMU_ERRORS._replace(
    gyro_noise_std_radps=0.0, gyro_bias_std_radps=0.0, gyro_bias_walk_radps_per_sqrt_s=0.0, heading_noise_std_rad=0.0,
    indoor_disturbance_amplitude_rad=math.radians(12.0), ahrs_time_constant_s=0.005, field_disturbance_vector=1)


def reading_at(imu, x_m, y_m, yaw_rad=0.3):
    imu.update(0.005, TruePose(x_m, y_m, yaw_rad), 0.0, 0.0, 0.0, 'smooth')
    return imu._sample


def test_the_heading_error_is_the_angle_of_the_disturbed_horizontal_field():
    imu = OrientusEmulator(QUIET, np.random.default_rng(3), indoor=True)
    earth = imu.EARTH_FIELD_NED_MGAUSS
    for x in np.linspace(0.0, 20.0, 9):
        sample = reading_at(imu, x, 1.0)
        field = imu.disturbed_field_ned(x, 1.0)
        expected = math.atan2(field[1], field[0]) - math.atan2(earth[1], earth[0])
        assert imu.heading_error_rad == pytest.approx(math.atan2(math.sin(expected), math.cos(expected)), abs=1e-9)
        # Level and at the true heading, the magnetometer reads that field turned into the body (FRD).
        heading = 0.5 * math.pi - 0.3
        c, s = math.cos(heading), math.sin(heading)
        assert sample[4] == pytest.approx([c * field[0] + s * field[1], -s * field[0] + c * field[1], field[2]])


def test_where_the_heading_is_bent_the_fields_magnitude_changes_too():
    imu = OrientusEmulator(QUIET, np.random.default_rng(5), indoor=True)
    earth_magnitude = np.linalg.norm(imu.EARTH_FIELD_NED_MGAUSS)
    bends, magnitudes = [], []
    for x in np.linspace(0.0, 60.0, 241):
        field = imu.disturbed_field_ned(x, 0.0)
        reading_at(imu, x, 0.0)
        bends.append(abs(imu.heading_error_rad))
        magnitudes.append(abs(np.linalg.norm(field) / earth_magnitude - 1.0))
    assert max(bends) > math.radians(8.0)
    assert max(magnitudes) > 0.05  # several percent where the steel is, as near a real beam
    assert 0.1 < np.corrcoef(bends, magnitudes)[0, 1]  # bent and changed in the same places, not in lockstep


def test_the_heading_only_model_keeps_the_fields_magnitude():
    imu = OrientusEmulator(QUIET._replace(field_disturbance_vector=0), np.random.default_rng(3), indoor=True)
    sample = reading_at(imu, 4.0, 2.0)
    assert np.linalg.norm(sample[4]) == pytest.approx(np.linalg.norm(imu.EARTH_FIELD_NED_MGAUSS))
