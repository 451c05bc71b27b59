"""`umbmark`: the UMBmark calibration from the command line. Reads the ten runs
(a CSV of end poses, or bags of wheel odometry with the measured true ends),
prints the analysis, writes the YAML (which encoder_odometry loads as its
~calibration_file) and the classic cluster plot."""
import argparse
import csv
import math
import os
import shutil
import sys

import yaml

from wheelchair_localization.kinematics.angles import wrap_angle_rad
from wheelchair_localization.calibration.umbmark import RunEnd, UmbmarkError, analyse, end_errors, thesis_spread

RUN_COLUMNS = ('direction', 'odom_x', 'odom_y', 'odom_theta', 'true_x', 'true_y', 'true_theta')
BAG_COLUMNS = ('direction', 'bag', 'true_x', 'true_y', 'true_theta')
THESIS_CW_M = (4.24, 3.22, 3.59, 2.18, 3.17)
THESIS_CCW_M = (3.34, 5.16, 3.93, 3.71, 3.58)
THESIS_STD_M = {'cw': 0.798, 'ccw': 0.722}


def _rows(path, columns):
    with open(path) as handle:
        reader = csv.DictReader(handle)
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            raise UmbmarkError('%s: missing columns %s (header must be %s)' % (path, ', '.join(missing),
                                                                               ','.join(columns)))
        return list(reader)


def _number(row, column, path, line):
    try:
        return float(row[column])
    except (TypeError, ValueError):
        raise UmbmarkError('%s line %d: %s is not a number (%r)' % (path, line, column, row[column]))


def read_runs_csv(path):
    runs = []
    for line, row in enumerate(_rows(path, RUN_COLUMNS), 2):
        runs.append(RunEnd(row['direction'].strip().lower(),
                           *(_number(row, c, path, line) for c in RUN_COLUMNS[1:])))
    return runs


def odometry_end_in_start_frame(bag_path, topic):
    """The last odometry pose of a bag relative to its first (the run's start frame)."""
    import rosbag
    from wheelchair_localization.evaluation.trajectory import yaw_of
    first = last = None
    with rosbag.Bag(bag_path) as bag:
        for _, message, _ in bag.read_messages(topics=[topic]):
            pose = message.pose.pose
            sample = (pose.position.x, pose.position.y, yaw_of(pose.orientation))
            first = first or sample
            last = sample
    if first is None:
        raise UmbmarkError('%s has no %s messages' % (bag_path, topic))
    dx, dy = last[0] - first[0], last[1] - first[1]
    c, s = math.cos(first[2]), math.sin(first[2])
    dtheta = last[2] - first[2]
    return c * dx + s * dy, -s * dx + c * dy, wrap_angle_rad(dtheta)


def read_bag_runs(path, topic):
    runs = []
    base = os.path.dirname(os.path.abspath(path))
    for line, row in enumerate(_rows(path, BAG_COLUMNS), 2):
        bag = row['bag'] if os.path.isabs(row['bag']) else os.path.join(base, row['bag'])
        odom = odometry_end_in_start_frame(bag, topic)
        runs.append(RunEnd(row['direction'].strip().lower(), odom[0], odom[1], odom[2],
                           *(_number(row, c, path, line) for c in BAG_COLUMNS[2:])))
    return runs


def plot_clusters(path, runs, result):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    errors = end_errors(runs)
    figure, axes = plt.subplots(figsize=(7, 7))
    for direction, colour, marker in (('cw', '#d62728', 'o'), ('ccw', '#1f77b4', 's')):
        xs = [dx for d, dx, _, _ in errors if d == direction]
        ys = [dy for d, _, dy, _ in errors if d == direction]
        axes.plot(xs, ys, marker, color=colour, label='%s runs' % direction, markerfacecolor='none')
        x_cg, y_cg = result['x_cg_%s_m' % direction], result['y_cg_%s_m' % direction]
        axes.plot([x_cg], [y_cg], '+', color=colour, markersize=16, markeredgewidth=2,
                  label='%s centre of gravity (r = %.3f m)' % (direction, result['r_cg_%s_m' % direction]))
        axes.add_patch(plt.Circle((0, 0), result['r_cg_%s_m' % direction], color=colour, fill=False,
                                  linestyle=':', alpha=0.6))
    axes.axhline(0, color='grey', linewidth=0.8)
    axes.axvline(0, color='grey', linewidth=0.8)
    axes.set_aspect('equal', adjustable='datalim')
    axes.grid(True, alpha=0.3)
    axes.set_xlabel('x error, true - odometry (m)')
    axes.set_ylabel('y error, true - odometry (m)')
    axes.set_title('UMBmark, %.1f m square: E_max,syst = %.3f m\nE_d = %.5f, E_b = %.5f' % (
        result['side_m'], result['E_max_syst'], result['E_d'], result['E_b']))
    axes.legend(fontsize=8, loc='best')
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def thesis_report():
    lines = ['The thesis\' UMBmark end-error distances (m), spread only (no x/y, so no systematic analysis):']
    for name, values in (('cw', THESIS_CW_M), ('ccw', THESIS_CCW_M)):
        spread = thesis_spread(values)
        lines.append('  %-3s %s: mean %.3f, sample std (n-1) %.3f, population std (n) %.3f; thesis says %.3f' % (
            name, ', '.join('%.2f' % v for v in values), spread['mean_m'], spread['sample_std_m'],
            spread['population_std_m'], THESIS_STD_M[name]))
    cw, ccw = thesis_spread(THESIS_CW_M), thesis_spread(THESIS_CCW_M)
    lines.append('  Neither matches exactly. The thesis\' ccw 0.722 is closest to the sample std (%.3f); its cw 0.798 '
                 'matches neither (sample %.3f, population %.3f).' % (ccw['sample_std_m'], cw['sample_std_m'],
                                                                      cw['population_std_m']))
    return '\n'.join(lines)


