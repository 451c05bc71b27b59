"""UMBmark (Borenstein & Feng, "Measurement and correction of systematic
odometry errors in mobile robots", IEEE T-RA 1996): from the end errors of a
square driven clockwise and counter-clockwise, the systematic errors of a
differential drive (type A: wheelbase, type B: unequal wheel diameters), their
correction factors, and the random-error spread. ROS-free, numpy.

Conventions: every run starts at the origin facing +x (the first leg); a
clockwise run turns right. An end error is true minus odometry (the paper's
epsilon = x_abs - x_calc). Angles alpha and beta come out in radians from the
paper's equations and are reported in degrees.
"""
import math
from collections import OrderedDict, namedtuple

import numpy as np

from wheelchair_localization.kinematics.angles import wrap_angle_rad
from wheelchair_localization.kinematics.diff_drive import DiffDriveGeometry, DiffDriveOdometry

RunEnd = namedtuple('RunEnd', 'direction odom_x odom_y odom_theta true_x true_y true_theta')
ClusterStats = namedtuple('ClusterStats', 'runs x_cg_m y_cg_m r_cg_m std_x_m std_y_m variance_x_m2 variance_y_m2')
# The x- and y-derived angles disagree, meaning non-systematic error is in the runs, when they differ by
# more than this (degrees) and by more than this share of the larger (the paper's equations are first order,
# so large systematic errors alone make them differ a little).
DISAGREEMENT_WARNING_DEG = 0.2
DISAGREEMENT_WARNING_FRACTION = 0.2
DIRECTIONS = ('cw', 'ccw')


class UmbmarkError(ValueError):
    pass


def end_errors(runs):
    """(direction, dx, dy, dtheta) true minus odometry for each run."""
    return [(run.direction, run.true_x - run.odom_x, run.true_y - run.odom_y,
             wrap_angle_rad(run.true_theta - run.odom_theta))
            for run in runs]


def cluster(errors, direction):
    points = np.array([(dx, dy) for d, dx, dy, _ in errors if d == direction])
    if len(points) < 2:
        raise UmbmarkError('UMBmark needs at least 2 %s runs (5 recommended), got %d' % (direction, len(points)))
    x_cg, y_cg = points.mean(axis=0)
    std = points.std(axis=0, ddof=1)
    return ClusterStats(len(points), float(x_cg), float(y_cg), float(math.hypot(x_cg, y_cg)), float(std[0]),
                        float(std[1]), float(std[0] ** 2), float(std[1] ** 2))


def systematic_angles(cw, ccw, side_m):
    """alpha (type A) and beta (type B), in radians, each from x and from y (B&F eqs. 10-13)."""
    minus_4l = -4.0 * side_m
    return OrderedDict([
        ('alpha_from_x', (cw.x_cg_m + ccw.x_cg_m) / minus_4l),
        ('alpha_from_y', (cw.y_cg_m - ccw.y_cg_m) / minus_4l),
        ('beta_from_x', (cw.x_cg_m - ccw.x_cg_m) / minus_4l),
        ('beta_from_y', (cw.y_cg_m + ccw.y_cg_m) / minus_4l),
    ])


def corrections(alpha_rad, beta_rad, side_m, wheel_base_m):
    """R, E_d, E_b, c_L, c_R from the paper's equations."""
    if abs(beta_rad) < 1e-12:
        radius_m, e_d = math.inf, 1.0
    else:
        radius_m = (side_m / 2.0) / math.sin(beta_rad / 2.0)
        e_d = (radius_m + wheel_base_m / 2.0) / (radius_m - wheel_base_m / 2.0)
    alpha_deg = math.degrees(alpha_rad)
    e_b = 90.0 / (90.0 - alpha_deg)
    return OrderedDict([('R_m', radius_m), ('E_d', e_d), ('E_b', e_b), ('c_L', 2.0 / (e_d + 1.0)),
                        ('c_R', 2.0 / (1.0 / e_d + 1.0))])


