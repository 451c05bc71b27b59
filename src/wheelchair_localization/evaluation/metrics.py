"""How good an estimate is, against the simulator's ground truth: loop-closure
error (how far the estimate's end is from its start, for a route that returns
to where it began) and absolute trajectory error after the best rigid planar
alignment (Horn's method, as evo and the TUM benchmark do). ROS-free, numpy."""
import math
from collections import namedtuple

import numpy as np

TrajectoryScore = namedtuple('TrajectoryScore', 'loop_closure_m ate_rms_m ate_max_m final_error_m samples')


def positions_at(trajectory, times_s):
    """Linear interpolation of x, y at the given times (clamped at the ends)."""
    return np.column_stack((np.interp(times_s, trajectory.t_s, trajectory.x_m),
                            np.interp(times_s, trajectory.t_s, trajectory.y_m)))


def align_rigid_2d(source_xy, target_xy):
    """Rotation R (2x2) and translation t minimising |R source + t - target|^2."""
    source_mean, target_mean = source_xy.mean(axis=0), target_xy.mean(axis=0)
    covariance = (target_xy - target_mean).T @ (source_xy - source_mean)
    u, _, vt = np.linalg.svd(covariance)
    d = np.sign(np.linalg.det(u @ vt))
    rotation = u @ np.diag([1.0, d]) @ vt
    return rotation, target_mean - rotation @ source_mean


def loop_closure_error_m(estimate, truth):
    """|estimate displacement - true displacement| between the run's start and
    end (the true displacement of a closed loop is zero to rounding)."""
    start, end = max(estimate.t_s[0], truth.t_s[0]), min(estimate.t_s[-1], truth.t_s[-1])
    estimated = positions_at(estimate, [start, end])
    true = positions_at(truth, [start, end])
    return float(np.linalg.norm((estimated[1] - estimated[0]) - (true[1] - true[0])))


def score(estimate, truth, period_s=0.1):
    """Loop closure and ATE of an estimate against the truth, on a common time grid."""
    start, end = max(estimate.t_s[0], truth.t_s[0]), min(estimate.t_s[-1], truth.t_s[-1])
    if end - start < period_s:
        raise ValueError('estimate and truth overlap for %.2f s only' % max(0.0, end - start))
    times = np.arange(start, end, period_s)
    estimated, true = positions_at(estimate, times), positions_at(truth, times)
    rotation, translation = align_rigid_2d(estimated, true)
    errors = np.linalg.norm(estimated @ rotation.T + translation - true, axis=1)
    return TrajectoryScore(loop_closure_error_m(estimate, truth), float(math.sqrt(np.mean(errors ** 2))),
                           float(errors.max()), float(errors[-1]), len(times))
