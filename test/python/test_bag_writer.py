"""bag_writer.BagWriter: the file rosbag.Bag writes for the same calls, byte for byte (several chunks,
several topics, a back-dated stamp, a message written by value), and read back by rosbag."""
import rospy
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import Imu

from wheelchair_localization.bag_writer import BagWriter

CHUNK_THRESHOLD_BYTES = 4096  # small enough for several chunks


def _messages():
    """(topic, message, record time) with the IMU's stamps now and then back-dated a sample."""
    messages = []
    for i in range(300):
        imu = Imu()
        imu.header.frame_id = 'imu_link'
        imu.header.stamp = rospy.Time(100, 10000000 * (i % 100)) + rospy.Duration(i // 100)
        imu.angular_velocity.z = 0.01 * i
        t = imu.header.stamp if i % 7 else imu.header.stamp - rospy.Duration(0, 10000000)
        messages.append(('/imu/data', imu, t))
        if i % 5 == 0:
            velocity = TwistWithCovarianceStamped()
            velocity.header.stamp = t
            velocity.twist.twist.linear.x = 0.1 * i
            messages.append(('/vel', velocity, t))
    return messages


def _raw(message):
    import io
    buffer = io.BytesIO()
    message.serialize(buffer)
    cls = type(message)
    return cls._type, buffer.getvalue(), cls._md5sum, cls


def test_the_file_is_the_one_rosbag_writes(tmp_path):
    import rosbag
    reference, written = str(tmp_path / 'rosbag.bag'), str(tmp_path / 'writer.bag')
    with rosbag.Bag(reference, 'w', chunk_threshold=CHUNK_THRESHOLD_BYTES) as bag:
        for index, (topic, message, t) in enumerate(_messages()):
            if index % 2:
                bag.write(topic, _raw(message), t, raw=True)
            else:
                bag.write(topic, message, t)
    with BagWriter(written, CHUNK_THRESHOLD_BYTES) as bag:
        for index, (topic, message, t) in enumerate(_messages()):
            if index % 2:
                bag.write_raw(topic, _raw(message), t.secs, t.nsecs)
            else:
                bag.write(topic, message, t.secs, t.nsecs)
    with open(reference, 'rb') as a, open(written, 'rb') as b:
        reference_bytes, written_bytes = a.read(), b.read()
    assert len(written_bytes) == len(reference_bytes)
    assert written_bytes == reference_bytes
    with rosbag.Bag(written) as bag:
        assert bag.get_message_count() == len(_messages())
        assert len(bag._chunks) > 3
        stamps = [t for _, _, t in bag.read_messages()]
        assert stamps == sorted(stamps)  # the back-dated ones in their place
        angular = [m.angular_velocity.z for _, m, _ in bag.read_messages(['/imu/data'])]
    assert sorted(angular) == sorted(0.01 * i for i in range(300))


def test_an_empty_bag_is_a_bag(tmp_path):
    import rosbag
    path = str(tmp_path / 'empty.bag')
    BagWriter(path).close()
    with rosbag.Bag(path) as bag:
        assert bag.get_message_count() == 0
