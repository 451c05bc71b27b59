"""Assembles Orientus packets into IMU samples in ROS conventions, deciding
which samples are good enough to publish. ROS-free.

Orientation comes from the Euler packet (39) or the system state packet (20),
status from the status packet (23) or the system state; angular velocity,
acceleration (with gravity, as sensor_msgs/Imu wants it) and the magnetic field
from the raw sensors packet (28), which completes a sample. Orientation standard
deviations come from the Euler std-dev packet (26) when the device sends it,
else from the configured (datasheet) values.
"""
import math
from collections import namedtuple

from wheelchair_localization.imu.ned_enu import frd_to_flu, ned_frd_euler_to_enu_flu_quaternion
from wheelchair_localization.protocols import anpp

TESLA_PER_MILLIGAUSS = 1e-7

ImuSample = namedtuple('ImuSample', [
    'orientation_enu_flu', 'orientation_variance_rad2', 'angular_velocity_flu_radps',
    'angular_velocity_variance', 'linear_acceleration_flu_mps2', 'linear_acceleration_variance'])
MagneticSample = namedtuple('MagneticSample', 'field_flu_tesla variance_tesla2')

_FAILURE = anpp.SYSTEM_STATUS_SYSTEM_FAILURE | anpp.SYSTEM_STATUS_ACCELEROMETER_FAILURE | \
    anpp.SYSTEM_STATUS_GYROSCOPE_FAILURE
_OVER_RANGE = anpp.SYSTEM_STATUS_ACCELEROMETER_OVER_RANGE | anpp.SYSTEM_STATUS_GYROSCOPE_OVER_RANGE
_MAGNETOMETER_BAD = anpp.SYSTEM_STATUS_MAGNETOMETER_FAILURE | anpp.SYSTEM_STATUS_MAGNETOMETER_OVER_RANGE


class OrientusSampleAssembler(object):
    """`feed(record)` returns (ImuSample or None, MagneticSample or None)."""

    def __init__(self, roll_pitch_std_dev_rad, heading_std_dev_rad, angular_velocity_std_dev_radps,
                 linear_acceleration_std_dev_mps2, magnetic_field_std_dev_tesla, use_device_std_dev=True):
        self.default_orientation_std_dev = (roll_pitch_std_dev_rad, roll_pitch_std_dev_rad, heading_std_dev_rad)
        self.angular_velocity_variance = angular_velocity_std_dev_radps ** 2
        self.linear_acceleration_variance = linear_acceleration_std_dev_mps2 ** 2
        self.magnetic_field_variance = magnetic_field_std_dev_tesla ** 2
        self.use_device_std_dev = use_device_std_dev
        self.orientation_rad = None  # (roll, pitch, heading), NED/FRD
        self.device_std_dev = None
        self._orientation_std_dev = self.default_orientation_std_dev
        self.system_status = 0
        self.filter_status = 0
        self.samples = 0
        self.dropped_failure = 0
        self.dropped_over_range = 0
        self.dropped_not_initialised = 0
        self.dropped_not_finite = 0
        self.magnetic_dropped = 0

    def feed(self, record):
        # By the record's type, one dict lookup where a chain of isinstance tests took up to five (three
        # packets per sample, 100 samples a second).
        handler = self._handlers.get(type(record))
        if handler is None:
            return None, None
        return handler(self, record)

    def _system_state(self, record):
        self.orientation_rad = (record.roll_rad, record.pitch_rad, record.heading_rad)
        self._status(record.system_status, record.filter_status)
        return None, None

    def _euler(self, record):
        self.orientation_rad = (record.roll_rad, record.pitch_rad, record.heading_rad)
        return None, None

    def _status_record(self, record):
        self._status(record.system_status, record.filter_status)
        return None, None

    def _euler_std_dev(self, record):
        self.device_std_dev = (record.roll_rad, record.pitch_rad, record.heading_rad)
        self._orientation_std_dev = self.device_std_dev if self.use_device_std_dev and all(
            math.isfinite(s) and s > 0 for s in self.device_std_dev) else self.default_orientation_std_dev
        return None, None

    def _raw_sensors(self, record):
        return self._sample(record), self._magnetic(record)

    _handlers = {anpp.SystemState: _system_state, anpp.Euler: _euler, anpp.Status: _status_record,
                 anpp.EulerStdDev: _euler_std_dev, anpp.RawSensors: _raw_sensors}

    def _status(self, system_status, filter_status):
        self.system_status = system_status
        self.filter_status = filter_status

    def orientation_std_dev(self):
        """The device's (when it sends them, they are usable and use_device_std_dev), else the datasheet's."""
        return self._orientation_std_dev

    def _sample(self, raw):
        if self.system_status & _FAILURE:
            self.dropped_failure += 1
            return None
        if self.system_status & _OVER_RANGE:
            # A clipped gyro or accelerometer reading is not a measurement (rough paving does this).
            self.dropped_over_range += 1
            return None
        orientation = self.orientation_rad
        if orientation is None or not self.filter_status & anpp.FILTER_STATUS_ORIENTATION_INITIALISED:
            self.dropped_not_initialised += 1
            return None
        if not (all(map(math.isfinite, raw.accelerometers_mps2)) and all(map(math.isfinite, raw.gyroscopes_radps))
                and all(map(math.isfinite, orientation))):
            self.dropped_not_finite += 1
            return None
        std_dev = self.orientation_std_dev()
        heading_std_dev = std_dev[2]
        if not self.filter_status & anpp.FILTER_STATUS_HEADING_INITIALISED:
            heading_std_dev = max(heading_std_dev, math.pi)  # attitude good, heading not yet
        self.samples += 1
        return ImuSample(
            ned_frd_euler_to_enu_flu_quaternion(*orientation),
            (std_dev[0] ** 2, std_dev[1] ** 2, heading_std_dev ** 2),
            frd_to_flu(raw.gyroscopes_radps), self.angular_velocity_variance,
            frd_to_flu(raw.accelerometers_mps2), self.linear_acceleration_variance)

    def _magnetic(self, raw):
        field = raw.magnetometers_mgauss
        if self.system_status & _MAGNETOMETER_BAD or not all(map(math.isfinite, field)):
            self.magnetic_dropped += 1
            return None
        return MagneticSample(tuple(TESLA_PER_MILLIGAUSS * v for v in frd_to_flu(field)), self.magnetic_field_variance)
