"""Fuzz and property tests of the three stream parsers: random and mutated byte
streams (100,000 per parser, seeded) never raise, and a valid frame embedded in
the noise is still found. Hypothesis adds shrinking property tests on top."""
import random
import struct

import pynmea2
from hypothesis import given, settings
from hypothesis import strategies as st

from wheelchair_localization.protocols import anpp, galileo
from wheelchair_localization.protocols.nmea import NmeaStreamParser

STREAMS_PER_PARSER = 100000


def galileo_frame(rng):
    return galileo.encode_counts(rng.getrandbits(32), rng.getrandbits(32), rng.getrandbits(31), -rng.getrandbits(31))


def anpp_frame(rng):
    return anpp.encode_packet(anpp.ID_EULER, struct.pack('<3f', rng.random(), rng.random(), rng.random()))


def nmea_sentence(rng):
    body = 'GPGGA,%02d%02d%02d.000,%04d.%04d,S,%05d.%04d,E,1,08,1.1,59.9,M,23.7,M,,0000' % (
        rng.randrange(24), rng.randrange(60), rng.randrange(60), rng.randrange(9000), rng.randrange(10000),
        rng.randrange(18000), rng.randrange(10000))
    return ('$%s*%02X\r\n' % (body, pynmea2.NMEASentence.checksum(body))).encode('ascii')


def noise(rng, size, alphabet=None):
    if alphabet is None:
        return bytes(rng.getrandbits(8) for _ in range(size))
    return bytes(rng.choice(alphabet) for _ in range(size))


def mutate(rng, frame):
    data = bytearray(frame)
    for _ in range(rng.randrange(1, 4)):
        kind = rng.randrange(3)
        position = rng.randrange(len(data)) if data else 0
        if kind == 0 and data:
            data[position] ^= 1 << rng.randrange(8)
        elif kind == 1 and data:
            del data[position]
        else:
            data.insert(position, rng.getrandbits(8))
    return bytes(data)


# NMEA noise: printable text with the characters that matter ($ * , CR LF) and a few
# other bytes, but no 0xA0 (a SiRF binary start would rightly cut a span out).
NMEA_ALPHABET = b'$*,.\r\n0123456789ABCDEFGPRMCSVTNE \x00\xff\xfe\x80'


# A frame cut short just before a valid one can borrow the valid frame's first bytes
# and pass its checksum by chance (for a 16-bit CRC with the sync as the borrowed
# bytes, about 1 in 256 truncations); the valid frame is then lost. Any framing has
# this; it must stay rare.
MAX_MISSED_FRACTION = 1e-3


def fuzz(make_decoder, feed, make_frame, is_frame, seed, alphabet=None):
    rng = random.Random(seed)
    missed = 0
    for index in range(STREAMS_PER_PARSER):
        frame = make_frame(rng)
        mode = index % 4
        if mode == 0:  # pure noise
            stream = noise(rng, rng.randrange(1, 80), alphabet)
            expected = None
        elif mode == 1:  # a mutated frame between noise
            stream = noise(rng, rng.randrange(0, 20), alphabet) + mutate(rng, frame) + noise(rng, rng.randrange(0, 20),
                                                                                             alphabet)
            expected = None
        else:  # a valid frame between noise (and a mutated one before it)
            before = noise(rng, rng.randrange(0, 40), alphabet)
            if mode == 3:
                before += mutate(rng, make_frame(rng))
            stream = before + frame
            expected = frame
        decoder = make_decoder()
        found = []
        cut = rng.randrange(len(stream) + 1)
        found += feed(decoder, stream[:cut])
        found += feed(decoder, stream[cut:])
        found += feed(decoder, noise(rng, 300, alphabet) if alphabet is None else b'\r\n')
        if expected is not None and not any(is_frame(item, expected) for item in found):
            missed += 1
            assert found, 'valid frame lost with nothing decoded in its place: %r' % (stream,)
    assert missed <= MAX_MISSED_FRACTION * STREAMS_PER_PARSER, missed


def test_fuzz_galileo_decoder():
    fuzz(galileo.GalileoDecoder, lambda d, b: d.feed(b), galileo_frame,
         lambda item, frame: item == galileo.GalileoDecoder().feed(frame)[0], seed=1)


def test_fuzz_anpp_decoder():
    def feed(pair, data):
        decoder, interpreter = pair
        return [interpreter.interpret(packet) or packet for packet in decoder.feed(data)]
    fuzz(lambda: (anpp.AnppDecoder(), anpp.PacketInterpreter()), feed, anpp_frame,
         lambda item, frame: isinstance(item, anpp.Euler) and
         item == anpp.PacketInterpreter().interpret(anpp.AnppDecoder().feed(frame)[0]), seed=2)


def test_fuzz_nmea_parser():
    fuzz(NmeaStreamParser, lambda d, b: d.feed(b), nmea_sentence,
         lambda item, frame: str(item) == frame.decode('ascii').strip(), seed=3, alphabet=NMEA_ALPHABET)


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=200), st.binary(max_size=200), st.integers(min_value=0, max_value=400))
def test_property_every_parser_survives_any_bytes_and_finds_the_frame(before, after, cut):
    streams = (
        (galileo.GalileoDecoder(), galileo.encode_counts(1, 2, 3, 4)),
        (anpp.AnppDecoder(), anpp.encode_packet(anpp.ID_STATUS, b'\x00\x40\x01\x12')),
    )
    for decoder, frame in streams:
        stream = before + frame + after
        found = decoder.feed(stream[:cut]) + decoder.feed(stream[cut:]) + decoder.feed(b'\x00' * 300)
        assert len(found) >= 1
    sentence = b'$GPGSA,A,3,17,28,06,01,30,20,26,13,,,,,1.8,1.1,1.5*33\r\n'
    text = before.replace(b'\xa0', b'') + sentence + after
    parser = NmeaStreamParser()
    parsed = parser.feed(text[:cut]) + parser.feed(text[cut:]) + parser.feed(b'\r\n')
    assert any(s.sentence_type == 'GSA' for s in parsed)
