"""From the board's absolute counts to trustworthy per-frame wheel deltas.

The board sends absolute 32-bit counts, so a lost frame loses no distance: the
next delta covers it. Deltas are taken modulo 2**32 (a count that wraps is not
a jump), sequence gaps are counted, a board reset (boot frame, or the sequence
going backwards) re-baselines instead of integrating the jump, and a delta no
wheel could have made in the elapsed time is rejected (and re-baselined). ROS-free.
"""
from collections import namedtuple

from wheelchair_localization.protocols.galileo import BootFrame, CountsFrame

_MODULUS = 1 << 32
_HALF = 1 << 31

WheelDelta = namedtuple('WheelDelta', 'left_counts right_counts dt_s board_time_s')


def wrapped_difference(new, old):
    """new - old for 32-bit counters, as a signed value in [-2**31, 2**31)."""
    return ((new - old + _HALF) % _MODULUS) - _HALF


class EncoderCountTracker(object):
    """Turns CountsFrame/BootFrame records into WheelDelta records.

    `max_counts_per_s`: the fastest a wheel's count can honestly change (from the
    top speed and the geometry, with margin); `max_frame_gap_s`: a gap in board time
    longer than this is treated as a loss of contact and re-baselined, since an
    average speed over it would be meaningless.
    """

    def __init__(self, max_counts_per_s, max_frame_gap_s=1.0, slack_counts=2):
        if max_counts_per_s <= 0:
            raise ValueError('max_counts_per_s must be positive')
        self.max_counts_per_s = float(max_counts_per_s)
        self.max_frame_gap_s = float(max_frame_gap_s)
        self.slack_counts = int(slack_counts)
        self._last = None
        self._board_time_s = 0.0
        self.frames = 0
        self.missed_frames = 0
        self.duplicates = 0
        self.resets = 0
        self.implausible = 0
        self.long_gaps = 0

    def reset(self):
        self._last = None

    def update(self, frame):
        """Returns a WheelDelta, or None when the frame only (re)sets the baseline."""
        if isinstance(frame, BootFrame):
            if self._last is not None:
                self.resets += 1
            self._last = None
            return None
        if not isinstance(frame, CountsFrame):
            raise TypeError('expected a CountsFrame or BootFrame, got %r' % (frame,))
        self.frames += 1
        last, self._last = self._last, frame
        if last is None:
            return None
        sequence_step = (frame.sequence - last.sequence) % _MODULUS
        if sequence_step == 0:
            self.duplicates += 1
            self._last = last
            return None
        if sequence_step >= _HALF:
            self.resets += 1  # sequence went backwards: the board restarted without a banner seen
            return None
        self.missed_frames += sequence_step - 1
        dt_s = ((frame.board_time_us - last.board_time_us) % _MODULUS) * 1e-6
        if dt_s <= 0.0 or dt_s > self.max_frame_gap_s:
            self.long_gaps += 1
            return None
        left = wrapped_difference(frame.left_count, last.left_count)
        right = wrapped_difference(frame.right_count, last.right_count)
        limit = self.max_counts_per_s * dt_s + self.slack_counts
        if abs(left) > limit or abs(right) > limit:
            self.implausible += 1
            return None
        self._board_time_s += dt_s
        return WheelDelta(left, right, dt_s, self._board_time_s)
