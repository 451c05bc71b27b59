"""Node nmea_gps_driver: NMEA 0183 receiver (GlobalSat BU-353, SiRF Star IV) to
sensor_msgs/NavSatFix on `fix`, geometry_msgs/TwistWithCovarianceStamped (ENU)
on `vel` and sensor_msgs/TimeReference on `time_reference`: nmea_navsat_driver's
names, so launch files written for it work."""
from collections import namedtuple

import rospy
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import NavSatFix, NavSatStatus, TimeReference

from wheelchair_localization.drivers import node_support
from wheelchair_localization.gps.fix_assembly import STATUS_NO_FIX, FixAssembler, Fix, GpsTime, UereTable, Velocity
from wheelchair_localization.protocols.nmea import NmeaStreamParser, sirf_switch_to_nmea_command

GpsParameters = namedtuple('GpsParameters', [
    'port', 'baud', 'frame_id', 'time_ref_source', 'uere_gps_m', 'uere_sbas_m', 'uere_rtk_float_m',
    'uere_rtk_fixed_m', 'velocity_std_dev_mps', 'min_speed_for_course_mps', 'switch_sirf_to_nmea'])

# A receiver in SiRF binary mode is told at most this often to switch back.
SIRF_SWITCH_INTERVAL_S = 5.0


def load_parameters(reader):
    def uere(name, default):
        return reader.number(name, default, minimum=0.0, exclusive_minimum=True, maximum=1000.0)

    return GpsParameters(
        port=reader.text('port', '/dev/ttyUSB0'),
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
        self.parser = NmeaStreamParser()
        self.assembler = FixAssembler(
            UereTable(parameters.uere_gps_m, parameters.uere_sbas_m, parameters.uere_rtk_float_m,
                      parameters.uere_rtk_fixed_m),
            parameters.velocity_std_dev_mps, parameters.min_speed_for_course_mps)
        self.fix_publisher = rospy.Publisher('fix', NavSatFix, queue_size=10)
        self.velocity_publisher = rospy.Publisher('vel', TwistWithCovarianceStamped, queue_size=10)
        self.time_publisher = rospy.Publisher('time_reference', TimeReference, queue_size=10)
        self.link = node_support.open_link(parameters.port, parameters.baud, on_connect=self._on_connect)
        self.last_status = None
        self.published_fixes = 0
        self.sirf_switch_commands = 0
        self._last_switch_s = -SIRF_SWITCH_INTERVAL_S
        self._sirf_seen = 0
        self.clock = node_support.ClockGate('nmea_gps_driver')
        self.updater = node_support.diagnostics_updater('nmea_gps@%s' % parameters.port, 'gps', self._diagnose)

    def _on_connect(self, link):
        self.parser.discard_partial()
        self.assembler.forget_receiver()

    def on_bytes(self, data):
        stamp = self.clock.stamp()
        for sentence in self.parser.feed(data):
            for record in self.assembler.feed(sentence):
                if stamp is None:
                    continue
                if isinstance(record, Fix):
                    self._publish_fix(record, stamp)
                elif isinstance(record, Velocity):
                    self._publish_velocity(record, stamp)
                elif isinstance(record, GpsTime):
                    self._publish_time(record, stamp)
        if self.parser.sirf_binary > self._sirf_seen:
            self._sirf_seen = self.parser.sirf_binary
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

    def _publish_fix(self, fix, stamp):
        message = NavSatFix()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.status.status = fix.status
        message.status.service = NavSatStatus.SERVICE_GPS
        message.latitude, message.longitude, message.altitude = fix.latitude_deg, fix.longitude_deg, fix.altitude_m
        message.position_covariance = list(fix.covariance)
        message.position_covariance_type = fix.covariance_type
        self.fix_publisher.publish(message)
        self.last_status = fix.status
        self.published_fixes += 1

    def _publish_velocity(self, velocity, stamp):
        message = TwistWithCovarianceStamped()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.twist.twist.linear.x = velocity.east_mps
        message.twist.twist.linear.y = velocity.north_mps
        covariance = [0.0] * 36
        covariance[0] = covariance[7] = velocity.variance_m2ps2
        for i in (2, 3, 4, 5):
            covariance[7 * i] = 1e6  # not measured by a GPS
        message.twist.covariance = covariance
        self.velocity_publisher.publish(message)

    def _publish_time(self, gps_time, stamp):
        message = TimeReference()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.time_ref = rospy.Time.from_sec(gps_time.unix_time_s)
        message.source = self.parameters.time_ref_source
        self.time_publisher.publish(message)

    def _diagnose(self, stat):
        parser, assembler = self.parser, self.assembler
        if parser.binary_mode_detected and parser.sentences == 0:
            stat.summary(DiagnosticStatus.ERROR, 'receiver sends SiRF binary, not NMEA')
        elif self.last_status is None or self.last_status == STATUS_NO_FIX:
            stat.summary(DiagnosticStatus.WARN, 'no fix')
        else:
            stat.summary(DiagnosticStatus.OK, 'fix')
        node_support.report_link(stat, self.link, self.clock)
        node_support.add_counts(stat, (('sentences', parser.sentences), ('bad checksums', parser.bad_checksums),
                            ('parse errors', parser.parse_errors), ('garbage lines', parser.garbage_lines),
                            ('non-ASCII lines', parser.non_ascii_lines), ('spliced lines', parser.spliced_lines),
                            ('overlong lines', parser.overlong_lines), ('proprietary sentences', parser.proprietary),
                            ('other talkers', parser.other_talkers), ('unused sentences', parser.ignored),
                            ('SiRF binary messages', parser.sirf_binary),
                            ('switch-to-NMEA commands sent', self.sirf_switch_commands),
                            ('fixes', assembler.fixes), ('no-fix epochs', assembler.no_fixes),
                            ('invalid fixes', assembler.invalid_fixes),
                            ('fixes from RMC/GLL (epoch without a good GGA)', assembler.fixes_without_gga),
                            ('fix messages', self.published_fixes)))
        return stat

    def spin(self):
        node_support.read_loop(self.link, self.on_bytes, self.updater.update)


def main():
    node_support.run_driver('nmea_gps_driver', load_parameters, NmeaGpsDriver)
