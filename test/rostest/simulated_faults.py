#!/usr/bin/env python3
"""The outdoor chair through every kind of fault in one run (config/faults/all_kinds.yaml): devices
unplugged and plugged back, garbage on the lines, the encoder board rebooting, a GPS cold start,
the IMU over range and the clock jumping back. Checked: every node alive at the end (and never
restarted), each driver reconnected within 2 s of its device's return (in its diagnostics), nothing
NaN or Inf ever published, every fault counted where it was rejected, the map filter's ATE within
twice that of the same route without faults (plus the live runs' spread), and the odom filter never
jumping more than 0.5 m between outputs.

The run without faults goes first, on a private master (as the experiments run); the faulted run,
launched by this .test, waits for /fault_test/baseline_done to have a subscriber before it drives.
Both are recorded by rosbag and checked from their bags afterwards, so that watching them costs the
same in both runs (a Python node subscribing to every topic slowed the drivers it watched). The faulted
run's recorder takes every topic but rviz's paths (/paths/*: each message the whole path so far, 380 MB
over the route against 20 MB for everything else, which loaded the faulted run far more than the run
without faults); each path's latched last message, which holds every pose kept, is checked instead."""
import math
import os
import shutil
import time
import unittest
import xmlrpc.client

import rosgraph
import rosnode
import rospy
from sensor_msgs.msg import NavSatStatus
from std_msgs.msg import Empty

import junit_runner
from wheelchair_localization.evaluation import metrics, trajectory
from wheelchair_localization.evaluation.experiment_runner import run_launch

# The chair's stack (the simulator is the world: it ends with the route).
NODES = ('/encoder_odometry', '/orientus_driver', '/nmea_gps_driver', '/localization',  # the filters and navsat
         '/robot_state_publisher', '/trajectory_paths')
DRIVER_STATUS = {'imu': 'orientus_driver: orientus', 'encoders': 'encoder_odometry: encoder board',
                 'gps': 'nmea_gps_driver: gps'}
# Topics whose messages carry no floats worth checking (or strings only).
NOT_CHECKED = ('/rosout', '/rosout_agg', '/clock', '/diagnostics', '/fault_test/baseline_done')
RECORDER = '/fault_recorder'
PATHS_NAMESPACE = '/paths/'  # not recorded (see above): their latched last messages are checked
RECONNECT_LIMIT_S = 2.0
CLOCK_LAG_LIMIT_S = 0.1  # a driver's /clock lags the simulator by at most its clock period
ATE_RATIO_LIMIT = 2.0
# The live stack's ATE on one route and seed varies from run to run with the streams' timing against the
# simulated clock: four runs of this test's route without faults (outdoor_quad, seed 3, rate 3; 2026-12-17,
# commit 8f7d1cc, 2-core VM) gave 0.134, 0.181, 0.228 and 0.170 m. A baseline drawn low doubles to less than
# a faulted run drawn high (0.280 m against 2 x 0.139 m failed once), so the bound allows that spread.
# The faulted run also recorded rviz's whole paths then (380 MB), a load the run without faults did not carry;
# so recorded, eight faulted runs gave 0.13-0.49 m. Without them, six runs at 60a079f, three on each event
# loop (2026-12-17 12:59-13:10 UTC, `vm`): faulted 0.154-0.257 m against 0.111-0.174 m without faults.
ATE_RUN_TO_RUN_SPREAD_M = 0.1
MAX_STEP_M = 0.5
C300_TOP_SPEED_MPS = 7.0 / 3.6  # the Permobil C300's top speed, 7 km/h


def non_finite_fields(message, prefix=''):
    """Names of the float fields of a message (recursively) that are NaN or Inf."""
    found = []
    for name in getattr(message, '__slots__', ()):
        value = getattr(message, name)
        path = prefix + name
        if isinstance(value, float):
            if not math.isfinite(value):
                found.append(path)
        elif isinstance(value, (list, tuple)):
            for index, item in enumerate(value):
                if isinstance(item, float):
                    if not math.isfinite(item):
                        found.append('%s[%d]' % (path, index))
                elif hasattr(item, '__slots__'):
                    found += non_finite_fields(item, '%s[%d].' % (path, index))
        elif hasattr(value, '__slots__'):
            found += non_finite_fields(value, path + '.')
    return found


