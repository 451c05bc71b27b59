"""An emulated serial device: a pseudo-terminal whose slave side appears at a
fixed path (a symlink, as udev gives /dev/ttyUSB0 a stable name), so a driver
opens it exactly as it opens the real device. `unplug()` closes the terminal
and removes the path, as pulling the USB cable does; `plug()` brings it back.
`write(..., baud=)` paces bytes at the line rate of a real UART. A device with a `device_baud` sends at
that rate whatever the port is set to, so a reader at another rate gets what a real UART would get
from it: garbage (sim/uart_line.py). On Linux a pseudo-terminal's master sees the line settings the
reader set on its side.
"""
import os
import select
import termios
import time
import tty

from wheelchair_localization.sim import uart_line

_BAUD_OF_SPEED = {getattr(termios, 'B%d' % b): b for b in (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200,
                                                           230400, 460800, 921600) if hasattr(termios, 'B%d' % b)}


class PtyDevice(object):
    def __init__(self, link_path, plugged=True, device_baud=None):
        self.link_path = link_path
        self.device_baud = device_baud
        self._master_fd = None
        self.slave_name = None
        if plugged:
            self.plug()

    @property
    def plugged(self):
        return self._master_fd is not None

    def plug(self):
        if self.plugged:
            return
        master_fd, slave_fd = os.openpty()
        tty.setraw(slave_fd)  # no echo, no line editing: bytes pass unchanged
        self.slave_name = os.ttyname(slave_fd)
        os.close(slave_fd)
        self._master_fd = master_fd
        temporary = '%s.%d.tmp' % (self.link_path, os.getpid())
        if os.path.lexists(temporary):
            os.unlink(temporary)
        os.symlink(self.slave_name, temporary)
        os.replace(temporary, self.link_path)

    def unplug(self):
        if not self.plugged:
            return
        if os.path.lexists(self.link_path):
            os.unlink(self.link_path)
        os.close(self._master_fd)
        self._master_fd = None
        self.slave_name = None

    def opened_by_driver(self):
        """True when some process holds the terminal open. Like a real port, the
        driver discards what arrived before it opened (pyserial flushes on open),
        so an emulator that must not lose its first bytes waits for this."""
        if not self.plugged:
            return False
        for pid in os.listdir('/proc'):
            if not pid.isdigit():
                continue
            fd_dir = '/proc/%s/fd' % pid
            try:
                for fd in os.listdir(fd_dir):
                    if os.readlink(os.path.join(fd_dir, fd)) == self.slave_name:
                        return True
            except OSError:
                continue  # process gone, or not ours to look at
        return False

    def wait_until_opened(self, timeout_s=10.0):
        deadline = time.monotonic() + timeout_s
        while time.monotonic() < deadline:
            if self.opened_by_driver():
                return True
            time.sleep(0.02)
        return False

    def line_baud(self):
        """The baud rate the reader set on the port (None when unplugged or not a standard rate)."""
        if not self.plugged:
            return None
        return _BAUD_OF_SPEED.get(termios.tcgetattr(self._master_fd)[4])

    def write(self, data, baud=None):
        """Writes bytes to the driver's side; with `baud`, at 10 bits per byte (8N1), in pieces of about
        10 ms of line time. Returns False when unplugged."""
        if not self.plugged:
            return False
        chunk = len(data) if baud is None else max(1, baud // 1000)
        due = time.monotonic()
        for start in range(0, len(data), chunk):
            if not self.plugged:
                return False  # unplugged mid-write
            sent = data[start:start + chunk]
            view = memoryview(self._as_received(sent))
            while view:
                _, writable, _ = select.select([], [self._master_fd], [], 1.0)
                if not writable:
                    return False  # nobody reads: the driver's buffer is full
                view = view[os.write(self._master_fd, view):]
            if baud is not None:
                # Against a deadline, so the pace does not drift by the sleeps' overshoot.
                due += len(sent) * 10.0 / baud
                time.sleep(max(0.0, due - time.monotonic()))
        return True

    def _as_received(self, piece):
        """The piece as the reader's UART gets it at the rate set now. Decided piece by piece, because a
        reader that changes its rate mid-write gets the bytes sent after the change at the new rate: a
        whole burst garbled (or not) by the rate at its start would let a reader hear clean sentences at
        a rate the device is not sending at."""
        if self.device_baud is None:
            return piece
        line = self.line_baud()
        if line is None or line == self.device_baud:
            return piece
        return uart_line.received(piece, self.device_baud, line)

    def read(self, timeout_s=0.0):
        """Bytes the driver wrote to the device (commands), b'' when none."""
        if not self.plugged:
            return b''
        readable, _, _ = select.select([self._master_fd], [], [], timeout_s)
        if not readable:
            return b''
        try:
            return os.read(self._master_fd, 65536)
        except OSError:
            return b''

    def close(self):
        self.unplug()

    def __enter__(self):
        return self

    def __exit__(self, *exc):
        self.close()
