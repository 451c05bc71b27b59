"""The encoder board's bytes to nav_msgs/Odometry, without ROS I/O: what
encoder_odometry publishes, and what an in-process simulated run records
(sim/offline_run.py). Frames decoded, deltas checked, differential-drive
odometry integrated, each delta's message built (a WireMessage: nav_msgs/Odometry's bytes, its genpy
form by to_message())."""
import math

from genpy import Duration

from wheelchair_localization.drivers.wire_messages import odometry_layout
from wheelchair_localization.kinematics.diff_drive import DiffDriveGeometry, DiffDriveOdometry
from wheelchair_localization.protocols.encoder_counts import EncoderCountTracker
from wheelchair_localization.protocols.galileo import BootFrame, GalileoDecoder

# Odometry says nothing about height, roll and pitch: "unknown", not "zero".
UNOBSERVED_VARIANCE = 1e6
# The chair cannot move sideways or vertically, nor roll or pitch on its wheels' rotation.
CONSTRAINED_VARIANCE = 1e-6


class EncoderOdometryConverter(object):
    """`parameters`: an EncoderOdometryParameters (encoder_odometry_node.load_parameters)."""

    def __init__(self, parameters, on_boot=None):
        self.parameters = parameters
        geometry = DiffDriveGeometry(parameters.counts_per_revolution, parameters.encoder_wheel_diameter_m,
                                     parameters.wheel_base_m, parameters.left_diameter_factor,
                                     parameters.right_diameter_factor, parameters.wheel_base_factor)
        self.odometry = DiffDriveOdometry(geometry, parameters.left_variance_per_m, parameters.right_variance_per_m)
        max_counts_per_s = parameters.max_wheel_speed_mps / min(geometry.left_metres_per_count,
                                                                geometry.right_metres_per_count)
        self.tracker = EncoderCountTracker(max_counts_per_s, parameters.max_frame_gap_s)
        self.decoder = GalileoDecoder()
        self.on_boot = on_boot or (lambda boot: None)
        self.converted = 0
        self.frame_period_s = 0.0  # board time between the last two counts frames; 0 until known
        self.layout = odometry_layout(parameters.frame_id, parameters.child_frame_id)

    def discard_partial(self):
        """Bytes of a frame cut by a disconnection must not join the next frame."""
        self.decoder.discard_partial()

    @property
    def bytes_into_next_frame(self):
        return self.decoder.pending_bytes

    def feed(self, data, stamp):
        """The odometry messages the bytes complete; the last is stamped `stamp` (when the bytes were read),
        each earlier one by the board's clock before the next. With stamp None (no clock yet) the odometry
        still integrates but no message is made."""
        messages = []
        frame_periods_s = []  # board time from each message's frame to the next's
        for frame in self.decoder.feed(data):
            if isinstance(frame, BootFrame):
                self.on_boot(frame)
            delta = self.tracker.update(frame)
            if delta is not None:
                self.odometry.update(delta.left_counts, delta.right_counts, delta.dt_s)
                self.frame_period_s = delta.dt_s
                if stamp is not None:
                    if messages:
                        frame_periods_s.append(delta.dt_s)
                    messages.append(self.message(stamp))
        age_s = 0.0
        for message, period_s in zip(reversed(messages[:-1]), reversed(frame_periods_s)):
            age_s += period_s
            message.header.stamp = stamp - Duration.from_sec(age_s)
        return messages

    def message(self, stamp):
        """The odometry now, as a WireMessage (wire_messages.py: its genpy form only where asked for)."""
        odometry = self.odometry
        # The 6x6 (x y z roll pitch yaw) pose covariance: the planar x, y, yaw block, and height, roll and
        # pitch unobserved; the twist's: vx and vyaw, the rest constrained. Written out: per message.
        (xx, xy, xh), (yx, yy, yh), (hx, hy, hh) = odometry.covariance
        u = UNOBSERVED_VARIANCE
        pose_covariance = (xx, xy, 0.0, 0.0, 0.0, xh,
                           yx, yy, 0.0, 0.0, 0.0, yh,
                           0.0, 0.0, u, 0.0, 0.0, 0.0,
                           0.0, 0.0, 0.0, u, 0.0, 0.0,
                           0.0, 0.0, 0.0, 0.0, u, 0.0,
                           hx, hy, 0.0, 0.0, 0.0, hh)
        (vv, vw), (wv, ww) = odometry.velocity_covariance
        c = CONSTRAINED_VARIANCE
        twist_covariance = (vv, 0.0, 0.0, 0.0, 0.0, vw,
                            0.0, c, 0.0, 0.0, 0.0, 0.0,
                            0.0, 0.0, c, 0.0, 0.0, 0.0,
                            0.0, 0.0, 0.0, c, 0.0, 0.0,
                            0.0, 0.0, 0.0, 0.0, c, 0.0,
                            wv, 0.0, 0.0, 0.0, 0.0, ww)
        half_heading_rad = 0.5 * odometry.heading_rad
        self.converted += 1
        return self.layout.message(stamp, (
            odometry.x_m, odometry.y_m, 0.0, 0.0, 0.0, math.sin(half_heading_rad), math.cos(half_heading_rad),
            *pose_covariance,
            odometry.linear_velocity_mps, 0.0, 0.0, 0.0, 0.0, odometry.angular_velocity_radps,
            *twist_covariance))
