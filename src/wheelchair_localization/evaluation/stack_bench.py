"""`make bench-stack`: what the whole chair stack costs a small computer. Runs the simulated outdoor chair
(`outdoor.launch sim:=true rate:=1`) in real time on a private master, and over a fixed span of simulated
time reads each process's CPU time and RSS from /proc; prints each node's CPU in percent of one core and
its RSS, the onboard total (what runs on the chair: drivers, filters, navsat, robot_state_publisher; not
the simulator, which stands in for the world, nor the visualisation), once at the thesis' rates (Orientus
at 100 Hz) and once with the Orientus at 1 kHz (on a 921600 baud line, the simulator stepping at 1 ms),
both with the filters and navsat in one process (filter_host, the launch file's default), and once more at
the thesis' rates with them as three processes (`one_process:=false`). The targets (issue 17) are printed
beside the figures.

Beside the stack a probe runs (host_probe.py: a Python process waking 100 times a second to build and
serialise one sensor_msgs/Imu): on a VM the same code costs up to twice as much in one hour as in another,
and the onboard total in probes compares across runs and hosts where the percentages do not.

The simulation runs on the wall clock (`sim_clock:=false`), as the chair does: on simulated time the
simulator's /clock, 100 messages a second into every node, costs each of them what a chair never pays
(`--sim-clock` measures that way too)."""
import argparse
import os
import sys
import tempfile
import time
from collections import OrderedDict

from wheelchair_localization.evaluation import provenance
from wheelchair_localization.evaluation.host_probe import HostProbe
from wheelchair_localization.evaluation.soak import (FILTER_HOST, Launch, PROGRESS, SEPARATE_FILTER_NODES, read_cpu_s,
                                                     read_rss_mb_and_wakes)

ONBOARD = ('/encoder_odometry', '/orientus_driver', '/nmea_gps_driver', FILTER_HOST) + SEPARATE_FILTER_NODES + (
    '/robot_state_publisher',)
SHOWN = ONBOARD + ('/trajectory_paths', '/wheelchair_simulator')
PYTHON_DRIVERS = ('/encoder_odometry', '/orientus_driver', '/nmea_gps_driver')
# (label, Orientus rate in Hz, its baud rate, the simulator's step in s, filters and navsat in one process).
# The last, outdoor.launch one_process:=false, measures each filter and navsat on its own (navsat's target is
# the map filter's CPU) and what the one process saves.
CONFIGURATIONS = (('thesis rates (IMU 100 Hz)', 100, 115200, 0.005, True), ('IMU 1 kHz', 1000, 921600, 0.001, True),
                  ('IMU 100 Hz, three processes', 100, 115200, 0.005, False))
TARGETS = {'onboard_percent': 6.0, 'orientus_1khz_percent': 10.0, 'nmea_percent': 0.3, 'driver_rss_mb': 40.0}


PROBE = '(host probe)'


def measure(route, imu_rate_hz, imu_baud, step_s, warm_up_s, span_s, directory, sim_clock=False, one_process=True):
    """Each node's (CPU % of one core, RSS MB) over span_s simulated seconds after warm_up_s, and the host
    probe's CPU over the same span (PROBE)."""
    extra = ['imu_rate_hz:=%d' % imu_rate_hz, 'imu_baud:=%d' % imu_baud, 'sim_step_s:=%g' % step_s,
             'sim_clock:=%s' % str(sim_clock).lower(), 'one_process:=%s' % str(one_process).lower()]
    log = os.path.join(directory, 'stack_%d%s.log' % (imu_rate_hz, '' if one_process else '_separate'))
    launch = Launch(route, 1.0, log, extra_arguments=extra)
    probe = HostProbe()
    probe_percent = float('nan')
    start = end = None
    try:
        deadline = time.monotonic() + 120.0 + 3.0 * (warm_up_s + span_s)
        while launch.running() and time.monotonic() < deadline and end is None:
            for line in launch.new_log_lines():
                progress = PROGRESS.search(line)
                if not progress:
                    continue
                sim_s = float(progress.group(1))
                if start is None and sim_s >= warm_up_s:
                    pids = launch.pids()
                    start = (time.monotonic(), {n: read_cpu_s(p) for n, p in pids.items()}, pids)
                    probe.start()
                elif start is not None and sim_s >= warm_up_s + span_s:
                    wall = time.monotonic()
                    end = (wall, {n: (read_cpu_s(p), read_rss_mb_and_wakes(p)[0]) for n, p in start[2].items()})
                    probe_percent = probe.stop()
                    break
            time.sleep(0.2)
    finally:
        probe.close()
        launch.stop()
    if end is None:
        raise RuntimeError('the run did not reach %.0f simulated s (log: %s)' % (warm_up_s + span_s, launch.log_path))
    wall_s = end[0] - start[0]
    results = OrderedDict((name, (100.0 * (end[1][name][0] - start[1][name]) / wall_s, end[1][name][1]))
                          for name in SHOWN if name in end[1])
    results[PROBE] = (probe_percent, float('nan'))
    return results


