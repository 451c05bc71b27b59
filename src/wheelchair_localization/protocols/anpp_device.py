"""The device's side of ANPP: the packets an Orientus sends, and reading the
configuration packets a host sends it. The simulator's emulated Orientus speaks
through this module, so the driver is tested against bytes laid out exactly as
`anpp` decodes them (the same field order as the ANPP reference). ROS-free.
"""
import struct
from collections import namedtuple

from wheelchair_localization.protocols import anpp

PacketPeriods = namedtuple('PacketPeriods', 'permanent clear_existing periods')  # periods: {id: ticks}
PacketTimerPeriod = namedtuple('PacketTimerPeriod', 'permanent utc_synchronisation period_us')


def encode_system_state(state):
    return anpp.encode_packet(anpp.ID_SYSTEM_STATE, struct.pack(
        '<HHIIddd16f', state.system_status, state.filter_status, state.unix_time_s, state.microseconds,
        state.latitude_rad, state.longitude_rad, state.height_m, *(
            tuple(state.velocity_ned_mps) + tuple(state.body_acceleration_mps2) +
            (state.g_force, state.roll_rad, state.pitch_rad, state.heading_rad) +
            tuple(state.angular_velocity_radps) + tuple(state.position_std_dev_m))))


def encode_raw_sensors(raw):
    return anpp.encode_packet(anpp.ID_RAW_SENSORS, struct.pack(
        '<12f', *(tuple(raw.accelerometers_mps2) + tuple(raw.gyroscopes_radps) + tuple(raw.magnetometers_mgauss) +
                  (raw.imu_temperature_c, raw.pressure_pa, raw.pressure_temperature_c))))


def encode_status(system_status, filter_status):
    return anpp.encode_packet(anpp.ID_STATUS, struct.pack('<HH', system_status, filter_status))


def encode_euler(roll_rad, pitch_rad, heading_rad):
    return anpp.encode_packet(anpp.ID_EULER, struct.pack('<3f', roll_rad, pitch_rad, heading_rad))


def encode_euler_std_dev(roll_rad, pitch_rad, heading_rad):
    return anpp.encode_packet(anpp.ID_EULER_STD_DEV, struct.pack('<3f', roll_rad, pitch_rad, heading_rad))


def encode_device_information(software_version, device_id, hardware_revision, serial_number):
    return anpp.encode_packet(anpp.ID_DEVICE_INFORMATION, struct.pack(
        '<III12s', software_version, device_id, hardware_revision, serial_number))


def encode_acknowledge(packet_id, packet_crc, result=0):
    return anpp.encode_packet(anpp.ID_ACKNOWLEDGE, struct.pack('<BHB', packet_id, packet_crc, result))


def decode_command(packet):
    """A host's configuration packet as a record, or None for anything else
    (or a malformed one)."""
    data = packet.data
    if packet.packet_id == anpp.ID_PACKET_TIMER_PERIOD and len(data) == 4:
        return PacketTimerPeriod(*struct.unpack('<BBH', data))
    if packet.packet_id == anpp.ID_PACKET_PERIODS and len(data) >= 2 and (len(data) - 2) % 5 == 0:
        permanent, clear_existing = struct.unpack('<BB', data[:2])
        periods = dict(struct.unpack('<BI', data[i:i + 5]) for i in range(2, len(data), 5))
        return PacketPeriods(permanent, clear_existing, periods)
    if packet.packet_id == anpp.ID_MAGNETIC_CALIBRATION_VALUES and len(data) == 49:
        return anpp.PacketInterpreter().interpret(packet)
    if packet.packet_id == anpp.ID_REQUEST:
        return tuple(bytearray(data))
    return None
