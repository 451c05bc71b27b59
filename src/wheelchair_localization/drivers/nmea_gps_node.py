"""Node nmea_gps_driver: NMEA 0183 receiver (GlobalSat BU-353, SiRF Star IV) to
sensor_msgs/NavSatFix on `fix`, geometry_msgs/TwistWithCovarianceStamped (ENU)
on `vel` and sensor_msgs/TimeReference on `time_reference`: nmea_navsat_driver's
names, so launch files written for it work."""
from collections import namedtuple

import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import NavSatFix, TimeReference

from wheelchair_localization.drivers import node_support
from wheelchair_localization.drivers.publishers import skipped_counts, synchronous_publisher
from wheelchair_localization.drivers.nmea_gps_converter import NmeaGpsConverter
from wheelchair_localization.gps.fix_assembly import STATUS_NO_FIX
from wheelchair_localization.protocols.nmea import sirf_switch_to_nmea_command

GpsParameters = namedtuple('GpsParameters', [
    'port', 'fallback_port', 'baud', 'frame_id', 'time_ref_source', 'uere_gps_m', 'uere_sbas_m',
    'uere_rtk_float_m', 'uere_rtk_fixed_m', 'velocity_std_dev_mps', 'min_speed_for_course_mps', 'switch_sirf_to_nmea'])

# The last byte of every SiRF binary message (its end sequence is 0xB0 0xB3); never in NMEA's 7-bit ASCII.
SIRF_END = b'\xb3'
# A receiver in SiRF binary mode is told at most this often to switch back.
SIRF_SWITCH_INTERVAL_S = 5.0


def load_parameters(reader):
    # A single-frequency receiver's UERE (4-6 m; the BU-353's 2.5 m CEP is 2.1 m per axis at open sky),
    # SBAS in the datasheet's ratio (2.0 against 2.5 m CEP); velocity twice the datasheet's 0.1 m/s, as the
    # real BU-353 capture shows while still (0.24 m/s RMS). docs/defaults.md has each.
    def uere(name, default):
        return reader.number(name, default, minimum=0.0, exclusive_minimum=True, maximum=1000.0)

    return GpsParameters(
        port=reader.text('port', '/dev/wheelchair/gps'),
        fallback_port=reader.text('fallback_port', '/dev/ttyUSB0', allow_empty=True),
        baud=reader.baud('baud', 4800),
        frame_id=reader.frame_id('frame_id', 'gps_link'),
        time_ref_source=reader.text('time_ref_source', 'gps'),
        uere_gps_m=uere('uere_gps_m', 4.0),
        uere_sbas_m=uere('uere_sbas_m', 3.0),
        uere_rtk_float_m=uere('uere_rtk_float_m', 0.5),
        uere_rtk_fixed_m=uere('uere_rtk_fixed_m', 0.05),
        velocity_std_dev_mps=reader.number('velocity_std_dev_mps', 0.2, minimum=0.0, exclusive_minimum=True,
                                           maximum=100.0),
        min_speed_for_course_mps=reader.number('min_speed_for_course_mps', 0.5, minimum=0.0, maximum=100.0),
        switch_sirf_to_nmea=reader.boolean('switch_sirf_to_nmea', False))


class NmeaGpsDriver(object):
    def __init__(self, parameters):
        self.parameters = parameters
        self.converter = NmeaGpsConverter(parameters)
        self.fix_publisher = synchronous_publisher('fix', NavSatFix)
        self.velocity_publisher = synchronous_publisher('vel', TwistWithCovarianceStamped)
        self.time_publisher = synchronous_publisher('time_reference', TimeReference)
        # A line at a time: NMEA sentences end in '\n', SiRF binary messages in 0xB0 0xB3 (serial_link.py).
        self.link = node_support.open_link(parameters.port, parameters.baud, on_connect=self._on_connect,
                                           fallback_port=parameters.fallback_port, line_ends=b'\n' + SIRF_END)
        self.last_status = None
        self.published_fixes = 0
        self.sirf_switch_commands = 0
        self._last_switch_s = -SIRF_SWITCH_INTERVAL_S
        self._sirf_seen = 0
        self.clock = node_support.ClockGate('nmea_gps_driver')
        self.updater = node_support.diagnostics_updater('nmea_gps@%s' % parameters.port, 'gps', self._diagnose)

    def _on_connect(self, link):
        self.converter.forget_receiver()

    def on_bytes(self, data):
        messages = self.converter.feed(data, self.clock.stamp())
        for message in messages.fixes:
            self.fix_publisher.publish(message)
            self.last_status = message.status.status
            self.published_fixes += 1
        for message in messages.velocities:
            self.velocity_publisher.publish(message)
        for message in messages.times:
            self.time_publisher.publish(message)
        parser = self.converter.parser
        if parser.sirf_binary > self._sirf_seen:
            self._sirf_seen = parser.sirf_binary
            self._on_sirf_binary()

    def _on_sirf_binary(self):
        if not self.parameters.switch_sirf_to_nmea:
            rospy.logwarn_throttle(30, 'GPS sends SiRF binary, not NMEA: set ~switch_sirf_to_nmea to switch it back')
            return
        now_s = rospy.get_time()
        if now_s - self._last_switch_s >= SIRF_SWITCH_INTERVAL_S:
            self._last_switch_s = now_s
            rospy.logwarn('GPS sends SiRF binary: asking it to switch back to NMEA at %d baud', self.parameters.baud)
            if self.link.write(sirf_switch_to_nmea_command(self.parameters.baud)):
                self.sirf_switch_commands += 1

    def _diagnose(self, stat):
        parser, assembler = self.converter.parser, self.converter.assembler
        if parser.binary_mode_detected and parser.sentences == 0:
            stat.summary(DiagnosticStatus.ERROR, 'receiver sends SiRF binary, not NMEA')
        elif self.last_status is None or self.last_status == STATUS_NO_FIX:
            stat.summary(DiagnosticStatus.WARN, 'no fix')
        else:
            stat.summary(DiagnosticStatus.OK, 'fix')
        node_support.report_link(stat, self.link, self.clock)
        node_support.add_counts(stat, (
            ('sentences', parser.sentences), ('bad checksums', parser.bad_checksums),
            ('parse errors', parser.parse_errors), ('garbage lines', parser.garbage_lines),
            ('non-ASCII lines', parser.non_ascii_lines), ('spliced lines', parser.spliced_lines),
            ('overlong lines', parser.overlong_lines), ('proprietary sentences', parser.proprietary),
            ('other talkers', parser.other_talkers), ('unused sentences', parser.ignored),
            ('SiRF binary messages', parser.sirf_binary),
            ('switch-to-NMEA commands sent', self.sirf_switch_commands),
            ('fixes', assembler.fixes), ('no-fix epochs', assembler.no_fixes),
            ('invalid fixes', assembler.invalid_fixes),
            ('fixes from RMC/GLL (epoch without a good GGA)', assembler.fixes_without_gga),
            ('fix messages', self.published_fixes)
        ))
        node_support.add_counts(stat, skipped_counts((self.fix_publisher, self.velocity_publisher,
                                                      self.time_publisher)))
        return stat

    def spin(self):
        node_support.read_loop(self.link, self.on_bytes, self.updater)


def main():
    node_support.run_driver('nmea_gps_driver', load_parameters, NmeaGpsDriver)
