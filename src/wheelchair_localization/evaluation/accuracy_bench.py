"""`make bench-accuracy-live`: our ekf_node configured as robot_localization would
be (the baseline) against the same node with the wheelchair model, on the same
simulated sensor data (both fuse each run at once), over several seeds of the
indoor corridor, the outdoor quad and a long outdoor route; dead reckoning
beside them. Prints ATE and loop closure per run and the ratios the issue sets
as targets, each computed in this run."""
import argparse
import os
import sys
import time
from collections import OrderedDict

import numpy as np

from wheelchair_localization.evaluation import metrics, trajectory
from wheelchair_localization.evaluation.experiment_runner import run_launch

TRUTH = '/ground_truth/odom'
ESTIMATES = OrderedDict([
    ('dead reckoning', '/wheel/odom'),
    ('baseline', '/baseline/odometry/filtered'),
    ('chair', '/chair/odometry/filtered'),
    ('baseline + GPS', '/baseline/odometry/filtered_map'),
    ('chair + GPS', '/chair/odometry/filtered_map'),
])


def run_case(route, seed, gps, rate, output, timeout_s):
    name = '%s_%d' % (route, seed)
    bag = os.path.join(output, name + '.bag')
    if os.path.exists(bag):
        os.remove(bag)
    run_launch('bench_accuracy.launch', ['route:=%s' % route, 'seed:=%d' % seed, 'rate:=%g' % rate,
                                         'gps:=%s' % ('true' if gps else 'false')],
               bag, timeout_s, os.path.join(output, name + '.log'))
    trajectories = trajectory.read_bag(bag, [TRUTH] + list(ESTIMATES.values()))
    truth = trajectories[TRUTH]
    scores = OrderedDict()
    for label, topic in ESTIMATES.items():
        if len(trajectories[topic].t_s) >= 2:
            scores[label] = metrics.score(trajectories[topic], truth)
    return scores


def mean(values):
    return float(np.mean(values)) if values else float('nan')


def main(argv=None):
    parser = argparse.ArgumentParser(prog='bench-accuracy-live', description=__doc__.split('\n\n')[0])
    parser.add_argument('--seeds', type=int, default=5)
    parser.add_argument('--long-seeds', type=int, default=2, help='seeds of the 1.2 km route')
    parser.add_argument('--rate', type=float, default=3.0)
    parser.add_argument('--output', default='/tmp/wheelchair_bench_accuracy')
    parser.add_argument('--timeout', type=float, default=900.0)
    arguments = parser.parse_args(argv)
    os.makedirs(arguments.output, exist_ok=True)
    cases = [('corridor_loop', False, arguments.seeds), ('outdoor_quad', True, arguments.seeds),
             ('outdoor_long', True, arguments.long_seeds)]
    results = OrderedDict()
    started = time.monotonic()
    print('%-14s %4s  %-16s %9s %11s' % ('route', 'seed', 'estimate', 'ATE m', 'closure m'))
    for route, gps, seeds in cases:
        for seed in range(1, seeds + 1):
            scores = run_case(route, seed, gps, arguments.rate, arguments.output, arguments.timeout)
            results[(route, seed)] = scores
            for label, score in scores.items():
                print('%-14s %4d  %-16s %9.2f %11.2f' % (route, seed, label, score.ate_rms_m, score.loop_closure_m),
                      flush=True)
    print('\nmeans over seeds (ATE m):')
    summary = OrderedDict()
    for route, _, _ in cases:
        runs = [scores for (r, _), scores in results.items() if r == route]
        summary[route] = {label: mean([s[label].ate_rms_m for s in runs if label in s]) for label in ESTIMATES}
        print('  %-14s ' % route + '  '.join('%s %.2f' % (label, value) for label, value in summary[route].items()
                                             if value == value))
    print('\ntargets (ratios of means, this run):')
    checks = []

    def check(text, value, limit):
        ok = value <= limit
        checks.append(ok)
        print('  %-62s %6.2f  (target <= %.2f) %s' % (text, value, limit, 'met' if ok else 'NOT MET'))
    corridor, quad, long_route = summary['corridor_loop'], summary['outdoor_quad'], summary['outdoor_long']
    check('indoor: chair / baseline ATE', corridor['chair'] / corridor['baseline'], 0.7)
    check('outdoor: chair + GPS / baseline + GPS ATE', quad['chair + GPS'] / quad['baseline + GPS'], 0.7)
    check('outdoor: chair + GPS / chair without GPS ATE', quad['chair + GPS'] / quad['chair'], 1.1)
    check('long outdoor (1.2 km): chair + GPS / chair without GPS ATE', long_route['chair + GPS'] / long_route['chair'],
          0.5)
    print('\n%d of %d targets met; %.0f s; bags and logs in %s' % (sum(checks), len(checks),
                                                                   time.monotonic() - started, arguments.output))
    return 0


if __name__ == '__main__':
    sys.exit(main())
