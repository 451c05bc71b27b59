#!/usr/bin/env python3
"""A measurement older than ekf_node's state, over a real roscore: corrected
without prediction (robot_localization's FilterBase::processMeasurement), not
rejected. The test publishes /clock itself and waits for the node to answer each
step, so the outcome does not depend on how the threads were scheduled."""
import time
import unittest

import rospy
from diagnostic_msgs.msg import DiagnosticArray
from geometry_msgs.msg import PoseWithCovarianceStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

import junit_runner
from driver_test_support import wait_for
from wheelchair_localization.bag_replay import wait_for_subscriptions

START_S = 100.0
SPEED_MPS = 1.0


class LateMeasurement(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.outputs = []
        cls.pose_status = {}
        rospy.Subscriber('/odometry/filtered', Odometry, cls.outputs.append, queue_size=1000)
        rospy.Subscriber('/diagnostics', DiagnosticArray, cls._on_diagnostics, queue_size=100)
        cls.clock = rospy.Publisher('/clock', Clock, queue_size=10)
        cls.odometry = rospy.Publisher('/wheel/odom', Odometry, queue_size=100)
        cls.pose = rospy.Publisher('/pose', PoseWithCovarianceStamped, queue_size=10)
        assert wait_for_subscriptions('/ekf_node', ('/wheel/odom', '/pose', '/clock'))
        assert wait_for(lambda: cls.odometry.get_num_connections() > 0 and cls.pose.get_num_connections() > 0 and
                        cls.clock.get_num_connections() > 0, 10.0)
        cls.now_s = START_S
        cls.tick()
        # One second of driving east at 1 m/s, each message before the tick that makes it due.
        for step in range(51):
            stamp_s = START_S + 0.02 * step
            odometry = Odometry()
            odometry.header.stamp = rospy.Time.from_sec(stamp_s)
            odometry.header.frame_id, odometry.child_frame_id = 'odom', 'base_link'
            odometry.twist.twist.linear.x = SPEED_MPS
            odometry.twist.covariance[0] = odometry.twist.covariance[7] = odometry.twist.covariance[35] = 1e-4
            cls.odometry.publish(odometry)
            cls.tick(stamp_s)
        cls.before = cls.wait_for_output(lambda o: abs(o.header.stamp.to_sec() - (START_S + 1.0)) < 1e-6)
        # A position fix taken at 100.5 s says the chair was at x = 0 then; it arrives after the state
        # has moved on to 101 s.
        fix = PoseWithCovarianceStamped()
        fix.header.stamp = rospy.Time.from_sec(START_S + 0.5)
        fix.header.frame_id = 'odom'
        fix.pose.pose.orientation.w = 1.0
        fix.pose.covariance[0] = fix.pose.covariance[7] = 0.01
        fix.pose.covariance[14] = fix.pose.covariance[21] = fix.pose.covariance[28] = fix.pose.covariance[35] = 1e6
        cls.pose.publish(fix)
        cls.after = cls.wait_for_output(lambda o: o.header.stamp.to_sec() > START_S + 0.999 and
                                        o.pose.pose.position.x < cls.before.pose.pose.position.x - 0.1, ticking=True)
        # Diagnostics come once a second of simulated time.
        deadline = time.monotonic() + 20.0
        while cls.pose_status.get('fused') != '1' and time.monotonic() < deadline:
            cls.tick(cls.now_s + 0.01)

    @classmethod
    def _on_diagnostics(cls, array):
        for status in array.status:
            if status.name.endswith('sensor pose0 (pose)'):
                cls.pose_status = {entry.key: entry.value for entry in status.values}

    @classmethod
    def tick(cls, time_s=None):
        if time_s is not None:
            cls.now_s = time_s
        cls.clock.publish(Clock(clock=rospy.Time.from_sec(cls.now_s)))
        time.sleep(0.005)

    @classmethod
    def wait_for_output(cls, condition, ticking=False, timeout_s=20.0):
        """The first output meeting `condition`; with ticking, the clock moves on meanwhile, by less than
        sensor_timeout (1 s here), so that the filter's state stays at the time of its last measurement."""
        found = []

        def seen():
            if ticking and cls.now_s < START_S + 1.5:
                cls.tick(cls.now_s + 0.01)
            found[:] = [o for o in list(cls.outputs) if condition(o)][:1]
            return bool(found)
        assert wait_for(seen, timeout_s), 'ekf_node never published the expected state'
        return found[0]

    def test_the_late_fix_corrects_the_current_state_without_moving_its_time(self):
        # Predicting nothing backwards, the correction applies at the state's own time (101 s).
        self.assertAlmostEqual(self.after.header.stamp.to_sec(), START_S + 1.0, places=6)
        self.assertAlmostEqual(self.before.pose.pose.position.x, SPEED_MPS * 1.0, delta=0.01)
        self.assertLess(self.after.pose.pose.position.x, 0.5)

    def test_the_late_fix_is_counted_as_fused_late_not_rejected(self):
        self.assertEqual(self.pose_status.get('fused'), '1', self.pose_status)
        self.assertEqual(self.pose_status.get('older than the filter state: corrected without prediction'), '1')
        self.assertEqual(self.pose_status.get("rejected: older than this sensor's previous message"), '0')
        self.assertEqual(self.pose_status.get('rejected: Mahalanobis gate'), '0')


if __name__ == '__main__':
    rospy.init_node('ekf_node_late_measurement')
    junit_runner.run(LateMeasurement, 'ekf_node_late_measurement')
