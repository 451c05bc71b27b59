#!/usr/bin/env python3
"""ekf_offline gives exactly ekf_node's outputs for the same inputs in the same order.

The test writes a bag of a simulated chair run (wheel odometry at 50 Hz, IMU at 100 Hz, /clock at 100 Hz,
the IMU mount on /tf_static, one IMU message late), runs ekf_offline on it, and plays the same events to the
live node in lockstep: each message, then each tick, followed by a service call to the node (its services
run in the same thread and queue as its subscriptions, so the call returns only once that event has been
taken, and a tick's cycle has run). Both use the wheelchair configuration; every output must agree
(stamps exactly, values to 1e-9)."""
import math
import os
import random
import subprocess
import tempfile
import unittest
import warnings

import rosbag
import rospy
from geometry_msgs.msg import TransformStamped
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock
from sensor_msgs.msg import Imu
from tf2_msgs.msg import TFMessage

import junit_runner
from driver_test_support import wait_for
from wheelchair_localization.bag_replay import wait_for_connections
from wheelchair_localization.srv import ToggleFilterProcessing

START_S = 50.0
TICK_S = 0.01
DURATION_S = 8.0
GRAVITY_MPS2 = 9.80665


def motion(t_s):
    """Forward speed and yaw rate of the simulated chair: still, a left arc, straight, still."""
    if t_s < 1.5 or t_s > 7.0:
        return 0.0, 0.0
    return 0.8, (0.35 if t_s < 4.0 else 0.0)


def stamp(t_s):
    return rospy.Time.from_sec(START_S + t_s)


def imu_mount(time):
    mount = TransformStamped()
    mount.header.stamp = time
    mount.header.frame_id = 'base_link'
    mount.child_frame_id = 'imu_link'
    mount.transform.translation.x = 0.2
    mount.transform.rotation.w = 1.0
    return TFMessage([mount])


def events(seed=7):
    """(record time, topic, message) in the order the node must take them."""
    noise = random.Random(seed)
    out = [(stamp(0.0) - rospy.Duration(0, 1000), '/tf_static', imu_mount(stamp(0.0)))]
    yaw = 0.0
    late = []
    for k in range(int(DURATION_S / TICK_S) + 1):
        t_s = k * TICK_S
        speed, yaw_rate = motion(t_s)
        yaw += yaw_rate * TICK_S
        messages = []
        if k % 2 == 0:
            odom = Odometry()
            odom.header.stamp, odom.header.frame_id, odom.child_frame_id = stamp(t_s), 'odom', 'base_link'
            odom.twist.twist.linear.x = speed * (1.0 + 0.01 * noise.gauss(0.0, 1.0))
            odom.twist.twist.angular.z = yaw_rate + 0.01 * noise.gauss(0.0, 1.0)
            odom.twist.covariance = [0.0] * 36
            for i, variance in enumerate((1e-4, 1e-4, 1e-4, 1e-3, 1e-3, 4e-4)):
                odom.twist.covariance[7 * i] = variance
            messages.append(('/wheel/odom', odom))
        imu = Imu()
        imu.header.stamp, imu.header.frame_id = stamp(t_s), 'imu_link'
        measured_yaw = yaw + 0.005 * noise.gauss(0.0, 1.0)
        imu.orientation.z, imu.orientation.w = math.sin(measured_yaw / 2), math.cos(measured_yaw / 2)
        imu.orientation_covariance = [1e-4, 0, 0, 0, 1e-4, 0, 0, 0, 3e-3]
        imu.angular_velocity.z = yaw_rate + 0.002 * noise.gauss(0.0, 1.0) + 0.004  # a gyro bias
        imu.angular_velocity_covariance = [4e-6, 0, 0, 0, 4e-6, 0, 0, 0, 4e-6]
        imu.linear_acceleration.x = 0.05 * noise.gauss(0.0, 1.0)
        imu.linear_acceleration.z = GRAVITY_MPS2 + 0.05 * noise.gauss(0.0, 1.0)
        imu.linear_acceleration_covariance = [1e-2, 0, 0, 0, 1e-2, 0, 0, 0, 1e-2]
        if k == 300:
            late.append(imu)  # delivered 8 ticks later: older than the state by then
        else:
            messages.append(('/imu/data', imu))
        if k == 308:
            messages.extend(('/imu/data', m) for m in late)
        tick_time = stamp(t_s)
        for j, (topic, message) in enumerate(messages):
            out.append((tick_time - rospy.Duration(0, 1000 * (len(messages) - j)), topic, message))
        out.append((tick_time, '/clock', Clock(tick_time)))
    return out


