"""Node encoder_odometry: the Galileo encoder board's counts to nav_msgs/Odometry
on `wheel/odom` (and odom -> base_link when ~publish_tf)."""
from collections import namedtuple

import rospy
import yaml
from diagnostic_msgs.msg import DiagnosticStatus
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry

from wheelchair_localization.drivers import node_support, read_batching
from wheelchair_localization.parameters import ParameterError
from wheelchair_localization.drivers.publishers import publish_together, skipped_counts, synchronous_publisher
from wheelchair_localization.drivers.encoder_odometry_converter import EncoderOdometryConverter
from wheelchair_localization.protocols import galileo

EncoderOdometryParameters = namedtuple('EncoderOdometryParameters', [
    'port', 'fallback_port', 'baud', 'frame_id', 'child_frame_id', 'publish_tf', 'counts_per_revolution',
    'encoder_wheel_diameter_m', 'wheel_base_m', 'left_diameter_factor', 'right_diameter_factor',
    'wheel_base_factor', 'left_variance_per_m', 'right_variance_per_m', 'max_wheel_speed_mps',
    'max_frame_gap_s', 'batch_delay_s'])


def load_calibration(path):
    """UMBmark results (umbmark tool's YAML): c_L, c_R, E_b and optional variance coefficients."""
    if not path:
        return {}
    try:
        with open(path) as calibration_file:
            calibration = yaml.safe_load(calibration_file) or {}
    except (OSError, yaml.YAMLError) as error:
        raise ParameterError('parameter ~calibration_file: cannot read %s (%s)' % (path, error))
    if not isinstance(calibration, dict):
        raise ParameterError('parameter ~calibration_file: %s holds no mapping' % path)
    names = {'c_L': 'left_diameter_factor', 'c_R': 'right_diameter_factor', 'E_b': 'wheel_base_factor',
             'left_variance_per_m': 'left_variance_per_m', 'right_variance_per_m': 'right_variance_per_m'}
    return {names[key]: value for key, value in calibration.items() if key in names}


def load_parameters(reader):
    # US Digital H1: 32 cycles x4 = 128 counts; 4.9 in skate wheels; the C300's 0.56 m track and twice its
    # 2 m/s top speed as the plausibility limit. docs/defaults.md has each.
    calibration = load_calibration(reader.text('calibration_file', '', allow_empty=True))

    def factor(name):
        return reader.number(name, calibration.get(name, 1.0), minimum=0.5, maximum=2.0)

    def variance(name):
        return reader.number(name, calibration.get(name, 1e-4), minimum=0.0, maximum=1.0)

    return EncoderOdometryParameters(
        port=reader.text('port', '/dev/wheelchair/encoders'),
        fallback_port=reader.text('fallback_port', '/dev/ttyACM0', allow_empty=True),
        baud=reader.baud('baud', 115200),
        frame_id=reader.frame_id('frame_id', 'odom'),
        child_frame_id=reader.frame_id('child_frame_id', 'base_link'),
        publish_tf=reader.boolean('publish_tf', False),
        counts_per_revolution=reader.number('counts_per_revolution', 128, minimum=1, maximum=1 << 20, integer=True),
        encoder_wheel_diameter_m=reader.number('encoder_wheel_diameter_m', 0.12446, minimum=0.0,
                                               exclusive_minimum=True, maximum=2.0),
        wheel_base_m=reader.number('wheel_base_m', 0.56, minimum=0.0, exclusive_minimum=True, maximum=5.0),
        left_diameter_factor=factor('left_diameter_factor'),
        right_diameter_factor=factor('right_diameter_factor'),
        wheel_base_factor=factor('wheel_base_factor'),
        left_variance_per_m=variance('left_variance_per_m'),
        right_variance_per_m=variance('right_variance_per_m'),
        max_wheel_speed_mps=reader.number('max_wheel_speed_mps', 4.0, minimum=0.0, exclusive_minimum=True,
                                          maximum=50.0),
        max_frame_gap_s=reader.number('max_frame_gap_s', 1.0, minimum=0.0, exclusive_minimum=True, maximum=60.0),
        batch_delay_s=read_batching.read_batch_delay(reader))


