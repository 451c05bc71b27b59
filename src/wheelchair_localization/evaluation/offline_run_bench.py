"""`bench/offline_run`: what one simulated outdoor run costs offline, simulation included (issue 15's
target: a 150 m outdoor run in under 2 CPU seconds). Per held-out seed of the outdoor quad (150 m, randomized
world): the simulation written to a bag (sim/offline_run.py, in this process), then ekf_offline with the
wheelchair configuration's outdoor filters (odom, map, navsat transform) and with the whole accuracy
benchmark's pipeline (both configurations).

Baselines measured in the same run, on the same seeds:
- the simulation with the settings it had before (a 5 ms step, /imu/mag recorded though no filter reads it);
- the same messages written by rosbag.Bag instead of bag_writer.BagWriter;
- with --baseline-tree (or OFFLINE_RUN_BASELINE_TREE): another checkout's simulation (its
  `python3 -m wheelchair_localization.sim.offline_run`, as it prints its CPU time), taking turns with this
  tree's own through the same command; and, where that checkout is built (its catkin_ws), its ekf_offline on
  this tree's bag and pipeline."""
import argparse
import os
import re
import shutil
import subprocess
import sys
import tempfile
import time

import numpy as np
import yaml

from wheelchair_localization.bag_replay import replay_bag_offline
from wheelchair_localization.bag_writer import BagWriter
from wheelchair_localization.evaluation import offline_experiments, provenance
from wheelchair_localization.sim.offline_run import PACKAGE_DIR, simulate_to_bag
from wheelchair_localization.sim.randomized_world import held_out_seeds

ROUTE = 'outdoor_quad'
TARGET_CPU_S = 2.0
EARLIER_STEP_S = 0.005


def _pipeline_file(directory, name, nodes):
    path = os.path.join(directory, name + '.pipeline.yaml')
    with open(path, 'w') as pipeline_file:
        yaml.safe_dump({'nodes': nodes}, pipeline_file)
    return path


def _simulate(path, seed, **options):
    started = time.process_time()
    run = simulate_to_bag(path, ROUTE, seed, 'randomized', calibration_file=offline_experiments.CALIBRATION,
                          **options)
    return run, time.process_time() - started


def _write_cpu_s(messages, path, writer):
    started = time.process_time()
    writer(path, messages)
    return time.process_time() - started


def _with_rosbag(path, messages):
    import rosbag
    with rosbag.Bag(path, 'w') as bag:
        for topic, raw, stamp in messages:
            bag.write(topic, raw, stamp, raw=True)


def _with_bag_writer(path, messages):
    with BagWriter(path) as bag:
        for topic, raw, stamp in messages:
            bag.write_raw(topic, raw, stamp.secs, stamp.nsecs)


def _read_raw(path):
    import rosbag
    with rosbag.Bag(path) as bag:
        return [(topic, (raw[0], raw[1], raw[2], raw[4]), stamp) for topic, raw, stamp in bag.read_messages(raw=True)]


