import os
import struct

import pytest

from wheelchair_localization.protocols import galileo
from wheelchair_localization.protocols.crc16 import crc16_ccitt_false
from wheelchair_localization.protocols.encoder_counts import EncoderCountTracker, wrapped_difference

GOLDEN = os.path.join(os.path.dirname(__file__), '..', 'data', 'galileo_golden_frames.txt')


def golden_frames():
    with open(GOLDEN) as golden:
        for line in golden:
            if line.startswith('#') or not line.strip():
                continue
            fields = line.split()
            yield fields[0], [int(value) for value in fields[1:-1]], bytes.fromhex(fields[-1])


def test_crc_check_value():
    assert crc16_ccitt_false(b'123456789') == 0x29B1


def test_golden_frames_decode_to_their_values_and_encode_to_their_bytes():
    count = 0
    for kind, values, frame in golden_frames():
        decoder = galileo.GalileoDecoder()
        (decoded,) = decoder.feed(frame)
        if kind == 'counts':
            assert decoded == galileo.CountsFrame(*values)
            assert galileo.encode_counts(*values) == frame
        else:
            assert decoded == galileo.BootFrame(galileo.PROTOCOL_VERSION, *values)
            assert galileo.encode_boot(*values) == frame
        count += 1
    assert count == 7


def test_frames_split_at_every_byte_and_surrounded_by_garbage_are_all_found():
    frames = [galileo.encode_boot(128, 10000)] + [galileo.encode_counts(i, 10000 * i, 3 * i, -i) for i in range(20)]
    stream = b'\x00\xaa\xaa\x55\x07garbage' + b'\xaa'.join(frames) + b'\xaa\x55\x01'
    for split in range(1, len(stream)):
        decoder = galileo.GalileoDecoder()
        found = decoder.feed(stream[:split]) + decoder.feed(stream[split:])
        assert len(found) == 21
        assert found[0] == galileo.BootFrame(1, 128, 10000)
        assert found[-1] == galileo.CountsFrame(19, 190000, 57, -19)


def test_corrupted_frame_is_counted_and_the_next_one_still_found():
    good = galileo.encode_counts(7, 70000, 10, 11)
    bad = bytearray(galileo.encode_counts(6, 60000, 9, 9))
    bad[10] ^= 0x40
    decoder = galileo.GalileoDecoder()
    assert decoder.feed(bytes(bad) + good) == [galileo.CountsFrame(7, 70000, 10, 11)]
    assert decoder.crc_errors == 1
    assert decoder.bytes_skipped == len(bad)


def test_wrong_boot_magic_is_rejected():
    body = struct.pack('<BB', galileo.TYPE_BOOT, 12) + b'XXXXX' + struct.pack('<BHI', 1, 128, 10000)
    frame = galileo.SYNC + body + struct.pack('<H', crc16_ccitt_false(body))
    decoder = galileo.GalileoDecoder()
    assert decoder.feed(frame) == []
    assert decoder.bad_boot_magic == 1


def test_wrapped_difference():
    assert wrapped_difference(5, 3) == 2
    assert wrapped_difference(-2147483648, 2147483647) == 1
    assert wrapped_difference(2147483647, -2147483648) == -1


def counts(sequence, time_us, left, right):
    return galileo.CountsFrame(sequence & 0xFFFFFFFF, time_us & 0xFFFFFFFF, left, right)


def test_tracker_wraps_counts_time_and_sequence():
    tracker = EncoderCountTracker(max_counts_per_s=10000)
    assert tracker.update(counts(0xFFFFFFFF, 0xFFFFFFFF - 5000, 2147483640, -2147483645)) is None
    delta = tracker.update(counts(0, 5000, -2147483640, 2147483640))
    assert (delta.left_counts, delta.right_counts) == (16, -11)
    assert delta.dt_s == pytest.approx(0.010001)
    assert tracker.missed_frames == 0


def test_tracker_counts_gaps_but_keeps_the_distance():
    tracker = EncoderCountTracker(max_counts_per_s=10000)
    tracker.update(counts(10, 100000, 0, 0))
    delta = tracker.update(counts(14, 140000, 40, 40))
    assert tracker.missed_frames == 3
    assert delta.left_counts == 40


def test_tracker_rebaselines_on_boot_and_on_sequence_restart():
    tracker = EncoderCountTracker(max_counts_per_s=10000)
    tracker.update(counts(500, 5000000, 90000, 80000))
    tracker.update(counts(501, 5010000, 90010, 80010))
    assert tracker.update(galileo.BootFrame(1, 128, 10000)) is None
    assert tracker.update(counts(0, 0, 0, 0)) is None  # new baseline, not a jump of -90010
    assert tracker.update(counts(1, 10000, 5, 5)).left_counts == 5
    assert tracker.update(counts(0, 20000, 0, 0)) is None  # restart without banner
    assert tracker.resets == 2
    assert tracker.update(counts(1, 30000, 3, 3)).left_counts == 3


def test_tracker_rejects_implausible_deltas_and_duplicates():
    tracker = EncoderCountTracker(max_counts_per_s=1000)
    tracker.update(counts(1, 10000, 0, 0))
    assert tracker.update(counts(2, 20000, 500, 0)) is None  # 500 counts in 10 ms
    assert tracker.implausible == 1
    assert tracker.update(counts(3, 30000, 505, 1)).left_counts == 5  # from the new baseline
    assert tracker.update(counts(3, 30000, 505, 1)) is None
    assert tracker.duplicates == 1
