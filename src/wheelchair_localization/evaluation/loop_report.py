"""The loop-closure table: per experiment and sensor set, the range, mean and
standard deviation of the loop-closure error over the trials, and the error
against ground truth (ATE), beside the original thesis' figures. ROS-free."""
import math
from collections import OrderedDict, namedtuple

TrialResult = namedtuple('TrialResult', 'experiment trial seed note scores')  # scores: {sensor set: TrajectoryScore}

# Loop-closure ranges (m) the 2017 thesis measured on the real chair.
THESIS_RANGES_M = {'dead reckoning': (2.1, 4.2), 'IMU + odometry': (0.5, 1.7), 'IMU + odometry + GPS': (1.2, 3.2)}


def _std(values):
    if len(values) < 2:
        return 0.0
    mean = sum(values) / len(values)
    return math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))  # sample std dev


def summarise(results):
    """{(experiment, sensor set): [TrajectoryScore, ...]} in first-seen order."""
    table = OrderedDict()
    for result in results:
        for sensor_set, trajectory_score in result.scores.items():
            table.setdefault((result.experiment, sensor_set), []).append(trajectory_score)
    return table


def format_trials(results):
    lines = ['%-8s %5s %5s  %-22s %10s %10s  %s' % ('run', 'trial', 'seed', 'sensor set', 'closure m', 'ATE m',
                                                     'note')]
    for result in results:
        for sensor_set, s in result.scores.items():
            lines.append('%-8s %5d %5d  %-22s %10.2f %10.2f  %s' % (result.experiment, result.trial, result.seed,
                                                                    sensor_set, s.loop_closure_m, s.ate_rms_m,
                                                                    result.note))
    return '\n'.join(lines)


def format_table(results):
    header = '%-8s %-22s %6s %14s %8s %8s %10s %16s' % ('run', 'sensor set', 'loops', 'closure m', 'mean',
                                                       'std', 'ATE rms m', 'thesis closure m')
    lines = [header, '-' * len(header)]
    for (experiment, sensor_set), scores in summarise(results).items():
        closures = [s.loop_closure_m for s in scores]
        ates = [s.ate_rms_m for s in scores]
        thesis = THESIS_RANGES_M.get(sensor_set)
        lines.append('%-8s %-22s %6d %14s %8.2f %8.2f %10.2f %16s' % (
            experiment, sensor_set, len(scores), '%.2f-%.2f' % (min(closures), max(closures)),
            sum(closures) / len(closures), _std(closures), sum(ates) / len(ates),
            '%.1f-%.1f' % thesis if thesis else '-'))
    return '\n'.join(lines)
