"""`loop_report`: loop-closure and trajectory errors of recorded runs. Each
bag is one run (named <experiment>_<n>.bag, e.g. indoor_1.bag, to group runs);
each sensor set is an Odometry topic; the ground truth is used when the bag
has it (simulated runs). Prints the table, writes Markdown, CSV, a plot per run
and, for evo, TUM trajectory files."""
import argparse
import os
import re
import sys

from wheelchair_localization.evaluation import loop_report, metrics, plots, trajectory

TRUTH_TOPIC = '/ground_truth/odom'
GPS_TOPIC = '/odometry/gps'


def experiment_of(bag_path):
    """indoor_3.bag -> ('indoor', 3); anything else -> (its name, 1)."""
    name = os.path.splitext(os.path.basename(bag_path))[0]
    match = re.match(r'^(.*)_(\d+)$', name)
    return (match.group(1), int(match.group(2))) if match else (name, 1)


def score_bag(bag_path, sensor_sets=loop_report.SENSOR_SETS, truth_topic=TRUTH_TOPIC, gps_topic=GPS_TOPIC):
    """({sensor set: TrajectoryScore}, {label: Trajectory} for plotting) of one run."""
    topics = [truth_topic, gps_topic] + [topic for _, topic in sensor_sets]
    trajectories = trajectory.read_bag(bag_path, topics)
    truth = trajectories[truth_topic]
    truth = None if trajectory.is_empty(truth) else truth
    scores, plotted = {}, {}
    if truth is not None:
        plotted['ground truth'] = truth
    for name, topic in sensor_sets:
        estimate = trajectories[topic]
        if len(estimate.t_s) < 2:
            continue
        scores[name] = metrics.score(estimate, truth)
        plotted[name] = estimate
    if not trajectory.is_empty(trajectories[gps_topic]):
        plotted['GPS fixes'] = trajectories[gps_topic]
    if not scores:
        raise ValueError('%s has none of the topics %s' % (bag_path, ', '.join(t for _, t in sensor_sets)))
    return scores, plotted


def write_run_outputs(output_dir, name, title, plotted, scores, tum=True):
    plots.plot_trial(os.path.join(output_dir, name + '.png'), title, plotted, scores)
    if tum:
        for label, path in plotted.items():
            slug = re.sub(r'[^a-z0-9]+', '_', label.lower()).strip('_')
            trajectory.write_tum(os.path.join(output_dir, '%s.%s.tum' % (name, slug)), path)


def write_reports(output_dir, results, stem='loop_closure'):
    """Text (table and per-run lines), Markdown and CSV; returns the text table."""
    table = loop_report.format_table(results)
    with open(os.path.join(output_dir, stem + '.txt'), 'w') as out:
        out.write(table + '\n\n' + loop_report.format_trials(results) + '\n')
    with open(os.path.join(output_dir, stem + '.md'), 'w') as out:
        out.write(loop_report.format_markdown(results) + '\n')
    with open(os.path.join(output_dir, stem + '.csv'), 'w') as out:
        out.write(loop_report.format_csv(results))
    return table


def parse_sensor_set(text):
    if '=' not in text:
        raise argparse.ArgumentTypeError('a sensor set is NAME=/topic, got %r' % text)
    name, topic = text.split('=', 1)
    return name.strip(), topic.strip()


def main(argv=None):
    parser = argparse.ArgumentParser(prog='loop_report', description=__doc__.split('\n\n')[0])
    parser.add_argument('bags', nargs='+', help='one bag per run')
    parser.add_argument('--sensor-set', action='append', type=parse_sensor_set, metavar='NAME=/topic',
                        help='an Odometry topic to score (repeat; default: the launch files\' three)')
    parser.add_argument('--truth', default=TRUTH_TOPIC, help='ground-truth Odometry topic, used when present')
    parser.add_argument('--output', default='loop_report', help='directory for tables, plots, TUM files')
    parser.add_argument('--no-tum', action='store_true', help='do not export TUM trajectories')
    arguments = parser.parse_args(argv)
    sensor_sets = tuple(arguments.sensor_set) if arguments.sensor_set else loop_report.SENSOR_SETS
    os.makedirs(arguments.output, exist_ok=True)
    results = []
    for bag_path in arguments.bags:
        experiment, trial = experiment_of(bag_path)
        try:
            scores, plotted = score_bag(bag_path, sensor_sets, arguments.truth)
        except (OSError, ValueError) as error:
            print('loop_report: %s: %s' % (bag_path, error), file=sys.stderr)
            return 2
        results.append(loop_report.TrialResult(experiment, trial, trial, '', scores))
        name = os.path.splitext(os.path.basename(bag_path))[0]
        write_run_outputs(arguments.output, name, name, plotted, scores, tum=not arguments.no_tum)
    print(write_reports(arguments.output, results))
    print('\n' + loop_report.format_trials(results))
    print('\nwrote tables (.txt, .md, .csv), plots%s in %s' % ('' if arguments.no_tum else ' and TUM files',
                                                               os.path.abspath(arguments.output)))
    return 0
