#!/usr/bin/env python3
"""encoder_odometry end to end: the board's frames as bytes on a pseudo-terminal,
wheel/odom out; the device unplugged and replugged mid-stream, the board reset."""
import math
import unittest

import rospy
from nav_msgs.msg import Odometry

import junit_runner
from driver_test_support import DiagnosticsWatcher, TopicCollector, wait_until_connected
from wheelchair_localization.protocols import galileo
from wheelchair_localization.sim.pty_device import PtyDevice

METRES_PER_COUNT = math.pi * 0.12446 / 128
PERIOD_US = 10000


class Board(object):
    """The Galileo as the host sees it: absolute counts, sequence, microsecond clock."""

    def __init__(self, device):
        self.device = device
        self.sequence = 0
        self.time_us = 0
        self.left = 0
        self.right = 0

    def boot(self):
        self.sequence = self.time_us = self.left = self.right = 0
        self.device.write(galileo.encode_boot(128, PERIOD_US))

    def drive(self, frames, left_per_frame, right_per_frame, send=True):
        stream = b''
        for _ in range(frames):
            self.sequence += 1
            self.time_us += PERIOD_US
            self.left += left_per_frame
            self.right += right_per_frame
            stream += galileo.encode_counts(self.sequence, self.time_us, self.left, self.right)
        if send:
            self.device.write(stream)


class EncoderOdometryOverPty(unittest.TestCase):
    def test_straight_run_unplug_replug_and_board_reset(self):
        port = rospy.get_param('~port')
        odometry = TopicCollector('/wheel/odom', Odometry)
        diagnostics = DiagnosticsWatcher()
        # The device appears after the node started: it must have been retrying.
        rospy.sleep(1.0)
        device = PtyDevice(port)
        self.assertTrue(wait_until_connected(device, diagnostics, 'encoder board', 1),
                        'encoder_odometry never opened %s' % port)
        self.assertTrue(odometry.wait_for_publisher(), 'no connection to wheel/odom')
        board = Board(device)
        board.boot()
        board.drive(100, 2, 2)
        self.assertTrue(odometry.wait_for_count(99), 'got %d odometry messages' % odometry.count())
        odometry.wait_until_quiet()
        # The first frame after boot is the baseline: 99 deltas of 2 counts.
        self.assertAlmostEqual(odometry.last().pose.pose.position.x, 198 * METRES_PER_COUNT, places=9)

        device.unplug()
        self.assertTrue(diagnostics.wait_for_value('encoder board', 'disconnects', lambda v: int(v) >= 1, 10.0))
        board.drive(30, 2, 2, send=False)  # the board keeps counting while the cable is out
        device.plug()
        self.assertTrue(wait_until_connected(device, diagnostics, 'encoder board', 2),
                        'encoder_odometry did not reopen %s' % port)
        before = odometry.count()
        board.drive(100, 2, 2)
        self.assertTrue(odometry.wait_for_count(before + 99), 'got %d of 99 after replug; diagnostics %s' % (
            odometry.count() - before, diagnostics.values_of('encoder_odometry')))
        odometry.wait_until_quiet()
        # Absolute counts: nothing driven while unplugged is lost.
        self.assertAlmostEqual(odometry.last().pose.pose.position.x, 458 * METRES_PER_COUNT, places=9)

        board.boot()  # counts restart at zero: no jump back
        board.drive(50, -2, 2)  # turn on the spot
        odometry.wait_until_quiet()
        last = odometry.last()
        self.assertAlmostEqual(last.pose.pose.position.x, 458 * METRES_PER_COUNT, places=6)
        expected_yaw = 49 * 4 * METRES_PER_COUNT / 0.56
        self.assertAlmostEqual(2 * math.atan2(last.pose.pose.orientation.z, last.pose.pose.orientation.w),
                               expected_yaw, places=6)
        self.assertGreater(last.pose.covariance[35], 0.0)
        self.assertTrue(diagnostics.wait_for_value('encoder board', 'board resets', lambda v: int(v) == 1, 5.0))
        self.assertTrue(diagnostics.wait_for_value('encoder board', 'missed frames', lambda v: int(v) == 30, 5.0))
        self.assertEqual(diagnostics.value('encoder board', 'crc errors'), '0')
        device.close()


if __name__ == '__main__':
    rospy.init_node('encoder_odometry_pty')
    junit_runner.run(EncoderOdometryOverPty, 'encoder_odometry_pty')
