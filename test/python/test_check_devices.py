"""check_devices over real pseudo-terminals carrying the simulator's byte streams: the three devices,
a GPS at the wrong baud rate, a port sending garbage and a silent one; and its table, launch
arguments and exit status."""
import os
import threading
import time

import numpy as np
import pytest

from wheelchair_localization.bringup import check_devices, device_identification as ident
from wheelchair_localization.protocols import anpp
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.chair_simulator import ChairSimulator
from wheelchair_localization.sim.pty_device import PtyDevice
from wheelchair_localization.sim.routes import load_route
from wheelchair_localization.sim.uart_line import received

ROUTES = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'routes')
SIMULATED_S = 3.0
CHUNK_S = 0.05
# Longer than the GPS' period (1 s) plus its burst of sentences at 4800 baud (about 0.6 s): whenever the
# listening starts, one whole burst falls inside it, so the test does not depend on the threads' timing.
LISTEN_S = 1.7


def simulated_streams():
    """SIMULATED_S of each device's bytes, in CHUNK_S pieces, from a simulated outdoor run."""
    route = load_route(os.path.join(ROUTES, 'outdoor_quad.yaml'))
    simulator = ChairSimulator(route, 3, error_models.DEFAULT_WHEEL_ERRORS, error_models.DEFAULT_IMU_ERRORS,
                               error_models.DEFAULT_GPS_ERRORS, with_gps=True)
    chunks = {name: [] for name in ident.DEVICES}
    pending = {name: b'' for name in ident.DEVICES}
    steps_per_chunk = int(round(CHUNK_S / simulator.step_s))
    for step in range(int(round(SIMULATED_S / simulator.step_s))):
        output = simulator.step()
        for name, data in zip((ident.ENCODERS, ident.IMU, ident.GPS), output):
            pending[name] += data
        if (step + 1) % steps_per_chunk == 0:
            for name in ident.DEVICES:
                chunks[name].append(pending[name])
                pending[name] = b''
    return chunks


class StreamingDevice(object):
    """A pseudo-terminal sending its chunks at its own baud rate, over and over, until stopped."""

    def __init__(self, path, chunks, device_baud):
        self.device = PtyDevice(path, device_baud=device_baud)
        self.chunks = chunks
        self.device_baud = device_baud
        self.stop = threading.Event()
        self.thread = threading.Thread(target=self._run, daemon=True)
        self.thread.start()

    def _run(self):
        # In real time: each chunk is CHUNK_S of the device's output, written at its baud rate.
        due = time.monotonic()
        while not self.stop.is_set():
            for chunk in self.chunks:
                if self.stop.is_set():
                    return
                if chunk:
                    self.device.write(chunk, baud=self.device_baud)
                due += CHUNK_S
                self.stop.wait(max(0.0, due - time.monotonic()))

    def close(self):
        self.stop.set()
        self.thread.join(5.0)
        self.device.close()


@pytest.fixture(scope='module')
def ports(tmp_path_factory):
    directory = tmp_path_factory.mktemp('ports')
    streams = simulated_streams()
    rng = np.random.default_rng(7)
    garbage = [rng.integers(0, 256, 500, dtype=np.uint8).tobytes() for _ in range(20)]
    devices = {
        'encoders': StreamingDevice(str(directory / 'ttyACM0'), streams[ident.ENCODERS], 115200),
        'imu': StreamingDevice(str(directory / 'ttyUSB0'), streams[ident.IMU], 115200),
        'gps': StreamingDevice(str(directory / 'ttyUSB1'), streams[ident.GPS], 4800),
        'gps_9600': StreamingDevice(str(directory / 'ttyUSB2'), streams[ident.GPS], 9600),
        'garbage': StreamingDevice(str(directory / 'ttyUSB3'), garbage, 115200),
        'silent': StreamingDevice(str(directory / 'ttyUSB4'), [b''], 115200),
    }
    yield {name: device.device.link_path for name, device in devices.items()}
    for device in devices.values():
        device.close()


def test_a_uart_at_another_baud_rate_reads_garbage():
    sentence = b'$GPGGA,010000.000,3351.0000,S,15112.0000,E,1,08,0.9,50.0,M,22.0,M,,0000*5F\r\n'
    assert received(sentence, 4800, 4800) == sentence
    for line_baud in (9600, 115200, 2400):
        garbled = received(sentence, 4800, line_baud)
        assert b'$GPGGA' not in garbled
        sniffer = ident.ProtocolSniffer()
        sniffer.feed(garbled * 3)
        assert sniffer.identify(1.0) is None


