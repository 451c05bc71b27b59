"""The Orientus' ANPP bytes to sensor_msgs/Imu and MagneticField in ENU/FLU,
without ROS I/O: what orientus_driver publishes, and what an in-process
simulated run records (sim/offline_run.py)."""
import math

from sensor_msgs.msg import Imu, MagneticField

from wheelchair_localization.calibration.calibration_file import apply_to_sample
from wheelchair_localization.imu.orientus_sample import OrientusSampleAssembler
from wheelchair_localization.protocols import anpp


def _diagonal(variances):
    matrix = [0.0] * 9
    for i, variance in enumerate(variances):
        matrix[4 * i] = variance
    return matrix


class OrientusConverter(object):
    """`parameters`: an OrientusParameters (orientus_node.load_parameters). `on_refused(packet_id, result)`
    hears of configuration packets the device refused."""

    def __init__(self, parameters, on_refused=None):
        self.parameters = parameters
        self.decoder = anpp.AnppDecoder()
        self.interpreter = anpp.PacketInterpreter()
        self.assembler = OrientusSampleAssembler(
            math.radians(parameters.roll_pitch_std_dev_deg), math.radians(parameters.heading_std_dev_deg),
            parameters.angular_velocity_std_dev_radps, parameters.linear_acceleration_std_dev_mps2,
            parameters.magnetic_field_std_dev_tesla, parameters.use_device_std_dev)
        self.device_information = None
        self.on_refused = on_refused or (lambda packet_id, result: None)

    def discard_partial(self):
        self.decoder.discard_partial()

    def feed(self, data, stamp, magnetic_wanted=True):
        """(imu messages, magnetic field messages) the bytes complete, stamped `stamp`; with stamp None (no
        clock yet) the packets still update the device's state but no message is made. magnetic_wanted False
        (nobody subscribes imu/mag): no magnetic field message is made."""
        imu_messages, magnetic_messages = [], []
        for packet in self.decoder.feed(data):
            record = self.interpreter.interpret(packet)
            if record is None:
                continue
            if isinstance(record, anpp.DeviceInformation):
                self.device_information = record
                continue
            if isinstance(record, anpp.Acknowledge) and record.result != 0:
                self.on_refused(record.packet_id, record.result)
                continue
            sample, magnetic = self.assembler.feed(record)
            if stamp is None:
                continue
            if sample is not None:
                imu_messages.append(self.imu_message(sample, stamp))
            if magnetic is not None and magnetic_wanted:
                magnetic_messages.append(self.magnetic_message(magnetic, stamp))
        return imu_messages, magnetic_messages

    def imu_message(self, sample, stamp):
        message = Imu()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        w, x, y, z = sample.orientation_enu_flu
        message.orientation.w, message.orientation.x, message.orientation.y, message.orientation.z = w, x, y, z
        message.orientation_covariance = _diagonal(sample.orientation_variance_rad2)
        (message.angular_velocity.x, message.angular_velocity.y,
         message.angular_velocity.z) = sample.angular_velocity_flu_radps
        message.angular_velocity_covariance = _diagonal((sample.angular_velocity_variance,) * 3)
        (message.linear_acceleration.x, message.linear_acceleration.y,
         message.linear_acceleration.z) = sample.linear_acceleration_flu_mps2
        message.linear_acceleration_covariance = _diagonal((sample.linear_acceleration_variance,) * 3)
        return message

    def magnetic_message(self, magnetic, stamp):
        message = MagneticField()
        message.header.stamp = stamp
        message.header.frame_id = self.parameters.frame_id
        field = magnetic.field_flu_tesla
        if self.parameters.magnetic_calibration is not None:
            field = apply_to_sample(self.parameters.magnetic_calibration, field)
        message.magnetic_field.x, message.magnetic_field.y, message.magnetic_field.z = field
        message.magnetic_field_covariance = _diagonal((magnetic.variance_tesla2,) * 3)
        return message