def predicted_square_covariance(side_m, wheel_base_m, direction, step_m=0.02):
    """End-pose covariance the odometry node's model (k = 1 m^2/m per wheel,
    no quantisation) predicts for one square: the random error grows like it."""
    class NoQuantisation(DiffDriveOdometry):
        def quantisation_variance_m2(self):
            return 0.0
    geometry = DiffDriveGeometry(1, 1.0 / math.pi, wheel_base_m)  # one count = one metre of travel
    odometry = NoQuantisation(geometry, 1.0, 1.0)
    turn_m = 0.5 * wheel_base_m * (math.pi / 2.0) * (-1.0 if direction == 'cw' else 1.0)
    for _ in range(4):
        for _ in range(int(round(side_m / step_m))):
            odometry.update(step_m, step_m, 0.0)
        steps = 20
        for _ in range(steps):
            odometry.update(-turn_m / steps, turn_m / steps, 0.0)
    return np.array(odometry.covariance)


def analyse(runs, side_m=4.0, wheel_base_m=0.56):
    """Everything UMBmark yields, as an ordered mapping (the YAML the tool writes)."""
    if not side_m > 0 or not wheel_base_m > 0:
        raise UmbmarkError('side and wheelbase must be positive')
    for run in runs:
        if run.direction not in DIRECTIONS:
            raise UmbmarkError('direction must be cw or ccw, got %r' % (run.direction,))
        if not all(math.isfinite(v) for v in run[1:]):
            raise UmbmarkError('a %s run has a value that is not a finite number' % run.direction)
    errors = end_errors(runs)
    cw, ccw = cluster(errors, 'cw'), cluster(errors, 'ccw')
    angles = systematic_angles(cw, ccw, side_m)
    alpha = 0.5 * (angles['alpha_from_x'] + angles['alpha_from_y'])
    beta = 0.5 * (angles['beta_from_x'] + angles['beta_from_y'])
    result = OrderedDict()
    result['side_m'] = side_m
    result['wheel_base_m'] = wheel_base_m
    result['runs_cw'], result['runs_ccw'] = cw.runs, ccw.runs
    result['end_errors'] = [OrderedDict([('direction', d), ('x_m', dx), ('y_m', dy), ('theta_rad', dtheta)])
                            for d, dx, dy, dtheta in errors]
    for name, stats in (('cw', cw), ('ccw', ccw)):
        result['x_cg_%s_m' % name], result['y_cg_%s_m' % name] = stats.x_cg_m, stats.y_cg_m
        result['r_cg_%s_m' % name] = stats.r_cg_m
    result['E_max_syst'] = max(cw.r_cg_m, ccw.r_cg_m)
    for name, value in angles.items():
        result[name.replace('_from', '_deg_from')] = math.degrees(value)
    result['alpha_deg'], result['beta_deg'] = math.degrees(alpha), math.degrees(beta)
    result.update(corrections(alpha, beta, side_m, wheel_base_m))
    warnings = []
    for name in ('alpha', 'beta'):
        from_x, from_y = math.degrees(angles[name + '_from_x']), math.degrees(angles[name + '_from_y'])
        gap = abs(from_x - from_y)
        if gap > DISAGREEMENT_WARNING_DEG and gap > DISAGREEMENT_WARNING_FRACTION * max(abs(from_x), abs(from_y)):
            warnings.append('%s from x and from y differ by %.2f deg: non-systematic errors (bumps, slip, '
                            'measurement) contaminated the runs; drive them again on a clean floor' % (name, gap))
    result['warnings'] = warnings
    # Random error: each cluster's spread about its centre, then the per-wheel k that explains it.
    for name, stats in (('cw', cw), ('ccw', ccw)):
        result['std_x_%s_m' % name], result['std_y_%s_m' % name] = stats.std_x_m, stats.std_y_m
        result['variance_x_%s_m2' % name], result['variance_y_%s_m2' % name] = stats.variance_x_m2, \
            stats.variance_y_m2
    measured = cw.variance_x_m2 + cw.variance_y_m2 + ccw.variance_x_m2 + ccw.variance_y_m2
    predicted = sum(np.trace(predicted_square_covariance(side_m, wheel_base_m, d)[:2, :2]) for d in DIRECTIONS)
    result['left_variance_per_m'] = result['right_variance_per_m'] = float(measured / predicted)
    return result


def thesis_spread(distances_m):
    """Mean, sample (n-1) and population (n) standard deviation of end-error distances."""
    values = np.asarray(distances_m, dtype=float)
    return OrderedDict([('mean_m', float(values.mean())), ('sample_std_m', float(values.std(ddof=1))),
                        ('population_std_m', float(values.std(ddof=0)))])
