"""SerialLink over real pseudo-terminals: bytes through, unplug, replug."""
import contextlib
import os
import time

from wheelchair_localization.drivers.serial_link import SerialLink
from wheelchair_localization.sim.pty_device import PtyDevice


def read_until_connected(link, timeout_s=5.0):
    """Reads (which reopens the port) until connected; False after timeout_s, never a hang."""
    deadline = time.monotonic() + timeout_s
    while not link.connected and time.monotonic() < deadline:
        link.read()
    return link.connected


def unplug_and_replug(link, device):
    """The device goes away until the link has noticed, then comes back and the link reopens it."""
    device.unplug()
    deadline = time.monotonic() + 5.0
    while link.connected and time.monotonic() < deadline:
        link.read()
    assert not link.connected
    device.plug()
    assert read_until_connected(link)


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
                      on_connect=lambda _link: connects.append(time.monotonic()))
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
    assert link.absent_checks >= 1 and link.open_failures == 0
    device.plug()
    assert read_until_connected(link), 'not reconnected within 5 s of the device coming back'
    device.write(b'after')
    assert b'after' in read_until(link, b'after')
    assert len(connects) == 2
    link.close()
    device.close()


def test_an_absent_port_is_watched_for_without_open_attempts(tmp_path):
    warnings = []
    link = SerialLink(str(tmp_path / 'absent'), 9600, read_timeout_s=0.01, log_warn=warnings.append)
    for _ in range(5):
        assert link.read() == b''
    assert link.open_failures == 0 and link.absent_checks == 5
    assert 'absent' in link.last_error
    assert len(warnings) == 1 and 'as soon as it appears' in warnings[0]  # said once, not per look


class FakeClock(object):
    def __init__(self):
        self.now_s = 0.0

    def __call__(self):
        return self.now_s


def test_a_port_that_is_there_but_cannot_be_opened_is_retried_with_backoff(tmp_path):
    # A directory stands for a device node that exists but will not open (udev has not yet set its
    # permissions, another process holds it). The clock is the test's, so the backoff is exact.
    clock = FakeClock()
    link = SerialLink(str(tmp_path), 9600, read_timeout_s=0.0, backoff_initial_s=0.125, backoff_max_s=0.5,
                      clock=clock)
    attempts_at = []
    for step in range(128):  # two seconds of the test's clock in steps of 1/64 s (exact in binary)
        clock.now_s = step / 64.0
        before = link.open_failures
        assert link.read() == b''
        if link.open_failures > before:
            attempts_at.append(clock.now_s)
    # Waits of 0.125, 0.25, then 0.5 s at most.
    assert attempts_at == [0.0, 0.125, 0.375, 0.875, 1.375, 1.875]
    assert link.absent_checks == 0


def test_a_device_that_returns_is_opened_at_once_whatever_the_backoff(tmp_path):
    device = PtyDevice(str(tmp_path / 'ttyTEST'), plugged=False)
    clock = FakeClock()
    link = SerialLink(device.link_path, 9600, read_timeout_s=0.0, backoff_initial_s=5.0, clock=clock)
    link.read()
    assert not link.connected
    device.plug()
    link.read()  # the same instant of the test's clock: no backoff applies to a device just back
    assert link.connected
    link.close()
    device.close()


def test_a_port_another_link_holds_is_not_shared(tmp_path):
    """A second reader on one pty would take bytes from the first (a driver left running on a name that
    now leads to another device did, in parallel rostests): the port is held exclusively instead, and the
    second link opens it only once the first lets go."""
    with PtyDevice(str(tmp_path / 'ttyTEST')) as device:
        owner = SerialLink(device.link_path, 115200, read_timeout_s=0.05)
        intruder = SerialLink(device.link_path, 115200, read_timeout_s=0.05, backoff_initial_s=0.05,
                              backoff_max_s=0.05)
        assert read_until_connected(owner)
        intruder.read()
        assert not intruder.connected and intruder.open_failures == 1
        assert 'lock' in intruder.last_error
        device.write(b'mine')
        assert b'mine' in read_until(owner, b'mine')
        owner.close()
        assert read_until_connected(intruder), 'the freed port was not opened'
        intruder.close()


def read_lines(link, count, timeout_s=3.0):
    """The next `count` non-empty reads (a load may delay one beyond a read's timeout)."""
    lines = []
    deadline = time.monotonic() + timeout_s
    while len(lines) < count and time.monotonic() < deadline:
        data = link.read()
        if data:
            lines.append(data)
    return lines


