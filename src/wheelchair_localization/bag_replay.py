"""Replays a bag through ekf_node on a private roscore and measures it.

Used by `make demo` (final pose, CPU time) and by bench/replay (CPU per input
message). The node runs as a separate process, exactly as on the robot; its CPU
time is read from /proc, so the figure is the node's own cost, not the player's.
"""
import collections
import json
import os
import re
import shlex
import socket
import subprocess
import sys
import tempfile
import time

import yaml

# summary: ekf_offline's counts per filter (its --summary JSON), None for a live replay.
ReplayResult = collections.namedtuple('ReplayResult', [
    'bag', 'input_messages', 'output_messages', 'cpu_s', 'wall_s', 'final_odometry', 'summary'],
    defaults=(None,))

SENSOR_PARAMETER = re.compile(r'^(odom|imu|pose|twist)[0-9]+$')


def clock_ticks_per_s():
    return os.sysconf(os.sysconf_names['SC_CLK_TCK'])


def parse_proc_stat_cpu_s(stat_line, ticks_per_s):
    """User + system CPU seconds from the text of /proc/<pid>/stat."""
    # The command name (field 2) may hold spaces and parentheses: split after its last ')'.
    fields = stat_line[stat_line.rindex(')') + 2:].split()
    user_ticks, system_ticks = int(fields[11]), int(fields[12])
    return (user_ticks + system_ticks) / float(ticks_per_s)


def process_cpu_s(pid):
    with open('/proc/%d/stat' % pid) as stat:
        return parse_proc_stat_cpu_s(stat.read(), clock_ticks_per_s())


def input_topics(config):
    """Absolute names of the topics an ekf_node configuration subscribes to."""
    topics = []
    for key, value in sorted(config.items()):
        if SENSOR_PARAMETER.match(key):
            topics.append(value if value.startswith('/') else '/' + value)
    return topics


ROSBAG_DEFAULT_CLOCK_HZ = 100.0


def clock_hz(rate, filter_frequency_hz):
    """rosbag publishes /clock at a wall-clock rate (ROSBAG_DEFAULT_CLOCK_HZ unless told): scale it with the
    playback rate so that simulated time advances in half filter periods. Steps of a
    whole period would skip a cycle whenever a tick comes a little early; shorter steps
    cost CPU, since every /clock message wakes every node."""
    return max(ROSBAG_DEFAULT_CLOCK_HZ, 2.0 * rate * filter_frequency_hz)


def free_port():
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as probe:
        probe.bind(('127.0.0.1', 0))
        return probe.getsockname()[1]


def count_bag_messages(bag_path, topics):
    import rosbag
    with rosbag.Bag(bag_path) as bag:
        return bag.get_message_count(topic_filters=topics)


