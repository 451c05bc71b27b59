"""SerialLink over real pseudo-terminals: bytes through, unplug, replug."""
import os
import time

from wheelchair_localization.drivers.serial_link import SerialLink
from wheelchair_localization.sim.pty_device import PtyDevice


def read_until(link, expected, timeout_s=3.0):
    received = b''
    deadline = time.monotonic() + timeout_s
    while expected not in received and time.monotonic() < deadline:
        received += link.read()
    return received


def test_bytes_both_ways(tmp_path):
    with PtyDevice(str(tmp_path / 'ttyTEST')) as device:
        link = SerialLink(device.link_path, 115200, read_timeout_s=0.05)
        assert not device.opened_by_driver()
        link.read()  # opens the port
        assert link.connected and device.opened_by_driver()
        device.write(b'hello\x00\xff')
        assert b'hello\x00\xff' in read_until(link, b'hello\x00\xff')
        assert link.write(b'\xa0\xa2cmd')
        assert device.read(timeout_s=1.0) == b'\xa0\xa2cmd'
        link.close()


def test_unplug_and_replug_recovers_by_itself(tmp_path):
    connects = []
    device = PtyDevice(str(tmp_path / 'ttyTEST'))
    link = SerialLink(device.link_path, 4800, read_timeout_s=0.05, backoff_initial_s=0.05, backoff_max_s=0.2,
                      on_connect=lambda l: connects.append(time.monotonic()))
    link.read()
    device.write(b'before')
    assert b'before' in read_until(link, b'before')
    device.unplug()
    assert not os.path.exists(device.link_path)
    deadline = time.monotonic() + 2.0
    while link.connected and time.monotonic() < deadline:
        link.read()
    assert not link.connected and link.disconnects == 1
    for _ in range(10):  # absent device: reads return nothing, never raise
        assert link.read() == b''
    assert link.open_failures >= 1
    device.plug()
    while not link.connected:
        link.read()
    device.write(b'after')
    assert b'after' in read_until(link, b'after')
    assert len(connects) == 2
    link.close()
    device.close()


def test_a_port_that_never_existed_is_retried_with_backoff(tmp_path):
    link = SerialLink(str(tmp_path / 'absent'), 9600, read_timeout_s=0.01, backoff_initial_s=0.01, backoff_max_s=0.04)
    start = time.monotonic()
    while time.monotonic() - start < 0.5:
        assert link.read() == b''
    # 0.01, 0.02, 0.04, 0.04, ... : about a dozen attempts in 0.5 s, not hundreds
    assert 3 <= link.open_failures <= 20
    assert 'absent' in link.last_error
