"""`bench/wakeup`: what a wake-up costs a Python driver here, against the work it wakes for. In one process:
the CPU of a sleep of 20 ms and its wake-up, alone; the encoder driver's conversion of a frame (decode,
odometry, message, serialisation) back to back; and the same conversion with a 20 ms sleep before each frame,
as a driver meets it at 50 Hz; and its message alone after such a sleep, made the genpy way or packed from its
values as the driver does (drivers/wire_messages.py). The conversion back to back is the baseline measured in
the same run: the ratio says how much a wake-up's cold caches multiply it. Medians of 5 rounds."""
import argparse
import io
import statistics
import sys
import time

from wheelchair_localization.evaluation import provenance


def _converter():
    from wheelchair_localization.drivers.encoder_odometry_converter import EncoderOdometryConverter
    from wheelchair_localization.drivers.encoder_odometry_node import load_parameters
    from wheelchair_localization.parameters import ParameterReader
    return EncoderOdometryConverter(load_parameters(ParameterReader(lambda name, default=None: default)))


def _frames(count):
    from wheelchair_localization.protocols import galileo
    return [galileo.encode_counts(i, 20000 * i, 3 * i, 4 * i) for i in range(count + 1)]


def cpu_us_per_frame(frames, sleep_s):
    """CPU per frame converted and serialised (us), with sleep_s before each (0: back to back)."""
    import genpy
    converter, stamp, buffer = _converter(), genpy.Time(100, 0), io.BytesIO()
    converter.feed(frames[0], stamp)  # the baseline frame: no message
    start = time.process_time()
    for frame in frames[1:]:
        if sleep_s:
            time.sleep(sleep_s)
        for message in converter.feed(frame, stamp):
            buffer.seek(0)
            message.serialize(buffer)
    return 1e6 * (time.process_time() - start) / (len(frames) - 1)


def _genpy_odometry(typed, stamp):
    """The message the encoder driver publishes, made the genpy way (its objects, then its fields)."""
    from nav_msgs.msg import Odometry
    message = Odometry()
    message.header.stamp = stamp
    message.header.frame_id = typed.header.frame_id
    message.child_frame_id = typed.child_frame_id
    message.pose.pose.position.x = typed.pose.pose.position.x
    message.pose.pose.position.y = typed.pose.pose.position.y
    message.pose.pose.orientation.z = typed.pose.pose.orientation.z
    message.pose.pose.orientation.w = typed.pose.pose.orientation.w
    message.pose.covariance = list(typed.pose.covariance)
    message.twist.twist.linear.x = typed.twist.twist.linear.x
    message.twist.twist.angular.z = typed.twist.twist.angular.z
    message.twist.covariance = list(typed.twist.covariance)
    return message


def cpu_us_per_odometry(wire, count, sleep_s):
    """CPU per nav_msgs/Odometry made and serialised (us), with sleep_s before each: from the values in one
    pack (drivers/wire_messages.py, wire True) or the genpy way."""
    import genpy
    frames = _frames(2)
    converter, stamp, buffer = _converter(), genpy.Time(100, 0), io.BytesIO()
    converter.feed(frames[0], stamp)
    (sample,) = converter.feed(frames[1], stamp)
    typed = sample.to_message()
    layout, values = converter.layout, tuple(sample.values)
    same = [io.BytesIO(), io.BytesIO()]
    layout.message(stamp, values).serialize(same[0])
    _genpy_odometry(typed, stamp).serialize(same[1])
    if same[0].getvalue() != same[1].getvalue():
        raise AssertionError('the genpy way and the packed values give different bytes')
    start = time.process_time()
    for _ in range(count):
        if sleep_s:
            time.sleep(sleep_s)
        message = layout.message(stamp, values) if wire else _genpy_odometry(typed, stamp)
        buffer.seek(0)
        message.serialize(buffer)
    return 1e6 * (time.process_time() - start) / count


def cpu_us_per_sleep(count, sleep_s):
    start = time.process_time()
    for _ in range(count):
        time.sleep(sleep_s)
    return 1e6 * (time.process_time() - start) / count


def main(argv=None):
    parser = argparse.ArgumentParser(prog='bench/wakeup', description=__doc__.split('\n\n')[0])
    parser.add_argument('--rounds', type=int, default=5)
    parser.add_argument('--sleeps', type=int, default=150, help='wake-ups per round (20 ms each)')
    arguments = parser.parse_args(argv)
    print(provenance.line('bench/wakeup'), flush=True)
    hot, cold, sleep, genpy_cold, wire_cold = [], [], [], [], []
    for _ in range(arguments.rounds):
        hot.append(cpu_us_per_frame(_frames(3000), 0.0))
        cold.append(cpu_us_per_frame(_frames(arguments.sleeps), 0.02))
        sleep.append(cpu_us_per_sleep(arguments.sleeps, 0.02))
        genpy_cold.append(cpu_us_per_odometry(False, arguments.sleeps, 0.02))
        wire_cold.append(cpu_us_per_odometry(True, arguments.sleeps, 0.02))
    hot_us, cold_us, sleep_us = statistics.median(hot), statistics.median(cold), statistics.median(sleep)
    genpy_us, wire_us = statistics.median(genpy_cold) - sleep_us, statistics.median(wire_cold) - sleep_us
    print('  a 20 ms sleep and its wake-up, alone           %7.1f us of CPU' % sleep_us)
    print('  an encoder frame converted, back to back       %7.1f us (the baseline)' % hot_us)
    print('  an encoder frame after a 20 ms sleep           %7.1f us, of which the frame %.1f us: %.1fx the baseline'
          % (cold_us, cold_us - sleep_us, (cold_us - sleep_us) / hot_us))
    print('  an Odometry made and serialised after a sleep: genpy objects %.1f us, one pack of its values %.1f us '
          '(%.2fx; the baseline: genpy, in the same run)' % (genpy_us, wire_us, wire_us / genpy_us))
    return 0


if __name__ == '__main__':
    sys.exit(main())
