"""Stamps for the samples of one serial read. ROS-free.

A read returns whatever the USB serial adapter buffered: at 200 Hz to 1 kHz often
several samples at once. Stamping them all with the read's time would give the
filter bursts of identical stamps (and zero-length prediction steps) followed by
gaps. The device samples at a steady rate, so the burst is laid out backwards
from the read's time (the newest sample is the one closest to it) at the sample
period, and squeezed, where it would overlap the previous burst, so that stamps
stay strictly increasing and never lie in the future (except by microseconds
while the clock stands still between reads, as a coarse simulated clock does).
"""


# A receive time this much before the last stamp is a clock jump back, not a stalled clock.
JUMP_BACK_S = 1.0
STALLED_STEP_S = 1e-6


class BurstStamper(object):
    def __init__(self, period_s):
        if not period_s > 0.0:
            raise ValueError('BurstStamper: period_s must be > 0, not %r' % (period_s,))
        self.period_s = float(period_s)
        self.last_stamp_s = None

    def stamps(self, receive_time_s, count):
        """Times in seconds for `count` samples read together at `receive_time_s`, oldest first."""
        if count <= 0:
            return []
        last_s = self.last_stamp_s
        if last_s is not None and last_s - JUMP_BACK_S < receive_time_s <= last_s:
            # The clock has not moved since the previous read (a simulated clock ticks coarsely, or is
            # paused): keep the stamps increasing, a microsecond apart, rather than lay them out backwards.
            result = [last_s + (i + 1) * STALLED_STEP_S for i in range(count)]
        else:
            first_s = receive_time_s - (count - 1) * self.period_s
            if last_s is not None and last_s < receive_time_s:
                # Never at or before the previous read's newest sample: squeeze into the time since it.
                first_s = max(first_s, last_s + (receive_time_s - last_s) / (count + 1.0))
            # (Otherwise the clock jumped back, e.g. a restarted simulation: start afresh.)
            step_s = (receive_time_s - first_s) / (count - 1) if count > 1 else 0.0
            result = [first_s + i * step_s for i in range(count)]
            result[-1] = receive_time_s
        self.last_stamp_s = result[-1]
        return result
