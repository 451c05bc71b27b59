#!/usr/bin/env python3
"""nmea_gps_driver end to end over a pseudo-terminal at the BU-353's 4800 baud
pacing: the real capture becomes NavSatFix, vel and time_reference; garbage and
no-fix epochs are handled; SiRF binary is answered with the switch-to-NMEA
command; the device is unplugged and replugged mid-stream."""
import math
import unittest

import pynmea2
import rospy
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import NavSatFix, NavSatStatus, TimeReference

import junit_runner
from driver_test_support import DiagnosticsWatcher, TopicCollector, wait_for, wait_until_connected
from wheelchair_localization.sim.pty_device import PtyDevice
from wheelchair_localization.shared_data import shared_data_file

BAUD = 4800


def sentence(body):
    return ('$%s*%02X\r\n' % (body, pynmea2.NMEASentence.checksum(body))).encode('ascii')


SYNTHETIC_EPOCH = (sentence('GPGGA,120000.000,4807.0380,N,01131.0000,E,1,08,0.9,545.4,M,46.9,M,,')
                   + sentence('GPRMC,120000.000,A,4807.0380,N,01131.0000,E,5.0,90.0,141226,,,A'))


class NmeaGpsOverPty(unittest.TestCase):
    """The tests run in name order on one device and one driver."""

    @classmethod
    def setUpClass(cls):
        cls.fixes = TopicCollector('/fix', NavSatFix)
        cls.velocities = TopicCollector('/vel', TwistWithCovarianceStamped)
        cls.times = TopicCollector('/time_reference', TimeReference)
        cls.diagnostics = DiagnosticsWatcher()
        cls.device = PtyDevice(rospy.get_param('~port'))
        assert wait_until_connected(cls.device, cls.diagnostics, 'gps', 1), 'the driver never opened its port'
        assert all(c.wait_for_publisher() for c in (cls.fixes, cls.velocities, cls.times)), \
            'no connection to the driver'

    @classmethod
    def tearDownClass(cls):
        cls.device.close()

    def test_1_real_capture(self):
        log_path, reason = shared_data_file('nmea', 'bu353s4.log')
        if log_path is None:
            self.skipTest(reason)
        fixes, device = self.fixes, self.device
        count = fixes.count()
        with open(log_path, 'rb') as log:
            device.write(log.read(), baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 25, 10.0), 'got %d of 25 fixes' % (fixes.count() - count))
        first = fixes.messages[count]
        self.assertAlmostEqual(first.latitude, -37.784788333, places=7)
        self.assertAlmostEqual(first.longitude, 175.314896667, places=7)
        self.assertAlmostEqual(first.altitude, 83.6, places=2)  # above the ellipsoid
        self.assertEqual(first.status.status, NavSatStatus.STATUS_FIX)
        self.assertAlmostEqual(first.position_covariance[0], (1.1 * 4.0) ** 2, places=6)

    def test_2_garbage_and_no_fix_then_a_fix_with_velocity_and_time(self):
        fixes, device = self.fixes, self.device
        count, velocity_count, time_count = fixes.count(), self.velocities.count(), self.times.count()
        device.write(b'\xff\xfe$GPGGA,12*00\r\n' + sentence('GPGGA,120001.000,,,,,0,00,,,M,,M,,'), baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 1))
        self.assertEqual(fixes.last().status.status, NavSatStatus.STATUS_NO_FIX)
        self.assertTrue(math.isnan(fixes.last().latitude))
        self.assertTrue(self.diagnostics.wait_for_value('gps', 'bad checksums', lambda v: int(v) >= 1, 5.0))

        device.write(SYNTHETIC_EPOCH, baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 2))
        self.assertEqual(fixes.last().status.status, NavSatStatus.STATUS_FIX)
        self.assertTrue(self.velocities.wait_for_count(velocity_count + 1) and
                        self.times.wait_for_count(time_count + 1))
        self.assertAlmostEqual(self.velocities.last().twist.twist.linear.x, 5.0 * 1852 / 3600, places=6)
        self.assertAlmostEqual(self.times.last().time_ref.to_sec(), 1797249600.0, places=3)  # 2026-12-14 12:00 UTC
        # Every subscriber here reads: nothing skipped, and the count is reported.
        self.assertTrue(self.diagnostics.wait_for_value(
            'gps', 'messages skipped for a subscriber not reading (/fix)', lambda v: v == '0', 5.0))

    def test_3_sirf_binary_is_answered_with_switch_to_nmea(self):
        # A receiver left in SiRF binary mode: the driver tells it to speak NMEA again.
        device = self.device
        device.write(b'\xa0\xa2\x00\x02\x84\x00\x00\x84\xb0\xb3' * 3, baud=BAUD)
        commands = []
        self.assertTrue(wait_for(lambda: commands.append(device.read(0.05)) or b'\xa0\xa2\x00\x18\x81'
                                 in b''.join(commands), 5.0), 'no switch-to-NMEA command')

    def test_4_an_unplugged_device_is_recovered(self):
        fixes, device = self.fixes, self.device
        count = fixes.count()
        connects = int(self.diagnostics.value('gps', 'connects'))
        device.unplug()
        self.assertTrue(self.diagnostics.wait_for_value('gps', 'disconnects', lambda v: int(v) >= 1, 10.0))
        device.plug()
        self.assertTrue(wait_until_connected(device, self.diagnostics, 'gps', connects + 1))
        device.write(SYNTHETIC_EPOCH, baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 1), 'no fix after replug')


if __name__ == '__main__':
    rospy.init_node('nmea_gps_driver_pty')
    junit_runner.run(NmeaGpsOverPty, 'nmea_gps_driver_pty')
