"""Node trajectory_paths: what rviz shows of a run. Each odometry topic in
~odometry_topics becomes a nav_msgs/Path on `paths/<topic>` in ~fixed_frame
(through tf, so the ground truth in `world` and the filters in `odom`/`map`
line up), and a north arrow marker sits at the origin."""
import math
import sys

import rospy
import tf2_geometry_msgs  # noqa: F401 (registers PoseStamped with tf2)
import tf2_ros
from geometry_msgs.msg import Point, PoseStamped
from nav_msgs.msg import Odometry, Path
from visualization_msgs.msg import Marker

from wheelchair_localization.parameters import ParameterError, ParameterReader
from wheelchair_localization.visualization.path_thinning import append_bounded


class TrajectoryPaths(object):
    def __init__(self, fixed_frame, topics, min_spacing_m, max_poses):
        self.fixed_frame = fixed_frame
        self.min_spacing_m = min_spacing_m
        self.max_poses = max_poses
        self.buffer = tf2_ros.Buffer(rospy.Duration(30.0))
        self.listener = tf2_ros.TransformListener(self.buffer)
        self.paths = {}
        self.publishers = {}
        for topic in topics:
            name = 'paths/' + topic.strip('/')
            self.publishers[topic] = rospy.Publisher(name, Path, queue_size=2, latch=True)
            self.paths[topic] = Path()
            rospy.Subscriber(topic, Odometry, self.on_odometry, callback_args=topic, queue_size=20)
        self.marker_publisher = rospy.Publisher('paths/north', Marker, queue_size=1, latch=True)
        self.publish_north_arrow()

    def publish_north_arrow(self):
        # REP-103: x east, y north, so north is +y of an ENU-aligned fixed frame.
        marker = Marker()
        marker.header.frame_id = self.fixed_frame
        marker.ns, marker.id, marker.type, marker.action = 'north', 0, Marker.ARROW, Marker.ADD
        marker.points = [Point(0.0, 0.0, 0.05), Point(0.0, 3.0, 0.05)]
        marker.scale.x, marker.scale.y, marker.scale.z = 0.25, 0.5, 0.6
        marker.color.r, marker.color.g, marker.color.b, marker.color.a = 0.7, 0.47, 1.0, 1.0  # no path has this colour
        marker.pose.orientation.w = 1.0
        self.marker_publisher.publish(marker)

    def on_odometry(self, odometry, topic):
        pose = PoseStamped(header=odometry.header, pose=odometry.pose.pose)
        if pose.header.frame_id != self.fixed_frame:
            # No waiting for the transform (a wait sleeps on the ROS clock, which may jump back): at the
            # message's time if there, else the latest.
            try:
                pose = self.buffer.transform(pose, self.fixed_frame)
            except (tf2_ros.LookupException, tf2_ros.ConnectivityException, tf2_ros.ExtrapolationException,
                    tf2_ros.TransformException):
                try:  # static or slow frames: the latest transform will do for a picture
                    pose.header.stamp = rospy.Time(0)
                    pose = self.buffer.transform(pose, self.fixed_frame)
                except tf2_ros.TransformException:
                    return
        path = self.paths[topic]
        if path.poses:
            last = path.poses[-1].pose.position
            if math.hypot(pose.pose.position.x - last.x, pose.pose.position.y - last.y) < self.min_spacing_m:
                return
        path.header.frame_id = self.fixed_frame
        path.header.stamp = odometry.header.stamp
        append_bounded(path.poses, pose, self.max_poses)
        self.publishers[topic].publish(path)


def main():
    rospy.init_node('trajectory_paths')
    reader = ParameterReader(rospy.get_param)
    try:
        fixed_frame = reader.frame_id('fixed_frame', 'odom')
        topics = rospy.get_param('~odometry_topics', ['odometry/filtered', 'wheel/odom', 'ground_truth/odom'])
        if not isinstance(topics, list) or not topics or not all(isinstance(t, str) and t for t in topics):
            raise ParameterError('parameter ~odometry_topics must be a non-empty list of topic names')
        spacing = reader.number('min_spacing_m', 0.05, minimum=0.0, maximum=100.0)
        # 2000 poses a path: 100 m at full resolution (older stretches thinned), about 1.1 MB of
        # rospy messages a path, so that a run of hours holds its memory (make soak).
        max_poses = reader.number('max_poses', 2000, minimum=10, maximum=10 ** 7, integer=True)
    except ParameterError as error:
        rospy.logfatal('%s: %s', rospy.get_name(), error)
        sys.exit(2)
    TrajectoryPaths(fixed_frame, topics, spacing, max_poses)
    rospy.spin()
