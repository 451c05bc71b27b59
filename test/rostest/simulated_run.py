#!/usr/bin/env python3
"""A whole simulated run over a real roscore: every driver publishes at its
device's rate from the simulator's bytes, the filters follow the ground truth,
and (outdoors) GPS fixes reach the map frame through navsat_transform_node."""
import math
import unittest

import numpy as np
import rospy
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, NavSatFix

import junit_runner
from driver_test_support import DiagnosticsWatcher, TopicCollector, assert_filters_ran_on_expected_loop
from wheelchair_localization.evaluation.consistency import heading_nees
from wheelchair_localization.evaluation.trajectory import from_samples, yaw_of


def distance(a, b):
    return math.hypot(a.pose.pose.position.x - b.pose.pose.position.x,
                      a.pose.pose.position.y - b.pose.pose.position.y)


class SimulatedRun(unittest.TestCase):
    def test_drivers_filters_and_truth(self):
        with_gps = rospy.get_param('~with_gps')
        truth = TopicCollector('/ground_truth/odom', Odometry)
        wheel = TopicCollector('/wheel/odom', Odometry)
        imu = TopicCollector('/imu/data', Imu)
        filtered = TopicCollector('/odometry/filtered', Odometry)
        diagnostics = DiagnosticsWatcher()
        if with_gps:
            fixes = TopicCollector('/fix', NavSatFix)
            gps = TopicCollector('/odometry/gps', Odometry)
            filtered_map = TopicCollector('/odometry/filtered_map', Odometry)
        # The simulator publishes its truth from the start to the settled end; wait until it stops.
        self.assertTrue(truth.wait_for_count(1, 60.0), 'the simulator never started')
        self.assertTrue(truth.wait_until_quiet(3.0, 200.0), "the run never ended")
        start_s, end_s = truth.messages[0].header.stamp.to_sec(), truth.messages[-1].header.stamp.to_sec()
        duration_s = end_s - start_s
        self.assertGreater(duration_s, 20.0)
        # Rates in simulated time: encoder board 50 Hz, Orientus 100 Hz (as the driver configured it).
        self.assertGreater(wheel.count() / duration_s, 40.0)
        self.assertGreater(imu.count() / duration_s, 80.0)
        # The filters cycle on ROS time at 30 Hz. A filter process starved on a loaded machine (the run goes at
        # 4x real time on 2 cores) does fewer cycles, each catching up to the clock: the estimate stays right
        # (checked below) but fewer outputs are published; a loaded run has been seen at 19.97 Hz. Half the
        # frequency still proves the cycles ran throughout the run.
        min_filter_rate_hz = 0.5 * 30.0
        self.assertGreater(filtered.count() / duration_s, min_filter_rate_hz)
        assert_filters_ran_on_expected_loop(self, diagnostics)
        final_truth = truth.last()
        error = distance(filtered.last(), final_truth)
        rospy.loginfo('final error: filtered %.2f m, wheel odometry %.2f m', error, distance(wheel.last(), final_truth))
        self.assertLess(error, rospy.get_param('~max_filtered_error_m'))
        if with_gps:
            self.assertGreater(fixes.count(), 0.8 * duration_s)  # 1 Hz, minus outages
            self.assertGreater(gps.count(), 0.5 * duration_s)
            self.assertGreater(filtered_map.count() / duration_s, min_filter_rate_hz)
            # Every GPS position lies near the true path (the map origin is the first fix, within metres).
            worst = max(min(distance(g, t) for t in truth.messages[::10]) for g in gps.messages)
            self.assertLess(worst, rospy.get_param('~max_gps_error_m'))
        if rospy.get_param('~check_heading_nees', False):
            # The filter's heading error against the truth, normalised by its own variance, every 5 s.
            # One run's samples are correlated, so only an upper bound holds for one run: a consistent
            # filter's mean NEES exceeds 10.83 with at most 0.1% probability whatever the correlation
            # (evaluation/consistency.py says why). It catches gross overconfidence, such as the
            # indoor compass taken at its clean-field accuracy (NEES 17).
            truth_path = from_samples([(m.header.stamp.to_sec(), 0.0, 0.0, yaw_of(m.pose.pose.orientation))
                                       for m in truth.messages])
            rows = np.array([(m.header.stamp.to_sec(), yaw_of(m.pose.pose.orientation), m.pose.covariance[35])
                             for m in filtered.messages])
            mean, bound, samples = heading_nees(rows, truth_path)
            rospy.loginfo('heading NEES %.2f over %d samples, one-run 99.9%% bound %.2f', mean, samples, bound)
            self.assertLessEqual(mean, bound, 'heading NEES %.2f above %.2f: the filter is overconfident'
                                 % (mean, bound))


if __name__ == '__main__':
    rospy.init_node('simulated_run_test')
    junit_runner.run(SimulatedRun, 'simulated_run')
