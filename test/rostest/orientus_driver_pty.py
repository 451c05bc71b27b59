#!/usr/bin/env python3
"""orientus_driver end to end over a pseudo-terminal: the driver configures the
device, the real ANPP capture and synthetic packets become imu/data in ENU/FLU,
flagged samples are dropped, and an unplugged device is recovered."""
import math
import struct
import unittest

import rospy
from sensor_msgs.msg import Imu, MagneticField

import junit_runner
from driver_test_support import DiagnosticsWatcher, TopicCollector, wait_for
from wheelchair_localization.protocols import anpp
from wheelchair_localization.sim.pty_device import PtyDevice
from wheelchair_localization.shared_data import shared_data_file


def system_state(system_status=0, filter_status=0x5, roll=0.0, pitch=0.0, heading=0.0):
    return anpp.encode_packet(anpp.ID_SYSTEM_STATE, struct.pack(
        '<HHIIddd16f', system_status, filter_status, 0, 0, 0.0, 0.0, 0.0, *([0.0] * 7 + [roll, pitch, heading]
                                                                            + [0.0] * 6)))


def raw_sensors(gyro_frd=(0.0, 0.0, 0.1), accel_frd=(0.0, 0.0, -9.81), mag_mgauss=(200.0, 0.0, 400.0)):
    return anpp.encode_packet(anpp.ID_RAW_SENSORS, struct.pack('<12f', *(accel_frd + gyro_frd + mag_mgauss
                                                                         + (30.0, 101325.0, 30.0))))


def slave_state(device):
    """What a failed wait reports about the pty (an open flake, see the issue notes): the slave's canonical
    mode, the bytes waiting on it and the processes holding it."""
    import fcntl
    import os
    import termios
    try:
        fd = os.open(device.slave_name, os.O_RDONLY | os.O_NOCTTY | os.O_NONBLOCK)
        try:
            canonical = bool(termios.tcgetattr(fd)[3] & termios.ICANON)
            waiting = struct.unpack('i', fcntl.ioctl(fd, termios.FIONREAD, b'\0\0\0\0'))[0]
        finally:
            os.close(fd)
    except (OSError, TypeError) as error:
        return 'slave %s: %s' % (device.slave_name, error)
    holders = []
    for pid in filter(str.isdigit, os.listdir('/proc')):
        try:
            if any(os.readlink('/proc/%s/fd/%s' % (pid, fd_name)) == device.slave_name
                   for fd_name in os.listdir('/proc/%s/fd' % pid)):
                with open('/proc/%s/cmdline' % pid) as cmdline:
                    holders.append('%s %s' % (pid, cmdline.read().replace('\0', ' ')[:80]))
        except OSError:
            continue
    return 'slave %s canonical %s, %d bytes waiting, held by %s' % (device.slave_name, canonical, waiting, holders)


def read_configuration(device):
    decoder = anpp.AnppDecoder()
    packets = []
    wait_for(lambda: packets.extend(decoder.feed(device.read(0.05))) or len(packets) >= 3, 5.0)
    return {p.packet_id: p.data for p in packets}


class OrientusOverPty(unittest.TestCase):
    """The tests run in name order on one device and one driver."""

    @classmethod
    def setUpClass(cls):
        cls.imu = TopicCollector('/imu/data', Imu)
        cls.mag = TopicCollector('/imu/mag', MagneticField)
        cls.diagnostics = DiagnosticsWatcher()
        cls.device = PtyDevice(rospy.get_param('~port'))
        assert cls.device.wait_until_opened(10.0), 'the driver never opened its port'
        cls.configuration = read_configuration(cls.device)
        assert cls.imu.wait_for_publisher() and cls.mag.wait_for_publisher(), 'no connection to the driver'

    @classmethod
    def tearDownClass(cls):
        cls.device.close()

    def why_nothing_arrived(self):
        driver = self.diagnostics.values_of('orientus')
        return 'no imu/data: driver %s; %s' % (
            {k: driver.get(k) for k in ('connected', 'connects', 'bytes read', 'packets', 'crc errors',
                                        'imu published', 'dropped: orientation not initialised')},
            slave_state(self.device))

    def test_1_the_driver_configures_the_device(self):
        self.assertEqual(self.configuration.get(anpp.ID_PACKET_TIMER_PERIOD), struct.pack('<BBH', 0, 1, 1000))
        periods = self.configuration.get(anpp.ID_PACKET_PERIODS, b'')
        for packet_id in (anpp.ID_STATUS, anpp.ID_EULER, anpp.ID_RAW_SENSORS):  # 200 Hz of 1 ms ticks
            self.assertIn(struct.pack("<BI", packet_id, 5), periods)

    def test_2_real_capture(self):
        capture_path, reason = shared_data_file('anpp', 'boreas_d90.anpp')
        if capture_path is None:
            self.skipTest(reason)
        before = self.imu.count()
        with open(capture_path, 'rb') as capture:
            self.device.write(capture.read(), baud=115200)  # as the device sends it, not in one burst
        self.imu.wait_for_count(before + 282, 10.0)
        self.assertEqual(self.imu.count(), before + 282)  # the first raw packet precedes any state
        resting = self.imu.last()
        self.assertAlmostEqual(resting.linear_acceleration.z, 9.79, delta=0.05)  # FLU: up is +
        self.assertEqual(self.mag.count(), 0)  # the capture's magnetometers are NaN
        self.assertTrue(self.diagnostics.wait_for_value('orientus', 'crc errors', lambda v: v == '0', 5.0))

    def test_3_conversion_and_dropouts(self):
        before, mag_before = self.imu.count(), self.mag.count()
        # Facing east (heading 90 deg) is ENU yaw 0; a yaw rate clockwise seen from above (FRD +z) is -z in FLU.
        self.device.write(system_state(heading=math.pi / 2) + raw_sensors())
        self.assertTrue(self.imu.wait_for_count(before + 1), self.why_nothing_arrived())
        east = self.imu.last()
        self.assertAlmostEqual(2 * math.atan2(east.orientation.z, east.orientation.w), 0.0, places=5)
        self.assertAlmostEqual(east.angular_velocity.z, -0.1, places=6)
        self.assertTrue(self.mag.wait_for_count(mag_before + 1))
        self.assertAlmostEqual(self.mag.last().magnetic_field.z, -4e-5, places=9)

        # Gyroscope over range (vibration on brick paving): not published as good data.
        self.device.write(system_state(system_status=1 << 7) + raw_sensors())
        self.assertTrue(self.diagnostics.wait_for_value('orientus', 'dropped: over range', lambda v: v == '1', 5.0))
        self.assertEqual(self.imu.count(), before + 1)

    def test_4_an_unplugged_device_is_recovered_and_reconfigured(self):
        before = self.imu.count()
        self.device.unplug()
        self.assertTrue(self.diagnostics.wait_for_value('orientus', 'disconnects', lambda v: int(v) >= 1, 10.0))
        self.device.plug()
        self.assertTrue(self.device.wait_until_opened(10.0))
        self.assertIn(anpp.ID_PACKET_PERIODS, read_configuration(self.device), 'not reconfigured after replug')
        self.device.write(system_state() + raw_sensors())
        self.assertTrue(self.imu.wait_for_count(before + 1), self.why_nothing_arrived())


if __name__ == '__main__':
    rospy.init_node('orientus_driver_pty')
    junit_runner.run(OrientusOverPty, 'orientus_driver_pty')
