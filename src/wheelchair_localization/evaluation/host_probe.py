"""A yardstick for bench/stack, measured in the same run: a Python process that wakes 100 times a second
(from a sleep, as a driver waits on its port) and builds and serialises one sensor_msgs/Imu each time, with
no I/O. On a VM its CPU moves with the host (here the same code has cost from 1x to 2x between hours), and so
does every node's: the stack's figures divided by the probe's compare across runs and hosts.

Run as a module it probes until killed; `start()`/`stop()` measure it."""
import io
import signal
import subprocess
import sys
import time

from wheelchair_localization.evaluation.soak import read_cpu_s

RATE_HZ = 100.0


def _probe_forever():
    from sensor_msgs.msg import Imu
    import genpy
    buffer = io.BytesIO()
    period_s = 1.0 / RATE_HZ
    next_s = time.monotonic()
    count = 0
    while True:
        next_s += period_s
        time.sleep(max(0.0, next_s - time.monotonic()))
        message = Imu()
        message.header.stamp = genpy.Time.from_sec(time.time())
        message.header.seq = count
        message.header.frame_id = 'imu_link'
        message.orientation.w = 1.0
        message.angular_velocity.z = 0.01 * (count % 100)
        message.linear_acceleration.z = 9.81
        message.orientation_covariance = [1e-4 if i % 4 == 0 else 0.0 for i in range(9)]
        buffer.seek(0)
        message.serialize(buffer)
        count += 1


class HostProbe(object):
    def __init__(self):
        self._process = subprocess.Popen([sys.executable, '-m', 'wheelchair_localization.evaluation.host_probe'])
        self._start = None

    def start(self):
        self._start = (time.monotonic(), read_cpu_s(self._process.pid))

    def stop(self):
        """Its CPU, % of one core, since start()."""
        wall_s, cpu_s = time.monotonic(), read_cpu_s(self._process.pid)
        self.close()
        return 100.0 * (cpu_s - self._start[1]) / (wall_s - self._start[0])

    def close(self):
        if self._process.poll() is None:
            self._process.send_signal(signal.SIGTERM)
            self._process.wait()


if __name__ == '__main__':
    signal.signal(signal.SIGTERM, lambda *_: sys.exit(0))
    _probe_forever()
