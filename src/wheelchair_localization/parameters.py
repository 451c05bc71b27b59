"""Reading a node's private parameters in one place, with the reason for any
rejection naming the parameter and what it accepts. ROS-free: the node passes
rospy.get_param (or a dict's get, in tests)."""
import math

STANDARD_BAUD_RATES = (1200, 2400, 4800, 9600, 19200, 38400, 57600, 115200, 230400, 460800, 921600,
                       1000000, 2000000)


class ParameterError(ValueError):
    pass


class ParameterReader(object):
    def __init__(self, get_param, prefix='~'):
        self._get_param = get_param
        self._prefix = prefix

    def _raw(self, name, default):
        return self._get_param(self._prefix + name, default)

    def _fail(self, name, accepted, value):
        raise ParameterError('parameter %s%s must be %s (got %r)' % (self._prefix, name, accepted, value))

    def number(self, name, default, minimum=None, maximum=None, exclusive_minimum=False, integer=False):
        value = self._raw(name, default)
        if isinstance(value, str):  # YAML 1.1 reads 1e-9 as a string, as robot_localization users write it
            try:
                value = float(value)
            except ValueError:
                pass
        kind = 'an integer' if integer else 'a number'
        accepted = kind
        if minimum is not None:
            accepted += (' > %g' if exclusive_minimum else ' >= %g') % minimum
        if maximum is not None:
            accepted += (' and <= %g' if minimum is not None else ' <= %g') % maximum
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
            self._fail(name, accepted, value)
        if integer and value != int(value):
            self._fail(name, accepted, value)
        if minimum is not None and (value <= minimum if exclusive_minimum else value < minimum):
            self._fail(name, accepted, value)
        if maximum is not None and value > maximum:
            self._fail(name, accepted, value)
        return int(value) if integer else float(value)

    def text(self, name, default, allow_empty=False):
        value = self._raw(name, default)
        if not isinstance(value, str) or (not allow_empty and not value.strip()):
            self._fail(name, 'a non-empty string' if not allow_empty else 'a string', value)
        return value

    def frame_id(self, name, default):
        value = self.text(name, default)
        if value.startswith('/') or ' ' in value:
            self._fail(name, 'a tf2 frame id (no leading slash, no spaces)', value)
        return value

    def boolean(self, name, default):
        value = self._raw(name, default)
        if not isinstance(value, bool):
            self._fail(name, 'true or false', value)
        return value

    def baud(self, name, default):
        value = self.number(name, default, integer=True)
        if value not in STANDARD_BAUD_RATES:
            self._fail(name, 'a standard baud rate (%s)' % ', '.join(str(b) for b in STANDARD_BAUD_RATES), value)
        return value

    def choice(self, name, default, choices):
        value = self._raw(name, default)
        if value not in choices:
            self._fail(name, 'one of %s' % ', '.join(repr(c) for c in choices), value)
        return value
