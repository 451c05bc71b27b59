"""Advanced Navigation Packet Protocol (ANPP), as spoken by the Orientus AHRS.

A packet is a 5-byte header (LRC, id, data length, CRC16 of the data, little-
endian) followed by the data. The LRC protects the header, CRC-16/CCITT-FALSE
the data; all fields are little-endian, floats IEEE-754. The decoder finds
packets in a byte stream: a header whose LRC fails, or data whose CRC fails,
advances the search by one byte (the packet may start inside what looked like
a header); a packet not yet complete waits for more bytes. ROS-free.
"""
import struct
from collections import namedtuple

from wheelchair_localization.protocols.crc16 import crc16_ccitt_false

HEADER_SIZE = 5
MAX_DATA_SIZE = 255

ID_ACKNOWLEDGE = 0
ID_REQUEST = 1
ID_DEVICE_INFORMATION = 3
ID_SYSTEM_STATE = 20
ID_UNIX_TIME = 21
ID_STATUS = 23
ID_EULER_STD_DEV = 26
ID_QUATERNION_STD_DEV = 27
ID_RAW_SENSORS = 28
ID_ACCELERATION = 37
ID_EULER = 39
ID_QUATERNION = 40
ID_ANGULAR_VELOCITY = 42
ID_PACKET_TIMER_PERIOD = 180
ID_PACKET_PERIODS = 181
ID_MAGNETIC_CALIBRATION_VALUES = 189

Acknowledge = namedtuple('Acknowledge', 'packet_id packet_crc result')
DeviceInformation = namedtuple('DeviceInformation', 'software_version device_id hardware_revision serial_number')
SystemState = namedtuple('SystemState', [
    'system_status', 'filter_status', 'unix_time_s', 'microseconds', 'latitude_rad', 'longitude_rad',
    'height_m', 'velocity_ned_mps', 'body_acceleration_mps2', 'g_force', 'roll_rad', 'pitch_rad',
    'heading_rad', 'angular_velocity_radps', 'position_std_dev_m'])
UnixTime = namedtuple('UnixTime', 'unix_time_s microseconds')
Status = namedtuple('Status', 'system_status filter_status')
EulerStdDev = namedtuple('EulerStdDev', 'roll_rad pitch_rad heading_rad')
QuaternionStdDev = namedtuple('QuaternionStdDev', 'q0 q1 q2 q3')
RawSensors = namedtuple('RawSensors', [
    'accelerometers_mps2', 'gyroscopes_radps', 'magnetometers_mgauss', 'imu_temperature_c', 'pressure_pa',
    'pressure_temperature_c'])
Acceleration = namedtuple('Acceleration', 'acceleration_mps2')
Euler = namedtuple('Euler', 'roll_rad pitch_rad heading_rad')
Quaternion = namedtuple('Quaternion', 'q0 q1 q2 q3')  # q0 is the scalar part
AngularVelocity = namedtuple('AngularVelocity', 'angular_velocity_radps')
MagneticCalibrationValues = namedtuple('MagneticCalibrationValues', 'permanent hard_iron_mgauss soft_iron')

# System status bits (ANPP reference).
SYSTEM_STATUS_BITS = {
    0: 'system failure', 1: 'accelerometer sensor failure', 2: 'gyroscope sensor failure',
    3: 'magnetometer sensor failure', 4: 'pressure sensor failure', 5: 'GNSS failure',
    6: 'accelerometer over range', 7: 'gyroscope over range', 8: 'magnetometer over range',
    9: 'pressure over range', 10: 'minimum temperature alarm', 11: 'maximum temperature alarm',
    12: 'low voltage alarm', 13: 'high voltage alarm', 14: 'GNSS antenna disconnected',
    15: 'data output overflow alarm'}
SYSTEM_STATUS_SYSTEM_FAILURE = 1 << 0
SYSTEM_STATUS_ACCELEROMETER_FAILURE = 1 << 1
SYSTEM_STATUS_GYROSCOPE_FAILURE = 1 << 2
SYSTEM_STATUS_MAGNETOMETER_FAILURE = 1 << 3
SYSTEM_STATUS_ACCELEROMETER_OVER_RANGE = 1 << 6
SYSTEM_STATUS_GYROSCOPE_OVER_RANGE = 1 << 7
SYSTEM_STATUS_MAGNETOMETER_OVER_RANGE = 1 << 8
FILTER_STATUS_ORIENTATION_INITIALISED = 1 << 0
FILTER_STATUS_HEADING_INITIALISED = 1 << 2
FILTER_STATUS_MAGNETIC_HEADING_ACTIVE = 1 << 10


def _decode_system_state(data):
    v = struct.unpack('<HHIIddd16f', data)
    return SystemState(v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7:10], v[10:13], v[13], v[14], v[15], v[16],
                       v[17:20], v[20:23])


def _decode_raw_sensors(data):
    v = struct.unpack('<12f', data)
    return RawSensors(v[0:3], v[3:6], v[6:9], v[9], v[10], v[11])


def _decode_magnetic_calibration(data):
    v = struct.unpack('<B12f', data)
    return MagneticCalibrationValues(v[0], v[1:4], (v[4:7], v[7:10], v[10:13]))


