"""`make soak`: the long outdoor route repeated for two simulated hours through the whole stack
(simulator, drivers, both filters, navsat), as fast as the machine holds, watching each node's
memory and CPU from /proc. A node that leaks grows; one whose work grows with time (a history
never trimmed, a list searched from the start) costs more per simulated minute as the run goes on.

It first finds the fastest rate the machine holds (the simulator paces itself in wall time and
slows down when the drivers cannot keep up: a rate is held when the simulated time per wall
second is within 5% of it over the outdoor quad), then runs the soak at that rate on a private
master, sampling every node's CPU time and RSS each time the simulator reports 10 simulated
seconds. Prints per node: RSS at the end of the first simulated minute and at the end, its growth
per hour (and over the second half alone: a cache that filled early is bounded, a leak still
grows), CPU per simulated minute over the first and the last 10 minutes, and the trend of a
least-squares line through the CPU of every minute, as a change over the run in percent of the
mean, raw and relative to the machine's speed (SPEED_REFERENCE), and the same for its wake-ups
(context switches) per simulated minute, a count of work that the host's speed does not move.
Targets: growth under 5 MB per node per hour and no upward trend (under +10%)."""
import argparse
import math
import os
import re
import signal
import subprocess
import sys
import tempfile
import time
import xmlrpc.client
from collections import OrderedDict

import numpy as np
import yaml

from wheelchair_localization.bag_replay import clock_ticks_per_s, free_port, parse_proc_stat_cpu_s

# The stack outdoor.launch runs (the simulator is the world, measured beside it): the filters and navsat in
# one process, filter_host, by default; as three nodes with one_process:=false.
FILTER_HOST = '/localization'
SEPARATE_FILTER_NODES = ('/ekf_odom', '/ekf_map', '/navsat_transform')
NODES = ('/encoder_odometry', '/orientus_driver', '/nmea_gps_driver', FILTER_HOST,
         '/robot_state_publisher', '/trajectory_paths', '/wheelchair_simulator')
PROGRESS = re.compile(r'wheelchair_simulator: (\d+) s simulated')
DONE = re.compile(r'route done after ([0-9.]+) s simulated \(([0-9.]+) s wall\)')
RSS_GROWTH_LIMIT_MB_PER_H = 5.0
CPU_TREND_LIMIT_PERCENT = 10.0
HELD_FRACTION = 0.95
# The simulator does the same work in every simulated minute (the same route, the same sensor
# rates), so its CPU per simulated minute measures the machine's speed: on these VMs it rose by
# 1.5% to 22% within a run of the same code as the host got busier. Each node's trend is judged
# relative to it; the simulator's own (raw) trend is printed, so a change in it shows.
SPEED_REFERENCE = '/wheelchair_simulator'


def read_rss_mb_and_wakes(pid):
    """RSS in MB and the context switches so far (voluntary + involuntary, summed over its threads).

    Context switches count the times the process slept or was preempted: unlike CPU time they do
    not depend on how fast the host runs, so a node whose work per simulated minute grows (more
    wake-ups, more messages) shows it there even while the host's speed moves. /proc/<pid>/status
    counts the main thread only, and ekf_node works in roscpp's network thread: every thread is read."""
    rss_mb, wakes = float('nan'), 0
    with open('/proc/%d/status' % pid) as status:
        for line in status:
            if line.startswith('VmRSS:'):
                rss_mb = int(line.split()[1]) / 1024.0
    task_directory = '/proc/%d/task' % pid
    for task in os.listdir(task_directory):
        try:
            with open(os.path.join(task_directory, task, 'status')) as status:
                for line in status:
                    if line.startswith(('voluntary_ctxt_switches:', 'nonvoluntary_ctxt_switches:')):
                        wakes += int(line.split()[1])
        except OSError:  # a thread that ended while we read (its switches are lost with it)
            continue
    return rss_mb, wakes


