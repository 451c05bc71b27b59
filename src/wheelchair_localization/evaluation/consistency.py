"""Filter consistency against ground truth: the normalised estimation error
squared (NEES) of the heading, e^2 / P, sampled far enough apart that the
samples are roughly independent, and its chi-square bounds. A consistent
filter's mean NEES lies within them; above means overconfident. ROS-free but
for reading the bag."""
import math

import numpy as np


def chi_square_quantile(probability, dof):
    """Wilson-Hilferty approximation (no scipy needed; within 1% for dof >= 10)."""
    # The standard normal quantile, by bisection on erf (scipy is not a dependency).
    low, high = -10.0, 10.0
    for _ in range(100):
        middle = 0.5 * (low + high)
        if 0.5 * (1.0 + math.erf(middle / math.sqrt(2.0))) < probability:
            low = middle
        else:
            high = middle
    z = 0.5 * (low + high)
    h = 2.0 / (9.0 * dof)
    return dof * (1.0 - h + z * math.sqrt(h)) ** 3


def read_yaw_with_variance(bag_path, topic):
    import rosbag
    from wheelchair_localization.evaluation.trajectory import yaw_of
    rows = []
    with rosbag.Bag(bag_path) as bag:
        for _, message, _ in bag.read_messages(topics=[topic]):
            rows.append((message.header.stamp.to_sec(), yaw_of(message.pose.pose.orientation),
                         message.pose.covariance[35]))
    return np.array(rows)


def heading_nees(estimate_rows, truth, spacing_s=5.0, skip_s=10.0):
    """Mean heading NEES over samples spacing_s apart (after skip_s), with its 99% bounds."""
    times = np.arange(estimate_rows[0, 0] + skip_s, min(estimate_rows[-1, 0], truth.t_s[-1]), spacing_s)
    true_yaw = np.interp(times, truth.t_s, np.unwrap(truth.yaw_rad))
    index = np.searchsorted(estimate_rows[:, 0], times).clip(0, len(estimate_rows) - 1)
    errors = np.angle(np.exp(1j * (estimate_rows[index, 1] - true_yaw)))
    nees = errors ** 2 / estimate_rows[index, 2]
    n = len(nees)
    return float(np.mean(nees)), chi_square_quantile(0.005, n) / n, chi_square_quantile(0.995, n) / n, n
