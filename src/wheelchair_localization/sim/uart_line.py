"""What a UART receives when the sender's baud rate is not its own: the sender's 8N1 frames as a line
level over time, sampled by a receiver that waits for a start bit, samples each bit at its middle at
its own rate, and drops a byte whose stop bit is not high (a framing error). At equal rates the bytes
pass unchanged; at another rate they become the garbage a real serial port shows. ROS-free.
"""
import numpy as np

BITS_PER_FRAME = 10  # start, 8 data bits (least significant first), stop


def line_levels(data):
    """The line's level during each bit time of the sender's frames (1 idle/mark, 0 space)."""
    if not data:
        return np.zeros(0, dtype=np.uint8)
    values = np.frombuffer(bytes(data), dtype=np.uint8)
    bits = (values[:, None] >> np.arange(8)[None, :]) & 1
    frames = np.concatenate([np.zeros((len(values), 1), np.uint8), bits.astype(np.uint8),
                             np.ones((len(values), 1), np.uint8)], axis=1)
    return frames.reshape(-1)


def received(data, sent_baud, line_baud):
    """The bytes a receiver at line_baud reads from data sent at sent_baud (back to back, then idle)."""
    if sent_baud == line_baud or not data:
        return bytes(data)
    levels = line_levels(data)
    # Sample the sender's bit sequence at times t measured in the sender's bit periods.
    ratio = float(sent_baud) / float(line_baud)  # sender bits per receiver bit
    total = len(levels)

    # The next space (0) at or after each sender bit: the receiver waits in idle until the line falls.
    spaces = np.flatnonzero(levels == 0)
    next_space = np.searchsorted(spaces, np.arange(total))

    def level_at(t):
        index = int(t)
        return levels[index] if index < total else 1

    out = bytearray()
    t = 0.0
    while t < total:
        if level_at(t) == 1:
            following = next_space[int(t)]
            if following >= len(spaces):
                break
            t = max(t, float(spaces[following]))
            continue
        start = t
        value = 0
        for bit in range(8):
            value |= int(level_at(start + (1.5 + bit) * ratio)) << bit
        stop = level_at(start + 9.5 * ratio)
        if stop == 1:
            out.append(value)
        t = start + 9.5 * ratio  # then waits for the next falling edge (after a framing error too)
    return bytes(out)
