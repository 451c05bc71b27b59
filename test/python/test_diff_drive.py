import math

import numpy as np
import pytest

from wheelchair_localization.kinematics.diff_drive import DiffDriveGeometry, DiffDriveOdometry

COUNTS_PER_REV = 128
ENCODER_WHEEL_DIAMETER_M = 0.12446
WHEEL_BASE_M = 0.56


def geometry(**factors):
    return DiffDriveGeometry(COUNTS_PER_REV, ENCODER_WHEEL_DIAMETER_M, WHEEL_BASE_M, **factors)


def test_one_revolution_of_the_skate_wheel_is_its_circumference():
    odometry = DiffDriveOdometry(geometry())
    odometry.update(128, 128, 1.0)
    assert odometry.x_m == pytest.approx(math.pi * ENCODER_WHEEL_DIAMETER_M)
    assert odometry.y_m == pytest.approx(0.0)
    assert odometry.linear_velocity_mps == pytest.approx(math.pi * ENCODER_WHEEL_DIAMETER_M)


def test_turning_on_the_spot_a_full_circle_returns_to_the_start():
    odometry = DiffDriveOdometry(geometry())
    # Each wheel rolls pi * b for a full turn on the spot.
    counts_per_turn = math.pi * WHEEL_BASE_M / geometry().metres_per_count
    steps = 400
    for _ in range(steps):
        odometry.update(-counts_per_turn / steps, counts_per_turn / steps, 0.01)
    assert odometry.x_m == pytest.approx(0.0, abs=1e-12)
    assert odometry.heading_rad == pytest.approx(0.0, abs=1e-9)
    assert odometry.angular_velocity_radps == pytest.approx(2 * math.pi / (steps * 0.01))


def test_exact_arc_matches_the_circle_in_one_big_step():
    odometry = DiffDriveOdometry(geometry())
    radius_m = 2.0
    quarter_m = 0.5 * math.pi
    left = quarter_m * (radius_m - WHEEL_BASE_M / 2) / geometry().metres_per_count
    right = quarter_m * (radius_m + WHEEL_BASE_M / 2) / geometry().metres_per_count
    odometry.update(left, right, 1.0)
    assert odometry.x_m == pytest.approx(radius_m, rel=1e-12)
    assert odometry.y_m == pytest.approx(radius_m, rel=1e-12)
    assert odometry.heading_rad == pytest.approx(math.pi / 2, rel=1e-12)


def test_umbmark_factors_scale_each_side_and_the_wheelbase():
    g = geometry(left_diameter_factor=0.99, right_diameter_factor=1.01, wheel_base_factor=1.02)
    step = g.step(100, 100)
    assert step.left_m == pytest.approx(100 * g.metres_per_count * 0.99)
    assert step.heading_change_rad == pytest.approx(100 * g.metres_per_count * 0.02 / (WHEEL_BASE_M * 1.02))


def test_covariance_grows_with_distance_and_stays_symmetric():
    odometry = DiffDriveOdometry(geometry(), left_variance_per_m=1e-3, right_variance_per_m=1e-3)
    traces = []
    for _ in range(50):
        odometry.update(40, 41, 0.1)
        covariance = np.array(odometry.covariance)
        traces.append(np.trace(covariance))
        assert np.allclose(covariance, covariance.T)
        # positive semi-definite: after the first step two wheels' noise spans only two of three dimensions
        assert np.all(np.linalg.eigvalsh(covariance) > -1e-12 * np.trace(covariance))
    assert all(b > a for a, b in zip(traces, traces[1:]))


def test_straight_line_along_track_variance_is_half_k_times_distance():
    odometry = DiffDriveOdometry(geometry(), left_variance_per_m=1e-3, right_variance_per_m=1e-3)
    for _ in range(50):
        odometry.update(40, 40, 0.1)
    # (k d_L + k d_R) / 4 plus 50 steps of quantisation
    quantisation = 50 * 2 * geometry().metres_per_count ** 2 / 6 / 4
    assert odometry.covariance[0][0] == pytest.approx(0.5 * 1e-3 * odometry.distance_m + quantisation, rel=1e-9)
    # heading error grows linearly, lateral error with distance cubed
    assert odometry.covariance[1][1] > odometry.covariance[0][0]


def test_standing_still_adds_only_quantisation():
    odometry = DiffDriveOdometry(geometry())
    odometry.update(0, 0, 0.01)
    quantum = geometry().metres_per_count
    assert odometry.velocity_covariance[0][0] == pytest.approx(0.5 * quantum ** 2 / 6 / 0.01 ** 2)


@pytest.mark.parametrize('bad', [0, -1, float('nan'), float('inf')])
def test_bad_geometry_is_refused_by_name(bad):
    with pytest.raises(ValueError, match='wheel_base_m'):
        DiffDriveGeometry(128, 0.12446, bad)
