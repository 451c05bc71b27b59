"""Timed faults for the simulator (`~faults`): what real hardware does to a
driver and a filter, on the route's clock. ROS-free.

Each fault is a mapping with its `kind`, the simulated second `at_s` (from the
start of the route) and the fields its kind takes:

  unplug           device, for_s   the device's pty closes and comes back at the same path for_s later
                                   (the Orientus and the BU-353 are powered by their USB cable, so they
                                   come back in their power-up state; the encoder board keeps counting)
  garbage          device, bytes   a burst of random bytes in the device's stream (line noise, a glitch)
  encoder_reboot   for_s           the encoder board resets: silent for for_s, then a boot frame and
                                   counts, sequence and board time restarting from zero
  gps_cold_start   for_s           the receiver loses its fix: no-fix epochs for for_s, then fixes
  imu_over_range   for_s           the Orientus flags its sensors over range (brick paving, a kerb)
  clock_jump_back  by_s            the simulated clock (and every stamp after it) jumps back by by_s

`parse_faults` validates a list of them (an error names the entry and field);
`FaultTimeline` says which begin and end as simulated time passes.
"""
from collections import namedtuple

DEVICES = ('encoders', 'imu', 'gps')
# kind -> the fields it needs beside kind and at_s
FIELDS_BY_KIND = {
    'unplug': ('device', 'for_s'),
    'garbage': ('device', 'bytes'),
    'encoder_reboot': ('for_s',),
    'gps_cold_start': ('for_s',),
    'imu_over_range': ('for_s',),
    'clock_jump_back': ('by_s',),
}
MAX_GARBAGE_BYTES = 1 << 20

Fault = namedtuple('Fault', 'kind at_s device for_s bytes by_s')


class FaultError(ValueError):
    pass


def _number(entry, name, where, minimum, exclusive=False, integer=False, maximum=float('inf')):
    value = entry.get(name)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or value != value:
        raise FaultError('%s: %s must be a number, got %r' % (where, name, value))
    if integer and int(value) != value:
        raise FaultError('%s: %s must be a whole number, got %r' % (where, name, value))
    if value < minimum or (exclusive and value == minimum) or value > maximum:
        bound = '> %g' % minimum if exclusive else '>= %g' % minimum
        raise FaultError('%s: %s must be %s%s, got %r' % (
            where, name, bound, '' if maximum == float('inf') else ' and <= %g' % maximum, value))
    return int(value) if integer else float(value)


def parse_faults(entries, where='faults'):
    """A list of fault mappings -> Faults in time order; FaultError names what is wrong."""
    if entries is None:
        return []
    if not isinstance(entries, list):
        raise FaultError('%s must be a list of faults, got %r' % (where, entries))
    faults = []
    for index, entry in enumerate(entries):
        here = '%s[%d]' % (where, index)
        if not isinstance(entry, dict):
            raise FaultError('%s must be a mapping with kind and at_s, got %r' % (here, entry))
        kind = entry.get('kind')
        if kind not in FIELDS_BY_KIND:
            raise FaultError('%s: kind must be one of %s, got %r' % (here, ', '.join(sorted(FIELDS_BY_KIND)), kind))
        needed = FIELDS_BY_KIND[kind]
        unknown = sorted(set(entry) - set(needed) - {'kind', 'at_s'})
        if unknown:
            raise FaultError('%s: %s takes %s, not %s' % (here, kind, ', '.join(('at_s',) + needed),
                                                          ', '.join(unknown)))
        device = entry.get('device')
        if 'device' in needed and device not in DEVICES:
            raise FaultError('%s: device must be one of %s, got %r' % (here, ', '.join(DEVICES), device))
        faults.append(Fault(
            kind=kind, at_s=_number(entry, 'at_s', here, 0.0),
            device=device if 'device' in needed else {'encoder_reboot': 'encoders', 'gps_cold_start': 'gps',
                                                      'imu_over_range': 'imu'}.get(kind),
            for_s=_number(entry, 'for_s', here, 0.0, exclusive=True) if 'for_s' in needed else 0.0,
            bytes=_number(entry, 'bytes', here, 1, integer=True, maximum=MAX_GARBAGE_BYTES)
            if 'bytes' in needed else 0,
            by_s=_number(entry, 'by_s', here, 0.0, exclusive=True) if 'by_s' in needed else 0.0))
    return sorted(faults, key=lambda fault: fault.at_s)


class FaultTimeline(object):
    """Which faults begin and end as the route's time passes."""

    def __init__(self, faults):
        self._pending = [('start', fault.at_s, fault) for fault in faults]
        self._pending += [('end', fault.at_s + fault.for_s, fault) for fault in faults if fault.for_s > 0.0]
        self._pending.sort(key=lambda event: event[1])

    def due(self, t_s):
        """(phase, fault) pairs due by route time t_s, in time order; each is given once."""
        events = []
        while self._pending and self._pending[0][1] <= t_s + 1e-9:
            phase, _, fault = self._pending.pop(0)
            events.append((phase, fault))
        return events

    @property
    def finished(self):
        return not self._pending