def format_result(result):
    keys = ['E_max_syst', 'r_cg_cw_m', 'r_cg_ccw_m', 'alpha_deg_from_x', 'alpha_deg_from_y', 'alpha_deg',
            'beta_deg_from_x', 'beta_deg_from_y', 'beta_deg', 'R_m', 'E_d', 'E_b', 'c_L', 'c_R',
            'std_x_cw_m', 'std_y_cw_m', 'std_x_ccw_m', 'std_y_ccw_m', 'left_variance_per_m']
    lines = ['%-4s run: error x %+.4f m, y %+.4f m, theta %+.3f deg' % (
        e['direction'], e['x_m'], e['y_m'], math.degrees(e['theta_rad'])) for e in result['end_errors']]
    lines += ['%-20s %.6g' % (key, result[key]) for key in keys]
    lines += ['WARNING: ' + warning for warning in result['warnings']]
    return '\n'.join(lines)


def _plain(value):
    if isinstance(value, dict):
        return {k: _plain(v) for k, v in value.items()}
    if isinstance(value, tuple):
        return [_plain(v) for v in value]
    if isinstance(value, list):
        return [_plain(v) for v in value]
    if isinstance(value, float) and math.isinf(value):
        return '.inf'
    return value


def write_yaml(path, result):
    with open(path, 'w') as out:
        out.write('# UMBmark calibration (wheelchair_localization umbmark). encoder_odometry reads c_L, c_R, E_b\n'
                  '# and left/right_variance_per_m from this file (~calibration_file).\n')
        for key, value in result.items():
            yaml.safe_dump({key: _plain(value)}, out, default_flow_style=False, sort_keys=False)


def default_install_path():
    here = os.path.dirname(os.path.abspath(__file__))
    return os.path.normpath(os.path.join(here, '..', '..', '..', 'config', 'umbmark_calibration.yaml'))


def main(argv=None):
    parser = argparse.ArgumentParser(prog='umbmark', description=__doc__.split('\n\n')[0])
    source = parser.add_mutually_exclusive_group()
    source.add_argument('--runs', help='CSV with header ' + ','.join(RUN_COLUMNS) + ' (cw/ccw; m, rad)')
    source.add_argument('--bags', help='CSV with header ' + ','.join(BAG_COLUMNS) + ': a bag per run')
    parser.add_argument('--topic', default='/wheel/odom', help='odometry topic in the bags')
    parser.add_argument('--side', type=float, default=4.0, help='side of the square L (m)')
    parser.add_argument('--wheelbase', type=float, default=0.56, help='nominal wheelbase b (m)')
    parser.add_argument('--output', default='umbmark.yaml', help='YAML with every figure')
    parser.add_argument('--install', nargs='?', const=default_install_path(), default=None,
                        help='also copy the YAML to this path (default config/umbmark_calibration.yaml)')
    parser.add_argument('--plot', help='PNG of the two clusters (default: next to --output)')
    parser.add_argument('--thesis', action='store_true', help='print the thesis table\'s spread statistics')
    arguments = parser.parse_args(argv)
    if arguments.thesis:
        print(thesis_report())
        if not (arguments.runs or arguments.bags):
            return 0
    if not (arguments.runs or arguments.bags):
        parser.error('give --runs RUNS.csv or --bags BAGRUNS.csv (or --thesis)')
    try:
        runs = read_runs_csv(arguments.runs) if arguments.runs else read_bag_runs(arguments.bags, arguments.topic)
        result = analyse(runs, arguments.side, arguments.wheelbase)
    except (UmbmarkError, OSError) as error:
        print('umbmark: %s' % error, file=sys.stderr)
        return 2
    print(format_result(result))
    write_yaml(arguments.output, result)
    plot_path = arguments.plot or os.path.splitext(arguments.output)[0] + '.png'
    plot_clusters(plot_path, runs, result)
    if arguments.install:
        shutil.copyfile(arguments.output, arguments.install)
    print('wrote %s and %s%s' % (arguments.output, plot_path,
                                 ' and installed %s' % arguments.install if arguments.install else ''))
    return 0
