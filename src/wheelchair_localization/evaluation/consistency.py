"""Filter consistency against ground truth: the normalised estimation error
squared (NEES) of the heading, e^2 / P, and bounds that a consistent filter's
NEES stays within. ROS-free but for reading the bag.

One run's heading errors are correlated over much of the run (a compass
disturbance is a function of position, a gyro bias lasts), so its samples are
not independent and the chi-square bounds of n independent samples do not
apply: a consistent filter falls outside them far more often than they promise
(the simulated runs did, 3 runs in 4). What does hold for any correlation: the
mean of n samples z_i^2 of unit-variance jointly Gaussian z_i is a weighted sum
of independent chi-square(1) variables whose weights (the eigenvalues of the
correlation matrix over n) sum to 1, and for a threshold t >= 1.54 no such sum
exceeds t more often than a single chi-square(1) variable does (Szekely and
Bakirov, "Extremal probabilities for Gaussian quadratic forms", Probab. Theory
Relat. Fields 126, 2003). So one run's mean NEES above the chi-square(1)
quantile, 10.83 at 99.9%, says the filter is overconfident with at most 0.1%
chance of a false alarm, whatever the correlation. Underconfidence cannot be
told from one run; the bounds for independent samples are for Monte-Carlo runs,
one sample per run.
"""
import math

import numpy as np

from wheelchair_localization.kinematics.angles import wrap_angles_rad


def normal_quantile(probability):
    """The standard normal quantile, by bisection on erf (scipy is not a dependency)."""
    low, high = -10.0, 10.0
    for _ in range(100):
        middle = 0.5 * (low + high)
        if 0.5 * (1.0 + math.erf(middle / math.sqrt(2.0))) < probability:
            low = middle
        else:
            high = middle
    return 0.5 * (low + high)


def chi_square_quantile(probability, dof):
    """Exact for one degree of freedom; Wilson-Hilferty otherwise (within 1% for dof >= 10)."""
    if dof == 1:
        return normal_quantile(0.5 * (1.0 + probability)) ** 2
    z = normal_quantile(probability)
    h = 2.0 / (9.0 * dof)
    return dof * (1.0 - h + z * math.sqrt(h)) ** 3


def single_run_upper_bound(probability=0.999):
    """The bound on one run's mean NEES (one-dimensional error) that a consistent filter exceeds with
    probability at most 1 - probability, however its samples are correlated (see the module text)."""
    bound = chi_square_quantile(probability, 1)
    assert bound >= 1.5365, 'the extremal-probability result holds for thresholds of at least 1.5365'
    return bound


def independent_sample_bounds(samples, probability=0.99):
    """Two-sided bounds on the mean of `samples` independent chi-square(1) NEES values (one per
    Monte-Carlo run, say)."""
    tail = 0.5 * (1.0 - probability)
    return (chi_square_quantile(tail, samples) / samples, chi_square_quantile(1.0 - tail, samples) / samples)


def read_yaw_with_variance(bag_path, topic):
    import rosbag
    from wheelchair_localization.evaluation.trajectory import yaw_of
    rows = []
    with rosbag.Bag(bag_path) as bag:
        for _, message, _ in bag.read_messages(topics=[topic]):
            rows.append((message.header.stamp.to_sec(), yaw_of(message.pose.pose.orientation),
                         message.pose.covariance[35]))
    return np.array(rows)


def heading_nees_samples(estimate_rows, truth, spacing_s=5.0, skip_s=10.0):
    """Heading NEES every spacing_s after skip_s: rows of (time, yaw, yaw variance) against a truth path."""
    times = np.arange(estimate_rows[0, 0] + skip_s, min(estimate_rows[-1, 0], truth.t_s[-1]), spacing_s)
    true_yaw = np.interp(times, truth.t_s, np.unwrap(truth.yaw_rad))
    index = np.searchsorted(estimate_rows[:, 0], times).clip(0, len(estimate_rows) - 1)
    errors = wrap_angles_rad(estimate_rows[index, 1] - true_yaw)
    return errors ** 2 / estimate_rows[index, 2]


def heading_nees(estimate_rows, truth, spacing_s=5.0, skip_s=10.0, probability=0.999):
    """One run's mean heading NEES, the bound it stays below when the filter is consistent, and the
    number of samples."""
    nees = heading_nees_samples(estimate_rows, truth, spacing_s, skip_s)
    return float(np.mean(nees)), single_run_upper_bound(probability), len(nees)
