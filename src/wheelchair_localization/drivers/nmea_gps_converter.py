"""NMEA 0183 bytes to sensor_msgs/NavSatFix, TwistWithCovarianceStamped (ENU)
and TimeReference, without ROS I/O: what nmea_gps_driver publishes, and what an
in-process simulated run records (sim/offline_run.py)."""
from collections import namedtuple

import rospy
from geometry_msgs.msg import TwistWithCovarianceStamped
from sensor_msgs.msg import NavSatFix, NavSatStatus, TimeReference

from wheelchair_localization.gps.fix_assembly import FixAssembler, Fix, GpsTime, UereTable, Velocity
from wheelchair_localization.protocols.nmea import NmeaStreamParser

# What one feed() completed, each a list of messages.
GpsMessages = namedtuple('GpsMessages', ['fixes', 'velocities', 'times'])

# A GPS says nothing about vertical speed and rotation.
UNMEASURED_VARIANCE = 1e6


class NmeaGpsConverter(object):
    """`parameters`: a GpsParameters (nmea_gps_node.load_parameters)."""

    def __init__(self, parameters):
        self.parameters = parameters
        self.parser = NmeaStreamParser()
        self.assembler = FixAssembler(
            UereTable(parameters.uere_gps_m, parameters.uere_sbas_m, parameters.uere_rtk_float_m,
                      parameters.uere_rtk_fixed_m),
            parameters.velocity_std_dev_mps, parameters.min_speed_for_course_mps)

    def forget_receiver(self):
        """After a reconnection: no partial line, no state of the receiver carried over."""
        self.parser.discard_partial()
        self.assembler.forget_receiver()

    def feed(self, data, stamp):
        """The messages the bytes complete, stamped `stamp` (none while stamp is None: no clock yet)."""
        out = GpsMessages([], [], [])
        for sentence in self.parser.feed(data):
            for record in self.assembler.feed(sentence):
                if stamp is None:
                    continue
                if isinstance(record, Fix):
                    out.fixes.append(self.fix_message(record, stamp))
                elif isinstance(record, Velocity):
                    out.velocities.append(self.velocity_message(record, stamp))
                elif isinstance(record, GpsTime):
                    out.times.append(self.time_message(record, stamp))
        return out

    def fix_message(self, fix, stamp):
        message = NavSatFix()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.status.status = fix.status
        message.status.service = NavSatStatus.SERVICE_GPS
        message.latitude, message.longitude, message.altitude = fix.latitude_deg, fix.longitude_deg, fix.altitude_m
        message.position_covariance = list(fix.covariance)
        message.position_covariance_type = fix.covariance_type
        return message

    def velocity_message(self, velocity, stamp):
        message = TwistWithCovarianceStamped()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.twist.twist.linear.x = velocity.east_mps
        message.twist.twist.linear.y = velocity.north_mps
        covariance = [0.0] * 36
        covariance[0] = covariance[7] = velocity.variance_m2ps2
        for i in (2, 3, 4, 5):
            covariance[7 * i] = UNMEASURED_VARIANCE
        message.twist.covariance = covariance
        return message

    def time_message(self, gps_time, stamp):
        message = TimeReference()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        message.time_ref = rospy.Time.from_sec(gps_time.unix_time_s)
        message.source = self.parameters.time_ref_source
        return message