class EncoderOdometryDriver(object):
    def __init__(self, parameters):
        self.parameters = parameters
        self.converter = EncoderOdometryConverter(parameters, on_boot=self._check_boot)
        self.link = node_support.open_link(parameters.port, parameters.baud, on_connect=self._on_connect,
                                           fallback_port=parameters.fallback_port)
        # Synchronous, in the read loop (publishers.py): a burst of frames (after a stall, a replug) cannot
        # overflow a queue (rospy's queue of 50 lost 1 to 6 of a burst of 100 on a loaded machine).
        self.publisher = synchronous_publisher('wheel/odom', Odometry)
        self.tf_broadcaster = None
        if parameters.publish_tf:
            import tf2_ros  # only then: it costs every driver 5 MB (issue 17)
            self.tf_broadcaster = tf2_ros.TransformBroadcaster()
        self.updater = node_support.diagnostics_updater('galileo_encoders@%s' % parameters.port, 'encoder board',
                                                        self._diagnose)
        self.published = 0
        self.clock = node_support.ClockGate('encoder_odometry')

    def _on_connect(self, link):
        self.converter.discard_partial()

    def on_bytes(self, data):
        converter = self.converter
        messages = converter.feed(data, self.clock.stamp())
        publish_together(self.publisher, messages)
        self.published += len(messages)
        if self.tf_broadcaster is not None:
            for message in messages:
                self._broadcast(message.to_message())
        self.link.wake_after(*read_batching.wake_bytes(self.parameters.batch_delay_s, converter.frame_period_s,
                                                       galileo.COUNTS_FRAME_SIZE, converter.bytes_into_next_frame))

    def _check_boot(self, boot):
        rospy.loginfo('encoder board booted: protocol %d, %d counts/rev, %d us period', boot.protocol_version,
                      boot.counts_per_revolution, boot.period_us)
        if boot.counts_per_revolution != self.parameters.counts_per_revolution:
            rospy.logwarn('encoder board counts %d per revolution but ~counts_per_revolution is %d',
                          boot.counts_per_revolution, self.parameters.counts_per_revolution)

    def _broadcast(self, message):
        transform = TransformStamped()
        transform.header = message.header
        transform.child_frame_id = message.child_frame_id
        transform.transform.translation.x = message.pose.pose.position.x
        transform.transform.translation.y = message.pose.pose.position.y
        transform.transform.rotation = message.pose.pose.orientation
        self.tf_broadcaster.sendTransform(transform)

    def _diagnose(self, stat):
        stat.summary(DiagnosticStatus.OK, 'counting')
        if node_support.report_link(stat, self.link, self.clock):
            if self.converter.tracker.implausible or self.converter.decoder.crc_errors:
                stat.summary(DiagnosticStatus.WARN, 'rejected frames or deltas (see counts)')
        tracker, decoder = self.converter.tracker, self.converter.decoder
        node_support.add_counts(stat, (
            ('frames decoded', decoder.frames_decoded), ('crc errors', decoder.crc_errors),
            ('bytes skipped', decoder.bytes_skipped), ('missed frames', tracker.missed_frames),
            ('duplicate frames', tracker.duplicates), ('board resets', tracker.resets),
            ('implausible deltas', tracker.implausible), ('long gaps', tracker.long_gaps),
            ('odometry published', self.published),
            ('distance travelled (m)', '%.3f' % self.converter.odometry.distance_m)
        ))
        node_support.add_counts(stat, skipped_counts((self.publisher,)))
        return stat

    def spin(self):
        node_support.read_loop(self.link, self.on_bytes, self.updater)


def main():
    node_support.run_driver('encoder_odometry', load_parameters, EncoderOdometryDriver)
