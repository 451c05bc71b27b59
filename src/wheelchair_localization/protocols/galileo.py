"""Wire protocol of the Galileo Gen 2 encoder board (firmware/galileo_encoders).

Every record is a frame::

    offset  size  field
    0       2     sync 0xAA 0x55
    2       1     type: 0x01 counts, 0x02 boot
    3       1     payload length N
    4       N     payload (little-endian)
    4+N     2     CRC-16/CCITT-FALSE of bytes 2 .. 4+N-1 (type, length, payload), little-endian

Counts payload (16 bytes): sequence u32, board time in microseconds u32 (both wrap),
left count i32, right count i32 (absolute, x4 quadrature counts since boot).
Boot payload (12 bytes): magic b'WCENC', protocol version u8, counts per revolution
u16, frame period in microseconds u32. The board sends it once after reset.

The decoder resynchronises after garbage by advancing one byte, waits for
partial frames and counts what it throws away. ROS-free.
"""
import struct
from collections import namedtuple

from wheelchair_localization.protocols.crc16 import crc16_ccitt_false

SYNC = b'\xaa\x55'
TYPE_COUNTS = 0x01
TYPE_BOOT = 0x02
BOOT_MAGIC = b'WCENC'
PROTOCOL_VERSION = 1
HEADER_SIZE = 4
CRC_SIZE = 2

_COUNTS = struct.Struct('<IIii')
_BOOT = struct.Struct('<5sBHI')
_PAYLOAD_SIZES = {TYPE_COUNTS: _COUNTS.size, TYPE_BOOT: _BOOT.size}
COUNTS_FRAME_SIZE = HEADER_SIZE + _COUNTS.size + CRC_SIZE

CountsFrame = namedtuple('CountsFrame', 'sequence board_time_us left_count right_count')
BootFrame = namedtuple('BootFrame', 'protocol_version counts_per_revolution period_us')


def _frame(frame_type, payload):
    body = struct.pack('<BB', frame_type, len(payload)) + payload
    return SYNC + body + struct.pack('<H', crc16_ccitt_false(body))


def encode_counts(sequence, board_time_us, left_count, right_count):
    """One counts frame; sequence and time wrap at 2**32 as on the board."""
    return _frame(TYPE_COUNTS, _COUNTS.pack(sequence & 0xFFFFFFFF, board_time_us & 0xFFFFFFFF,
                                            _to_int32(left_count), _to_int32(right_count)))


def encode_boot(counts_per_revolution, period_us, protocol_version=PROTOCOL_VERSION):
    return _frame(TYPE_BOOT, _BOOT.pack(BOOT_MAGIC, protocol_version, counts_per_revolution, period_us))


def _to_int32(value):
    return ((int(value) + 0x80000000) & 0xFFFFFFFF) - 0x80000000


class GalileoDecoder(object):
    """Feeds on bytes, returns the frames found in them, in order."""

    def __init__(self):
        self._buffer = bytearray()
        self.frames_decoded = 0
        self.crc_errors = 0
        self.unknown_types = 0
        self.bad_lengths = 0
        self.bad_boot_magic = 0
        self.bytes_skipped = 0

    def discard_partial(self):
        """Forgets buffered bytes (after a reconnect: they belong to a cut frame)."""
        del self._buffer[:]

    @property
    def pending_bytes(self):
        """Bytes held for a frame not yet complete."""
        return len(self._buffer)

    def feed(self, data):
        self._buffer += data
        frames = []
        buffer = self._buffer
        position = 0
        while True:
            start = buffer.find(SYNC, position)
            if start < 0:
                # Keep a trailing 0xAA: it may be the first half of the next sync.
                keep_from = len(buffer) - 1 if buffer.endswith(b'\xaa') else len(buffer)
                self.bytes_skipped += keep_from - position
                position = keep_from
                break
            self.bytes_skipped += start - position
            position = start
            if len(buffer) - start < HEADER_SIZE:
                break
            frame_type, length = buffer[start + 2], buffer[start + 3]
            expected_length = _PAYLOAD_SIZES.get(frame_type)
            if expected_length is None:
                self.unknown_types += 1
                position = start + 1
                self.bytes_skipped += 1
                continue
            if length != expected_length:
                self.bad_lengths += 1
                position = start + 1
                self.bytes_skipped += 1
                continue
            end = start + HEADER_SIZE + length + CRC_SIZE
            if len(buffer) < end:
                break
            body = bytes(buffer[start + 2:end - CRC_SIZE])
            (crc,) = struct.unpack_from('<H', buffer, end - CRC_SIZE)
            if crc != crc16_ccitt_false(body):
                self.crc_errors += 1
                position = start + 1
                self.bytes_skipped += 1
                continue
            frame = self._decode_payload(frame_type, body[2:])
            if frame is not None:
                frames.append(frame)
                self.frames_decoded += 1
            position = end
        del buffer[:position]
        return frames

    def _decode_payload(self, frame_type, payload):
        if frame_type == TYPE_COUNTS:
            return CountsFrame(*_COUNTS.unpack(payload))
        magic, version, counts_per_revolution, period_us = _BOOT.unpack(payload)
        if magic != BOOT_MAGIC:
            self.bad_boot_magic += 1
            return None
        return BootFrame(version, counts_per_revolution, period_us)