def command_line_simulation_cpu_s(tree, seed, directory):
    """The CPU seconds a checkout's offline_run command prints for the seed's run (imports excluded)."""
    environment = dict(os.environ, PYTHONPATH=os.pathsep.join(
        [os.path.join(tree, 'src')] + [p for p in os.environ.get('PYTHONPATH', '').split(os.pathsep) if p]))
    finished = subprocess.run([sys.executable, '-m', 'wheelchair_localization.sim.offline_run',
                               os.path.join(directory, 'command.bag'), '--route', ROUTE, '--seed', str(seed),
                               '--world', 'randomized'], env=environment, cwd=tree,
                              stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    found = re.search(r'([0-9.]+) CPU s', finished.stdout)
    if finished.returncode != 0 or found is None:
        raise RuntimeError('%s: offline_run failed: %s' % (tree, finished.stdout.strip()[-500:]))
    return float(found.group(1))


def tree_filters_cpu_s(tree, bag, pipeline_path):
    """The CPU seconds a checkout's own ekf_offline (built in its catkin_ws) takes on the bag's pipeline, with
    that build's libraries (LD_LIBRARY_PATH would otherwise give it this tree's); None when it is not built."""
    lib = os.path.join(tree, 'catkin_ws', 'devel', 'lib')
    binary = os.path.join(lib, 'wheelchair_localization', 'ekf_offline')
    if not os.access(binary, os.X_OK):
        return None
    environment = dict(os.environ, LD_LIBRARY_PATH=os.pathsep.join(
        [lib] + [p for p in os.environ.get('LD_LIBRARY_PATH', '').split(os.pathsep) if p]))
    return replay_bag_offline(bag, None, pipeline_path=pipeline_path, command=(binary,),
                              environment=environment).cpu_s


def measure(seed, directory, baseline_tree=None):
    document, _ = offline_experiments.pipeline('outdoor', True)
    chair_path = _pipeline_file(directory, 'chair', [n for n in document['nodes'] if n['namespace'] == '/chair'])
    both_path = _pipeline_file(directory, 'both', document['nodes'])
    magnetic = offline_experiments.reads_magnetic_field(document)
    bag = os.path.join(directory, 'run.bag')
    run, simulation_s = _simulate(bag, seed, magnetic_field=magnetic)
    chair_s = replay_bag_offline(bag, None, pipeline_path=chair_path).cpu_s
    baseline_chair_s = tree_filters_cpu_s(baseline_tree, bag, chair_path) if baseline_tree else None
    both_s = replay_bag_offline(bag, None, pipeline_path=both_path).cpu_s
    earlier_bag = os.path.join(directory, 'earlier.bag')
    _, earlier_simulation_s = _simulate(earlier_bag, seed, step_s=EARLIER_STEP_S, magnetic_field=True)
    earlier_chair_s = replay_bag_offline(earlier_bag, None, pipeline_path=chair_path).cpu_s
    messages = _read_raw(earlier_bag)
    rosbag_s = _write_cpu_s(messages, os.path.join(directory, 'rosbag.bag'), _with_rosbag)
    writer_s = _write_cpu_s(messages, os.path.join(directory, 'writer.bag'), _with_bag_writer)
    return {'distance_m': run.distance_m, 'simulated_s': run.simulated_s, 'simulation': simulation_s,
            'chair filters': chair_s, 'both configurations': both_s, 'earlier simulation': earlier_simulation_s,
            'earlier chair filters': earlier_chair_s, 'rosbag.Bag writes': rosbag_s, 'BagWriter writes': writer_s,
            'messages': len(messages), 'baseline tree chair filters': baseline_chair_s}


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=5, help='held-out seeds (default 5)')
    parser.add_argument('--baseline-tree', default=os.environ.get('OFFLINE_RUN_BASELINE_TREE'),
                        help='another checkout whose simulation takes turns with this one\'s')
    args = parser.parse_args(argv)
    print(provenance.line('bench/offline_run --runs %d%s' % (
        args.runs, ' --baseline-tree %s' % args.baseline_tree if args.baseline_tree else '')))
    directory = tempfile.mkdtemp(prefix='offline_run_bench_')
    try:
        rows = []
        for seed in held_out_seeds(args.runs):
            row = measure(seed, directory, args.baseline_tree)
            if args.baseline_tree:
                row['baseline tree simulation'] = command_line_simulation_cpu_s(args.baseline_tree, seed, directory)
                row['own tree simulation'] = command_line_simulation_cpu_s(PACKAGE_DIR, seed, directory)
                print('seed %d: offline_run command: %s %.2f CPU s, this tree %.2f' % (
                    seed, args.baseline_tree, row['baseline tree simulation'], row['own tree simulation']))
                if row['baseline tree chair filters'] is not None:
                    print('seed %d: chair filters: %s\'s ekf_offline %.2f CPU s, this tree\'s %.2f' % (
                        seed, args.baseline_tree, row['baseline tree chair filters'], row['chair filters']))
            rows.append(row)
            print('seed %d: %.0f m in %.0f s simulated | simulation %.2f + chair filters %.2f = %.2f CPU s '
                  '(both configurations %.2f) | earlier settings: simulation %.2f + chair filters %.2f | writing '
                  'its %d messages: rosbag.Bag %.2f, BagWriter %.2f CPU s' % (
                      seed, row['distance_m'], row['simulated_s'], row['simulation'], row['chair filters'],
                      row['simulation'] + row['chair filters'], row['both configurations'],
                      row['earlier simulation'], row['earlier chair filters'], row['messages'],
                      row['rosbag.Bag writes'], row['BagWriter writes']))
    finally:
        shutil.rmtree(directory, ignore_errors=True)

    def median(key):
        return float(np.median([r[key] for r in rows]))

    total = median('simulation') + median('chair filters')
    fastest = min(r['simulation'] + r['chair filters'] for r in rows)  # the least the host's load added
    earlier = median('earlier simulation') + median('earlier chair filters')
    print('medians over %d runs of %.0f m: simulation %.2f CPU s, chair filters %.2f, together %.2f (target %.1f: '
          '%s; the fastest run %.2f); earlier settings together %.2f (now %.2fx); writing: BagWriter %.2fx '
          'rosbag.Bag\'s CPU' % (
              len(rows), median('distance_m'), median('simulation'), median('chair filters'), total, TARGET_CPU_S,
              'met' if total <= TARGET_CPU_S else 'missed', fastest, earlier, total / earlier,
              median('BagWriter writes') / median('rosbag.Bag writes')))
    if args.baseline_tree:
        print('offline_run command, medians: %s %.2f CPU s, this tree %.2f (%.2fx)' % (
            args.baseline_tree, median('baseline tree simulation'), median('own tree simulation'),
            median('own tree simulation') / median('baseline tree simulation')))
        if all(r['baseline tree chair filters'] is not None for r in rows):
            print('chair filters, medians: %s\'s ekf_offline %.2f CPU s, this tree\'s %.2f (%.2fx); the baseline tree '
                  'together %.2f' % (args.baseline_tree, median('baseline tree chair filters'), median('chair filters'),
                                     median('chair filters') / median('baseline tree chair filters'),
                                     median('baseline tree simulation') + median('baseline tree chair filters')))
        else:
            print('chair filters: %s has no built ekf_offline (catkin_ws/devel): not compared' % args.baseline_tree)
    return 0


if __name__ == '__main__':
    raise SystemExit(main())