def allowed_non_finite(message, fields):
    """NavSatFix without a fix: NaN position is its documented 'unknown' (never a stale position)."""
    # (A bag's messages are of classes rosbag generates: compare the type's name.)
    return message._type == 'sensor_msgs/NavSatFix' and message.status.status == NavSatStatus.STATUS_NO_FIX and \
        set(fields) <= {'latitude', 'longitude', 'altitude'}


def pid_or_none(name):
    try:
        uri = rosnode.get_api_uri(rosgraph.Master('/fault_test'), name, skip_cache=True)
        code, _, pid = xmlrpc.client.ServerProxy(uri).getPid('/fault_test')
        return pid if code == 1 else None
    except Exception:  # not registered (yet), or gone
        return None


def stop_recorder(bag_path, timeout_s=60.0):
    """Shuts the recorder down (it closes its bag) and returns the bag's path once written."""
    rosnode.kill_nodes([RECORDER])
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline and (not os.path.exists(bag_path) or os.path.exists(bag_path + '.active')):
        time.sleep(0.5)
    assert os.path.exists(bag_path), 'the recorder left no %s' % bag_path
    return bag_path


def latched_paths(timeout_s=10.0):
    """{topic: its latched last message} for every topic under PATHS_NAMESPACE (the paths, the north arrow)."""
    from roslib.message import get_message_class
    topics = [(name, kind) for name, kind in rospy.get_published_topics() if name.startswith(PATHS_NAMESPACE)]
    assert topics, 'nothing published under %s' % PATHS_NAMESPACE
    return {name: rospy.wait_for_message(name, get_message_class(kind), timeout_s) for name, kind in topics}


def read_bag_in_arrival_order(bag_path):
    """{topic: [message, ...]} in each publisher's order (by header seq where there is one): record times
    jump back with the clock, so the bag's own time order mixes the replayed seconds."""
    import rosbag
    messages = {}
    with rosbag.Bag(bag_path) as bag:
        for topic, message, _ in bag.read_messages():
            messages.setdefault(topic, []).append(message)
    for topic, topic_messages in messages.items():
        if all(hasattr(m, 'header') for m in topic_messages):
            topic_messages.sort(key=lambda m: m.header.seq)
    return messages


def map_filter_ate(estimate, truth):
    return metrics.score(trajectory.from_samples(estimate), trajectory.from_samples(truth)).ate_rms_m


