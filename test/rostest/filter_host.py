#!/usr/bin/env python3
"""filter_host runs two ekf_node instances and navsat_transform_node in one process, each the node it would
be on its own: its parameters from its name's namespace, its remappings, its services and diagnostics under
its name; the map filter finds the odom filter's transform in the shared buffer. A bad list, a bad hosted
parameter or two servers of one service stop the process with a message naming what is wrong."""
import subprocess
import threading
import unittest

import rosgraph
import rospy
import tf2_ros
from nav_msgs.msg import Odometry
from tf2_msgs.msg import TFMessage

import junit_runner
from driver_test_support import DiagnosticsWatcher, wait_for
from wheelchair_localization.srv import SetPose, SetPoseRequest

SPEED_MPS = 0.5
ODOM_CONFIG = [False] * 6 + [True, False, False, False, False, True] + [False] * 3


class WheelOdometry(object):
    """Wheel odometry at 50 Hz: straight ahead at SPEED_MPS."""

    def __init__(self):
        self.publisher = rospy.Publisher('wheel/odom', Odometry, queue_size=10)
        self._stop = False
        self._thread = threading.Thread(target=self._run, daemon=True)
        self._thread.start()

    def _run(self):
        rate = rospy.Rate(50)
        while not self._stop and not rospy.is_shutdown():
            message = Odometry()
            message.header.stamp = rospy.Time.now()
            message.header.frame_id = 'odom'
            message.child_frame_id = 'base_link'
            message.twist.twist.linear.x = SPEED_MPS
            for i in range(6):
                message.twist.covariance[7 * i] = 1e-4
            self.publisher.publish(message)
            rate.sleep()

    def stop(self):
        self._stop = True
        self._thread.join(2.0)


def run_host(name, parameters, run_for_s=3.0, until=None, until_timeout_s=30.0):
    """A filter_host named `name` with these parameters (absolute names); its exit code and output. With
    `until`, it runs until until() holds or it exits (at most until_timeout_s), not for run_for_s: what a test
    waits to see then arrives however long a loaded machine takes to start the host."""
    for key, value in parameters.items():
        rospy.set_param(key, value)
    process = subprocess.Popen(['rosrun', 'wheelchair_localization', 'filter_host', '__name:=' + name],
                               stdout=subprocess.PIPE, stderr=subprocess.STDOUT, universal_newlines=True)
    if until is not None:
        wait_for(lambda: process.poll() is not None or until(), until_timeout_s)
        run_for_s = 0.0
    try:
        output, _ = process.communicate(timeout=run_for_s)
    except subprocess.TimeoutExpired:
        process.terminate()
        output, _ = process.communicate(timeout=30)
    return process.returncode, output


