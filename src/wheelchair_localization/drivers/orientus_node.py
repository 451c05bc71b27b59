"""Node orientus_driver: Advanced Navigation Orientus (ANPP over serial) to
sensor_msgs/Imu on `imu/data` and sensor_msgs/MagneticField on `imu/mag`,
in ENU/FLU (REP-103, REP-145)."""
from collections import namedtuple

import rospy
import yaml
from diagnostic_msgs.msg import DiagnosticStatus
from sensor_msgs.msg import Imu, MagneticField

from wheelchair_localization.calibration import calibration_file
from wheelchair_localization.drivers import node_support, read_batching
from wheelchair_localization.drivers.orientus_converter import OrientusConverter
from wheelchair_localization.parameters import ParameterError
from wheelchair_localization.drivers.publishers import publish_together, skipped_counts, synchronous_publisher
from wheelchair_localization.protocols import anpp

OrientusParameters = namedtuple('OrientusParameters', [
    'port', 'fallback_port', 'baud', 'frame_id', 'rate_hz', 'packet_timer_period_us', 'configure_device',
    'roll_pitch_std_dev_deg', 'heading_std_dev_deg', 'angular_velocity_std_dev_radps',
    'linear_acceleration_std_dev_mps2', 'magnetic_field_std_dev_tesla', 'use_device_std_dev', 'magnetic_calibration',
    'batch_delay_s'])

# The orientation standard deviations change slowly: a tenth of the IMU rate is plenty.
STD_DEV_RATE_DIVISOR = 10


def load_magnetic_calibration(path):
    """magcal's YAML (hard iron in tesla after conversion), or None without a file."""
    if not path:
        return None
    try:
        return calibration_file.load_calibration(path)
    except (OSError, ValueError, yaml.YAMLError) as error:
        raise ParameterError('parameter ~magnetic_calibration_file: %s' % error)


def load_parameters(reader):
    # Standard deviations from the Orientus datasheet: roll/pitch 0.6 and heading 1.0 deg dynamic; the
    # sensors' noise densities over their bandwidths (gyro 0.08 deg/s, accelerometer 2 mg, magnetometer
    # 2.2 mG) times 2.5 for a chair's vibration and its motors' fields. docs/defaults.md has each.
    parameters = OrientusParameters(
        port=reader.text('port', '/dev/wheelchair/imu'),
        fallback_port=reader.text('fallback_port', '/dev/ttyUSB0', allow_empty=True),
        baud=reader.baud('baud', 115200),
        frame_id=reader.frame_id('frame_id', 'imu_link'),
        rate_hz=reader.number('rate_hz', 100.0, minimum=1.0, maximum=1000.0),
        packet_timer_period_us=reader.number('packet_timer_period_us', 1000, minimum=100, maximum=65535,
                                             integer=True),
        configure_device=reader.boolean('configure_device', True),
        roll_pitch_std_dev_deg=reader.number('roll_pitch_std_dev_deg', 0.6, minimum=0.0, exclusive_minimum=True,
                                             maximum=180.0),
        heading_std_dev_deg=reader.number('heading_std_dev_deg', 1.0, minimum=0.0, exclusive_minimum=True,
                                          maximum=180.0),
        angular_velocity_std_dev_radps=reader.number('angular_velocity_std_dev_radps', 0.0035, minimum=0.0,
                                                     exclusive_minimum=True, maximum=10.0),
        linear_acceleration_std_dev_mps2=reader.number('linear_acceleration_std_dev_mps2', 0.05, minimum=0.0,
                                                       exclusive_minimum=True, maximum=100.0),
        magnetic_field_std_dev_tesla=reader.number('magnetic_field_std_dev_tesla', 5e-7, minimum=0.0,
                                                   exclusive_minimum=True, maximum=1e-3),
        use_device_std_dev=reader.boolean('use_device_std_dev', True),
        magnetic_calibration=load_magnetic_calibration(reader.text('magnetic_calibration_file', '', allow_empty=True)),
        batch_delay_s=read_batching.read_batch_delay(reader))
    if parameters.configure_device and line_load_fraction(parameters.rate_hz, parameters.baud) > 0.9:
        raise ParameterError('parameter ~rate_hz: %g Hz needs %.0f%% of a %d baud line; lower ~rate_hz or raise '
                             '~baud (and the device\'s baud rate) so it stays below 90%%' % (
                                 parameters.rate_hz, 100 * line_load_fraction(parameters.rate_hz, parameters.baud),
                                 parameters.baud))
    return parameters


# Per sample the driver asks for status (23), Euler angles (39) and raw sensors
# (28): 79 bytes with headers, where the system state packet (20) alone is 105.
# At the factory 115200 baud that carries up to ~140 Hz; above, raise the baud.
SAMPLE_PACKET_IDS = (anpp.ID_STATUS, anpp.ID_EULER, anpp.ID_RAW_SENSORS)
_PACKET_BYTES = {anpp.ID_STATUS: 9, anpp.ID_EULER: 17, anpp.ID_RAW_SENSORS: 53, anpp.ID_EULER_STD_DEV: 17}
BITS_PER_BYTE_ON_LINE = 10  # 8N1: start and stop bit


