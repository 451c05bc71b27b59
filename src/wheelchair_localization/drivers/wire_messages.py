"""Messages a driver publishes already laid out as TCPROS bytes, built from their values in one struct.pack.

A driver wakes for a few samples and runs from cold caches (docs/results.md, "The whole stack"; bench/wakeup): there a
genpy message costs more than its values do. nav_msgs/Odometry is ten Python objects (header, pose, twist and
their parts) made one by one and then serialised by some twenty calls; at the encoder's rate that was about
a sixth of the driver's CPU. A WireMessage is the same bytes from one pack of the values into a layout fixed
per topic (frame ids included), so the genpy objects are made only where someone asks for them
(to_message(): a latched topic, a bag, a test).

It passes where rospy's serialize_message takes a message (a header whose seq rospy sets, serialize()), so
publishers.publish_together sends it like any other; its header's stamp may be changed until then. ROS-free
but for genpy's message classes, which give the layouts' types and md5 sums."""
import struct

_STAMPED_HEADER = struct.Struct('<3I')  # seq, stamp secs, stamp nsecs: what precedes the frame id


def _string(text):
    data = text.encode('utf-8')
    return struct.pack('<I', len(data)) + data


class WireHeader(object):
    __slots__ = ('seq', 'stamp', 'frame_id')

    def __init__(self, stamp, frame_id):
        self.seq = 0
        self.stamp = stamp
        self.frame_id = frame_id


class WireMessage(object):
    """One message: its header, and the bytes after the header's stamp (frame id onwards)."""
    __slots__ = ('header', '_layout', '_values')
    _has_header = True  # rospy's serialize_message sets header.seq of messages that say so

    def __init__(self, layout, stamp, values):
        self.header = WireHeader(stamp, layout.frame_id)
        self._layout = layout
        self._values = values

    def serialize(self, buff):
        stamp = self.header.stamp
        buff.write(_STAMPED_HEADER.pack(self.header.seq, stamp.secs, stamp.nsecs))
        buff.write(self._layout.prefix)
        buff.write(self._layout.values.pack(*self._values))

    def to_message(self):
        """The genpy message of these bytes."""
        message = self._layout.message_class()
        message.deserialize(self._bytes())
        return message

    @property
    def values(self):
        """The values after the strings, in the layout's order."""
        return self._values

    def raw(self):
        """What rosbag's write(..., raw=True) takes: the same bytes as to_message() would write."""
        message_class = self._layout.message_class
        return message_class._type, self._bytes(), message_class._md5sum, message_class

    def _bytes(self):
        """What serialize() writes, in one piece."""
        stamp, layout = self.header.stamp, self._layout
        return _STAMPED_HEADER.pack(self.header.seq, stamp.secs, stamp.nsecs) + layout.prefix + \
            layout.values.pack(*self._values)


class WireLayout(object):
    """A message class whose header is followed by fixed strings (`strings`: the frame id and any others,
    in the message's order) and then only the values `value_format` (struct codes, little-endian) packs."""

    def __init__(self, message_class, strings, value_format):
        self.message_class = message_class
        self.frame_id = strings[0]
        self.prefix = b''.join(_string(s) for s in strings)
        self.values = struct.Struct('<' + value_format)

    def message(self, stamp, values):
        return WireMessage(self, stamp, values)


def odometry_layout(frame_id, child_frame_id):
    """nav_msgs/Odometry: position xyz, orientation xyzw, pose covariance (36), linear and angular
    velocity (xyz each), twist covariance (36): 85 doubles."""
    from nav_msgs.msg import Odometry
    return WireLayout(Odometry, (frame_id, child_frame_id), '85d')


def imu_layout(frame_id):
    """sensor_msgs/Imu: orientation xyzw, its covariance (9), angular velocity xyz, its covariance (9),
    linear acceleration xyz, its covariance (9): 37 doubles."""
    from sensor_msgs.msg import Imu
    return WireLayout(Imu, (frame_id,), '37d')


def magnetic_field_layout(frame_id):
    """sensor_msgs/MagneticField: the field xyz, its covariance (9): 12 doubles."""
    from sensor_msgs.msg import MagneticField
    return WireLayout(MagneticField, (frame_id,), '12d')


def as_genpy(message):
    """A genpy message for a WireMessage; anything else as it is."""
    return message.to_message() if isinstance(message, WireMessage) else message
