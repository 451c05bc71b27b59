"""What the driver rostests share: waiting, collecting a topic, reading a node's
diagnostics."""
import threading
import time

import rospy
from diagnostic_msgs.msg import DiagnosticArray

from wheelchair_localization.bag_replay import wait_for_connections


def wait_for(condition, timeout_s=10.0, step_s=0.02):
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if condition():
            return True
        time.sleep(step_s)
    return condition()


class TopicCollector(object):
    def __init__(self, topic, message_type):
        self.messages = []
        self._lock = threading.Lock()
        self._subscriber = rospy.Subscriber(topic, message_type, self._on_message, queue_size=10000)

    def _on_message(self, message):
        with self._lock:
            self.messages.append(message)

    def wait_for_publisher(self, timeout_s=10.0):
        """Messages published before the connection is made are lost: wait for it. This side counts the
        connection when the publisher's header arrives; the publisher adds it to its own list a moment later
        and what it publishes meanwhile is lost (a loaded machine stretched that moment past a test's first
        write: 3 of 22 runs lost their first imu/data or imu/mag message). So the publishing node is asked
        too (its getBusInfo) until it lists this subscriber."""
        return (wait_for(lambda: self._subscriber.get_num_connections() > 0, timeout_s)
                and wait_for_connections([self._subscriber.resolved_name], timeout_s=timeout_s))

    def count(self):
        with self._lock:
            return len(self.messages)

    def last(self):
        with self._lock:
            return self.messages[-1] if self.messages else None

    def wait_for_count(self, count, timeout_s=10.0):
        return wait_for(lambda: self.count() >= count, timeout_s)

    def wait_until_quiet(self, quiet_s=0.5, timeout_s=10.0):
        """Waits until no message arrived for quiet_s (the driver caught up)."""
        previous = [-1, time.monotonic()]

        def quiet():
            count = self.count()
            if count != previous[0]:
                previous[0], previous[1] = count, time.monotonic()
            return time.monotonic() - previous[1] >= quiet_s
        return wait_for(quiet, timeout_s)


class DiagnosticsWatcher(object):
    """The latest values of each diagnostic status, by status name."""

    def __init__(self):
        self.latest = {}
        self._subscriber = rospy.Subscriber('/diagnostics', DiagnosticArray, self._on_array, queue_size=100)

    def _on_array(self, array):
        for status in array.status:
            self.latest[status.name] = status

    def value(self, status_suffix, key):
        for name, status in list(self.latest.items()):
            if name.endswith(status_suffix):
                for entry in status.values:
                    if entry.key == key:
                        return entry.value
        return None

    def values_of(self, name_prefix):
        """key -> value of the latest status whose name starts with name_prefix ({} before there is one)."""
        for name, status in list(self.latest.items()):
            if name.startswith(name_prefix):
                return {entry.key: entry.value for entry in status.values}
        return {}

    def filter_event_loops(self):
        """Filter status name -> the event loop it reports running on (ekf_node's 'event loop')."""
        loops = {}
        for name, status in list(self.latest.items()):
            values = {entry.key: entry.value for entry in status.values}
            if name.endswith(': filter') and 'event loop' in values:
                loops[name] = values['event loop']
        return loops

    def wait_for_value(self, status_suffix, key, predicate, timeout_s=10.0):
        def matches():
            value = self.value(status_suffix, key)
            return value is not None and predicate(value)
        return wait_for(matches, timeout_s)


def assert_filters_ran_on_expected_loop(test, diagnostics):
    """Every filter that reported diagnostics ran on the loop the test was started for (~event_loop)."""
    expected = rospy.get_param('~event_loop', 'network_thread')
    loops = diagnostics.filter_event_loops()
    test.assertTrue(loops, 'no filter reported its event loop')
    test.assertEqual(set(loops.values()), {expected}, loops)


def wait_until_connected(device, diagnostics, status_suffix, connects, timeout_s=10.0):
    """The driver holds the port and has finished opening it (its connects count has reached `connects`).
    PtyDevice.wait_until_opened sees the file descriptor as soon as it exists, but pyserial flushes what
    arrived before its open() returned: bytes written in between are lost (under load, a whole burst was).
    The driver counts a connect only after open() returned, and says so in its diagnostics."""
    return device.wait_until_opened(timeout_s) and \
        diagnostics.wait_for_value(status_suffix, 'connects', lambda v: int(v) >= connects, timeout_s)
