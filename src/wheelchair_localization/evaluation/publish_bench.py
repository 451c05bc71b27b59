"""`bench/publish`: what a driver pays per message to publish, rospy's queued way (queue_size=1000, a
sending thread per subscriber) against the drivers' synchronous publisher (drivers/publishers.py), on a
private master with two ekf_node subscribers (the chair's two filters, reading imu0). A publisher process
sends sensor_msgs/Imu at a fixed rate for a fixed count; its CPU time (all its threads) per message and
in percent of a core is printed, at 100 Hz and 1 kHz, both ways in turns, each figure the median of the
runs. The queued way is the baseline measured in the same run."""
import argparse
import statistics
import subprocess
import sys
import time

from wheelchair_localization.bag_replay import PrivateRosMaster
from wheelchair_localization.evaluation import provenance

TOPIC = '/publish_bench/imu'

PUBLISHER = r'''
import sys, time
from wheelchair_localization.drivers.lean_imports import decline_numpy
decline_numpy()
import rospy
from sensor_msgs.msg import Imu
from wheelchair_localization.drivers.publishers import synchronous_publisher
way, rate_hz, count, subscribers = sys.argv[1], float(sys.argv[2]), int(sys.argv[3]), int(sys.argv[4])
rospy.init_node('publish_bench_publisher', anonymous=True)
if way == 'queued':
    publisher = rospy.Publisher(%r, Imu, queue_size=1000)
else:
    publisher = synchronous_publisher(%r, Imu)
deadline = time.monotonic() + 30.0
while publisher.get_num_connections() < subscribers and time.monotonic() < deadline:
    time.sleep(0.05)
if publisher.get_num_connections() < subscribers:
    sys.exit('only %%d of %%d subscribers connected' %% (publisher.get_num_connections(), subscribers))
time.sleep(0.5)
period_s = 1.0 / rate_hz
cpu_start, wall_start = time.process_time(), time.monotonic()
next_s = wall_start
for sequence in range(count):
    message = Imu()
    message.header.stamp = rospy.Time.now()
    message.header.frame_id = 'imu_link'
    message.orientation.w = 1.0
    publisher.publish(message)
    next_s += period_s
    delay_s = next_s - time.monotonic()
    if delay_s > 0:
        time.sleep(delay_s)
cpu_s, wall_s = time.process_time() - cpu_start, time.monotonic() - wall_start
print('RESULT %%.9f %%.9f' %% (cpu_s, wall_s), flush=True)
''' % (TOPIC, TOPIC)


def start_subscribers(master, count):
    processes = []
    for index in range(count):
        name = '/publish_bench_ekf%d' % index
        subprocess.check_call(['rosparam', 'set', name, '{frequency: 30, two_d_mode: true, imu0: %s, imu0_config: '
                               '[false, false, false, false, false, true, false, false, false, false, false, true, '
                               'true, false, false]}' % TOPIC], env=master.env)
        processes.append(subprocess.Popen(['rosrun', 'wheelchair_localization', 'ekf_node', '__name:=' + name[1:]],
                                          env=master.env, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL))
    return processes


def publish_once(master, way, rate_hz, count, subscribers):
    """(CPU s per message, % of a core) of one publisher run."""
    output = subprocess.run([sys.executable, '-c', PUBLISHER, way, str(rate_hz), str(count), str(subscribers)],
                            env=master.env, capture_output=True, text=True, timeout=120 + 2.0 * count / rate_hz)
    if output.returncode != 0:
        raise RuntimeError('the %s publisher failed: %s' % (way, output.stderr.strip()[-500:]))
    result = [line.split()[1:] for line in output.stdout.splitlines() if line.startswith('RESULT ')]
    if not result:
        raise RuntimeError('the %s publisher printed no result: %s' % (way, output.stdout.strip()[-500:]))
    cpu_s, wall_s = (float(v) for v in result[-1])
    return cpu_s / count, 100.0 * cpu_s / wall_s


def main(argv=None):
    parser = argparse.ArgumentParser(prog='publish_bench', description=__doc__.split('\n\n')[0])
    parser.add_argument('--runs', type=int, default=3, help='runs of each way and rate (default 3)')
    parser.add_argument('--seconds', type=float, default=8.0, help='publishing span of each run (default 8)')
    arguments = parser.parse_args(argv)
    print(provenance.line('bench/publish'), flush=True)
    subscribers = 2
    master = PrivateRosMaster()
    processes = start_subscribers(master, subscribers)
    try:
        time.sleep(2.0)
        print('| rate | rospy queued (baseline): us CPU per message, % of a core | synchronous publisher | ratio |')
        print('|---|---|---|---|')
        for rate_hz in (100, 1000):
            count = int(rate_hz * arguments.seconds)
            figures = {'queued': [], 'synchronous': []}
            for _ in range(arguments.runs):
                for way in ('queued', 'synchronous'):  # in turns: a busier host hurts both alike
                    figures[way].append(publish_once(master, way, rate_hz, count, subscribers))
            medians = {way: (statistics.median(f[0] for f in runs), statistics.median(f[1] for f in runs))
                       for way, runs in figures.items()}
            queued, synchronous = medians['queued'], medians['synchronous']
            print('| %d Hz | %.0f us, %.2f%% | %.0f us, %.2f%% | %.2fx |' % (
                rate_hz, 1e6 * queued[0], queued[1], 1e6 * synchronous[0], synchronous[1],
                synchronous[0] / queued[0]), flush=True)
    finally:
        for process in processes:
            process.terminate()
        for process in processes:
            try:
                process.wait(10)
            except subprocess.TimeoutExpired:
                process.kill()
        master.close()
    return 0


if __name__ == '__main__':
    sys.exit(main())
