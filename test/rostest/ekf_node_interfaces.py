#!/usr/bin/env python3
"""ekf_node over a real roscore: topics in, topics and tf out, a rotated IMU,
a sensor that stops and comes back, a NaN measurement, set_pose and toggle."""
import math
import threading
import time
import unittest

import rospy

import junit_runner
import tf2_ros
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus
from geometry_msgs.msg import PoseWithCovarianceStamped, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu

from wheelchair_localization.srv import SetPose, SetPoseRequest, ToggleFilterProcessing


def yaw_of(q):
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def quaternion_from_yaw(yaw):
    return (0.0, 0.0, math.sin(yaw / 2.0), math.cos(yaw / 2.0))


class SensorStreams(object):
    """Publishes wheel odometry and IMU at fixed rates until told to stop."""

    def __init__(self):
        self.odom_pub = rospy.Publisher('wheel/odom', Odometry, queue_size=10)
        self.imu_pub = rospy.Publisher('imu/data', Imu, queue_size=10)
        self.pose_pub = rospy.Publisher('pose', PoseWithCovarianceStamped, queue_size=10)
        self.vx = 0.0
        self.imu_world_yaw = math.pi / 2.0  # IMU turned 90 deg left: base yaw 0
        self.imu_roll_rate = 0.0  # about imu x = base y
        self.odom_enabled = True
        self.odom_nan = False
        self._stop = False
        self._thread = threading.Thread(target=self._run)
        self._thread.daemon = True
        self._thread.start()

    def _run(self):
        rate = rospy.Rate(50)
        while not rospy.is_shutdown() and not self._stop:
            now = rospy.Time.now()
            if self.odom_enabled:
                odom = Odometry()
                odom.header.stamp = now
                odom.header.frame_id = 'odom'
                odom.child_frame_id = 'base_link'
                odom.twist.twist.linear.x = float('nan') if self.odom_nan else self.vx
                for i in range(6):
                    odom.twist.covariance[i * 7] = 1e-4
                self.odom_pub.publish(odom)
            imu = Imu()
            imu.header.stamp = now
            imu.header.frame_id = 'imu_link'
            (imu.orientation.x, imu.orientation.y, imu.orientation.z,
             imu.orientation.w) = quaternion_from_yaw(self.imu_world_yaw)
            imu.angular_velocity.x = self.imu_roll_rate
            for i in range(3):
                imu.orientation_covariance[i * 4] = 1e-4
                imu.angular_velocity_covariance[i * 4] = 1e-4
            imu.linear_acceleration_covariance[0] = -1.0
            self.imu_pub.publish(imu)
            rate.sleep()

    def stop(self):
        self._stop = True
        self._thread.join(2.0)