def read_host_busy_and_steal_s():
    """The host's CPU seconds busy (all but idle and iowait) and stolen by the hypervisor, summed over cores."""
    with open('/proc/stat') as stat:
        fields = [int(f) for f in stat.readline().split()[1:]]
    ticks = float(clock_ticks_per_s())
    idle = fields[3] + fields[4]
    steal = fields[7] if len(fields) > 7 else 0
    return (sum(fields[:8]) - idle - steal) / ticks, steal / ticks


def read_cpu_s(pid):
    with open('/proc/%d/stat' % pid) as stat:
        return parse_proc_stat_cpu_s(stat.read(), clock_ticks_per_s())


def route_lasting(base_route_path, minimum_s, directory):
    """A copy of a route with `repeat` raised until it lasts at least minimum_s; returns (path, duration_s)."""
    from wheelchair_localization.sim.chair_motion import ChairMotion, TruePose
    from wheelchair_localization.sim.routes import load_route
    with open(base_route_path) as handle:
        document = yaml.safe_load(handle)
    lap = dict(document, repeat=1)
    lap_path = os.path.join(directory, 'lap.yaml')
    with open(lap_path, 'w') as handle:
        yaml.safe_dump(lap, handle)
    motion = ChairMotion(load_route(lap_path), start=TruePose(0.0, 0.0, 0.0))
    lap_s = 0.0
    while not motion.finished:
        motion.step(0.05)
        lap_s += 0.05
    repeat = int(math.ceil(minimum_s / lap_s))
    document = dict(document, repeat=repeat, name='soak_%s' % document.get('name', 'route'))
    path = os.path.join(directory, 'soak_route.yaml')
    with open(path, 'w') as handle:
        yaml.safe_dump(document, handle)
    return path, repeat * lap_s


class Launch(object):
    """outdoor.launch sim:=true on a private master, its screen output in a log we follow."""

    def __init__(self, route, rate, log_path, seed=1, extra_arguments=()):
        self.port = free_port()
        self.master_uri = 'http://127.0.0.1:%d' % self.port
        self.env = dict(os.environ, ROS_MASTER_URI=self.master_uri, ROS_HOSTNAME='127.0.0.1')
        self.env.pop('ROS_IP', None)
        self.log_path = log_path
        self.log = open(log_path, 'w')
        command = ['roslaunch', '-p', str(self.port), '--screen', 'wheelchair_localization', 'outdoor.launch',
                   'sim:=true', 'route:=%s' % route, 'seed:=%d' % seed, 'rate:=%g' % rate,
                   'sim_port_dir:=/tmp/wheelchair_soak_%d' % self.port] + list(extra_arguments)
        self.process = subprocess.Popen(command, env=self.env, stdout=self.log, stderr=subprocess.STDOUT,
                                        start_new_session=True)
        self._read_to = 0

    def new_log_lines(self):
        with open(self.log_path, errors='replace') as handle:
            handle.seek(self._read_to)
            text = handle.read()
            cut = text.rfind('\n') + 1
            self._read_to += len(text[:cut].encode('utf-8', errors='replace'))
            return text[:cut].splitlines()

    def pids(self):
        import rosgraph
        master = rosgraph.Master('/soak', master_uri=self.master_uri)
        found = {}
        for name in NODES + SEPARATE_FILTER_NODES:
            try:
                uri = master.lookupNode(name)
                code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/soak')
                if code == 1:
                    found[name] = pid
            except Exception:  # not (yet) registered
                continue
        return found

    def running(self):
        return self.process.poll() is None

    def stop(self):
        if self.running():
            os.killpg(self.process.pid, signal.SIGINT)
            try:
                self.process.wait(timeout=30)
            except subprocess.TimeoutExpired:
                os.killpg(self.process.pid, signal.SIGKILL)
        self.log.close()


