"""Filter consistency as a Monte-Carlo property (Bar-Shalom, Li and Kirubarajan, "Estimation with
Applications to Tracking and Navigation", 5.4): at each of K common times, the NEES of N independent
runs (randomized worlds, one filter each) is averaged; a consistent filter's average of N chi-square
(d) values, times N, is chi-square(N d), so each time's average lies within the two-sided bounds of
that distribution with the stated probability, and about that share of the K times do. NIS per
sensor likewise. Samples within one run are correlated, which is why the average is taken across
runs, one sample per run and time. ROS-free.
"""
from collections import namedtuple

import numpy as np

from wheelchair_localization.evaluation.consistency import chi_square_quantile
from wheelchair_localization.kinematics.angles import wrap_angles_rad

MonteCarloConsistency = namedtuple('MonteCarloConsistency',
                                   'dof runs times average_per_time low high share_within mean')


def position_nees(error_xy_m, covariance_xy):
    """e^T P^-1 e of a horizontal position error (2 dof)."""
    error = np.asarray(error_xy_m, dtype=float)
    return float(error.dot(np.linalg.solve(np.asarray(covariance_xy, dtype=float), error)))


def heading_nees(error_rad, variance_rad2):
    wrapped = float(wrap_angles_rad(error_rad))
    return wrapped * wrapped / variance_rad2


def average_bounds(runs, dof, probability=0.95):
    """Two-sided bounds on the average of `runs` independent chi-square(dof) values."""
    tail = 0.5 * (1.0 - probability)
    total = runs * dof
    return chi_square_quantile(tail, total) / runs, chi_square_quantile(1.0 - tail, total) / runs


def judge(nees_by_run, dof, probability=0.95):
    """nees_by_run: one row per run, one column per common time (NaN where a run has no sample).
    Times where fewer than two runs have a sample are left out."""
    table = np.asarray(nees_by_run, dtype=float)
    if table.ndim != 2 or table.shape[0] < 2:
        raise ValueError('a Monte-Carlo consistency check needs at least two runs, got %s' % (table.shape,))
    counts = np.sum(np.isfinite(table), axis=0)
    keep = counts >= 2
    averages = np.nanmean(table[:, keep], axis=0) if np.any(keep) else np.array([])
    runs = int(np.min(counts[keep])) if np.any(keep) else 0
    low, high = average_bounds(max(runs, 1), dof, probability)
    within = (averages >= low) & (averages <= high)
    return MonteCarloConsistency(dof, runs, int(np.sum(keep)), averages, low, high,
                                 float(np.mean(within)) if len(within) else float('nan'),
                                 float(np.nanmean(table)))


def consistent(result, probability=0.95, slack=0.1):
    """Whether about `probability` of the times lie within the bounds (at least probability - slack):
    a filter overconfident at a time its error is large leaves the upper bound there."""
    return result.times > 0 and result.share_within >= probability - slack
