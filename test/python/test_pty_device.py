"""The emulated serial device over a real pseudo-terminal: a device sending at its own baud rate is heard
clean at that rate and as garbage at another, decided by the rate the reader has set when the bytes go
out, not when a write began (check_devices changes rate while a GPS burst is on the line)."""
import threading
import time

import serial

from wheelchair_localization.protocols import nmea
from wheelchair_localization.sim.pty_device import PtyDevice

SENTENCE = b'$GPGGA,010000.000,3351.0000,S,15112.0000,E,1,08,0.9,50.0,M,22.0,M,,0000*76\r\n'
DEVICE_BAUD = 9600
# 3 s of sentences at 9600 baud: long enough that the reader changes rate in the middle of one write.
STREAM = SENTENCE * int(3.0 * DEVICE_BAUD / 10 / len(SENTENCE))


def sentences_in(data):
    parser = nmea.NmeaStreamParser()
    parser.feed(data)
    return parser.sentences


def test_a_rate_change_mid_write_garbles_what_follows(tmp_path):
    device = PtyDevice(str(tmp_path / 'ttyUSB0'), device_baud=DEVICE_BAUD)
    writer = threading.Thread(target=device.write, args=(STREAM,), kwargs=dict(baud=DEVICE_BAUD), daemon=True)
    try:
        with serial.Serial(device.link_path, DEVICE_BAUD, timeout=0.05) as line:
            writer.start()
            heard = b''
            while sentences_in(heard) < 2 and (writer.is_alive() or line.in_waiting):
                heard += line.read(256)
            assert sentences_in(heard) >= 2  # at the device's rate: clean
            line.baudrate = 115200
            line.reset_input_buffer()  # what is in the buffer came at 9600
            after = b''
            while writer.is_alive() or line.in_waiting:
                after += line.read(256)
            # The rest of the same write, at the wrong rate: garbage, apart from the ~10 ms piece on the
            # line at the change (about 10 bytes, less than a sentence).
            assert after, 'the write ended before the rate changed: the stream is too short'
            assert sentences_in(after) == 0
            assert SENTENCE[:20] not in after
    finally:
        writer.join(10.0)
        device.close()


def test_a_write_is_paced_at_the_line_rate(tmp_path):
    device = PtyDevice(str(tmp_path / 'ttyUSB0'))
    data = SENTENCE * 12  # 912 bytes: 0.95 s at 9600 baud
    try:
        with serial.Serial(device.link_path, DEVICE_BAUD, timeout=0.05) as line:
            start = time.monotonic()
            assert device.write(data, baud=DEVICE_BAUD)
            elapsed_s = time.monotonic() - start
            received = b''
            while len(received) < len(data):
                piece = line.read(len(data))
                assert piece, 'bytes lost'
                received += piece
        assert received == data
        # Never faster than the line allows (a deadline, so a busy machine only makes it later).
        assert elapsed_s >= len(data) * 10.0 / DEVICE_BAUD - 0.011
    finally:
        device.close()
