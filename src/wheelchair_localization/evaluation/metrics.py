"""How good an estimate is, against the simulator's ground truth: loop-closure
error (how far the estimate's end is from its start, for a route that returns
to where it began) and absolute trajectory error after the best rigid planar
alignment (Horn's method, as evo and the TUM benchmark do). ROS-free, numpy."""
import math
from collections import namedtuple

import numpy as np

# ATE figures are NaN without a ground truth; closure_percent is of the distance travelled (the truth's
# path length when there is one, else the estimate's).
TrajectoryScore = namedtuple('TrajectoryScore', 'loop_closure_m ate_rms_m ate_max_m final_error_m samples '
                                                'path_length_m closure_percent')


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


def path_length_m(trajectory):
    return float(np.sum(np.hypot(np.diff(trajectory.x_m), np.diff(trajectory.y_m))))


def loop_closure_error_m(estimate, truth=None):
    """Without truth: the distance between the estimate's first and last
    position. With truth: |estimate displacement - true displacement| over the
    common time span (the same for a loop that truly closes)."""
    if truth is None:
        return float(math.hypot(estimate.x_m[-1] - estimate.x_m[0], estimate.y_m[-1] - estimate.y_m[0]))
    start, end = max(estimate.t_s[0], truth.t_s[0]), min(estimate.t_s[-1], truth.t_s[-1])
    estimated = positions_at(estimate, [start, end])
    true = positions_at(truth, [start, end])
    return float(np.linalg.norm((estimated[1] - estimated[0]) - (true[1] - true[0])))


def score(estimate, truth=None, period_s=0.1):
    """Loop closure, path length and (with a truth) ATE on a common time grid."""
    if len(estimate.t_s) < 2:
        raise ValueError('an estimate needs at least two poses')
    if truth is None:
        closure, length = loop_closure_error_m(estimate), path_length_m(estimate)
        nan = float('nan')
        return TrajectoryScore(closure, nan, nan, nan, len(estimate.t_s), length,
                               100.0 * closure / length if length > 0 else nan)
    start, end = max(estimate.t_s[0], truth.t_s[0]), min(estimate.t_s[-1], truth.t_s[-1])
    if end - start < period_s:
        raise ValueError('estimate and truth overlap for %.2f s only' % max(0.0, end - start))
    times = np.arange(start, end, period_s)
    estimated, true = positions_at(estimate, times), positions_at(truth, times)
    rotation, translation = align_rigid_2d(estimated, true)
    errors = np.linalg.norm(estimated @ rotation.T + translation - true, axis=1)
    closure, length = loop_closure_error_m(estimate, truth), path_length_m(truth)
    closure_percent = 100.0 * closure / length if length > 0 else float('nan')
    return TrajectoryScore(closure, float(math.sqrt(np.mean(errors ** 2))), float(errors.max()), float(errors[-1]),
                           len(times), path_length_m(estimate), closure_percent)
