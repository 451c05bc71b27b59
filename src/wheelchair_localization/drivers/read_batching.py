"""How many bytes a driver lets gather in its serial port before a read (SerialLink.wake_after), so that
one wake-up reads several samples. ROS-free.

On a small computer a wake-up is most of what a message costs a Python driver: here, waking a process
from a sleep takes ~75 us of a core before any of its code runs, and that code then runs from cold
caches at several times its speed in a loop (docs/results.md, "The whole stack"). A sample that waits in the port
for the next ones costs the filters nothing while the wait stays under their cycle (1/30 s at
robot_localization's default `frequency`, ours too) and its stamp stays the time it left the device:
the driver stamps the last sample of a read with the read's time and the earlier ones from the
device's period or clock (the converters' feed).
"""

# ~batch_delay_s by default: under one filter cycle at 30 Hz; at the thesis' rates 3 IMU samples (100 Hz)
# or 2 encoder frames (50 Hz) a wake-up.
DEFAULT_BATCH_DELAY_S = 0.02
MAXIMUM_BATCH_DELAY_S = 0.1


def read_batch_delay(reader):
    """~batch_delay_s: how long a message may wait in the port for the next ones (0: read each at once)."""
    return reader.number('batch_delay_s', DEFAULT_BATCH_DELAY_S, minimum=0.0, maximum=MAXIMUM_BATCH_DELAY_S)


def wake_bytes(batch_delay_s, message_period_s, bytes_per_message, bytes_into_next, limit_bytes=255):
    """(byte count, timeout in s) for SerialLink.wake_after: the rest of the message in progress and as many
    more as arrive within batch_delay_s, within the port's limit; (1, None) (each message read as it
    completes, the link's own timeout) while the stream's period or message size is unknown. The timeout
    bounds what waits when fewer bytes come than expected (the stream stopped)."""
    if batch_delay_s <= 0.0 or message_period_s <= 0.0 or bytes_per_message <= 0:
        return 1, None
    messages = 1 + int(batch_delay_s / message_period_s + 1e-9)
    messages = max(1, min(messages, (limit_bytes + bytes_into_next) // bytes_per_message))
    if messages == 1:
        return 1, None
    count = messages * bytes_per_message - bytes_into_next
    if count <= 1:
        return 1, None  # the message in progress is longer than its kind usually is: read what comes
    return count, (messages + 0.5) * message_period_s
