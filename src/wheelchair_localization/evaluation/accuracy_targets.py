"""The accuracy benchmark's targets over randomized worlds, judged from per-run scores: the chair
against the robot_localization-faithful baseline on the same runs (median, 90th percentile, worst
single run), and the chair with GPS against the chair without it. ROS-free: a run is a mapping of
estimate label -> ATE in metres.

Targets (issue 15): per route family, chair median ATE <= 0.6 x the baseline's, 90th percentile
<= 0.8 x, no single run worse than 1.2 x the baseline on that run; outdoors, chair with GPS <= 1.05 x
chair without GPS on at least 95% of runs, and on the long routes the median with GPS <= 0.5 x
the median without.
"""
from collections import OrderedDict, namedtuple

import numpy as np

MEDIAN_RATIO_LIMIT = 0.6
P90_RATIO_LIMIT = 0.8
WORST_RUN_RATIO_LIMIT = 1.2
GPS_RUN_RATIO_LIMIT = 1.05
GPS_RUN_SHARE = 0.95
LONG_GPS_MEDIAN_RATIO_LIMIT = 0.5

Check = namedtuple('Check', 'family text value limit met')


def percentile(values, q):
    return float(np.percentile(np.asarray(values, dtype=float), q)) if len(values) else float('nan')


def family_summary(runs, label):
    """Median and 90th percentile of one estimate's ATE over a family's runs (those that have it)."""
    values = [run[label] for run in runs if label in run]
    return OrderedDict([('runs', len(values)), ('median_m', percentile(values, 50)), ('p90_m', percentile(values, 90))])


def _ratio(numerator, denominator):
    return numerator / denominator if denominator > 0 else float('inf')


def chair_against_baseline(family, runs, chair='chair', baseline='baseline'):
    """The three checks of the chair against the baseline over one family's runs."""
    paired = [run for run in runs if chair in run and baseline in run]
    chair_values = [run[chair] for run in paired]
    baseline_values = [run[baseline] for run in paired]
    worst = max((_ratio(run[chair], run[baseline]) for run in paired), default=float('nan'))
    checks = []
    for text, value, limit in (
            ('%s / %s median ATE' % (chair, baseline),
             _ratio(percentile(chair_values, 50), percentile(baseline_values, 50)), MEDIAN_RATIO_LIMIT),
            ('%s / %s 90th-percentile ATE' % (chair, baseline),
             _ratio(percentile(chair_values, 90), percentile(baseline_values, 90)), P90_RATIO_LIMIT),
            ('worst run, %s / %s ATE' % (chair, baseline), worst, WORST_RUN_RATIO_LIMIT)):
        checks.append(Check(family, text, value, limit, bool(paired) and value <= limit))
    return checks


def share_within_gps_limit(runs, with_gps='chair + GPS', without_gps='chair'):
    """The share of the runs that have both where with_gps is at most 1.05 x without_gps (NaN counts as
    worse); NaN without such runs."""
    within = [run[with_gps] <= GPS_RUN_RATIO_LIMIT * run[without_gps] for run in runs
              if with_gps in run and without_gps in run]
    return float(np.mean(within)) if within else float('nan')


def gps_against_no_gps(family, runs, long_routes, with_gps='chair + GPS', without_gps='chair'):
    """Outdoors: the share of runs where GPS does not make the chair worse than 1.05 x; on long routes
    also the median ratio."""
    paired = [run for run in runs if with_gps in run and without_gps in run]
    share = share_within_gps_limit(paired, with_gps, without_gps)
    checks = [Check(family, 'runs where %s <= %.2f x %s (share)' % (with_gps, GPS_RUN_RATIO_LIMIT, without_gps),
                    share, GPS_RUN_SHARE, bool(paired) and share >= GPS_RUN_SHARE)]
    if long_routes:
        ratio = _ratio(percentile([r[with_gps] for r in paired], 50), percentile([r[without_gps] for r in paired], 50))
        checks.append(Check(family, '%s / %s median ATE' % (with_gps, without_gps), ratio,
                            LONG_GPS_MEDIAN_RATIO_LIMIT, bool(paired) and ratio <= LONG_GPS_MEDIAN_RATIO_LIMIT))
    return checks


def format_check(check):
    if check.text.endswith('(share)'):
        target = '>= %.2f' % check.limit
    else:
        target = '<= %.2f' % check.limit
    return '  %-16s %-58s %6.2f  (target %s) %s' % (check.family, check.text, check.value, target,
                                                    'met' if check.met else 'NOT MET')