def test_line_mode_wakes_once_a_line_and_passes_every_byte(tmp_path):
    # Every byte a terminal would otherwise act on (EOF, erase, kill, interrupt, NUL, CR, XON/XOFF, high bytes)
    # reaches the driver unchanged; a read returns a whole line, ended by b'\n' or the extra end byte.
    awkward = bytes([0x00, 0x03, 0x04, 0x08, 0x11, 0x13, 0x15, 0x16, 0x17, 0x12, 0x1a, 0x1c, 0x7f, 0x0d, 0xff])
    with PtyDevice(str(tmp_path / 'ttyTEST')) as device:
        link = SerialLink(device.link_path, 4800, read_timeout_s=0.05, line_ends=b'\n\xb3')
        link.read()
        assert link.connected
        device.write(b'$GPGGA,1' + awkward)
        assert link.read() == b'', 'a partial line was delivered'
        device.write(b'2,3*00\r\n$GPRMC,4*00\r\n\xa0\xa2\x00\x02\x84\x00\x00\x84\xb0\xb3$GPV')
        assert read_lines(link, 3) == [b'$GPGGA,1' + awkward + b'2,3*00\r\n', b'$GPRMC,4*00\r\n',
                                       b'\xa0\xa2\x00\x02\x84\x00\x00\x84\xb0\xb3']
        assert link.read() == b''  # '$GPV' waits for its end
        device.write(b'TG*00\r\n')
        assert read_lines(link, 1) == [b'$GPVTG*00\r\n']
        # Still line mode after the device comes back.
        unplug_and_replug(link, device)
        device.write(b'ab')
        assert link.read() == b''
        device.write(b'c\n')
        assert read_lines(link, 1) == [b'abc\n']
        link.close()


def test_line_ends_are_checked():
    for bad in (b'\xb3', b'\n\x01\x02\x03', b'\n\0'):
        try:
            SerialLink('/dev/null', 4800, line_ends=bad)
        except ValueError as error:
            assert 'line_ends' in str(error)
        else:
            raise AssertionError('accepted %r' % bad)


def test_wake_after_waits_for_a_batch_and_reads_it_whole(tmp_path):
    with PtyDevice(str(tmp_path / 'ttyTEST')) as device:
        link = SerialLink(device.link_path, 115200, read_timeout_s=0.05)
        link.read()
        assert link.connected
        # Below the count nothing is read until the timeout; then what came is read, not lost.
        link.wake_after(100, 0.5)
        device.write(b'a' * 60)
        start = time.monotonic()
        assert link.read() == b'a' * 60
        assert time.monotonic() - start >= 0.45
        # At the count the read returns at once (the timeout is far longer) with every byte, more than the
        # 64 bytes the line discipline hands out per read once VMIN is above 1.
        link.wake_after(100, 30.0)
        device.write(bytes(range(150)))
        start, reads = time.monotonic(), link.reads
        assert link.read() == bytes(range(150))
        assert time.monotonic() - start < 10.0
        assert link.reads == reads + 1 and link.bytes_read == 60 + 150
        # Found idle, the link waits for anything again.
        link.wake_after(100, 0.1)
        assert link.read() == b''
        device.write(b'z')
        start = time.monotonic()
        assert link.read() == b'z'
        assert time.monotonic() - start < 10.0
        link.close()


@contextlib.contextmanager
def batching_link(tmp_path, byte_count, timeout_s):
    """A pty device, and a link to it that waits for byte_count bytes (wake_after)."""
    device = PtyDevice(str(tmp_path / 'ttyTEST'))
    try:
        link = SerialLink(device.link_path, 115200, read_timeout_s=0.05, absent_check_s=0.01)
        link.read()
        link.wake_after(byte_count, timeout_s)
        yield device, link
        link.close()
    finally:
        device.close()


def test_a_reopened_port_reads_at_the_first_byte_again(tmp_path):
    with batching_link(tmp_path, 200, 30.0) as (device, link):
        unplug_and_replug(link, device)
        device.write(b'q')
        start = time.monotonic()
        assert read_until(link, b'q') == b'q'
        assert time.monotonic() - start < 10.0


def test_a_device_gone_when_the_batch_count_changes_is_lost_not_raised(tmp_path):
    # termios reports a vanished device as termios.error, not OSError: the idle fallback of a batching
    # link (wake_after(1) after a quiet read) met it once at shutdown and ended the driver.
    with batching_link(tmp_path, 100, 0.1) as (device, link):
        device.unplug()
        link.wake_after(1)
        assert not link.connected and link.disconnects == 1
        device.plug()
        assert read_until_connected(link)
        device.write(b'q')
        assert read_until(link, b'q') == b'q'
