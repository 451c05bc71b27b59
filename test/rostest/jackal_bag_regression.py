#!/usr/bin/env python3
"""Replays the real Jackal bag into ekf_node and checks robot_localization's expected end point."""
import math
import subprocess
import time
import unittest

import rospy

import junit_runner
from driver_test_support import DiagnosticsWatcher, assert_filters_ran_on_expected_loop
from nav_msgs.msg import Odometry

from wheelchair_localization.bag_replay import clock_hz, wait_for_subscriptions
from wheelchair_localization.shared_data import shared_data_file

INPUT_TOPICS = ('/jackal_velocity_controller/odom', '/imu/data')


class JackalBagRegression(unittest.TestCase):
    def test_final_position_matches_robot_localization(self):
        bag, reason = shared_data_file('bags', 'jackal_odom_imu.bag')
        if bag is None:
            self.skipTest(reason)
        outputs = []
        rospy.Subscriber('/odometry/filtered', Odometry, outputs.append, queue_size=1000)
        diagnostics = DiagnosticsWatcher()
        self.assertTrue(wait_for_subscriptions('/ekf_node', INPUT_TOPICS),
                        'ekf_node never subscribed to the bag topics')
        rate = rospy.get_param('~rate', 1.0)
        hz = clock_hz(rate, rospy.get_param('/ekf_node/frequency', 30.0))
        subprocess.run(['rosbag', 'play', '--clock', '--hz', str(hz), '-q', '-r', str(rate), bag],
                       check=True, timeout=600)
        time.sleep(1.0)  # wall time: the simulated clock stopped with the bag
        self.assertGreater(len(outputs), 1000, 'too few filtered outputs')
        final = outputs[-1].pose.pose.position
        expected = (rospy.get_param('~final_x'), rospy.get_param('~final_y'), rospy.get_param('~final_z'))
        error = math.sqrt((final.x - expected[0]) ** 2 + (final.y - expected[1]) ** 2 + (final.z - expected[2]) ** 2)
        rospy.loginfo('final position (%.4f, %.4f, %.4f), %.4f m from robot_localization\'s', final.x, final.y,
                      final.z, error)
        print('final position (%.4f, %.4f, %.4f), %.4f m from expected' % (final.x, final.y, final.z, error))
        self.assertLessEqual(error, rospy.get_param('~tolerance'))
        for value in outputs[-1].pose.covariance:
            self.assertTrue(math.isfinite(value))
        assert_filters_ran_on_expected_loop(self, diagnostics)


if __name__ == '__main__':
    rospy.init_node('jackal_bag_regression')
    junit_runner.run(JackalBagRegression, 'jackal_bag_regression')
