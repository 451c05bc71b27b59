"""Stamps for the samples of one serial read. ROS-free.

A read returns whatever the USB serial adapter buffered: at 200 Hz to 1 kHz often
several samples at once. Stamping them all with the read's time would give the
filter bursts of identical stamps (and zero-length prediction steps) followed by
gaps. The device samples at a steady rate, so the burst is laid out backwards
from the read's time (the newest sample is the one closest to it) at the sample
period, and squeezed, where it would overlap the previous burst, so that stamps
stay strictly increasing and never lie in the future.
"""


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
        first_s = receive_time_s - (count - 1) * self.period_s
        if self.last_stamp_s is not None and self.last_stamp_s < receive_time_s:
            # Never at or before the previous burst's newest sample: squeeze into the time since it.
            earliest_s = self.last_stamp_s + (receive_time_s - self.last_stamp_s) / (count + 1.0)
            first_s = max(first_s, earliest_s)
        # (A receive time at or before the last stamp is a clock jump back, e.g. a restarted
        # simulation: start afresh from the new time.)
        step_s = (receive_time_s - first_s) / (count - 1) if count > 1 else 0.0
        result = [first_s + i * step_s for i in range(count)]
        result[-1] = receive_time_s
        self.last_stamp_s = receive_time_s
        return result