# id -> (data size, decoder)
_DECODERS = {
    ID_ACKNOWLEDGE: (4, lambda d: Acknowledge(*struct.unpack('<BHB', d))),
    ID_DEVICE_INFORMATION: (24, lambda d: DeviceInformation(*struct.unpack('<III12s', d))),
    ID_SYSTEM_STATE: (100, _decode_system_state),
    ID_UNIX_TIME: (8, lambda d: UnixTime(*struct.unpack('<II', d))),
    ID_STATUS: (4, lambda d: Status(*struct.unpack('<HH', d))),
    ID_EULER_STD_DEV: (12, lambda d: EulerStdDev(*struct.unpack('<3f', d))),
    ID_QUATERNION_STD_DEV: (16, lambda d: QuaternionStdDev(*struct.unpack('<4f', d))),
    ID_RAW_SENSORS: (48, _decode_raw_sensors),
    ID_ACCELERATION: (12, lambda d: Acceleration(struct.unpack('<3f', d))),
    ID_EULER: (12, lambda d: Euler(*struct.unpack('<3f', d))),
    ID_QUATERNION: (16, lambda d: Quaternion(*struct.unpack('<4f', d))),
    ID_ANGULAR_VELOCITY: (12, lambda d: AngularVelocity(struct.unpack('<3f', d))),
    ID_MAGNETIC_CALIBRATION_VALUES: (49, lambda d: _decode_magnetic_calibration(d)),
}


def header_lrc(packet_id, length, crc):
    return (((packet_id + length + (crc & 0xFF) + (crc >> 8)) ^ 0xFF) + 1) & 0xFF


_HEADER = struct.Struct('<BBBH')


def encode_packet(packet_id, data):
    length = len(data)
    if length > MAX_DATA_SIZE:
        raise ValueError('ANPP data is at most %d bytes, got %d' % (MAX_DATA_SIZE, length))
    crc = crc16_ccitt_false(data)
    return _HEADER.pack(header_lrc(packet_id, length, crc), packet_id, length, crc) + bytes(data)


def encode_request(packet_ids):
    """Asks the device to send each listed packet once."""
    return encode_packet(ID_REQUEST, bytes(bytearray(packet_ids)))


def encode_packet_timer_period(period_us, permanent=False, utc_synchronisation=True):
    """The base tick that packet periods count in (default 1000 us)."""
    return encode_packet(ID_PACKET_TIMER_PERIOD, struct.pack('<BBH', int(permanent), int(utc_synchronisation),
                                                             period_us))


def encode_packet_periods(periods, permanent=False, clear_existing=True):
    """`periods`: {packet id: period in packet-timer ticks}."""
    data = struct.pack('<BB', int(permanent), int(clear_existing))
    for packet_id, period in sorted(periods.items()):
        data += struct.pack('<BI', packet_id, period)
    return encode_packet(ID_PACKET_PERIODS, data)


def encode_magnetic_calibration_values(hard_iron_mgauss, soft_iron, permanent=True):
    """Hard-iron offset (3 values, mG) and row-major 3x3 soft-iron matrix."""
    soft = [value for row in soft_iron for value in row] if len(soft_iron) == 3 else list(soft_iron)
    if len(hard_iron_mgauss) != 3 or len(soft) != 9:
        raise ValueError('hard iron needs 3 values and soft iron 9')
    return encode_packet(ID_MAGNETIC_CALIBRATION_VALUES,
                         struct.pack('<B12f', int(permanent), *(list(hard_iron_mgauss) + soft)))


Packet = namedtuple('Packet', 'packet_id data')


class AnppDecoder(object):
    """Finds packets in bytes; `feed` returns the complete, CRC-checked packets."""

    def __init__(self):
        self._buffer = bytearray()
        self.packets = 0
        self.crc_errors = 0
        self.lrc_errors = 0
        self.bytes_skipped = 0

    def discard_partial(self):
        del self._buffer[:]

    @property
    def pending_bytes(self):
        """Bytes held for a packet not yet complete."""
        return len(self._buffer)

    def feed(self, data):
        buffer = self._buffer
        buffer += data
        stream = bytes(buffer)  # its slices are the packets' data, copied once
        packets = []
        position = 0
        size = len(stream)
        crc = crc16_ccitt_false
        unpack_header = _HEADER.unpack_from
        while size - position >= HEADER_SIZE:
            lrc, packet_id, length, data_crc = unpack_header(stream, position)
            if header_lrc(packet_id, length, data_crc) != lrc:
                self.lrc_errors += 1
                position += 1
                self.bytes_skipped += 1
                continue
            end = position + HEADER_SIZE + length
            if end > size:
                break  # wait for the rest
            data_bytes = stream[position + HEADER_SIZE:end]
            if crc(data_bytes) != data_crc:
                self.crc_errors += 1
                position += 1
                self.bytes_skipped += 1
                continue
            packets.append(Packet(packet_id, data_bytes))
            self.packets += 1
            position = end
        del buffer[:position]
        return packets


class PacketInterpreter(object):
    """Turns packets into records; counts unknown ids and wrong lengths."""

    def __init__(self):
        self.decoded = 0
        self.unknown_ids = 0
        self.bad_lengths = 0

    def interpret(self, packet):
        entry = _DECODERS.get(packet.packet_id)
        if entry is None:
            self.unknown_ids += 1
            return None
        size, decode = entry
        if len(packet.data) != size:
            self.bad_lengths += 1
            return None
        self.decoded += 1
        return decode(packet.data)


def active_status_flags(system_status):
    return [name for bit, name in sorted(SYSTEM_STATUS_BITS.items()) if system_status & (1 << bit)]
