"""The Orientus' ANPP bytes to sensor_msgs/Imu and MagneticField in ENU/FLU,
without ROS I/O: what orientus_driver publishes, and what an in-process
simulated run records (sim/offline_run.py). Messages are WireMessages (their
bytes; the genpy form by to_message())."""
import collections
import functools
import math

from genpy import Duration

from wheelchair_localization.calibration.calibration_file import apply_to_sample
from wheelchair_localization.drivers.wire_messages import imu_layout, magnetic_field_layout
from wheelchair_localization.imu.orientus_sample import OrientusSampleAssembler
from wheelchair_localization.protocols import anpp


def _diagonal(variances):
    matrix = [0.0] * 9
    for i, variance in enumerate(variances):
        matrix[4 * i] = variance
    return matrix


def _seconds_between(earlier, later):
    """(later - earlier).to_sec() of two rospy/genpy times, without making the Duration (per sample)."""
    whole_s, nanoseconds = divmod((later.secs - earlier.secs) * 1000000000 + later.nsecs - earlier.nsecs, 1000000000)
    return float(whole_s) + float(nanoseconds) / 1e9


@functools.lru_cache(maxsize=8)
def _isotropic(variance):
    """The 3x3 covariance variance * I, row-major: the same few (datasheet) variances at every sample."""
    return tuple(_diagonal((variance,) * 3))


class OrientusConverter(object):
    """`parameters`: an OrientusParameters (orientus_node.load_parameters). `on_refused(packet_id, result)`
    hears of configuration packets the device refused."""

    def __init__(self, parameters, on_refused=None):
        self.parameters = parameters
        self.decoder = anpp.AnppDecoder()
        self.interpreter = anpp.PacketInterpreter()
        self.assembler = OrientusSampleAssembler(
            math.radians(parameters.roll_pitch_std_dev_deg), math.radians(parameters.heading_std_dev_deg),
            parameters.angular_velocity_std_dev_radps, parameters.linear_acceleration_std_dev_mps2,
            parameters.magnetic_field_std_dev_tesla, parameters.use_device_std_dev)
        self.device_information = None
        self.on_refused = on_refused or (lambda packet_id, result: None)
        # Learnt from the reads (a device left configured by someone else may send at another rate than
        # ~rate_hz); ~rate_hz until then.
        self.sample_period_s = 1.0 / parameters.rate_hz
        self.imu_layout = imu_layout(parameters.frame_id)
        self.magnetic_layout = magnetic_field_layout(parameters.frame_id)
        self._last_read_stamp = None
        self._bytes_since_sample = 0  # of the packets decoded since the last sample
        self._sample_count_seen = 0
        self._sample_sizes = collections.deque(maxlen=4)  # bytes from one sample to the next, recently

    def discard_partial(self):
        self.decoder.discard_partial()
        self._bytes_since_sample = 0
        self._sample_count_seen = 0  # the first sample after a cut says nothing of a sample's size
        self._last_read_stamp = None

    @property
    def bytes_into_next_sample(self):
        """Bytes of the sample in progress received so far."""
        return self._bytes_since_sample + self.decoder.pending_bytes

    @property
    def bytes_per_sample(self):
        """Bytes from one sample to the next (the smallest of the last few: the device adds other packets
        now and then); 0 until two samples have been seen."""
        return min(self._sample_sizes) if self._sample_sizes else 0

    def feed(self, data, stamp, magnetic_wanted=True):
        """(imu messages, magnetic field messages) the bytes complete; the last sample is stamped `stamp`
        (when the bytes were read), each earlier one a sample period (1/~rate_hz) before the next. With
        stamp None (no clock yet) the packets still update the device's state but no message is made.
        magnetic_wanted False (nobody subscribes imu/mag): no magnetic field message is made."""
        imu_messages, magnetic_messages = [], []
        magnetic_sample_index = []  # of each magnetic message: the sample it belongs to
        for packet in self.decoder.feed(data):
            self._bytes_since_sample += anpp.HEADER_SIZE + len(packet.data)
            record = self.interpreter.interpret(packet)
            if record is None:
                continue
            kind = type(record)
            if kind is anpp.DeviceInformation:
                self.device_information = record
                continue
            if kind is anpp.Acknowledge and record.result != 0:
                self.on_refused(record.packet_id, record.result)
                continue
            sample, magnetic = self.assembler.feed(record)
            if sample is not None:
                if self._sample_count_seen:
                    self._sample_sizes.append(self._bytes_since_sample)
                self._sample_count_seen += 1
                self._bytes_since_sample = 0
            if stamp is None:
                continue
            if magnetic is not None and magnetic_wanted:
                magnetic_messages.append(self.magnetic_message(magnetic, stamp))
                magnetic_sample_index.append(len(imu_messages))
            if sample is not None:
                imu_messages.append(self.imu_message(sample, stamp))
        if imu_messages:
            self._learn_period(stamp, len(imu_messages))
        if len(imu_messages) > 1 or len(magnetic_messages) > 1:
            self._date_back(imu_messages, range(len(imu_messages)), stamp, len(imu_messages))
            self._date_back(magnetic_messages, magnetic_sample_index, stamp, len(imu_messages))
        return imu_messages, magnetic_messages

    # How fast the learnt period follows the reads: a read's interval is only as good as its wake-up's timing.
    PERIOD_LEARNING_GAIN = 0.05

    def _learn_period(self, stamp, samples):
        if self._last_read_stamp is not None:
            period_s = _seconds_between(self._last_read_stamp, stamp) / samples
            if 0.1 * self.sample_period_s < period_s < 10.0 * self.sample_period_s:  # not across a stall or a jump
                self.sample_period_s += self.PERIOD_LEARNING_GAIN * (period_s - self.sample_period_s)
        self._last_read_stamp = stamp

    def _date_back(self, messages, sample_indices, stamp, sample_count):
        """Samples read together left the device a sample period apart, the last one just before the read."""
        for message, index in zip(messages, sample_indices):
            samples_after = sample_count - 1 - index
            if samples_after > 0:
                message.header.stamp = stamp - Duration.from_sec(samples_after * self.sample_period_s)

    def imu_message(self, sample, stamp):
        """A WireMessage (wire_messages.py: its genpy form only where asked for)."""
        w, x, y, z = sample.orientation_enu_flu
        return self.imu_layout.message(stamp, (
            x, y, z, w, *_diagonal(sample.orientation_variance_rad2),
            *sample.angular_velocity_flu_radps, *_isotropic(sample.angular_velocity_variance),
            *sample.linear_acceleration_flu_mps2, *_isotropic(sample.linear_acceleration_variance)))

    def magnetic_message(self, magnetic, stamp):
        field = magnetic.field_flu_tesla
        if self.parameters.magnetic_calibration is not None:
            field = apply_to_sample(self.parameters.magnetic_calibration, field)
        return self.magnetic_layout.message(stamp, (*field, *_isotropic(magnetic.variance_tesla2)))
