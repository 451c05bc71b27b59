"""A ROS bag (format 2.0, uncompressed) written in one pass by a process that only appends: the offline
simulated runs (sim/offline_run.py), which write some 300 messages per simulated second.

Why not rosbag.Bag: its writer is general (appending, reading while writing, compression, encryption) and
pays for it on every message: a seek, a dict of header fields packed one by one, and a binary-search
insert into an index of the whole bag, about 25 us a message, a quarter of a simulated run's CPU. This
writer keeps the chunk being written in memory and each record's header bytes fixed per connection.

The file is the one rosbag.Bag writes for the same calls (the same records in the same order, chunks cut
at the same threshold: a test compares the bytes), so rosbag, rqt_bag and the C++ reader read it as any
other. ROS-free but for the messages' genpy classes (their type, md5 sum and definition)."""
import io
import struct

_VERSION_LINE = b'#ROSBAG V2.0\n'
_FILE_HEADER_LENGTH = 4096  # the bag header record is padded to this (the index position is filled in last)
_OP_MESSAGE_DATA, _OP_FILE_HEADER, _OP_INDEX_DATA, _OP_CHUNK, _OP_CHUNK_INFO, _OP_CONNECTION = 2, 3, 4, 5, 6, 7
_INDEX_VERSION = 1
_CHUNK_INFO_VERSION = 1
DEFAULT_CHUNK_THRESHOLD_BYTES = 768 * 1024  # rosbag's default

_UINT32 = struct.Struct('<L')
_TIME_AND_SIZE = struct.Struct('<LLL')  # secs, nsecs, then the length of the data that follows
_INDEX_ENTRY = struct.Struct('<LLL')  # secs, nsecs, offset in the chunk


def _field(name, value):
    if not isinstance(value, bytes):
        value = value.encode()
    return _UINT32.pack(len(name) + 1 + len(value)) + name.encode() + b'=' + value


def _header(fields):
    """A record header: its length, then each name=value with its own length."""
    data = b''.join(_field(name, value) for name, value in fields)
    return _UINT32.pack(len(data)) + data


def _record(fields, data):
    return _header(fields) + _UINT32.pack(len(data)) + data


class _Connection(object):
    __slots__ = ('id', 'message_prefix', 'record')

    def __init__(self, connection_id, topic, message_type, md5sum, definition):
        self.id = connection_id
        # Everything of a message record up to its time, the same for each message of the connection.
        self.message_prefix = _header((('op', bytes([_OP_MESSAGE_DATA])), ('conn', _UINT32.pack(connection_id)),
                                       ('time', b'\0' * 8)))[:-8]
        self.record = _header((('op', bytes([_OP_CONNECTION])), ('topic', topic),
                               ('conn', _UINT32.pack(connection_id)))) + _header(
            (('topic', topic), ('type', message_type), ('md5sum', md5sum), ('message_definition', definition)))


class _Chunk(object):
    """The chunk being written: its data, and per connection (in the order they first appear in it) the
    (secs, nsecs, offset) of each message."""

    def __init__(self, position):
        self.position = position
        self.data = bytearray()
        self.entries = {}
        self.start = self.end = None