def achieved_rate(route, rate, directory, timeout_s=600.0):
    """Simulated seconds per wall second the whole stack held over `route` at `rate`."""
    launch = Launch(route, rate, os.path.join(directory, 'probe_%g.log' % rate))
    try:
        deadline = time.monotonic() + timeout_s
        while launch.running() and time.monotonic() < deadline:
            for line in launch.new_log_lines():
                done = DONE.search(line)
                if done:
                    return float(done.group(1)) / float(done.group(2))
            time.sleep(0.5)
        raise RuntimeError('the probe at %gx did not finish (log: %s)' % (rate, launch.log_path))
    finally:
        launch.stop()


def fastest_held_rate(candidates, directory, probe_route):
    for rate in sorted(candidates, reverse=True):
        held = achieved_rate(probe_route, rate, directory)
        print('   probe at %gx: the stack held %.2fx' % (rate, held), flush=True)
        if held >= HELD_FRACTION * rate:
            return rate
    return min(candidates)


def trend_percent(values):
    """The least-squares line's rise from the first to the last value, in percent of the mean."""
    values = np.asarray(values, dtype=float)
    if len(values) < 3 or not np.mean(values) > 0:
        return float('nan')
    index = np.arange(len(values))
    slope = np.polyfit(index, values, 1)[0]
    return 100.0 * slope * (len(values) - 1) / np.mean(values)


def per_minute(samples, field=1):
    """[(sim_s, cpu_s, rss_mb[, wakes])] -> the increase of a cumulative field (CPU seconds by default)
    in each whole simulated minute (linear between samples)."""
    if len(samples) < 2:
        return []
    times = np.array([s[0] for s in samples])
    cpu = np.array([s[field] for s in samples], dtype=float)
    edges = np.arange(60.0 * math.ceil(times[0] / 60.0), times[-1] + 1e-9, 60.0)
    at_edges = np.interp(edges, times, cpu)
    return list(np.diff(at_edges))


def relative_to(minutes, reference_minutes):
    """Per-minute CPU divided by the reference's in the same minutes (as many as both have)."""
    count = min(len(minutes), len(reference_minutes))
    reference = np.asarray(reference_minutes[:count], dtype=float)
    if count == 0 or not np.all(reference > 0):
        return []
    return list(np.asarray(minutes[:count], dtype=float) / reference)


def summarize(samples_by_node, hours, reference=SPEED_REFERENCE):
    rows = OrderedDict()
    reference_minutes = per_minute(samples_by_node.get(reference, []))
    for name, samples in samples_by_node.items():
        if len(samples) < 2:
            continue
        minutes = per_minute(samples)
        first = [s for s in samples if s[0] >= 60.0][:1] or samples[:1]
        start_rss, end_rss = first[0][2], samples[-1][2]
        span_h = (samples[-1][0] - first[0][0]) / 3600.0
        # The second half alone tells a cache that filled early (bounded) from a leak (still growing).
        middle_s = 0.5 * (first[0][0] + samples[-1][0])
        middle = [s for s in samples if s[0] >= middle_s][:1] or samples[-1:]
        half_h = (samples[-1][0] - middle[0][0]) / 3600.0
        rows[name] = OrderedDict([
            ('rss_start_mb', start_rss), ('rss_end_mb', end_rss),
            ('growth_mb_per_h', (end_rss - start_rss) / span_h if span_h > 0 else float('nan')),
            ('growth_second_half_mb_per_h', (end_rss - middle[0][2]) / half_h if half_h > 0 else float('nan')),
            ('cpu_ms_per_min_first', 1000.0 * float(np.mean(minutes[:10])) if minutes else float('nan')),
            ('cpu_ms_per_min_last', 1000.0 * float(np.mean(minutes[-10:])) if minutes else float('nan')),
            ('cpu_trend_percent', trend_percent(minutes)),
            ('cpu_trend_relative_percent', trend_percent(relative_to(minutes, reference_minutes))
             if name != reference else float('nan')),
            ('minutes', len(minutes)),
        ])
        if all(len(s) > 3 for s in samples):
            wakes = per_minute(samples, field=3)
            rows[name].update([
                ('wakes_per_min_first', float(np.mean(wakes[:10])) if wakes else float('nan')),
                ('wakes_per_min_last', float(np.mean(wakes[-10:])) if wakes else float('nan')),
                ('wakes_trend_percent', trend_percent(wakes)),
            ])
    return rows


