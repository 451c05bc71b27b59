"""Planar trajectories (time, x, y, yaw) read from nav_msgs/Odometry messages
in bags. No rospy: rosbag reads the file."""
import math
from collections import namedtuple

import numpy as np

Trajectory = namedtuple('Trajectory', 't_s x_m y_m yaw_rad')


def yaw_of(orientation):
    q = orientation
    return math.atan2(2.0 * (q.w * q.z + q.x * q.y), 1.0 - 2.0 * (q.y * q.y + q.z * q.z))


def from_samples(samples):
    """[(t, x, y, yaw), ...] -> Trajectory of arrays, sorted by time."""
    if not samples:
        return Trajectory(np.zeros(0), np.zeros(0), np.zeros(0), np.zeros(0))
    array = np.array(sorted(samples))
    return Trajectory(array[:, 0], array[:, 1], array[:, 2], array[:, 3])


def read_bag(bag_path, topics):
    """{topic: Trajectory} for the Odometry topics of a bag (header stamps)."""
    import rosbag
    samples = {topic: [] for topic in topics}
    with rosbag.Bag(bag_path) as bag:
        for topic, message, _ in bag.read_messages(topics=list(topics)):
            pose = message.pose.pose
            samples[topic].append((message.header.stamp.to_sec(), pose.position.x, pose.position.y,
                                   yaw_of(pose.orientation)))
    return {topic: from_samples(values) for topic, values in samples.items()}


def unwrap_clock_jumps(stamps_s, jumps_s):
    """Stamps of one topic in arrival order, made monotonic across the clock's jumps back (jumps_s: how
    far each jumped, in order): from the first stamp that falls behind by more than half the next
    jump, that jump is added. A stamp alone cannot tell which side of a jump it is on; the arrival
    order can."""
    unwrapped, offset, pending, latest = [], 0.0, list(jumps_s), -float('inf')
    for stamp in stamps_s:
        if pending and stamp + 0.5 * pending[0] < latest:
            offset += pending.pop(0)
        latest = max(latest, stamp)
        unwrapped.append(stamp + offset)
    return unwrapped


def is_empty(trajectory):
    return len(trajectory.t_s) == 0


def write_tum(path, trajectory):
    """TUM trajectory format (timestamp tx ty tz qx qy qz qw), which evo reads."""
    with open(path, 'w') as out:
        for t, x, y, yaw in zip(trajectory.t_s, trajectory.x_m, trajectory.y_m, trajectory.yaw_rad):
            out.write('%.9f %.6f %.6f 0 0 0 %.9f %.9f\n' % (t, x, y, math.sin(0.5 * yaw), math.cos(0.5 * yaw)))