def line_load_fraction(rate_hz, baud):
    """The share of the line the configured packets take."""
    bytes_per_sample = sum(_PACKET_BYTES[i] for i in SAMPLE_PACKET_IDS) + \
        _PACKET_BYTES[anpp.ID_EULER_STD_DEV] / float(STD_DEV_RATE_DIVISOR)
    return rate_hz * bytes_per_sample * BITS_PER_BYTE_ON_LINE / float(baud)


def configuration_packets(rate_hz, packet_timer_period_us):
    """What the driver sends on every (re)connect: the timer, the periods, and a request."""
    ticks = max(1, int(round(1e6 / (packet_timer_period_us * rate_hz))))
    periods = {packet_id: ticks for packet_id in SAMPLE_PACKET_IDS}
    periods[anpp.ID_EULER_STD_DEV] = ticks * STD_DEV_RATE_DIVISOR
    return [anpp.encode_packet_timer_period(packet_timer_period_us), anpp.encode_packet_periods(periods),
            anpp.encode_request([anpp.ID_DEVICE_INFORMATION, anpp.ID_STATUS])]


class OrientusDriver(object):
    def __init__(self, parameters):
        self.parameters = parameters
        self.converter = OrientusConverter(parameters, on_refused=self._on_refused)
        # Synchronous, in the read loop (publishers.py): no queue to overflow when a read carries a burst.
        self.imu_publisher = synchronous_publisher('imu/data', Imu)
        self.mag_publisher = synchronous_publisher('imu/mag', MagneticField)
        self.link = node_support.open_link(parameters.port, parameters.baud, on_connect=self._on_connect,
                                           fallback_port=parameters.fallback_port)
        self.published = 0
        self.clock = node_support.ClockGate('orientus_driver')
        self.updater = node_support.diagnostics_updater('orientus@%s' % parameters.port, 'orientus', self._diagnose)

    def _on_connect(self, link):
        self.converter.discard_partial()
        if self.parameters.configure_device:
            for packet in configuration_packets(self.parameters.rate_hz, self.parameters.packet_timer_period_us):
                link.write(packet)

    @staticmethod
    def _on_refused(packet_id, result):
        rospy.logwarn('orientus refused packet %d (result %d)', packet_id, result)

    def on_bytes(self, data):
        imu_messages, magnetic_messages = self.converter.feed(
            data, self.clock.stamp(), magnetic_wanted=self.mag_publisher.get_num_connections() > 0)
        publish_together(self.imu_publisher, imu_messages)
        self.published += len(imu_messages)
        publish_together(self.mag_publisher, magnetic_messages)
        converter = self.converter
        self.link.wake_after(*read_batching.wake_bytes(self.parameters.batch_delay_s, converter.sample_period_s,
                                                       converter.bytes_per_sample, converter.bytes_into_next_sample))

    def _diagnose(self, stat):
        converter = self.converter
        assembler, decoder, interpreter = converter.assembler, converter.decoder, converter.interpreter
        flags = anpp.active_status_flags(assembler.system_status)
        serious = [f for f in flags if 'failure' in f or 'over range' in f]
        if serious:
            stat.summary(DiagnosticStatus.ERROR, ', '.join(serious))
        elif flags:
            stat.summary(DiagnosticStatus.WARN, ', '.join(flags))
        else:
            stat.summary(DiagnosticStatus.OK, 'streaming')
        node_support.report_link(stat, self.link, self.clock)
        stat.add('system status', '0x%04x' % assembler.system_status)
        stat.add('filter status', '0x%04x' % assembler.filter_status)
        stat.add('orientation initialised', bool(assembler.filter_status & anpp.FILTER_STATUS_ORIENTATION_INITIALISED))
        stat.add('heading initialised', bool(assembler.filter_status & anpp.FILTER_STATUS_HEADING_INITIALISED))
        if converter.device_information is not None:
            stat.add('device id', converter.device_information.device_id)
            stat.add('serial number', converter.device_information.serial_number.hex())
        node_support.add_counts(stat, (
            ('packets', decoder.packets), ('crc errors', decoder.crc_errors),
            ('header lrc errors', decoder.lrc_errors), ('bytes skipped', decoder.bytes_skipped),
            ('unknown packet ids', interpreter.unknown_ids), ('bad packet lengths', interpreter.bad_lengths),
            ('imu published', self.published),
            ('dropped: sensor failure', assembler.dropped_failure),
            ('dropped: over range', assembler.dropped_over_range),
            ('dropped: orientation not initialised', assembler.dropped_not_initialised),
            ('dropped: not finite', assembler.dropped_not_finite),
            ('magnetometer samples dropped', assembler.magnetic_dropped)
        ))
        node_support.add_counts(stat, skipped_counts((self.imu_publisher, self.mag_publisher)))
        return stat

    def spin(self):
        node_support.read_loop(self.link, self.on_bytes, self.updater)


def main():
    node_support.run_driver('orientus_driver', load_parameters, OrientusDriver)
