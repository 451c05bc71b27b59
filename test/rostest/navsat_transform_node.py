#!/usr/bin/env python3
"""navsat_transform_node over a real roscore: the first good fix becomes the map
origin with the IMU's heading, the antenna offset (gps_link) is taken off, a
no-fix is not transformed, and fromLL/toLL/gps/filtered agree with it."""
import math
import unittest

import rospy
import tf2_ros
from geographiclib.geodesic import Geodesic
from geometry_msgs.msg import Point, TransformStamped
from nav_msgs.msg import Odometry
from sensor_msgs.msg import Imu, NavSatFix, NavSatStatus

import junit_runner
from driver_test_support import TopicCollector, wait_for
from wheelchair_localization.srv import FromLL, ToLL

DATUM = (-27.4975, 153.0137)
ANTENNA_IN_BASE = (-0.25, 0.0, 1.1)


def fix_at(east_m, north_m, status=NavSatStatus.STATUS_FIX):
    azimuth = math.degrees(math.atan2(east_m, north_m))
    point = Geodesic.WGS84.Direct(DATUM[0], DATUM[1], azimuth, math.hypot(east_m, north_m))
    message = NavSatFix()
    message.header.stamp = rospy.Time.now()
    message.header.frame_id = 'gps_link'
    message.status.status = status
    message.latitude, message.longitude, message.altitude = point['lat2'], point['lon2'], 30.0
    message.position_covariance = [4.0, 0, 0, 0, 9.0, 0, 0, 0, 16.0]
    message.position_covariance_type = NavSatFix.COVARIANCE_TYPE_DIAGONAL_KNOWN
    return message


class NavSatTransformNode(unittest.TestCase):
    def test_datum_heading_offset_services_and_filtered_fix(self):
        broadcaster = tf2_ros.StaticTransformBroadcaster()
        mount = TransformStamped()
        mount.header.stamp = rospy.Time.now()
        mount.header.frame_id, mount.child_frame_id = 'base_link', 'gps_link'
        mount.transform.translation.x, mount.transform.translation.y, mount.transform.translation.z = ANTENNA_IN_BASE
        mount.transform.rotation.w = 1.0
        broadcaster.sendTransform(mount)
        fix_publisher = rospy.Publisher('gps/fix', NavSatFix, queue_size=10)
        imu_publisher = rospy.Publisher('imu/data', Imu, queue_size=10)
        odometry_publisher = rospy.Publisher('odometry/filtered', Odometry, queue_size=10)
        gps_odometry = TopicCollector('odometry/gps', Odometry)
        filtered = TopicCollector('gps/filtered', NavSatFix)
        self.assertTrue(gps_odometry.wait_for_publisher() and filtered.wait_for_publisher())
        self.assertTrue(wait_for(lambda: fix_publisher.get_num_connections() > 0 and
                                 imu_publisher.get_num_connections() > 0 and
                                 odometry_publisher.get_num_connections() > 0, 10.0))

        # The chair faces north (ENU yaw 90 deg) and sits at the map origin facing map +x.
        imu = Imu()
        imu.header.frame_id = 'base_link'
        imu.orientation.z, imu.orientation.w = math.sin(math.pi / 4), math.cos(math.pi / 4)
        odometry = Odometry()
        odometry.header.frame_id, odometry.child_frame_id = 'map', 'base_link'
        odometry.pose.pose.orientation.w = 1.0

        def publish_all(fix):
            imu.header.stamp = odometry.header.stamp = rospy.Time.now()
            imu_publisher.publish(imu)
            odometry_publisher.publish(odometry)
            rospy.sleep(0.1)
            fix_publisher.publish(fix)

        publish_all(fix_at(0.0, 0.0, status=NavSatStatus.STATUS_NO_FIX))
        rospy.sleep(0.3)
        self.assertEqual(gps_odometry.count(), 0)  # a no-fix never makes a datum or a position
        publish_all(fix_at(0.0, 0.0))
        self.assertTrue(gps_odometry.wait_for_count(1))
        origin = gps_odometry.last()
        self.assertAlmostEqual(origin.pose.pose.position.x, 0.0, places=3)
        self.assertAlmostEqual(origin.pose.pose.position.y, 0.0, places=3)
        self.assertEqual(origin.header.frame_id, 'map')

        # Ten metres north of the first fix is ten metres along map x; the north variance becomes x variance.
        publish_all(fix_at(0.0, 10.0))
        self.assertTrue(gps_odometry.wait_for_count(2))
        ahead = gps_odometry.last()
        self.assertAlmostEqual(ahead.pose.pose.position.x, 10.0, delta=0.01)
        self.assertAlmostEqual(ahead.pose.pose.position.y, 0.0, delta=0.01)
        self.assertAlmostEqual(ahead.pose.pose.position.z, 0.0)  # zero_altitude
        self.assertAlmostEqual(ahead.pose.covariance[0], 9.0, places=6)
        self.assertAlmostEqual(ahead.pose.covariance[7], 4.0, places=6)

        from_ll = rospy.ServiceProxy('navsat_transform/fromLL', FromLL)
        to_ll = rospy.ServiceProxy('navsat_transform/toLL', ToLL)
        rospy.wait_for_service('navsat_transform/fromLL', 5.0)
        east_point = fix_at(5.0, 0.0)
        # The datum is the antenna; base_link stood 0.25 m south of it (behind, facing north).
        mapped = from_ll(east_point.latitude, east_point.longitude, 30.0).map_point
        self.assertAlmostEqual(mapped.x, -0.25, delta=0.01)
        self.assertAlmostEqual(mapped.y, -5.0, delta=0.01)
        back = to_ll(Point(mapped.x, mapped.y, 0.0))
        self.assertAlmostEqual(back.latitude, east_point.latitude, places=7)
        self.assertAlmostEqual(back.longitude, east_point.longitude, places=7)

        # gps/filtered: the antenna's position for the filter's pose (the map origin) is the datum fix.
        self.assertTrue(filtered.wait_for_count(1))
        self.assertAlmostEqual(filtered.messages[0].latitude, DATUM[0], places=7)
        self.assertAlmostEqual(filtered.messages[0].longitude, DATUM[1], places=7)

        # The utm frame was broadcast from the map.
        buffer = tf2_ros.Buffer()
        tf2_ros.TransformListener(buffer)
        self.assertTrue(wait_for(lambda: buffer.can_transform('map', 'utm', rospy.Time(0)), 5.0))
        utm = buffer.lookup_transform('utm', 'map', rospy.Time(0)).transform.translation
        self.assertGreater(utm.y, 6.9e6)  # southern hemisphere northing of the datum, zone 56

        # The IMU's heading set the datum; with it set, the node no longer reads imu/data.
        self.assertTrue(wait_for(lambda: imu_publisher.get_num_connections() == 0, 5.0))
        self.assertGreater(fix_publisher.get_num_connections(), 0)


if __name__ == '__main__':
    rospy.init_node('navsat_transform_node_test')
    junit_runner.run(NavSatTransformNode, 'navsat_transform_node')
