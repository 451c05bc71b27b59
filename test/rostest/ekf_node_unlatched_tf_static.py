#!/usr/bin/env python3
"""A bag whose /tf_static (base_link -> imu_link) is written once, at the start,
without the latched flag, as conversion scripts write them: by the time the
first IMU message needs the mount it has been published and is gone, so only a
tf listener that exists from start-up has it (robot_localization's does). Both
the chair configuration and the robot_localization one must fuse every IMU
message of the bag, and the IMU's mount (turned 90 degrees) must be applied.

The bag also carries the IMU as /imu/unmounted, in a frame no transform leads to: a chair filter fed that
one drops every message, says so with the frame pair, and keeps its heading from the wheels' yaw rate
instead of going blind."""
import math
import os
import shutil
import subprocess
import tempfile
import time
import unittest

import rosbag
import rosgraph
import rospy
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from std_srvs.srv import SetBool
from tf2_msgs.msg import TFMessage

import junit_runner
from driver_test_support import DiagnosticsWatcher
from wheelchair_localization.bag_replay import wait_for_connections, wait_for_subscriptions

START_S = 1000.0
DURATION_S = 20.0
IMU_HZ, ODOMETRY_HZ = 100, 50
SPEED_MPS, YAW_RATE_RADPS = 0.5, 0.1
# The IMU is mounted turned 90 degrees to the left: its x axis points along base_link's y.
MOUNT_YAW_RAD = math.pi / 2
NODES = ('/ekf_chair', '/ekf_robot_localization')
UNMOUNTED_NODE = '/ekf_chair_unmounted'
INPUT_TOPICS = ('/imu/data', '/wheel/odom')


def quaternion_z(yaw_rad):
    return 0.0, 0.0, math.sin(0.5 * yaw_rad), math.cos(0.5 * yaw_rad)