def main(argv=None):
    parser = argparse.ArgumentParser(prog='stack_bench', description=__doc__.split('\n\n')[0])
    parser.add_argument('--route', default='outdoor_long')
    parser.add_argument('--span', type=float, default=90.0, help='simulated seconds measured (default 90)')
    parser.add_argument('--warm-up', type=float, default=20.0, help='simulated seconds before (default 20)')
    parser.add_argument('--sim-clock', action='store_true', help='on simulated time (/clock), not the wall clock')
    arguments = parser.parse_args(argv)
    directory = tempfile.mkdtemp(prefix='stack_bench_')
    print(provenance.line('make bench-stack'), flush=True)
    results = OrderedDict()
    for label, rate_hz, baud, step_s, one_process in CONFIGURATIONS:
        print('== %s: %s at rate 1 for %.0f simulated s after %.0f, on the %s' % (
            label, arguments.route, arguments.span, arguments.warm_up,
            'simulated clock' if arguments.sim_clock else 'wall clock'), flush=True)
        results[label] = measure(arguments.route, rate_hz, baud, step_s, arguments.warm_up, arguments.span,
                                 directory, sim_clock=arguments.sim_clock, one_process=one_process)
    labels = list(results)
    print('\n| node | ' + ' | '.join('CPU %% of a core, %s | RSS MB' % label for label in labels) + ' |')
    print('|---|' + '---|---|' * len(labels))
    for name in SHOWN:
        cells = []
        for label in labels:
            cpu, rss = results[label].get(name, (float('nan'), float('nan')))
            cells += ['%.2f' % cpu, '%.0f' % rss]
        print('| `%s` | %s |' % (name.lstrip('/'), ' | '.join(cells)))
    totals = [sum(results[label][n][0] for n in ONBOARD if n in results[label]) for label in labels]
    print('| onboard total | %s |' % ' | '.join('**%.2f** | ' % t for t in totals))
    probes = [results[label][PROBE][0] for label in labels]
    print('| host probe (the yardstick) | %s |' % ' | '.join('%.2f | ' % p for p in probes))
    print('| onboard total in probes | %s |' % ' | '.join('%.2f | ' % (t / p) for t, p in zip(totals, probes)))
    thesis, fast, separate = results[labels[0]], results[labels[1]], results[labels[2]]
    checks = [
        ('onboard total at the thesis\' rates', totals[0], TARGETS['onboard_percent'], '%'),
        ('orientus_driver at 1 kHz', fast.get('/orientus_driver', (float('nan'),))[0],
         TARGETS['orientus_1khz_percent'], '%'),
        ('nmea_gps_driver', thesis.get('/nmea_gps_driver', (float('nan'),))[0], TARGETS['nmea_percent'], '%'),
        ('navsat_transform against ekf_map (3 processes)', separate.get('/navsat_transform', (float('nan'),))[0],
         separate.get('/ekf_map', (float('nan'),))[0], '%'),
    ] + [('RSS of %s' % n.lstrip('/'), thesis.get(n, (0, float('nan')))[1], TARGETS['driver_rss_mb'], ' MB')
         for n in PYTHON_DRIVERS]
    print('')
    missed = 0
    for what, value, limit, unit in checks:
        met = value <= limit
        missed += not met
        print('  %-40s %8.2f%s  (target <= %.2f%s) %s' % (what, value, unit, limit, unit, 'met' if met else 'NOT MET'))
    return 1 if missed else 0


if __name__ == '__main__':
    sys.exit(main())
