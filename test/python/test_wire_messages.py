"""The drivers' messages as bytes (wire_messages): each field where genpy puts it, the bytes genpy would write
for the same message, and bags written from them that read back as the messages."""
import io
import math

import genpy
import pytest
import rosbag
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, MagneticField

from wheelchair_localization.drivers.encoder_odometry_converter import (
    CONSTRAINED_VARIANCE, UNOBSERVED_VARIANCE, EncoderOdometryConverter)
from wheelchair_localization.drivers.encoder_odometry_node import load_parameters as load_encoder_parameters
from wheelchair_localization.drivers.orientus_converter import OrientusConverter
from wheelchair_localization.drivers.orientus_node import load_parameters as load_orientus_parameters
from wheelchair_localization.parameters import ParameterReader
from wheelchair_localization.drivers.wire_messages import WireMessage, as_genpy
from wheelchair_localization.protocols import anpp_device, galileo
from wheelchair_localization.protocols.anpp import RawSensors


def reader(values):
    return ParameterReader(lambda name, default=None: values.get(name.lstrip('~'), default))


def serialized(message, seq):
    """A genpy or a wire message's bytes, its header's seq set as rospy sets it at publishing."""
    message.header.seq = seq
    buff = io.BytesIO()
    message.serialize(buff)
    return buff.getvalue()


def test_odometry_fields_are_where_genpy_puts_them():
    converter = EncoderOdometryConverter(load_encoder_parameters(reader({'frame_id': 'odom_wheels'})))
    converter.feed(galileo.encode_boot(128, 20000) + galileo.encode_counts(0, 0, 0, 0), genpy.Time(1, 0))
    left = right = 0
    for i in range(1, 60):
        left, right = left + 10 + i // 10, right + 8  # forward and turning right, under 2 m/s
        stamp = genpy.Time(1, 20000000 * i)
        (message,) = converter.feed(galileo.encode_counts(i, 20000 * i, left, right), stamp)
        assert isinstance(message, WireMessage) and message.header.stamp == stamp
        odometry = converter.odometry
        typed = message.to_message()
        assert isinstance(typed, Odometry)
        assert (typed.header.frame_id, typed.child_frame_id, typed.header.stamp) == ('odom_wheels', 'base_link', stamp)
        assert (typed.pose.pose.position.x, typed.pose.pose.position.y) == (odometry.x_m, odometry.y_m)
        assert typed.pose.pose.orientation.z == pytest.approx(math.sin(0.5 * odometry.heading_rad), abs=1e-15)
        assert typed.pose.pose.orientation.w == pytest.approx(math.cos(0.5 * odometry.heading_rad), abs=1e-15)
        assert typed.pose.covariance[0] == odometry.covariance[0][0]
        assert (typed.pose.covariance[5], typed.pose.covariance[30]) == (odometry.covariance[0][2],
                                                                         odometry.covariance[2][0])
        assert typed.pose.covariance[35] == odometry.covariance[2][2]
        assert [typed.pose.covariance[7 * i] for i in (2, 3, 4)] == [UNOBSERVED_VARIANCE] * 3
        assert typed.twist.twist.linear.x == odometry.linear_velocity_mps
        assert typed.twist.twist.angular.z == odometry.angular_velocity_radps
        assert typed.twist.covariance[35] == odometry.velocity_covariance[1][1]
        assert [typed.twist.covariance[7 * i] for i in (1, 2, 3, 4)] == [CONSTRAINED_VARIANCE] * 4
        # The bytes are genpy's for the same message, whatever seq rospy gives it.
        assert serialized(message, 1000 + i) == serialized(typed, 1000 + i)
    assert converter.odometry.heading_rad < -0.05 and converter.odometry.x_m > 0.0


def orientus_sample(yaw_rad, rate_radps):
    return (anpp_device.encode_status(0, 0x1ff) + anpp_device.encode_euler(0.01, -0.02, yaw_rad) +
            anpp_device.encode_raw_sensors(RawSensors((0.1, 0.2, -9.8), (0.01, -0.02, rate_radps),
                                                      (200.0, 10.0, 400.0), 31.0, 101325.0, 31.0)))


def test_imu_and_magnetic_field_fields_are_where_genpy_puts_them():
    converter = OrientusConverter(load_orientus_parameters(reader({'rate_hz': 100.0, 'frame_id': 'imu_link'})))
    converter.feed(orientus_sample(0.0, 0.0), genpy.Time(5, 0))
    for i in range(1, 20):
        stamp = genpy.Time(5, 10000000 * i)
        imu, magnetic = converter.feed(orientus_sample(0.1 * i, 0.03 * i), stamp)
        (message,), (field,) = imu, magnetic
        typed, typed_field = message.to_message(), field.to_message()
        assert isinstance(typed, Imu) and isinstance(typed_field, MagneticField)
        assert (typed.header.frame_id, typed.header.stamp) == ('imu_link', stamp)
        q = typed.orientation
        assert q.x ** 2 + q.y ** 2 + q.z ** 2 + q.w ** 2 == pytest.approx(1.0)
        # NED heading 0.1 i clockwise from north is ENU yaw pi/2 - 0.1 i (REP-103), FRD z rate is FLU -z.
        yaw_enu = math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y ** 2 + q.z ** 2))
        assert math.cos(yaw_enu - (math.pi / 2 - 0.1 * i)) == pytest.approx(1.0, abs=1e-4)
        assert typed.angular_velocity.z == pytest.approx(-0.03 * i, abs=1e-6)
        assert typed.angular_velocity.y == pytest.approx(0.02, abs=1e-6)
        assert typed.linear_acceleration.z == pytest.approx(9.8, abs=1e-5)
        for covariance in (typed.orientation_covariance, typed.angular_velocity_covariance,
                           typed.linear_acceleration_covariance, typed_field.magnetic_field_covariance):
            assert all(covariance[k] > 0.0 for k in (0, 4, 8))
            assert all(covariance[k] == 0.0 for k in (1, 2, 3, 5, 6, 7))
        assert serialized(message, i) == serialized(typed, i)
        assert serialized(field, i) == serialized(typed_field, i)


def test_a_bag_written_raw_reads_back_as_the_messages(tmp_path):
    converter = EncoderOdometryConverter(load_encoder_parameters(reader({})))
    converter.feed(galileo.encode_boot(128, 20000), genpy.Time(1, 0))
    messages = converter.feed(b''.join(galileo.encode_counts(i, 20000 * i, 10 * i, 12 * i) for i in range(6)),
                              genpy.Time(2, 0))
    assert len(messages) == 5
    path = str(tmp_path / 'wire.bag')
    with rosbag.Bag(path, 'w') as bag:
        for message in messages:
            bag.write('/wheel/odom', message.raw(), message.header.stamp, raw=True)
    with rosbag.Bag(path) as bag:
        read = [m for _, m, _ in bag.read_messages()]
    assert [serialized(m, 0) for m in read] == [serialized(as_genpy(m), 0) for m in messages]
    assert [m.header.stamp for m in read] == [m.header.stamp for m in messages]
    assert as_genpy(read[0]) is read[0]