class BagWriter(object):
    """write_raw(topic, (type, bytes, md5sum, message class), secs, nsecs) or write(topic, message, secs,
    nsecs); then close() (or use it as a context manager). Stamps are the record times."""

    def __init__(self, path, chunk_threshold_bytes=DEFAULT_CHUNK_THRESHOLD_BYTES):
        self.chunk_threshold_bytes = chunk_threshold_bytes
        self._file = open(path, 'wb')
        self._file.write(_VERSION_LINE)
        self._file_header_position = self._file.tell()
        self._write_file_header(0, 0, 0)
        self._position = self._file.tell()
        self._connections = {}  # topic -> _Connection
        self._chunks = []  # (position, start, end, [(connection id, messages)]) of each chunk written
        self._chunk = None
        self._buffer = io.BytesIO()

    def __enter__(self):
        return self

    def __exit__(self, *exception):
        self.close()

    def write(self, topic, message, secs, nsecs):
        """A genpy message (or anything with serialize() and its class's _type, _md5sum, _full_text)."""
        buffer = self._buffer
        buffer.seek(0)
        buffer.truncate(0)
        message.serialize(buffer)
        cls = type(message)
        self._append(topic, cls._type, cls._md5sum, cls, buffer.getvalue(), secs, nsecs)

    def write_raw(self, topic, raw, secs, nsecs):
        """raw: (type, serialized bytes, md5sum, message class), as rosbag's write(..., raw=True) takes it."""
        message_type, data, md5sum, message_class = raw
        self._append(topic, message_type, md5sum, message_class, data, secs, nsecs)

    def _append(self, topic, message_type, md5sum, message_class, data, secs, nsecs):
        chunk = self._chunk
        if chunk is None:
            chunk = self._chunk = _Chunk(self._position)
        connection = self._connections.get(topic)
        if connection is None:
            connection = _Connection(len(self._connections), topic, message_type, md5sum, message_class._full_text)
            self._connections[topic] = connection
            chunk.data += connection.record
        entries = chunk.entries.get(connection.id)
        if entries is None:
            entries = chunk.entries[connection.id] = []
        entries.append((secs, nsecs, len(chunk.data)))
        stamp = (secs, nsecs)
        if chunk.start is None or stamp < chunk.start:
            chunk.start = stamp
        if chunk.end is None or stamp > chunk.end:
            chunk.end = stamp
        chunk.data += connection.message_prefix
        chunk.data += _TIME_AND_SIZE.pack(secs, nsecs, len(data))
        chunk.data += data
        if len(chunk.data) > self.chunk_threshold_bytes:
            self._write_chunk()

    def _write_chunk(self):
        chunk, self._chunk = self._chunk, None
        size = _UINT32.pack(len(chunk.data))
        out = [_header((('op', bytes([_OP_CHUNK])), ('compression', 'none'), ('size', size))), size, chunk.data]
        for connection_id, entries in chunk.entries.items():
            # A back-dated stamp goes before the later ones already written, after any equal (as rosbag sorts).
            entries.sort(key=lambda entry: (entry[0], entry[1]))
            index = b''.join(_INDEX_ENTRY.pack(*entry) for entry in entries)
            out.append(_record((('op', bytes([_OP_INDEX_DATA])), ('conn', _UINT32.pack(connection_id)),
                                ('ver', _UINT32.pack(_INDEX_VERSION)), ('count', _UINT32.pack(len(entries)))),
                               index))
        for part in out:
            self._file.write(part)
            self._position += len(part)
        self._chunks.append((chunk.position, chunk.start, chunk.end,
                             [(c, len(entries)) for c, entries in chunk.entries.items()]))

    def close(self):
        if self._file is None:
            return
        if self._chunk is not None:
            self._write_chunk()
        index_position = self._position
        for connection in self._connections.values():
            self._file.write(connection.record)
        for position, start, end, counts in self._chunks:
            self._file.write(_record(
                (('op', bytes([_OP_CHUNK_INFO])), ('ver', _UINT32.pack(_CHUNK_INFO_VERSION)),
                 ('chunk_pos', struct.pack('<Q', position)), ('start_time', struct.pack('<LL', *start)),
                 ('end_time', struct.pack('<LL', *end)), ('count', _UINT32.pack(len(counts)))),
                b''.join(struct.pack('<LL', c, n) for c, n in counts)))
        self._file.seek(self._file_header_position)
        self._write_file_header(index_position, len(self._connections), len(self._chunks))
        self._file.close()
        self._file = None

    def _write_file_header(self, index_position, connection_count, chunk_count):
        header = _header((('op', bytes([_OP_FILE_HEADER])), ('index_pos', struct.pack('<Q', index_position)),
                          ('conn_count', _UINT32.pack(connection_count)),
                          ('chunk_count', _UINT32.pack(chunk_count))))
        padding = b' ' * max(0, _FILE_HEADER_LENGTH - (len(header) - 4))
        self._file.write(header + _UINT32.pack(len(padding)) + padding)