def format_table(rows):
    heading = '%-24s %10s %10s %10s %10s %13s %13s %9s %11s %12s %12s %9s'
    lines = [heading % ('node', 'RSS start', 'RSS end', 'growth', 'growth', 'CPU/sim min', 'CPU/sim min', 'CPU',
                        'CPU trend', 'wakes/sim', 'wakes/sim', 'wakes'),
             heading % ('', 'MB', 'MB', 'MB/h', '2nd half', 'first 10, ms', 'last 10, ms', 'trend',
                        'vs speed', 'min first 10', 'min last 10', 'trend')]
    for name, row in rows.items():
        relative = row['cpu_trend_relative_percent']
        lines.append('%-24s %10.1f %10.1f %+10.2f %+10.2f %13.0f %13.0f %+8.1f%% %11s %12.0f %12.0f %+8.1f%%' % (
            name, row['rss_start_mb'], row['rss_end_mb'], row['growth_mb_per_h'],
            row['growth_second_half_mb_per_h'], row['cpu_ms_per_min_first'], row['cpu_ms_per_min_last'],
            row['cpu_trend_percent'], '(reference)' if math.isnan(relative) else '%+.1f%%' % relative,
            row.get('wakes_per_min_first', float('nan')), row.get('wakes_per_min_last', float('nan')),
            row.get('wakes_trend_percent', float('nan'))))
    return '\n'.join(lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='soak', description=__doc__.split('\n\n')[0])
    parser.add_argument('--hours', type=float, default=2.0, help='simulated hours (default 2)')
    parser.add_argument('--rate', default='auto', help='simulated seconds per wall second, or auto (the fastest '
                                                       'of --candidates the machine holds)')
    parser.add_argument('--candidates', default='12,8,6,4', help='rates tried by --rate auto')
    parser.add_argument('--route', default='outdoor_long', help='the route repeated (config/routes/)')
    parser.add_argument('--output', default='/tmp/wheelchair_soak')
    arguments = parser.parse_args(argv)
    if not arguments.hours > 0:
        parser.error('--hours must be > 0')
    os.makedirs(arguments.output, exist_ok=True)
    directory = tempfile.mkdtemp(prefix='soak_', dir=arguments.output)
    from wheelchair_localization.sim.simulator_node import route_path
    route, duration_s = route_lasting(route_path(arguments.route), 3600.0 * arguments.hours, directory)
    started = time.monotonic()
    if arguments.rate == 'auto':
        candidates = [float(c) for c in arguments.candidates.split(',')]
        print('== soak: finding the fastest rate the machine holds (outdoor quad at %s x)' % arguments.candidates,
              flush=True)
        rate = fastest_held_rate(candidates, directory, 'outdoor_quad')
    else:
        rate = float(arguments.rate)
    print('== soak: %s repeated for %.0f simulated s (%.2f h) at %gx, about %.0f min; logs in %s' % (
        arguments.route, duration_s, duration_s / 3600.0, rate, duration_s / rate / 60.0, directory), flush=True)
    launch = Launch(route, rate, os.path.join(directory, 'soak.log'))
    samples = OrderedDict((name, []) for name in NODES)
    host_samples = []
    pids = {}
    gone = set()
    done = None
    try:
        deadline = time.monotonic() + 3.0 * duration_s / rate + 600.0
        while launch.running() and time.monotonic() < deadline and done is None:
            for line in launch.new_log_lines():
                progress, finished = PROGRESS.search(line), DONE.search(line)
                if finished:
                    done = (float(finished.group(1)), float(finished.group(2)))
                if not progress:
                    continue
                sim_s = float(progress.group(1))
                if not pids:
                    pids = launch.pids()
                host_samples.append((sim_s,) + read_host_busy_and_steal_s())
                for name, pid in pids.items():
                    if name in gone:
                        continue
                    try:
                        samples[name].append((sim_s, read_cpu_s(pid)) + read_rss_mb_and_wakes(pid))
                    except OSError:  # died (a respawned node comes back under another pid)
                        gone.add(name)
                        print('   %s (pid %d) is gone at %.0f s simulated' % (name, pid, sim_s), flush=True)
                if sim_s % 600 == 0:
                    print('   %5.0f s simulated (%.1f min wall)' % (sim_s, (time.monotonic() - started) / 60.0),
                          flush=True)
            time.sleep(1.0)
    finally:
        launch.stop()
    if done is None:
        print('soak: the run did not finish (log: %s)' % launch.log_path, file=sys.stderr)
        return 2
    missing = sorted(set(NODES) - set(pids))
    restarted = sorted(gone | set(missing))
    rows = summarize(samples, duration_s / 3600.0)
    print('\n%s repeated for %.0f simulated s at %gx (held %.2fx), %s, %s' % (
        arguments.route, done[0], rate, done[0] / done[1], time.strftime('%Y-%m-%d'), os.uname().nodename))
    print(format_table(rows))
    with open(os.path.join(directory, 'soak_cpu_per_minute.csv'), 'w') as out:
        out.write('node,minute,cpu_ms\n')
        for name, node_samples in samples.items():
            for minute, cpu_s in enumerate(per_minute(node_samples)):
                out.write('%s,%d,%.1f\n' % (name, minute, 1000.0 * cpu_s))
    with open(os.path.join(directory, 'soak_wakes_per_minute.csv'), 'w') as out:
        out.write('node,minute,wakes\n')
        for name, node_samples in samples.items():
            for minute, wakes in enumerate(per_minute(node_samples, field=3)):
                out.write('%s,%d,%.0f\n' % (name, minute, wakes))
    with open(os.path.join(directory, 'soak_host_per_minute.csv'), 'w') as out:
        out.write('minute,busy_cpu_s,stolen_cpu_s\n')
        for minute, (busy_s, stolen_s) in enumerate(zip(per_minute(host_samples, field=1),
                                                        per_minute(host_samples, field=2))):
            out.write('%d,%.2f,%.2f\n' % (minute, busy_s, stolen_s))
    with open(os.path.join(directory, 'soak_rss.csv'), 'w') as out:
        out.write('node,simulated_s,rss_mb\n')
        for name, node_samples in samples.items():
            for sim_s, _, rss_mb, _ in node_samples:
                out.write('%s,%.0f,%.2f\n' % (name, sim_s, rss_mb))
    leaks = [n for n, r in rows.items() if not r['growth_mb_per_h'] < RSS_GROWTH_LIMIT_MB_PER_H]
    trends = [n for n, r in rows.items()
              if n != SPEED_REFERENCE and not r['cpu_trend_relative_percent'] < CPU_TREND_LIMIT_PERCENT]
    print('\nRSS growth under %.0f MB per node per hour: %s' % (
        RSS_GROWTH_LIMIT_MB_PER_H, 'met' if not leaks else 'NOT met by ' + ', '.join(leaks)))
    speed = rows.get(SPEED_REFERENCE, {}).get('cpu_trend_percent', float('nan'))
    print('no upward CPU trend (under +%.0f%% over the run, relative to the machine\'s speed; the simulator, '
          'constant work per simulated minute, moved %+.1f%%): %s' % (
              CPU_TREND_LIMIT_PERCENT, speed, 'met' if not trends else 'NOT met by ' + ', '.join(trends)))
    print('nodes that died or restarted: %s' % (', '.join(restarted) or 'none'))
    print('per-minute CPU, wakes, host load and RSS over time in %s (soak_cpu_per_minute.csv, '
          'soak_wakes_per_minute.csv, soak_host_per_minute.csv, soak_rss.csv)' % directory)
    return 0 if not leaks and not trends and not restarted else 1


if __name__ == '__main__':
    sys.exit(main())
