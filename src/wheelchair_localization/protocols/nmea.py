"""NMEA 0183 from a byte stream, as real receivers send it. ROS-free.

Lines are cut at LF; what pynmea2 then parses with its checksum enforced is
returned. Everything else is counted, never raised: bad checksums, lines with
non-ASCII bytes, lines spliced by a lost newline (the last '$' wins, and its
checksum decides), overlong lines, proprietary $P... sentences, sentences we do
not use, and SiRF binary (0xA0 0xA2 ... 0xB0 0xB3), which a SiRF receiver left
in binary mode sends instead of NMEA.
"""
import pynmea2

# The standard's limit is 82 characters; allow some slack for receivers that exceed it.
MAX_LINE_BYTES = 120
SIRF_BINARY_START = b'\xa0\xa2'
SIRF_BINARY_END = b'\xb0\xb3'
USED_SENTENCE_TYPES = ('GGA', 'RMC', 'GLL', 'GSA', 'VTG', 'GST')


# SiRF binary message 129, "switch to NMEA": (period in seconds, checksum on) for
# GGA, GLL, GSA, GSV, RMC, VTG, MSS, EPE, ZDA and one unused slot.
_SIRF_NMEA_PERIODS_S = (1, 0, 1, 5, 1, 1, 0, 0, 0, 0)


def sirf_switch_to_nmea_command(baud=4800):
    """The SiRF binary frame that puts a receiver left in binary mode back on NMEA
    (GGA, GSA, RMC, VTG every second, GSV every 5 s) at `baud`."""
    payload = bytearray([129, 2])  # message id; mode 2 = keep the debug setting
    for period_s in _SIRF_NMEA_PERIODS_S:
        payload += bytes([period_s, 1 if period_s else 0])
    payload += baud.to_bytes(2, 'big')
    checksum = sum(payload) & 0x7FFF
    return (SIRF_BINARY_START + len(payload).to_bytes(2, 'big') + bytes(payload) + checksum.to_bytes(2, 'big')
            + SIRF_BINARY_END)


class NmeaStreamParser(object):
    def __init__(self):
        self._partial = bytearray()
        self.sentences = 0
        self.bad_checksums = 0
        self.parse_errors = 0
        self.garbage_lines = 0
        self.non_ascii_lines = 0
        self.spliced_lines = 0
        self.overlong_lines = 0
        self.proprietary = 0
        self.ignored = 0
        self.other_talkers = 0
        self.sirf_binary = 0

    def discard_partial(self):
        del self._partial[:]

    @property
    def binary_mode_detected(self):
        return self.sirf_binary > 0

    def feed(self, data):
        """Returns the pynmea2 sentences of GGA, RMC, GLL, GSA, VTG and GST type completed by `data`."""
        self._partial += data
        self._remove_sirf_binary()
        *lines, rest = self._partial.split(b'\n')
        if len(rest) > MAX_LINE_BYTES:
            self.overlong_lines += 1
            start = rest.rfind(b'$')  # a sentence may still be starting at the end
            rest = rest[start:] if 0 <= start and len(rest) - start <= MAX_LINE_BYTES else b''
        self._partial = bytearray(rest)
        sentences = []
        for line in lines:
            sentence = self._parse_line(bytes(line))
            if sentence is not None:
                sentences.append(sentence)
        return sentences

    def _remove_sirf_binary(self):
        """Cuts complete SiRF binary messages (start 0xA0 0xA2, end 0xB0 0xB3) out of
        the buffer and counts them; binary carries no line ends, so it must not wait
        for one."""
        buffer = self._partial
        while True:
            start = buffer.find(SIRF_BINARY_START)
            if start < 0:
                return
            end = buffer.find(SIRF_BINARY_END, start + 2)
            if end < 0:
                return  # wait for the rest of the message
            self.sirf_binary += 1
            del buffer[start:end + len(SIRF_BINARY_END)]

    def _parse_line(self, raw):
        raw = raw.strip(b'\r\n\x00 ')
        if not raw:
            return None
        start = raw.rfind(b'$')
        if start < 0:
            if len(raw) > MAX_LINE_BYTES:
                self.overlong_lines += 1
            else:
                self.garbage_lines += 1
            return None
        if start > 0:
            self.spliced_lines += 1
        raw = raw[start:]
        if len(raw) > MAX_LINE_BYTES:
            self.overlong_lines += 1
            return None
        try:
            line = raw.decode('ascii')
        except UnicodeDecodeError:
            self.non_ascii_lines += 1
            return None
        if not line.isprintable():
            self.non_ascii_lines += 1
            return None
        if line.startswith('$P'):
            self.proprietary += 1
            return None
        try:
            sentence = pynmea2.parse(line, check=True)
        except pynmea2.ChecksumError:
            self.bad_checksums += 1
            return None
        except (pynmea2.ParseError, ValueError, TypeError, AttributeError, IndexError):
            self.parse_errors += 1
            return None
        sentence_type = getattr(sentence, 'sentence_type', '')
        if sentence_type not in USED_SENTENCE_TYPES:
            self.ignored += 1
            return None
        if getattr(sentence, 'talker', 'GP') != 'GP':
            self.other_talkers += 1
        self.sentences += 1
        return sentence
