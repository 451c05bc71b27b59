"""The simulated experiments: each trial launches indoor.launch or
outdoor.launch with sim:=true on a private ROS master, records a bag, and is
scored against the ground truth; the loop-closure table and the trajectory
plots are written at the end. `rosrun wheelchair_localization run_experiments
--help` (and `make demo`) run it."""
import argparse
import os
import signal
import subprocess
import sys
import time
from collections import namedtuple

from wheelchair_localization.bag_replay import free_port
from wheelchair_localization.evaluation import loop_report, loop_report_tool

Trial = namedtuple('Trial', 'experiment launch route seed imu_dropouts')


def default_trials(indoor_loops=3, outdoor_loops=4):
    trials = [Trial('indoor', 'indoor.launch', 'corridor_loop', seed, False) for seed in range(1, indoor_loops + 1)]
    # The last outdoor loop has the IMU dropping out on the brick paving, as on the real chair.
    trials += [Trial('outdoor', 'outdoor.launch', 'outdoor_quad', seed, seed == outdoor_loops)
               for seed in range(1, outdoor_loops + 1)]
    return trials


def run_launch(launch_file, launch_args, bag_path, timeout_s, log_path):
    """roslaunch wheelchair_localization LAUNCH ARGS on a private master; waits until the
    simulator ends the launch, and checks the bag was written."""
    port = free_port()
    environment = dict(os.environ, ROS_MASTER_URI='http://localhost:%d' % port)
    command = ['roslaunch', '-p', str(port), '--screen', 'wheelchair_localization', launch_file,
               'record:=%s' % bag_path, 'sim_port_dir:=/tmp/wheelchair_sim_%d' % port] + list(launch_args)
    with open(log_path, 'w') as log:
        process = subprocess.Popen(command, env=environment, stdout=log, stderr=subprocess.STDOUT,
                                   start_new_session=True)
        try:
            process.wait(timeout=timeout_s)
        except subprocess.TimeoutExpired:
            os.killpg(process.pid, signal.SIGINT)
            try:
                process.wait(timeout=20)
            except subprocess.TimeoutExpired:
                os.killpg(process.pid, signal.SIGKILL)
            raise RuntimeError('%s %s did not finish within %.0f s (log: %s)' % (
                launch_file, ' '.join(launch_args), timeout_s, log_path))
    if not os.path.exists(bag_path):
        raise RuntimeError('%s %s wrote no bag (log: %s)' % (launch_file, ' '.join(launch_args), log_path))


def run_trial(trial, bag_path, rate, timeout_s, log_path):
    """Launches one simulated trial and waits for the simulator to finish it."""
    launch_args = ['sim:=true', 'route:=%s' % trial.route, 'seed:=%d' % trial.seed, 'rate:=%g' % rate]
    if trial.launch == 'outdoor.launch':
        launch_args.append('imu_dropouts:=%s' % ('true' if trial.imu_dropouts else 'false'))
    run_launch(trial.launch, launch_args, bag_path, timeout_s, log_path)


def score_trial(trial, index, bag_path):
    scores, plotted = loop_report_tool.score_bag(bag_path)
    if 'ground truth' not in plotted:
        raise RuntimeError('%s has no ground truth' % bag_path)
    note = 'IMU dropouts on brick' if trial.imu_dropouts else ''
    return loop_report.TrialResult(trial.experiment, index, trial.seed, note, scores), plotted


def main(argv=None):
    parser = argparse.ArgumentParser(description=__doc__.split('\n\n')[0])
    parser.add_argument('--output', default='experiment_results', help='directory for bags, plots, logs, table')
    parser.add_argument('--rate', type=float, default=4.0, help='simulated seconds per wall second')
    parser.add_argument('--indoor-loops', type=int, default=3)
    parser.add_argument('--outdoor-loops', type=int, default=4)
    parser.add_argument('--timeout', type=float, default=300.0, help='wall seconds allowed per trial')
    arguments = parser.parse_args(argv)
    if arguments.rate <= 0 or arguments.indoor_loops < 0 or arguments.outdoor_loops < 0:
        parser.error('--rate must be > 0 and the loop counts >= 0')
    os.makedirs(arguments.output, exist_ok=True)
    trials = default_trials(arguments.indoor_loops, arguments.outdoor_loops)
    results = []
    started = time.monotonic()
    for index, trial in enumerate(trials, 1):
        name = '%s_%d' % (trial.experiment, trial.seed)
        bag_path = os.path.join(arguments.output, name + '.bag')
        if os.path.exists(bag_path):
            os.remove(bag_path)
        print('[%3.0f s] trial %d/%d: %s loop %d (%s%s) ...' % (
            time.monotonic() - started, index, len(trials), trial.experiment, trial.seed, trial.route,
            ', IMU dropouts' if trial.imu_dropouts else ''), flush=True)
        run_trial(trial, bag_path, arguments.rate, arguments.timeout, os.path.join(arguments.output, name + '.log'))
        result, plotted = score_trial(trial, trial.seed, bag_path)
        results.append(result)
        loop_report_tool.write_run_outputs(arguments.output, name, '%s loop %d (seed %d)%s' % (
            trial.experiment, trial.seed, trial.seed, ', IMU dropouts on brick' if trial.imu_dropouts else ''),
            plotted, result.scores)
        print('         ' + ', '.join('%s %.2f m' % (k, v.loop_closure_m) for k, v in result.scores.items()),
              flush=True)
    table = loop_report_tool.write_reports(arguments.output, results)
    trials_text = loop_report.format_trials(results)
    print('\nLoop-closure error (m) per sensor set, simulated; ATE = RMS error against ground truth after the '
          'best rigid alignment\n')
    print(table)
    print('\nPer trial:\n' + trials_text)
    print('\nPlots, bags and logs in %s (%.0f s)' % (os.path.abspath(arguments.output), time.monotonic() - started))
    return 0


if __name__ == '__main__':
    sys.exit(main())
