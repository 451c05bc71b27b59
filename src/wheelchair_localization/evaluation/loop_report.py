"""The loop-closure table: per experiment and sensor set, the range, mean and
standard deviation of the loop-closure error over the runs, path length,
error as a share of it, and the error against ground truth (ATE) when there
is one, beside the original thesis' figures. Text, Markdown and CSV. ROS-free."""
import csv
import io
import math
from collections import OrderedDict, namedtuple

TrialResult = namedtuple('TrialResult', 'experiment trial seed note scores')  # scores: {sensor set: TrajectoryScore}
SENSOR_SETS = (('dead reckoning', '/wheel/odom'), ('IMU + odometry', '/odometry/filtered'),
               ('IMU + odometry + GPS', '/odometry/filtered_map'))

# Loop-closure ranges (m) the 2017 thesis measured on the real chair.
THESIS_RANGES_M = {'dead reckoning': (2.1, 4.2), 'IMU + odometry': (0.5, 1.7), 'IMU + odometry + GPS': (1.2, 3.2)}
COLUMNS = ('run', 'sensor set', 'loops', 'closure min-max m', 'mean m', 'std m', 'path m', 'closure % of path',
           'ATE rms m', 'thesis closure m')


def _std(values):
    if len(values) < 2:
        return 0.0
    mean = sum(values) / len(values)
    return math.sqrt(sum((v - mean) ** 2 for v in values) / (len(values) - 1))  # sample std dev


def _mean(values):
    finite = [v for v in values if not math.isnan(v)]
    return sum(finite) / len(finite) if finite else float('nan')


def summarise(results):
    """{(experiment, sensor set): [TrajectoryScore, ...]} in first-seen order."""
    table = OrderedDict()
    for result in results:
        for sensor_set, trajectory_score in result.scores.items():
            table.setdefault((result.experiment, sensor_set), []).append(trajectory_score)
    return table


def _figure(value, digits=2):
    return '-' if math.isnan(value) else '%.*f' % (digits, value)


def table_rows(results):
    rows = []
    for (experiment, sensor_set), scores in summarise(results).items():
        closures = [s.loop_closure_m for s in scores]
        thesis = THESIS_RANGES_M.get(sensor_set)
        rows.append((experiment, sensor_set, str(len(scores)), '%.2f-%.2f' % (min(closures), max(closures)),
                     '%.2f' % _mean(closures), '%.2f' % _std(closures),
                     '%.1f' % _mean([s.path_length_m for s in scores]),
                     _figure(_mean([s.closure_percent for s in scores])),
                     _figure(_mean([s.ate_rms_m for s in scores])), '%.1f-%.1f' % thesis if thesis else '-'))
    return rows


def format_table(results):
    rows = [COLUMNS] + table_rows(results)
    widths = [max(len(row[i]) for row in rows) for i in range(len(COLUMNS))]
    lines = ['  '.join(cell.ljust(width) if i < 2 else cell.rjust(width) for i, (cell, width) in
                       enumerate(zip(row, widths))) for row in rows]
    lines.insert(1, '-' * len(lines[0]))
    return '\n'.join(lines)


def format_markdown(results):
    lines = ['| ' + ' | '.join(COLUMNS) + ' |', '|' + '---|' * len(COLUMNS)]
    lines += ['| ' + ' | '.join(row) + ' |' for row in table_rows(results)]
    return '\n'.join(lines)


def format_csv(results):
    out = io.StringIO()
    writer = csv.writer(out)
    writer.writerow(('run', 'trial', 'seed', 'sensor set', 'loop_closure_m', 'ate_rms_m', 'ate_max_m',
                     'path_length_m', 'closure_percent', 'note'))
    for result in results:
        for sensor_set, s in result.scores.items():
            writer.writerow((result.experiment, result.trial, result.seed, sensor_set, '%.4f' % s.loop_closure_m,
                             '%.4f' % s.ate_rms_m, '%.4f' % s.ate_max_m, '%.3f' % s.path_length_m,
                             '%.3f' % s.closure_percent, result.note))
    return out.getvalue()


def format_trials(results):
    lines = ['%-8s %5s %5s  %-22s %10s %10s %8s  %s' % ('run', 'trial', 'seed', 'sensor set', 'closure m', 'ATE m',
                                                        'path m', 'note')]
    for result in results:
        for sensor_set, s in result.scores.items():
            lines.append('%-8s %5d %5d  %-22s %10.2f %10s %8.1f  %s' % (
                result.experiment, result.trial, result.seed, sensor_set, s.loop_closure_m, _figure(s.ate_rms_m),
                s.path_length_m, result.note))
    return '\n'.join(lines)
