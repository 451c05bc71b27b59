"""Which of the chair's devices is talking, judged from the bytes alone: the three protocol decoders the
drivers use (ANPP for the Orientus, NMEA 0183 for the BU-353, our frames for the Galileo) each read the
same bytes, and a device is named by the protocol whose checksummed frames it sends. A checksum makes a
false identification from noise or a wrong baud rate practically impossible (a CRC16 frame by chance is
1 in 65536), so MIN_FRAMES valid frames are evidence enough. ROS-free.
"""
from collections import namedtuple

from wheelchair_localization.protocols import anpp, galileo, nmea

ENCODERS, IMU, GPS = 'encoders', 'imu', 'gps'
DEVICES = (ENCODERS, IMU, GPS)
DEVICE_NAMES = {ENCODERS: 'Galileo encoder board', IMU: 'Orientus AHRS (ANPP)', GPS: 'BU-353 GPS (NMEA)'}
# The baud rates each device is listened for at, the usual one first: the Galileo sketch and the Orientus'
# factory setting are 115200; the BU-353 speaks NMEA at 4800 but may have been set to another standard rate.
BINARY_BAUDS = (115200,)
NMEA_BAUDS = (4800, 9600, 19200, 38400, 57600, 115200)
EXPECTED_BAUD = {ENCODERS: 115200, IMU: 115200, GPS: 4800}
MIN_FRAMES = 2

Identification = namedtuple('Identification', 'device evidence frames errors rate_hz')


class ProtocolSniffer(object):
    """Feeds bytes to all three decoders; `identify()` says which protocol, if any, they carried."""

    def __init__(self):
        self.anpp = anpp.AnppDecoder()
        self.anpp_interpreter = anpp.PacketInterpreter()
        self.galileo = galileo.GalileoDecoder()
        self.nmea = nmea.NmeaStreamParser()
        self.bytes_seen = 0
        self.anpp_ids = set()
        self.device_information = None
        self.boot = None
        self.counts_frames = 0
        self.talkers = set()
        self.sentence_types = set()

    def feed(self, data):
        self.bytes_seen += len(data)
        for packet in self.anpp.feed(data):
            self.anpp_ids.add(packet.packet_id)
            if packet.packet_id == anpp.ID_DEVICE_INFORMATION:
                self.device_information = self.anpp_interpreter.interpret(packet)
        for frame in self.galileo.feed(data):
            if isinstance(frame, galileo.BootFrame):
                self.boot = frame
            else:
                self.counts_frames += 1
        for sentence in self.nmea.feed(data):
            self.talkers.add(sentence.talker)
            self.sentence_types.add(sentence.sentence_type)

    def nmea_sentences(self):
        return self.nmea.sentences + self.nmea.ignored + self.nmea.proprietary

    def identify(self, duration_s):
        """The device these bytes came from over duration_s of listening, or None."""
        rate = (lambda frames: frames / duration_s) if duration_s > 0 else (lambda frames: 0.0)
        galileo_frames = self.galileo.frames_decoded
        if self.anpp.packets >= MIN_FRAMES and self.anpp.packets >= galileo_frames:
            ids = ', '.join(str(i) for i in sorted(self.anpp_ids))
            evidence = 'ANPP: %d packets (ids %s)' % (self.anpp.packets, ids)
            if self.device_information is not None:
                serial = self.device_information.serial_number.rstrip(b'\0').decode('ascii', 'replace')
                evidence += ', device id %d, serial %s' % (self.device_information.device_id, serial)
            # Header (LRC) misses are the search for a packet start, not errors: only failed CRCs count.
            return Identification(IMU, evidence, self.anpp.packets, self.anpp.crc_errors, rate(self.anpp.packets))
        if galileo_frames >= MIN_FRAMES or self.boot is not None:
            if self.boot is not None:
                evidence = 'Galileo: boot frame, protocol %d, %d counts/rev, %.0f ms period; %d count frames' % (
                    self.boot.protocol_version, self.boot.counts_per_revolution, self.boot.period_us * 1e-3,
                    self.counts_frames)
            else:
                evidence = 'Galileo: %d count frames (protocol %d framing; no boot frame heard)' % (
                    self.counts_frames, galileo.PROTOCOL_VERSION)
            errors = self.galileo.crc_errors
            return Identification(ENCODERS, evidence, galileo_frames, errors, rate(self.counts_frames))
        sentences = self.nmea_sentences()
        if sentences >= MIN_FRAMES:
            evidence = 'NMEA: %d sentences, talker %s (%s)' % (
                sentences, '/'.join(sorted(self.talkers)) or '?', ' '.join(sorted(self.sentence_types)) or 'other')
            errors = self.nmea.bad_checksums + self.nmea.parse_errors
            return Identification(GPS, evidence, sentences, errors, rate(sentences))
        if self.nmea.sirf_binary >= MIN_FRAMES:
            evidence = 'SiRF binary: %d messages (a BU-353 left in binary mode; --configure switches it to NMEA)' % (
                self.nmea.sirf_binary)
            return Identification(GPS, evidence, self.nmea.sirf_binary, 0, rate(self.nmea.sirf_binary))
        return None
