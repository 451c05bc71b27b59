"""A serial port that survives the device going away.

USB serial devices vanish (cable, vibration, a board reset re-enumerating) and
come back, often under the same name. `SerialLink.read()` never raises for that:
it closes the port, counts the loss, and reopens it, so a driver's loop just
keeps calling read(). While the device node is absent the link only looks for
it (a stat per read timeout) and opens it as soon as it is back; a node that is
there but cannot be opened (permissions not yet set by udev, busy) is retried
with exponential backoff, and so is one another process holds (the port is
opened exclusively). `on_connect` runs after every open, for drivers that
must (re)configure the device. ROS-free (logging via callables).

A port may have a fallback: the launch files name each device by its stable udev name
(/dev/wheelchair/imu, udev/99-wheelchair-localization.rules) and fall back to the kernel's name
(/dev/ttyUSB0) on a machine where the rules are not installed. The fallback is used only while the
stable names' directory is absent altogether: where it exists the rules are installed and this device
is merely unplugged, and the kernel name may then be another device's. Once the stable name has been
seen the link never falls back.

A line-oriented device (NMEA) can be read a line at a time (`line_ends`): the kernel's canonical mode
holds the bytes until a line end arrives, so the driver wakes once a sentence rather than once per
few bytes (a 4800 baud line delivers two or three bytes per wake-up otherwise), and a line's time of
arrival is unchanged. Every byte still passes unchanged: echo, signals and line editing are off.

A binary stream can be read a batch at a time (`wake_after`): the port reports itself readable only once a
given number of bytes wait in it (termios VMIN with VTIME 0, which the line discipline's poll honours), so
a sample that arrives in several pieces, or several samples, cost one wake-up, the driver's largest cost
per message on a small computer. Bytes that stay below the count are read after a timeout the driver sets.
"""
import os
import select
import termios
import time

import serial


# Canonical mode's line-editing and signal characters, all disabled (_POSIX_VDISABLE is NUL on Linux,
# and the line discipline then treats NUL as an ordinary byte).
_EDITING_CHARACTERS = tuple(getattr(termios, name) for name in (
    'VEOF', 'VERASE', 'VKILL', 'VWERASE', 'VREPRINT', 'VLNEXT', 'VINTR', 'VQUIT', 'VSUSP', 'VSTART', 'VSTOP',
    'VDISCARD') if hasattr(termios, name))


def _check_line_ends(line_ends):
    """b'' (raw) or b'\\n' and at most two more line-ending bytes (the terminal's EOL and EOL2)."""
    line_ends = bytes(line_ends)
    if line_ends and (b'\n' not in line_ends or len(line_ends) > 3 or b'\0' in line_ends):
        raise ValueError('line_ends must hold b"\\n" and at most two other non-NUL bytes, got %r' % line_ends)
    return line_ends


def _set_line_mode(fd, line_ends):
    """Canonical input ending lines at each of line_ends, every other byte passed as it is."""
    iflag, oflag, cflag, lflag, ispeed, ospeed, cc = termios.tcgetattr(fd)
    iflag &= ~(termios.ICRNL | termios.INLCR | termios.IGNCR | termios.ISTRIP | termios.IXON | termios.IXOFF |
               getattr(termios, 'IUCLC', 0))
    lflag |= termios.ICANON
    lflag &= ~(termios.ECHO | termios.ECHOE | termios.ECHOK | termios.ECHONL | termios.ISIG | termios.IEXTEN)
    cc = list(cc)
    for index in _EDITING_CHARACTERS:
        cc[index] = b'\0'
    extra = [bytes([b]) for b in line_ends if b != ord('\n')] + [b'\0', b'\0']
    cc[termios.VEOL], cc[termios.VEOL2] = extra[0], extra[1]
    termios.tcsetattr(fd, termios.TCSANOW, [iflag, oflag, cflag, lflag, ispeed, ospeed, cc])