class FilterHost(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.latest = {}
        cls.diagnostics = DiagnosticsWatcher()
        for topic in ('odometry/filtered', 'odometry/filtered_map'):
            rospy.Subscriber(topic, Odometry, cls._on_odometry, callback_args=topic, queue_size=50)
        cls.tf_messages = []
        rospy.Subscriber('/tf', TFMessage, lambda m: cls.tf_messages.append(m), queue_size=100)
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.wheels = WheelOdometry()
        rospy.wait_for_service('ekf_map/set_pose', 30.0)
        assert wait_for(lambda: len(cls.latest) == 2, 30.0), 'no filtered odometry'

    @classmethod
    def tearDownClass(cls):
        cls.wheels.stop()

    @classmethod
    def _on_odometry(cls, message, topic):
        cls.latest[topic] = message

    def test_1_one_process_reads_each_sensor_topic_once(self):
        state = rosgraph.Master('/filter_host_test').getSystemState()
        subscribers = dict(state[1]).get('/wheel/odom', [])
        self.assertIn('/localization', subscribers)
        self.assertEqual(subscribers.count('/localization'), 1)
        for name in ('/ekf_odom', '/ekf_map', '/navsat_transform'):
            self.assertNotIn(name, subscribers)  # hosted nodes are not nodes of the graph

    def test_2_both_filters_integrate_and_the_map_filter_finds_the_odom_filters_transform(self):
        self.assertTrue(wait_for(lambda: all(m.pose.pose.position.x > 0.3 for m in self.latest.values()), 20.0),
                        {t: m.pose.pose.position.x for t, m in self.latest.items()})
        self.assertEqual(self.latest['odometry/filtered'].header.frame_id, 'odom')
        self.assertEqual(self.latest['odometry/filtered_map'].header.frame_id, 'map')
        # map -> odom needs odom -> base_link, which only the odom filter in the same process publishes.
        transform = self.tf_buffer.lookup_transform('map', 'odom', rospy.Time(0), rospy.Duration(10.0))
        self.assertLess(abs(transform.transform.translation.x), 0.5)

    def test_2b_the_filters_transforms_of_a_cycle_go_out_in_one_message(self):
        def pairs(message):
            return sorted((t.header.frame_id, t.child_frame_id) for t in message.transforms)
        self.assertTrue(wait_for(lambda: len(self.tf_messages) >= 30, 10.0))
        both = [m for m in self.tf_messages if pairs(m) == [('map', 'odom'), ('odom', 'base_link')]]
        self.assertGreater(len(both), 0.8 * len(self.tf_messages), [pairs(m) for m in self.tf_messages[:5]])

    def test_3_each_filters_services_act_on_that_filter(self):
        rospy.wait_for_service('set_pose', 10.0)  # the odom filter's, as on its own
        request = SetPoseRequest()
        request.pose.header.stamp = rospy.Time.now()
        request.pose.header.frame_id = 'map'
        request.pose.pose.pose.position.x = 50.0
        request.pose.pose.pose.orientation.w = 1.0
        for i in range(6):
            request.pose.pose.covariance[7 * i] = 1e-3
        rospy.ServiceProxy('ekf_map/set_pose', SetPose)(request)
        self.assertTrue(wait_for(lambda: self.latest['odometry/filtered_map'].pose.pose.position.x > 45.0, 10.0))
        self.assertLess(self.latest['odometry/filtered'].pose.pose.position.x, 45.0)

    def test_4_diagnostics_carry_each_hosted_nodes_name(self):
        expected = ('ekf_odom: filter', 'ekf_map: filter', 'navsat_transform: navsat_transform')
        latest = self.diagnostics.latest
        self.assertTrue(wait_for(lambda: all(n in latest for n in expected), 15.0), sorted(latest))
        self.assertFalse([n for n in latest if n.startswith('localization:')])

    def test_5_a_bad_list_stops_the_process(self):
        code, output = run_host('bad_list', {'/bad_list/nodes': [{'type': 'ukf_node', 'name': 'a'}]})
        self.assertEqual(code, 2, output)
        self.assertIn("parameter 'nodes'", output)
        self.assertIn("type 'ukf_node' is not ekf_node or navsat_transform_node", output)

    def test_6_a_bad_hosted_parameter_names_the_node_and_the_parameter(self):
        code, output = run_host('bad_hosted', {
            '/bad_hosted/nodes': [{'type': 'ekf_node', 'name': 'bad_filter'}],
            '/bad_filter/odom0': 'wheel/odom', '/bad_filter/odom0_config': ODOM_CONFIG, '/bad_filter/frequency': -5.0})
        self.assertEqual(code, 2, output)
        self.assertIn("bad_filter: parameter 'frequency'", output)

    def test_7_two_servers_of_one_service_stop_the_process(self):
        code, output = run_host('twice', {
            '/twice/nodes': [{'type': 'ekf_node', 'name': 'twice_a', 'remap': ['odometry/filtered:=twice/a']},
                             {'type': 'ekf_node', 'name': 'twice_b', 'remap': ['odometry/filtered:=twice/b',
                                                                               'set_pose:=twice/set_pose']}],
            '/twice_a/odom0': 'twice/wheels', '/twice_a/odom0_config': ODOM_CONFIG,
            '/twice_b/odom0': 'twice/wheels', '/twice_b/odom0_config': ODOM_CONFIG})
        self.assertEqual(code, 2, output)
        self.assertIn('twice_b:', output)
        self.assertIn('is already served in this process: remap it', output)

    def test_8_the_hosts_event_loop_runs_every_hosted_node(self):
        code, output = run_host('on_roscpp', {
            '/on_roscpp/event_loop': 'roscpp',
            '/on_roscpp/nodes': [{'type': 'ekf_node', 'name': 'loop_a', 'remap': ['odometry/filtered:=loop/a']}],
            '/loop_a/odom0': 'loop/wheels', '/loop_a/odom0_config': ODOM_CONFIG,
            '/loop_a/event_loop': 'network_thread'},
            until=lambda: 'event loop' in self.diagnostics.values_of('loop_a: filter'))
        self.assertIn('/loop_a/event_loop (network_thread) ignored', output)
        self.assertEqual(self.diagnostics.values_of('loop_a: filter').get('event loop'), 'roscpp')
        code, output = run_host('bad_loop', {
            '/bad_loop/event_loop': 'spinner', '/bad_loop/nodes': [{'type': 'ekf_node', 'name': 'loop_b'}],
            '/loop_b/odom0': 'loop/wheels', '/loop_b/odom0_config': ODOM_CONFIG})
        self.assertEqual(code, 2, output)
        self.assertIn("parameter 'event_loop' is 'spinner', must be 'network_thread' or 'roscpp'", output)


if __name__ == '__main__':
    rospy.init_node('filter_host_test')
    junit_runner.run(FilterHost, 'filter_host')