def write_bag(path):
    """The chair drives a circle at 0.5 m/s and 0.1 rad/s; returns the number of IMU messages."""
    imu_count = 0
    with rosbag.Bag(path, 'w') as bag:
        mount = TransformStamped()
        mount.header.stamp = rospy.Time.from_sec(START_S)
        mount.header.frame_id, mount.child_frame_id = 'base_link', 'imu_link'
        (mount.transform.rotation.x, mount.transform.rotation.y, mount.transform.rotation.z,
         mount.transform.rotation.w) = quaternion_z(MOUNT_YAW_RAD)
        # No connection header given: rosbag records the topic as not latched.
        bag.write('/tf_static', TFMessage(transforms=[mount]), mount.header.stamp)
        for step in range(int(DURATION_S * IMU_HZ)):
            t_s = START_S + step / float(IMU_HZ)
            stamp = rospy.Time.from_sec(t_s)
            yaw = YAW_RATE_RADPS * (t_s - START_S)
            imu = Imu()
            imu.header.stamp, imu.header.frame_id = stamp, 'imu_link'
            (imu.orientation.x, imu.orientation.y, imu.orientation.z,
             imu.orientation.w) = quaternion_z(yaw + MOUNT_YAW_RAD)
            imu.orientation_covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 1e-4]
            imu.angular_velocity.z = YAW_RATE_RADPS  # about z, the same in both frames
            imu.angular_velocity_covariance = [1.2e-5, 0, 0, 0, 1.2e-5, 0, 0, 0, 1.2e-5]
            # Centripetal acceleration to base_link's left, which is the IMU's -x; gravity up.
            imu.linear_acceleration.x = -SPEED_MPS * YAW_RATE_RADPS
            imu.linear_acceleration.z = 9.80665
            imu.linear_acceleration_covariance = [2.5e-3, 0, 0, 0, 2.5e-3, 0, 0, 0, 2.5e-3]
            bag.write('/imu/data', imu, stamp)
            imu.header.frame_id = 'unmounted_link'
            bag.write('/imu/unmounted', imu, stamp)
            imu_count += 1
            if step % (IMU_HZ // ODOMETRY_HZ) == 0:
                odometry = Odometry()
                odometry.header.stamp, odometry.header.frame_id = stamp, 'odom'
                odometry.child_frame_id = 'base_link'
                odometry.pose.covariance = [1e6 if i % 7 == 0 else 0.0 for i in range(36)]
                odometry.twist.twist.linear.x = SPEED_MPS
                odometry.twist.twist.angular.z = YAW_RATE_RADPS
                odometry.twist.covariance = [(1e-4 if i < 3 else 1e-3) if i % 7 == 0 else 0.0
                                             for i in range(36)]
                bag.write('/wheel/odom', odometry, stamp)
    return imu_count


def play_bag_when_connected(bag, topics):
    """rosbag play, started paused and let go once every subscriber of `topics` is connected to it: the
    bag's one unlatched /tf_static message is lost to a subscriber not yet connected when it is sent
    (rosbag's own 0.2 s delay after advertising was not enough on a loaded machine)."""
    player = subprocess.Popen(['rosbag', 'play', '--clock', '--hz', '200', '-q', '--pause', bag],
                              stdin=subprocess.DEVNULL)
    try:
        assert wait_for_connections(topics, timeout_s=60.0), 'rosbag play never connected to %s' % (topics,)
        player_node = dict(rosgraph.Master('/unlatched_test').getSystemState()[0])['/tf_static'][0]
        service = player_node + '/pause_playback'
        rospy.wait_for_service(service, timeout=30.0)
        rospy.ServiceProxy(service, SetBool)(False)
        player.wait(timeout=120)
    finally:
        if player.poll() is None:
            player.kill()
    assert player.returncode == 0, 'rosbag play exited %s' % player.returncode


def sensor_values(diagnostics, node, sensor):
    """The latest diagnostics of one node's sensor status."""
    return diagnostics.values_of(node.lstrip('/') + ': sensor ' + sensor)


class UnlatchedStaticTransform(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.directory = tempfile.mkdtemp(prefix='wcl_unlatched_tf_')
        cls.bag = os.path.join(cls.directory, 'unlatched_tf_static.bag')
        cls.imu_count = write_bag(cls.bag)
        cls.diagnostics = DiagnosticsWatcher()
        cls.unmounted_statuses = []
        rospy.Subscriber('/diagnostics', DiagnosticArray, lambda array: cls.unmounted_statuses.extend(
            status for status in array.status if status.name.startswith(UNMOUNTED_NODE.lstrip('/'))),
            queue_size=100)
        outputs = {'/ekf_chair': '/odometry/filtered',
                   '/ekf_robot_localization': '/odometry/filtered_robot_localization',
                   UNMOUNTED_NODE: '/odometry/filtered_unmounted'}
        cls.outputs = {node: [] for node in outputs}
        for node, topic in outputs.items():
            rospy.Subscriber(topic, Odometry, cls.outputs[node].append, queue_size=1000)
        for node in NODES:
            assert wait_for_subscriptions(node, INPUT_TOPICS), '%s never subscribed to %s' % (node, INPUT_TOPICS)
        assert wait_for_subscriptions(UNMOUNTED_NODE, ('/imu/unmounted', '/wheel/odom'))
        cls.tf_subscribed_before_any_lookup = {node: wait_for_subscriptions(node, ('/tf', '/tf_static'), timeout_s=1.0)
                                               for node in NODES}
        play_bag_when_connected(cls.bag, ('/tf_static',) + INPUT_TOPICS + ('/imu/unmounted',))
        # The bag's clock stops with it: keep time moving until every node has reported all it received.
        clock = rospy.Publisher('/clock', Clock, queue_size=10)
        end_s = START_S + DURATION_S
        deadline = time.monotonic() + 20.0

        def reported():
            count = str(cls.imu_count)
            return all(sensor_values(cls.diagnostics, node, 'imu0').get('messages') == count for node in NODES) \
                and sensor_values(cls.diagnostics, UNMOUNTED_NODE, 'imu0').get('dropped: no transform') == count
        while time.monotonic() < deadline and not reported():
            end_s += 0.01
            clock.publish(Clock(clock=rospy.Time.from_sec(end_s)))
            time.sleep(0.01)
        for _ in range(150):  # one more diagnostics period after the last count arrived
            end_s += 0.01
            clock.publish(Clock(clock=rospy.Time.from_sec(end_s)))
            time.sleep(0.01)

    @classmethod
    def tearDownClass(cls):
        shutil.rmtree(cls.directory, ignore_errors=True)

    def check_every_imu_message_fused(self, node):
        values = sensor_values(self.diagnostics, node, 'imu0')
        self.assertEqual(values.get('messages'), str(self.imu_count), '%s: %r' % (node, values))
        self.assertEqual(values.get('dropped: no transform'), '0', node)
        self.assertEqual(values.get('waiting for a transform'), '0', node)
        self.assertEqual(values.get('rejected: older than this sensor\'s previous message'), '0', node)
        self.assertEqual(values.get('dropped by the wheelchair model'), '0', node)
        # Orientation and rates of every message: one measurement each, all fused.
        self.assertEqual(values.get('fused'), values.get('measurements queued'), '%s: %r' % (node, values))
        self.assertEqual(int(values.get('fused')), 2 * self.imu_count, node)
        # The mount was applied: the chair's heading is the IMU's less 90 degrees.
        final = self.outputs[node][-1]
        yaw = 2.0 * math.atan2(final.pose.pose.orientation.z, final.pose.pose.orientation.w)
        true_yaw = YAW_RATE_RADPS * (final.header.stamp.to_sec() - START_S)
        self.assertLess(abs(math.atan2(math.sin(yaw - true_yaw), math.cos(yaw - true_yaw))), 0.02, node)

    def test_the_tf_listener_exists_from_start_up(self):
        for node in NODES:
            self.assertTrue(self.tf_subscribed_before_any_lookup[node], node)

    def test_chair_configuration_fuses_every_imu_message(self):
        self.check_every_imu_message_fused('/ekf_chair')

    def test_robot_localization_configuration_fuses_every_imu_message(self):
        self.check_every_imu_message_fused('/ekf_robot_localization')

    def test_a_missing_mount_is_reported_and_the_chair_keeps_its_heading_from_the_wheels(self):
        values = sensor_values(self.diagnostics, UNMOUNTED_NODE, 'imu0')
        self.assertEqual(values.get('dropped: no transform'), str(self.imu_count), values)
        self.assertEqual(values.get('missing transform'), 'unmounted_link -> base_link')
        warned = [s for s in self.unmounted_statuses if 'sensor imu0' in s.name and s.level == DiagnosticStatus.WARN
                  and 'no transform unmounted_link -> base_link' in s.message]
        self.assertTrue(warned, 'the IMU status never went to WARN naming the frame pair')
        model = [s for s in self.unmounted_statuses if s.name.endswith('wheelchair model')]
        self.assertTrue(any(s.level == DiagnosticStatus.WARN and 'IMU silent' in s.message for s in model))
        fused_for_silent = max(int({e.key: e.value for e in s.values}[
            'wheel yaw rates fused while the gyro was silent']) for s in model)
        self.assertGreater(fused_for_silent, 0.9 * DURATION_S * ODOMETRY_HZ)
        final = self.outputs[UNMOUNTED_NODE][-1]
        yaw = 2.0 * math.atan2(final.pose.pose.orientation.z, final.pose.pose.orientation.w)
        true_yaw = YAW_RATE_RADPS * (final.header.stamp.to_sec() - START_S)
        self.assertLess(abs(math.atan2(math.sin(yaw - true_yaw), math.cos(yaw - true_yaw))), 0.05)


if __name__ == '__main__':
    rospy.init_node('ekf_node_unlatched_tf_static')
    junit_runner.run(UnlatchedStaticTransform, 'ekf_node_unlatched_tf_static')