class PrivateRosMaster(object):
    """A roscore of our own on a free port, so a replay never disturbs a running system."""

    def __init__(self):
        self.port = free_port()
        self.uri = 'http://127.0.0.1:%d' % self.port
        self.env = dict(os.environ, ROS_MASTER_URI=self.uri, ROS_HOSTNAME='127.0.0.1')
        self.env.pop('ROS_IP', None)
        self.log_dir = tempfile.mkdtemp(prefix='wheelchair_replay_')
        self.env['ROS_LOG_DIR'] = self.log_dir
        self.process = subprocess.Popen(['roscore', '-p', str(self.port)], env=self.env,
                                        stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        deadline = time.time() + 30.0
        while time.time() < deadline:
            if subprocess.call(['rosparam', 'list'], env=self.env, stdout=subprocess.DEVNULL,
                               stderr=subprocess.DEVNULL) == 0:
                return
            time.sleep(0.2)
        self.close()
        raise RuntimeError('roscore did not come up on port %d' % self.port)

    def close(self):
        if self.process.poll() is None:
            self.process.terminate()
            try:
                self.process.wait(10)
            except subprocess.TimeoutExpired:
                self.process.kill()


def wait_for_subscriptions(node_name, topics, master_uri=None, timeout_s=30.0):
    """True once `node_name` subscribes to every topic (master_uri: None = ROS_MASTER_URI)."""
    import rosgraph
    master = rosgraph.Master('/replay_probe', master_uri=master_uri)
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        _, subscribers, _ = master.getSystemState()
        subscribed = {topic for topic, nodes in subscribers if node_name in nodes}
        if all(topic in subscribed for topic in topics):
            return True
        time.sleep(0.1)
    return False


def connected_subscribers(node_uri, topic, caller_id='/replay_probe'):
    """The subscribers a publishing node reports connected on `topic` (its slave API's getBusInfo:
    rospy and roscpp both list [id, destination, direction, transport, topic, connected, ...])."""
    import xmlrpc.client
    code, _, connections = xmlrpc.client.ServerProxy(node_uri).getBusInfo(caller_id)
    if code != 1:
        return set()
    return {c[1] for c in connections if len(c) > 5 and c[2] == 'o' and c[4] == topic and c[5]}


def topics_connected(master, topics, require_publisher=False):
    """Whether every topic has a subscriber and each of its publishers is connected to every subscriber
    registered for it (registration comes first; what is published before the connection is lost).
    With require_publisher, a topic nobody publishes yet is not ready either."""
    publishers, subscribers, _ = master.getSystemState()
    publishers, subscribers = dict(publishers), dict(subscribers)
    for topic in topics:
        readers = set(subscribers.get(topic, []))
        writers = publishers.get(topic, [])
        if not readers or (require_publisher and not writers):
            return False
        for node in writers:
            if not readers <= connected_subscribers(master.lookupNode(node), topic, master.caller_id):
                return False
    return True


def wait_for_connections(topics, master_uri=None, timeout_s=30.0, require_publisher=True):
    """True once topics_connected(...) holds (master busy or a node going: asked again)."""
    import rosgraph
    master = rosgraph.Master('/replay_probe', master_uri=master_uri)
    deadline = time.time() + timeout_s
    while time.time() < deadline:
        try:
            if topics_connected(master, topics, require_publisher):
                return True
        except Exception:  # master busy, a node restarting or going
            pass
        time.sleep(0.05)
    return False


EKF_NODE_COMMAND = ('rosrun', 'wheelchair_localization', 'ekf_node')


def replay_bag(bag_path, config_path, rate=2.0, progress=None, clock_rate_hz=None, node_command=EKF_NODE_COMMAND):
    """Plays `bag_path` (with its clock, at `clock_rate_hz` wall ticks per second, by default
    clock_hz()'s) into ekf_node configured by `config_path`. `node_command` runs another node in
    ekf_node's place (bench/replay's baselines); it is named ekf_node and gets the same parameters."""
    with open(config_path) as config_file:
        config = yaml.safe_load(config_file)
    topics = input_topics(config)
    master = PrivateRosMaster()
    node = None
    try:
        os.environ.update(ROS_MASTER_URI=master.uri, ROS_HOSTNAME='127.0.0.1')
        subprocess.check_call(['rosparam', 'set', '/use_sim_time', 'true'], env=master.env)
        subprocess.check_call(['rosparam', 'load', config_path, '/ekf_node'], env=master.env)
        node = subprocess.Popen(list(node_command) + ['__name:=ekf_node'],
                                env=master.env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                universal_newlines=True)
        import rospy
        from nav_msgs.msg import Odometry
        if rospy.core.is_initialized():
            # rospy cannot move to another master: the observer would never see an output, and
            # the node, having no subscriber, would not even send them (its CPU would look low).
            raise RuntimeError('replay_bag runs once per process (rospy is tied to the first private master); '
                               'run further replays in new processes (python3 -m wheelchair_localization.bag_replay)')
        rospy.init_node('replay_observer', anonymous=True, disable_signals=True)
        outputs = {'count': 0, 'last': None}

        def on_output(message):
            outputs['count'] += 1
            outputs['last'] = message
        rospy.Subscriber('/odometry/filtered', Odometry, on_output, queue_size=1000)
        if not wait_for_subscriptions('/ekf_node', topics, master.uri):
            raise RuntimeError('ekf_node did not subscribe to %s' % ', '.join(topics))
        cpu_before = process_cpu_s(node.pid)
        wall_before = time.time()
        ticks_hz = clock_rate_hz or clock_hz(rate, float(config.get('frequency', 30.0)))
        player = subprocess.Popen(['rosbag', 'play', '--clock', '--hz', str(ticks_hz), '-q', '-r', str(rate), bag_path],
                                  env=master.env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                                  universal_newlines=True)
        while player.poll() is None:
            if progress:
                progress(outputs['count'])
            time.sleep(0.5)
        if player.returncode != 0:
            raise RuntimeError('rosbag play failed: %s' % player.stderr.read())
        time.sleep(0.5)  # let the last outputs arrive
        cpu_s = process_cpu_s(node.pid) - cpu_before
        wall_s = time.time() - wall_before
        if node.poll() is not None:
            raise RuntimeError('ekf_node exited: %s' % node.stderr.read())
        return ReplayResult(bag_path, count_bag_messages(bag_path, topics), outputs['count'], cpu_s, wall_s,
                            outputs['last'])
    finally:
        if node is not None and node.poll() is None:
            node.terminate()
            node.wait(10)
        master.close()


_ekf_offline_command = []


def ekf_offline_command():
    """ekf_offline's executable, found as rosrun finds it but once per process: rosrun is a shell script
    that runs a Python catkin_find on every call, 0.2-0.35 CPU s, a third of a 150 m run's filtering."""
    if not _ekf_offline_command:
        from catkin.find_in_workspaces import find_in_workspaces
        found = [path for path in find_in_workspaces(['libexec'], 'wheelchair_localization', 'ekf_offline')
                 if os.access(path, os.X_OK)]
        if not found:
            raise RuntimeError('ekf_offline not found in the catkin workspaces (%s): build the package' %
                               os.environ.get('CMAKE_PREFIX_PATH', 'CMAKE_PREFIX_PATH unset'))
        _ekf_offline_command.append(found[0])
    return tuple(_ekf_offline_command)


def replay_bag_offline(bag_path, config_paths, output_path=None, parameters=(), clock_hz=None,
                       command=None, pipeline_path=None, topics=None, environment=None):
    """`bag_path` through ekf_offline (ekf_node's engine, no master: as fast as the CPU goes) with the
    parameters of `config_paths` (later ones win) and `parameters` ('name=value' overrides), or with the
    nodes of `pipeline_path` (then config_paths is None). The filtered outputs go to `output_path` (a
    temporary bag when None, removed afterwards). cpu_s is the runner's; output_messages and
    final_odometry are of `topics`' first (default /odometry/filtered). environment: the runner's (None:
    this process's)."""
    import resource
    if isinstance(config_paths, str):
        config_paths = [config_paths]
    inputs = []
    for path in config_paths or ():
        with open(path) as config_file:
            inputs.extend(t for t in input_topics(yaml.safe_load(config_file) or {}) if t not in inputs)
    keep = output_path is not None
    if not keep:
        handle, output_path = tempfile.mkstemp(suffix='.bag', prefix='ekf_offline_')
        os.close(handle)
    arguments = list(command or ekf_offline_command())
    if pipeline_path is not None:
        arguments += ['--pipeline', pipeline_path]
    for path in config_paths or ():
        arguments += ['--config', path]
    for assignment in parameters:
        arguments += ['--param', assignment]
    if clock_hz is not None:
        arguments += ['--clock-hz', str(clock_hz)]
    summary_path = output_path + '.summary.json'
    arguments += ['--summary', summary_path, '--output', output_path, bag_path]
    output_topic = (topics or ['/odometry/filtered'])[0]
    try:
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        wall_before = time.time()
        finished = subprocess.run(arguments, stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                                  universal_newlines=True, env=environment)
        wall_s = time.time() - wall_before
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        if finished.returncode != 0:
            raise RuntimeError('ekf_offline failed: %s' % (finished.stderr.strip() or finished.stdout.strip()))
        import rosbag
        count, last = 0, None
        with rosbag.Bag(output_path) as bag:
            for _, message, _ in bag.read_messages([output_topic]):
                count, last = count + 1, message
        cpu_s = (after.ru_utime + after.ru_stime) - (before.ru_utime + before.ru_stime)
        input_messages = count_bag_messages(bag_path, inputs) if inputs else count_bag_messages(bag_path, None)
        with open(summary_path) as summary_file:
            summary = json.load(summary_file)
        return ReplayResult(bag_path, input_messages, count, cpu_s, wall_s, last, summary)
    finally:
        for path in ([] if keep else [output_path]) + [summary_path]:
            if os.path.exists(path):
                os.unlink(path)


def format_result(result):
    per_kmsg = 1000.0 * result.cpu_s / max(1, result.input_messages)
    rate = result.input_messages / result.cpu_s if result.cpu_s > 0 else float('inf')
    lines = ['bag: %s' % result.bag,
             'input messages: %d, filtered outputs: %d, wall time: %.1f s' % (
                 result.input_messages, result.output_messages, result.wall_s),
             'ekf_node CPU: %.3f s = %.4f CPU s per 1000 input messages (%.3f ms each) = %.0f messages per CPU s' % (
                 result.cpu_s, per_kmsg, per_kmsg, rate)]
    if result.final_odometry is not None:
        p = result.final_odometry.pose.pose.position
        lines.append('final filtered position: (%.4f, %.4f, %.4f) m in %s' % (
            p.x, p.y, p.z, result.final_odometry.header.frame_id))
    return '\n'.join(lines)


def main(argv=None):
    import argparse
    parser = argparse.ArgumentParser(description='Replay a bag through ekf_node and measure its CPU time.')
    parser.add_argument('bag')
    parser.add_argument('config', help='ekf_node parameters (robot_localization YAML)')
    parser.add_argument('--rate', type=float, default=2.0, help='playback rate (default 2x)')
    parser.add_argument('--clock-hz', type=float, default=None,
                        help='/clock ticks per wall second (default: enough for two per filter period)')
    parser.add_argument('--node', default=' '.join(EKF_NODE_COMMAND),
                        help='command that runs the node in ekf_node\'s place (default: %(default)s)')
    parser.add_argument('--json', action='store_true', help='print the figures as one JSON object')
    parser.add_argument('--offline', action='store_true',
                        help='run ekf_node\'s filter in this process tree without a master, as fast as the CPU '
                             'goes (ekf_offline; same outputs as the node for the same message order)')
    parser.add_argument('--output', help='with --offline: keep the filtered outputs in this bag')
    parser.add_argument('--param', action='append', default=[], metavar='NAME=VALUE',
                        help='with --offline: override one parameter of the configuration')
    args = parser.parse_args(argv)
    if args.offline:
        result = replay_bag_offline(args.bag, args.config, args.output, args.param, args.clock_hz)
        print(json.dumps({'input_messages': result.input_messages, 'output_messages': result.output_messages,
                          'cpu_s': result.cpu_s, 'wall_s': result.wall_s}) if args.json else format_result(result))
        return result
    if args.output or args.param:
        parser.error('--output and --param go with --offline')
    show_progress = sys.stdout.isatty() and not args.json

    def progress(count):
        sys.stdout.write('\r  %d filtered outputs so far' % count)
        sys.stdout.flush()
    result = replay_bag(args.bag, args.config, args.rate, progress if show_progress else None,
                        clock_rate_hz=args.clock_hz, node_command=shlex.split(args.node))
    if show_progress:
        sys.stdout.write('\n')
    if args.json:
        print(json.dumps({'input_messages': result.input_messages, 'output_messages': result.output_messages,
                          'cpu_s': result.cpu_s, 'wall_s': result.wall_s}))
    else:
        print(format_result(result))
    return result


if __name__ == '__main__':
    main()