class EkfNodeInterfaces(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.latest = None
        cls.diagnostics = {}
        rospy.Subscriber('odometry/filtered', Odometry, cls._on_odometry, queue_size=50)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls._on_diagnostics, queue_size=50)
        static = tf2_ros.StaticTransformBroadcaster()
        mount = TransformStamped()
        mount.header.stamp = rospy.Time.now()
        mount.header.frame_id = 'base_link'
        mount.child_frame_id = 'imu_link'
        mount.transform.translation.x = 0.2
        (mount.transform.rotation.x, mount.transform.rotation.y, mount.transform.rotation.z,
         mount.transform.rotation.w) = quaternion_from_yaw(math.pi / 2.0)
        static.sendTransform(mount)
        cls.static = static
        cls.tf_buffer = tf2_ros.Buffer()
        cls.tf_listener = tf2_ros.TransformListener(cls.tf_buffer)
        cls.streams = SensorStreams()
        rospy.wait_for_service('set_pose', 20.0)
        cls.set_pose = rospy.ServiceProxy('set_pose', SetPose)
        cls.toggle = rospy.ServiceProxy('toggle', ToggleFilterProcessing)
        cls.wait_until(lambda: cls.latest is not None, 20.0)

    @classmethod
    def tearDownClass(cls):
        cls.streams.stop()

    @classmethod
    def _on_odometry(cls, message):
        cls.latest = message

    @classmethod
    def _on_diagnostics(cls, message):
        for status in message.status:
            cls.diagnostics[status.name] = status

    @staticmethod
    def wait_until(condition, timeout_s):
        deadline = time.time() + timeout_s
        while time.time() < deadline and not rospy.is_shutdown():
            if condition():
                return True
            time.sleep(0.05)
        return False

    def sensor_status(self, prefix):
        for name, status in self.diagnostics.items():
            if prefix in name:
                return status
        return None

    def sensor_value(self, prefix, key):
        status = self.sensor_status(prefix)
        if status is None:
            return None
        for pair in status.values:
            if pair.key == key:
                return float(pair.value)
        return None

    def reset_pose(self, x=0.0, y=0.0, yaw=0.0):
        request = SetPoseRequest()
        request.pose.header.frame_id = 'odom'
        request.pose.pose.pose.position.x = x
        request.pose.pose.pose.position.y = y
        (request.pose.pose.pose.orientation.x, request.pose.pose.pose.orientation.y,
         request.pose.pose.pose.orientation.z, request.pose.pose.pose.orientation.w) = quaternion_from_yaw(yaw)
        for i in range(6):
            request.pose.pose.covariance[i * 7] = 1e-4
        self.set_pose(request)

    def test_1_topics_in_odometry_and_tf_out(self):
        self.streams.vx = 1.0
        self.reset_pose()
        start = rospy.Time.now()
        time.sleep(2.0)
        odom = self.latest
        elapsed = (odom.header.stamp - start).to_sec()
        self.assertEqual(odom.header.frame_id, 'odom')
        self.assertEqual(odom.child_frame_id, 'base_link')
        self.assertAlmostEqual(odom.twist.twist.linear.x, 1.0, delta=0.05)
        self.assertAlmostEqual(odom.pose.pose.position.x, elapsed, delta=0.25)
        self.assertAlmostEqual(odom.pose.pose.position.y, 0.0, delta=0.1)
        transform = self.tf_buffer.lookup_transform('odom', 'base_link', rospy.Time(0), rospy.Duration(2.0))
        self.assertAlmostEqual(transform.transform.translation.x, odom.pose.pose.position.x, delta=0.2)
        self.assertGreater(odom.pose.covariance[0], 0.0)
        self.streams.vx = 0.0

    def test_2_rotated_imu_is_brought_into_base_link(self):
        # The IMU sits turned 90 deg left and reports a world yaw of 90 deg:
        # base_link faces yaw 0. Its x-axis rate is the base's y (pitch) rate.
        self.streams.imu_roll_rate = 0.3
        self.reset_pose(yaw=0.5)
        self.assertTrue(self.wait_until(lambda: abs(self.latest.twist.twist.angular.y - 0.3) < 0.03, 10.0),
                        'pitch rate %.3f, expected 0.3' % self.latest.twist.twist.angular.y)
        self.assertAlmostEqual(self.latest.twist.twist.angular.x, 0.0, delta=0.03)
        self.streams.imu_roll_rate = 0.0
        self.reset_pose(yaw=0.5)
        self.assertTrue(self.wait_until(lambda: abs(yaw_of(self.latest.pose.pose.orientation)) < 0.05, 10.0),
                        'yaw %.3f, expected 0' % yaw_of(self.latest.pose.pose.orientation))

    def test_3_sensor_timeout_and_recovery(self):
        self.streams.vx = 0.5
        self.streams.odom_enabled = False
        self.assertTrue(self.wait_until(
            lambda: (self.sensor_status('odom0') is not None and
                     self.sensor_status('odom0').level == DiagnosticStatus.WARN and
                     'silent' in self.sensor_status('odom0').message), 10.0),
            'odom0 never reported silent')
        # The filter keeps publishing while a sensor is away.
        stamp = self.latest.header.stamp
        time.sleep(0.5)
        self.assertGreater(self.latest.header.stamp, stamp)
        fused_before = self.sensor_value('odom0', 'fused')
        self.streams.odom_enabled = True
        self.assertTrue(self.wait_until(
            lambda: self.sensor_status('odom0').level == DiagnosticStatus.OK and
            self.sensor_value('odom0', 'fused') > fused_before, 10.0), 'odom0 did not recover')
        self.assertAlmostEqual(self.latest.twist.twist.linear.x, 0.5, delta=0.1)
        self.streams.vx = 0.0

    def test_4_nan_measurement_is_rejected_and_filter_continues(self):
        rejected = 'rejected: invalid (NaN/Inf, bad covariance)'
        self.assertTrue(self.wait_until(lambda: self.sensor_value('odom0', rejected) is not None, 10.0))
        rejected_before = self.sensor_value('odom0', 'rejected: invalid (NaN/Inf, bad covariance)')
        self.streams.odom_nan = True
        time.sleep(0.5)
        self.streams.odom_nan = False
        self.assertTrue(self.wait_until(
            lambda: self.sensor_value('odom0', 'rejected: invalid (NaN/Inf, bad covariance)') > rejected_before,
            5.0), 'NaN odometry was not counted as rejected')
        stamp = self.latest.header.stamp
        time.sleep(0.3)
        latest = self.latest
        self.assertGreater(latest.header.stamp, stamp)
        for value in (latest.pose.pose.position.x, latest.pose.pose.position.y, latest.twist.twist.linear.x):
            self.assertTrue(math.isfinite(value))
        for value in latest.pose.covariance:
            self.assertTrue(math.isfinite(value))

    def test_5_set_pose_moves_the_estimate(self):
        self.reset_pose(x=5.0, y=-3.0)
        self.assertTrue(self.wait_until(lambda: abs(self.latest.pose.pose.position.x - 5.0) < 0.1 and
                                        abs(self.latest.pose.pose.position.y + 3.0) < 0.1, 5.0),
                        'pose after set_pose: %s' % self.latest.pose.pose.position)

    def test_6_pose_input_and_toggle(self):
        publisher = self.streams.pose_pub
        pose = PoseWithCovarianceStamped()
        pose.header.frame_id = 'odom'
        pose.pose.pose.position.x = -2.0
        pose.pose.pose.orientation.w = 1.0
        pose.pose.covariance[0] = pose.pose.covariance[7] = 1e-6
        for _ in range(10):
            pose.header.stamp = rospy.Time.now()
            publisher.publish(pose)
            time.sleep(0.05)
        self.assertTrue(self.wait_until(lambda: abs(self.latest.pose.pose.position.x + 2.0) < 0.1, 5.0))
        self.assertTrue(self.toggle(False).status)
        time.sleep(0.3)
        stamp = self.latest.header.stamp
        time.sleep(0.5)
        self.assertEqual(self.latest.header.stamp, stamp, 'published while paused')
        self.toggle(True)
        self.assertTrue(self.wait_until(lambda: self.latest.header.stamp > stamp, 5.0), 'did not resume')


if __name__ == '__main__':
    rospy.init_node('ekf_node_interfaces')
    junit_runner.run(EkfNodeInterfaces, 'ekf_node_interfaces')