def test_each_device_is_named_by_its_protocol(ports, capsys):
    names = ('encoders', 'imu', 'gps', 'gps_9600', 'garbage', 'silent')
    status = check_devices.main([ports[n] for n in names] + ['--listen', str(LISTEN_S)])
    output = capsys.readouterr().out
    assert status == 0, output
    rows = {line.split()[0]: line for line in output.splitlines() if line.startswith('/')}
    encoders = rows[ports['encoders']]
    assert 'Galileo encoder board' in encoders and ('boot frame, protocol 1' in encoders or 'count frames' in encoders)
    assert 'Orientus' in rows[ports['imu']] and 'ANPP' in rows[ports['imu']]
    assert 'BU-353' in rows[ports['gps']] and ' 4800 ' in rows[ports['gps']] and 'talker GP' in rows[ports['gps']]
    assert 'BU-353' in rows[ports['gps_9600']] and ' 9600 ' in rows[ports['gps_9600']]
    assert 'not the usual 4800 baud' in rows[ports['gps_9600']]
    assert 'no valid frame at 115200/4800/9600/19200/38400/57600 baud' in rows[ports['garbage']]
    assert 'silent at 115200/4800/9600/19200/38400/57600 baud' in rows[ports['silent']]
    # The rates are the devices': the Galileo's 50 frames a second, the Orientus' factory 50 Hz.
    assert 35.0 < float(rows[ports['encoders']].split()[-2].rstrip('/s')) < 65.0
    # The first of two GPS ports goes into the launch arguments; the second is flagged.
    assert 'a second gps' in rows[ports['gps_9600']]
    command = [line for line in output.splitlines() if line.startswith('roslaunch')][0]
    assert command == 'roslaunch wheelchair_localization outdoor.launch encoder_port:=%s imu_port:=%s ' \
        'gps_port:=%s' % (ports['encoders'], ports['imu'], ports['gps'])


def test_the_gps_at_the_wrong_baud_rate_gets_its_launch_argument(ports, capsys):
    status = check_devices.main([ports['encoders'], ports['imu'], ports['gps_9600'], '--listen', str(LISTEN_S)])
    output = capsys.readouterr().out
    assert status == 0, output
    assert 'gps_port:=%s gps_baud:=9600' % ports['gps_9600'] in output


def test_a_missing_device_fails_the_check(ports, capsys):
    status = check_devices.main([ports['imu'], ports['garbage'], '--listen', str(LISTEN_S)])
    output = capsys.readouterr().out
    assert status == 1
    assert 'missing: Galileo encoder board, BU-353 GPS (NMEA)' in output
    # Indoors the GPS is not needed.
    status = check_devices.main([ports['encoders'], ports['imu'], '--listen', str(LISTEN_S),
                                 '--require', 'encoders,imu'])
    output = capsys.readouterr().out
    assert status == 0, output
    assert 'roslaunch wheelchair_localization indoor.launch encoder_port:=%s imu_port:=%s' % (
        ports['encoders'], ports['imu']) in output


def test_nothing_is_written_unless_configure(tmp_path):
    """Without --configure the device hears nothing; with it, the Orientus is asked for its device
    information, and its answer (device id, serial number) shows in the evidence."""
    streams = simulated_streams()
    device = StreamingDevice(str(tmp_path / 'ttyUSB9'), streams[ident.IMU], 115200)
    try:
        row = check_devices.check_port(device.device.link_path, [115200], 0.6, configure=False)
        assert row['device'] == ident.IMU and 'device id' not in row['evidence']
        assert device.device.read(0.2) == b''
        # A configured run: answer the request as the Orientus would.
        answered = threading.Event()

        def answer():
            request = b''
            while not answered.is_set() and anpp.encode_request([anpp.ID_DEVICE_INFORMATION]) not in request:
                request += device.device.read(0.05)
            from wheelchair_localization.protocols import anpp_device
            device.device.write(anpp_device.encode_device_information(7, 7, 1, b'SN-TEST\0\0\0\0\0'))

        responder = threading.Thread(target=answer, daemon=True)
        responder.start()
        row = check_devices.check_port(device.device.link_path, [115200], 1.5, configure=True)
        answered.set()
        responder.join(5.0)
        assert 'device id 7, serial SN-TEST' in row['evidence'], row
    finally:
        device.close()


def test_a_port_another_process_holds_is_reported_busy(tmp_path):
    import serial
    with PtyDevice(str(tmp_path / 'ttyUSB8')) as device:
        with serial.Serial(device.link_path, 115200, exclusive=True):
            row = check_devices.check_port(device.link_path, [115200], 0.2, configure=False)
    assert row['device'] == '' and row['evidence'].startswith('busy')


if __name__ == '__main__':
    # The table in docs/bringup.md: the three devices (the GPS set to 9600 baud) and a port of noise.
    import sys
    import tempfile
    directory = tempfile.mkdtemp(prefix='devs')
    streams = simulated_streams()
    noise = np.random.default_rng(7)
    shown = [StreamingDevice(os.path.join(directory, 'ttyACM0'), streams[ident.ENCODERS], 115200),
             StreamingDevice(os.path.join(directory, 'ttyUSB0'), streams[ident.IMU], 115200),
             StreamingDevice(os.path.join(directory, 'ttyUSB1'), streams[ident.GPS], 9600),
             StreamingDevice(os.path.join(directory, 'ttyUSB2'),
                             [noise.integers(0, 256, 500, dtype=np.uint8).tobytes() for _ in range(20)], 115200)]
    try:
        status = check_devices.main([device.device.link_path for device in shown])
    finally:
        for device in shown:
            device.close()
    sys.exit(status)