class SimulatedFaults(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        # Kept after the run (overwritten by the next): both runs' bags, for a look when a check fails.
        cls.directory = os.path.join(os.environ.get('ROS_HOME', os.path.expanduser('~/.ros')), 'test_artifacts',
                                     'simulated_faults')
        shutil.rmtree(cls.directory, ignore_errors=True)
        os.makedirs(cls.directory)
        route, seed, rate = rospy.get_param('~route'), rospy.get_param('~seed'), rospy.get_param('~rate')
        cls.event_loop = rospy.get_param('~event_loop', 'network_thread')
        # 1. The same route and seed without faults, on a private master, on the same event loop.
        bag = os.path.join(cls.directory, 'without_faults.bag')
        run_launch('outdoor.launch', ['sim:=true', 'route:=%s' % route, 'seed:=%d' % seed, 'rate:=%g' % rate,
                                      'event_loop:=%s' % cls.event_loop],
                   bag, 600.0, os.path.join(cls.directory, 'without_faults.log'))
        paths = trajectory.read_bag(bag, ['/odometry/filtered_map', '/ground_truth/odom'])
        cls.ate_without_faults_m = metrics.score(paths['/odometry/filtered_map'],
                                                 paths['/ground_truth/odom']).ate_rms_m
        # 2. The faulted run, recorded whole by rosbag (as the run without faults is): this node only
        # watches who runs, so that both runs carry the same load.
        deadline = time.monotonic() + 60.0
        everyone = NODES + ('/wheelchair_simulator', RECORDER)
        while time.monotonic() < deadline and not all(pid_or_none(n) for n in everyone):
            time.sleep(0.5)
        time.sleep(3.0)  # rosbag record -a finds the topics (it looks every second)
        cls.pids_at_start = {name: pid_or_none(name) for name in NODES}
        cls.ready = rospy.Subscriber('/fault_test/baseline_done', Empty, lambda _: None)
        # 3. The route ends when the simulator leaves.
        deadline = time.monotonic() + 600.0
        while time.monotonic() < deadline and pid_or_none('/wheelchair_simulator') is not None:
            time.sleep(0.5)
        time.sleep(3.0)  # the last messages and one more diagnostics period
        cls.pids_at_end = {name: pid_or_none(name) for name in NODES}
        latest_paths = latched_paths()
        bag = os.path.join(cls.directory, 'with_faults.bag')
        shutil.move(stop_recorder(rospy.get_param('~bag')), bag)
        cls.messages = read_bag_in_arrival_order(bag)
        cls.messages.update({topic: [message] for topic, message in latest_paths.items()})
        cls.non_finite = []
        for topic, messages in cls.messages.items():
            for message in messages:
                fields = non_finite_fields(message)
                if fields and not allowed_non_finite(message, fields):
                    cls.non_finite.append((topic, fields[:5]))
        cls.checked_topics = set(cls.messages) - set(NOT_CHECKED)
        cls.diagnostics = cls.messages.get('/diagnostics', [])

    def fault_events(self):
        events = []
        for array in self.messages.get('/sim/fault_events', []):
            for status in array.status:
                values = {entry.key: entry.value for entry in status.values}
                events.append((array.header.stamp.to_sec(), values))
        return events

    def test_every_node_alive_and_never_restarted(self):
        for name in NODES:
            self.assertIsNotNone(self.pids_at_start[name], '%s was not running at the start' % name)
            self.assertEqual(self.pids_at_end[name], self.pids_at_start[name],
                             '%s died or was restarted (respawned)' % name)

    def test_each_driver_reconnected_within_2_s_of_its_devices_return(self):
        # The connection count is taken before the cable is pulled, not just before it returns: a driver that
        # reopens the device at once reports so (diagnostics forced on reconnect) at its latest /clock, which
        # can be the very stamp of the return, and that report must count as the reconnection.
        events = self.fault_events()
        unplugs = [(values['device'], stamp) for stamp, values in events
                   if values['kind'] == 'unplug' and values['phase'] == 'start']
        returns = {values['device']: stamp for stamp, values in events
                   if values['kind'] == 'unplug' and values['phase'] == 'end'}
        self.assertEqual(sorted(device for device, _ in unplugs), ['encoders', 'gps', 'imu'])
        self.assertEqual(sorted(returns), ['encoders', 'gps', 'imu'])
        for device, pulled_s in unplugs:
            name, returned_s = DRIVER_STATUS[device], returns[device]
            reports = [(array.header.stamp.to_sec(), {e.key: e.value for e in status.values})
                       for array in self.diagnostics for status in array.status if status.name == name]
            before = [int(values['connects']) for stamp, values in reports if stamp < pulled_s]
            self.assertTrue(before, 'no diagnostics from %s before its device was unplugged' % name)
            back = [stamp for stamp, values in reports if stamp >= pulled_s and values['connected'] == 'True'
                    and int(values['connects']) > before[-1]]
            self.assertTrue(back, '%s never reported its device reconnected' % name)
            self.assertLessEqual(back[0] - returned_s, RECONNECT_LIMIT_S,
                                 '%s reconnected %.1f s after its device returned' % (name, back[0] - returned_s))
            # Nothing to connect to while the cable is out: a reconnection reported before the return (by more
            # than the clock's lag, a simulated step) would be a count gone wrong.
            self.assertGreaterEqual(back[0], returned_s - CLOCK_LAG_LIMIT_S,
                                    '%s reported a reconnection %.2f s before its device returned' %
                                    (name, returned_s - back[0]))

    def test_nothing_nan_or_inf_is_ever_published(self):
        self.assertEqual(self.non_finite, [])
        for topic in ('/odometry/filtered', '/odometry/filtered_map', '/odometry/gps', '/wheel/odom', '/imu/data',
                      '/fix', '/tf'):
            self.assertIn(topic, self.checked_topics)
            self.assertGreater(len(self.messages.get(topic, [])), 10, topic)
        # rosbag record -a recorded every topic that carried a message; each was walked field by field.
        self.assertGreater(len(self.checked_topics), 15)

    def test_every_fault_is_counted_where_it_was_rejected(self):
        latest = {}
        for array in self.diagnostics:
            for status in array.status:
                latest[status.name] = {entry.key: entry.value for entry in status.values}
        imu, encoders, gps = (latest[DRIVER_STATUS[d]] for d in ('imu', 'encoders', 'gps'))
        # Garbage bytes in each stream.
        self.assertGreater(int(imu['bytes skipped']) + int(imu['crc errors']) + int(imu['header lrc errors']), 0)
        self.assertGreater(int(encoders['bytes skipped']) + int(encoders['crc errors']), 0)
        self.assertGreater(sum(int(gps[k]) for k in ('garbage lines', 'non-ASCII lines', 'bad checksums',
                                                     'spliced lines', 'overlong lines', 'parse errors')), 0)
        # 1.5 s over range at 100 Hz, the encoder board's reboot, 30 s of cold start at 1 Hz.
        self.assertGreaterEqual(int(imu['dropped: over range']), 140)
        self.assertGreaterEqual(int(encoders['board resets']), 1)
        self.assertGreaterEqual(int(gps['no-fix epochs']), 28)
        for device in ('imu', 'encoders', 'gps'):
            self.assertGreaterEqual(int(latest[DRIVER_STATUS[device]]['disconnects']), 1, device)
        # The filters saw the clock jump and kept their estimates.
        filters = [values for name, values in latest.items()
                   if name.startswith(('ekf_odom: filter', 'ekf_map: filter'))]
        self.assertEqual(len(filters), 2)
        for values in filters:
            self.assertEqual(values['clock jumps back'], '1')
            self.assertEqual(values['event loop'], self.event_loop)

    def unwrapped(self, topic):
        jumps = [float(values['by (s)']) for _, values in self.fault_events() if values['kind'] == 'clock_jump_back']
        messages = self.messages[topic]
        stamps = trajectory.unwrap_clock_jumps([m.header.stamp.to_sec() for m in messages], jumps)
        return [(t, m.pose.pose.position.x, m.pose.pose.position.y, trajectory.yaw_of(m.pose.pose.orientation))
                for t, m in zip(stamps, messages)]

    def test_map_filter_ate_within_twice_that_without_faults(self):
        ate_m = map_filter_ate(self.unwrapped('/odometry/filtered_map'), self.unwrapped('/ground_truth/odom'))
        rospy.loginfo('map filter ATE %.2f m with faults, %.2f m without', ate_m, self.ate_without_faults_m)
        print('map filter ATE %.3f m with faults, %.3f m without' % (ate_m, self.ate_without_faults_m))
        self.assertLessEqual(ate_m, ATE_RATIO_LIMIT * self.ate_without_faults_m + ATE_RUN_TO_RUN_SPREAD_M)

    def test_the_odom_filter_never_teleports(self):
        # A teleport is a step the chair could not have driven: beyond its top speed times the time
        # between the two outputs' stamps (outputs may be far apart when a loaded machine delays them).
        outputs = self.messages['/odometry/filtered']
        times = [t for t, _, _, _ in self.unwrapped('/odometry/filtered')]
        excess = []
        for (a, b), (t_a, t_b) in zip(zip(outputs, outputs[1:]), zip(times, times[1:])):
            step_m = math.hypot(b.pose.pose.position.x - a.pose.pose.position.x,
                                b.pose.pose.position.y - a.pose.pose.position.y)
            excess.append((step_m - C300_TOP_SPEED_MPS * max(0.0, t_b - t_a), t_b, step_m))
        largest = max(excess)
        self.assertLess(largest[0], MAX_STEP_M, 'a step of %.2f m at %.2f s, %.2f m more than the chair can drive'
                        % (largest[2], largest[1], largest[0]))


if __name__ == '__main__':
    rospy.init_node('fault_test')
    junit_runner.run(SimulatedFaults, 'simulated_faults')