class SerialLink(object):
    def __init__(self, port, baud, read_timeout_s=0.1, backoff_initial_s=0.1, backoff_max_s=5.0,
                 on_connect=None, log_info=None, log_warn=None, clock=time.monotonic, fallback_port='',
                 line_ends=b'', absent_check_s=None):
        self.line_ends = _check_line_ends(line_ends)
        self.requested_port = port
        self.fallback_port = fallback_port
        self.port = port  # the one in use: the requested port or its fallback
        self._stable_name_seen = False
        self.baud = baud
        self.read_timeout_s = read_timeout_s
        # How often an absent or unopenable device is looked for (a stat; only while it is away).
        self.absent_check_s = read_timeout_s if absent_check_s is None else absent_check_s
        self.backoff_initial_s = backoff_initial_s
        self.backoff_max_s = backoff_max_s
        self.on_connect = on_connect
        self._log_info = log_info or (lambda message: None)
        self._log_warn = log_warn or (lambda message: None)
        self._clock = clock
        self._serial = None
        self._fd = -1
        self._backoff_s = backoff_initial_s
        self._next_attempt_s = 0.0
        self._present = None  # whether the device node was there at the last look
        self.connects = 0
        self.disconnects = 0
        self.open_failures = 0
        self.absent_checks = 0
        self.bytes_read = 0
        self.reads = 0  # that returned bytes: bytes_read / reads is what a wake-up reads
        self.last_error = ''
        self._read_at_first_byte()

    @property
    def connected(self):
        return self._serial is not None

    def _choose_port(self):
        """The requested port, or its fallback while the requested one's directory is absent."""
        if os.path.exists(self.requested_port):
            self._stable_name_seen = True
            return self.requested_port
        directory = os.path.dirname(self.requested_port)
        if self.fallback_port and not self._stable_name_seen and not os.path.isdir(directory):
            return self.fallback_port
        return self.requested_port

    def _try_open(self):
        chosen = self._choose_port()
        if chosen != self.port:
            if chosen == self.fallback_port:
                self._log_warn('%s is absent and so is %s (no udev rules installed: see tools/install-udev-rules): '
                               'using %s' % (self.requested_port, os.path.dirname(self.requested_port), chosen))
            else:
                self._log_info('using %s' % chosen)
            self.port = chosen
            self._present = None
        if not os.path.exists(self.port):
            if self._present is not False:
                self._log_warn('%s: no such device; opening it as soon as it appears' % self.port)
            self._present = False
            self.absent_checks += 1
            self.last_error = 'no such device: %s' % self.port
            time.sleep(self.absent_check_s)
            return False
        if self._present is False:
            # It has just come back: open it now, not when a backoff begun while it was away ends.
            self._next_attempt_s = 0.0
            self._backoff_s = self.backoff_initial_s
        self._present = True
        now = self._clock()
        if now < self._next_attempt_s:
            time.sleep(min(self.absent_check_s, self._next_attempt_s - now))
            return False
        try:
            # Exclusive (an flock): a second driver, or a process left over on a name that now leads to
            # another device, cannot read this device's bytes from under the driver that owns it.
            self._serial = serial.Serial(self.port, self.baud, timeout=self.read_timeout_s, exclusive=True)
        except (serial.SerialException, OSError, ValueError) as error:
            self.open_failures += 1
            self.last_error = str(error)
            if self.open_failures == 1 or self._backoff_s >= self.backoff_max_s:
                self._log_warn('%s: cannot open (%s); retrying every %.1f s at most' %
                               (self.port, error, self.backoff_max_s))
            self._next_attempt_s = self._clock() + self._backoff_s
            self._backoff_s = min(self.backoff_max_s, 2.0 * self._backoff_s)
            return False
        self._fd = self._serial.fileno()
        os.set_blocking(self._fd, False)  # select decides when to read; a read never waits
        self._read_at_first_byte()  # pyserial leaves VMIN 0, which select treats as 1
        if self.line_ends:
            _set_line_mode(self._fd, self.line_ends)
        self.connects += 1
        self._backoff_s = self.backoff_initial_s
        self._log_info('%s: open at %d baud' % (self.port, self.baud))
        if self.on_connect is not None:
            self.on_connect(self)
        return True

    def _lost(self, error):
        self.disconnects += 1
        self.last_error = str(error)
        self._log_warn('%s: lost (%s); reconnecting' % (self.port, error))
        self.close()
        self._next_attempt_s = self._clock() + self._backoff_s

    # termios' VMIN is one byte.
    MAX_WAKE_BYTES = 255

    def _read_at_first_byte(self):
        """No batch (a new port): readable at its first byte, within read_timeout_s."""
        self._wake_bytes = 1  # the VMIN in force
        self._wake_timeout_s = self.read_timeout_s
        self._attributes = None  # the port's termios attributes, as wake_after last set them

    def wake_after(self, byte_count, timeout_s=None):
        """Until the port is found idle or reopened: read() returns once byte_count bytes (1 to 255) have
        arrived, or after timeout_s with what has (a stream that stopped, a message shorter than
        expected). byte_count 1: as soon as anything arrives, waiting up to read_timeout_s."""
        byte_count = max(1, min(self.MAX_WAKE_BYTES, int(byte_count)))
        self._wake_timeout_s = timeout_s if byte_count > 1 and timeout_s is not None else self.read_timeout_s
        if byte_count == self._wake_bytes or self._serial is None or self.line_ends:
            return
        try:
            if self._attributes is None:
                self._attributes = termios.tcgetattr(self._fd)  # once per open: the count changes every few reads
                self._attributes[6][termios.VTIME] = 0
            self._attributes[6][termios.VMIN] = byte_count
            termios.tcsetattr(self._fd, termios.TCSANOW, self._attributes)
        except termios.error as error:  # not an OSError: a device gone between two reads (EIO)
            self._lost(error)
            return
        self._wake_bytes = byte_count

    def read(self, max_bytes=4096):
        """Bytes available now (waiting up to read_timeout_s, or as wake_after says); b'' when none or
        disconnected.

        One select and one read of whatever has arrived: pyserial's read(n) would return after its first
        byte when nothing was waiting (a second call for the rest of the burst) or poll until n arrive."""
        if self._serial is None and not self._try_open():
            return b''
        batching = self._wake_bytes > 1
        try:
            ready, _, _ = select.select((self._fd,), (), (), self._wake_timeout_s)
            if not ready and not batching:
                return b''
            data = self._read_batch(max_bytes) if batching else os.read(self._fd, max_bytes)
        except OSError as error:  # EIO: the device went away (a pty's other end closed, a USB unplug)
            self._lost(error)
            return b''
        if not data:
            if batching and not ready:
                self.wake_after(1)  # idle: wait for anything, as without batching
                return b''
            self._lost('device reports readiness to read but returned no data')
            return b''
        self.bytes_read += len(data)
        self.reads += 1
        return data

    # With VMIN above 1, Linux's line discipline hands a read at most this many bytes.
    _TTY_READ_PIECE = 64

    def _read_batch(self, max_bytes):
        """All that waits, read in the pieces the line discipline hands out (a shorter one is the last)."""
        pieces = []
        while True:
            try:
                piece = os.read(self._fd, max_bytes)
            except BlockingIOError:
                break
            pieces.append(piece)
            if len(piece) < self._TTY_READ_PIECE:
                break
        return b''.join(pieces)

    def write(self, data):
        """Sends data; returns False (and schedules a reconnect) when the port is gone."""
        if self._serial is None:
            return False
        try:
            self._serial.write(data)
            self._serial.flush()
        except (serial.SerialException, OSError) as error:
            self._lost(error)
            return False
        return True

    def close(self):
        if self._serial is not None:
            try:
                self._serial.close()
            except (serial.SerialException, OSError):
                pass
            self._serial = None