def write_bag(path, recorded):
    with rosbag.Bag(path, 'w') as bag:
        for time, topic, message in recorded:
            bag.write(topic, message, time)


def offline_outputs(bag_path, config_path):
    output_path = bag_path + '.filtered.bag'
    subprocess.check_call(['rosrun', 'wheelchair_localization', 'ekf_offline', '--config', config_path,
                           '--output', output_path, bag_path])
    with rosbag.Bag(output_path) as bag:
        return [message for _, message, _ in bag.read_messages(['/odometry/filtered'])]


class OfflineMatchesNode(unittest.TestCase):
    def test_same_outputs_for_the_same_inputs(self):
        recorded = events()
        directory = tempfile.mkdtemp(prefix='ekf_offline_')
        bag_path = os.path.join(directory, 'inputs.bag')
        write_bag(bag_path, recorded)
        expected = offline_outputs(bag_path, rospy.get_param('~config'))
        self.assertGreater(len(expected), 100, 'the offline run produced too few outputs')

        live = []
        rospy.Subscriber('/odometry/filtered', Odometry, live.append, queue_size=10000)
        # queue_size None: publish() writes to the socket before it returns, so the service call that
        # follows reaches the node after the message (rospy warns that it is not the usual choice).
        with warnings.catch_warnings():
            warnings.simplefilter('ignore', SyntaxWarning)
            publishers = {topic: rospy.Publisher(topic, kind, queue_size=None, latch=(topic == '/tf_static'))
                          for topic, kind in (('/tf_static', TFMessage), ('/wheel/odom', Odometry),
                                              ('/imu/data', Imu), ('/clock', Clock))}
        self.assertTrue(wait_for_connections(['/wheel/odom', '/imu/data', '/clock', '/odometry/filtered'],
                                             timeout_s=20.0), 'no connection to ekf_node')
        rospy.wait_for_service('/toggle', 20.0)
        taken = rospy.ServiceProxy('/toggle', ToggleFilterProcessing, persistent=True)
        for _, topic, message in recorded:
            publishers[topic].publish(message)
            taken(True)  # the node is already on: only a barrier
        self.assertTrue(wait_for(lambda: len(live) >= len(expected), 20.0),
                        'the node gave %d outputs, the offline run %d' % (len(live), len(expected)))
        wait_for(lambda: False, 0.5)  # nothing more may come
        self.assertEqual(len(live), len(expected))
        for index, (node_output, offline_output) in enumerate(zip(live, expected)):
            where = 'output %d (stamp %.3f)' % (index, node_output.header.stamp.to_sec())
            self.assertEqual(node_output.header.stamp, offline_output.header.stamp, where)
            for name in ('x', 'y', 'z'):
                self.assertAlmostEqual(getattr(node_output.pose.pose.position, name),
                                       getattr(offline_output.pose.pose.position, name), delta=1e-9, msg=where)
                self.assertAlmostEqual(getattr(node_output.twist.twist.linear, name),
                                       getattr(offline_output.twist.twist.linear, name), delta=1e-9, msg=where)
            for name in ('x', 'y', 'z', 'w'):
                self.assertAlmostEqual(getattr(node_output.pose.pose.orientation, name),
                                       getattr(offline_output.pose.pose.orientation, name), delta=1e-9, msg=where)
            for a, b in zip(node_output.pose.covariance, offline_output.pose.covariance):
                self.assertAlmostEqual(a, b, delta=1e-9, msg=where)


if __name__ == '__main__':
    rospy.init_node('ekf_offline_matches_node')
    junit_runner.run(OfflineMatchesNode, 'ekf_offline_matches_node')
