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
from driver_test_support import DiagnosticsWatcher, TopicCollector, wait_for
from wheelchair_localization.sim.pty_device import PtyDevice
from wheelchair_localization.shared_data import shared_data_file

BAUD = 4800


def sentence(body):
    return ('$%s*%02X\r\n' % (body, pynmea2.NMEASentence.checksum(body))).encode('ascii')


SYNTHETIC_EPOCH = (sentence('GPGGA,120000.000,4807.0380,N,01131.0000,E,1,08,0.9,545.4,M,46.9,M,,')
                   + sentence('GPRMC,120000.000,A,4807.0380,N,01131.0000,E,5.0,90.0,141226,,,A'))


class NmeaGpsOverPty(unittest.TestCase):
    def test_capture_garbage_no_fix_binary_and_replug(self):
        port = rospy.get_param('~port')
        fixes = TopicCollector('/fix', NavSatFix)
        velocities = TopicCollector('/vel', TwistWithCovarianceStamped)
        times = TopicCollector('/time_reference', TimeReference)
        diagnostics = DiagnosticsWatcher()
        device = PtyDevice(port)
        self.assertTrue(device.wait_until_opened(10.0))

        self.assertTrue(all(c.wait_for_publisher() for c in (fixes, velocities, times)), 'no connection to the driver')
        log_path, reason = shared_data_file('nmea', 'bu353s4.log')
        if log_path is not None:
            with open(log_path, 'rb') as log:
                device.write(log.read(), baud=BAUD)
            self.assertTrue(fixes.wait_for_count(25, 10.0), 'got %d of 25 fixes' % fixes.count())
            first = fixes.messages[0]
            self.assertAlmostEqual(first.latitude, -37.784788333, places=7)
            self.assertAlmostEqual(first.longitude, 175.314896667, places=7)
            self.assertAlmostEqual(first.altitude, 83.6, places=2)  # above the ellipsoid
            self.assertEqual(first.status.status, NavSatStatus.STATUS_FIX)
            self.assertAlmostEqual(first.position_covariance[0], (1.1 * 4.0) ** 2, places=6)
        else:
            rospy.logwarn('real NMEA capture skipped: %s', reason)
        count = fixes.count()

        device.write(b'\xff\xfe$GPGGA,12*00\r\n' + sentence('GPGGA,120001.000,,,,,0,00,,,M,,M,,'), baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 1))
        self.assertEqual(fixes.last().status.status, NavSatStatus.STATUS_NO_FIX)
        self.assertTrue(math.isnan(fixes.last().latitude))

        device.write(SYNTHETIC_EPOCH, baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 2))
        self.assertEqual(fixes.last().status.status, NavSatStatus.STATUS_FIX)
        self.assertTrue(velocities.wait_for_count(1) and times.wait_for_count(1))
        self.assertAlmostEqual(velocities.last().twist.twist.linear.x, 5.0 * 1852 / 3600, places=6)
        self.assertAlmostEqual(times.last().time_ref.to_sec(), 1797249600.0, places=3)  # 2026-12-14 12:00 UTC

        # A receiver left in SiRF binary mode: the driver tells it to speak NMEA again.
        device.write(b'\xa0\xa2\x00\x02\x84\x00\x00\x84\xb0\xb3' * 3, baud=BAUD)
        commands = []
        self.assertTrue(wait_for(lambda: commands.append(device.read(0.05)) or b'\xa0\xa2\x00\x18\x81'
                                 in b''.join(commands), 5.0), 'no switch-to-NMEA command')

        device.unplug()
        self.assertTrue(diagnostics.wait_for_value('gps', 'disconnects', lambda v: int(v) >= 1, 10.0))
        device.plug()
        self.assertTrue(device.wait_until_opened(10.0))
        device.write(SYNTHETIC_EPOCH, baud=BAUD)
        self.assertTrue(fixes.wait_for_count(count + 3), 'no fix after replug')
        self.assertTrue(diagnostics.wait_for_value('gps', 'bad checksums', lambda v: int(v) >= 1, 5.0))
        device.close()


if __name__ == '__main__':
    rospy.init_node('nmea_gps_driver_pty')
    junit_runner.run(NmeaGpsOverPty, 'nmea_gps_driver_pty')
