#!/usr/bin/env python3
"""The drivers' synchronous publishers over a real master: a subscriber that connects and then stops
reading (a raw TCPROS client with a small receive buffer) holds nothing up: once its socket is full it
misses messages (counted) while a healthy subscriber keeps receiving, no publish() waits, and its
connection stays; when it reads again its stream is intact (whole TCPROS frames) and fresh messages
arrive (rospy subscribers never reconnect to a publisher that closed on them, so closing would blind them).
Without the guard the publishing loop would block for good (the test's deadline). Messages published
together (several samples from one read) reach a rospy subscriber and a raw TCPROS client whole, in
order and numbered as one by one."""
import socket
import threading
import time
import unittest
import xmlrpc.client

import rosgraph.network
import rospy
from std_msgs.msg import String

import junit_runner
from wheelchair_localization.drivers.publishers import publish_together, synchronous_publisher

TOPIC = '/driver_publishers_test'
PAYLOAD = 'x' * 20000  # big messages fill the stalled socket's buffers within a second


def stalled_subscriber(topic):
    """A TCPROS subscriber that completes the handshake and never reads again."""
    node = xmlrpc.client.ServerProxy(rosgraph.Master('/stalled').lookupNode(rospy.get_name()))
    code, _, (protocol, host, port) = node.requestTopic('/stalled', topic, [['TCPROS']])
    assert code == 1 and protocol == 'TCPROS'
    sock = socket.socket(socket.AF_INET, socket.SOCK_STREAM)
    sock.setsockopt(socket.SOL_SOCKET, socket.SO_RCVBUF, 4096)
    sock.connect((host, port))
    sock.sendall(rosgraph.network.encode_ros_handshake_header({
        'callerid': '/stalled', 'topic': topic, 'md5sum': String._md5sum, 'type': String._type,
        'tcp_nodelay': '0'}))
    length = int.from_bytes(sock.recv(4), 'little')
    header = b''
    while len(header) < length:
        header += sock.recv(length - len(header))
    assert b'error=' not in header, header
    return sock


def tcpros_frames(sock, timeout_s):
    """Each whole TCPROS frame (its body) the client receives within timeout_s, as it arrives."""
    sock.settimeout(0.2)
    buffer = b''
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        try:
            chunk = sock.recv(65536)
        except socket.timeout:
            continue
        if not chunk:
            return
        buffer += chunk
        while len(buffer) >= 4 and len(buffer) >= 4 + int.from_bytes(buffer[:4], 'little'):
            length = int.from_bytes(buffer[:4], 'little')
            frame, buffer = buffer[4:4 + length], buffer[4 + length:]
            yield frame


def read_frames(sock, payload_bytes, timeout_s):
    """Reads the stalled client's stream for timeout_s: (the arrival time of each whole frame, how many frames
    were not a String of payload_bytes) - a frame cut by a skipped or partial write would show as the latter."""
    arrivals, bad = [], 0
    for frame in tcpros_frames(sock, timeout_s):
        arrivals.append(time.monotonic())
        bad += int(len(frame) != 4 + payload_bytes or int.from_bytes(frame[:4], 'little') != payload_bytes)
    return arrivals, bad


def read_strings(sock, count, timeout_s):
    """The std_msgs/String payloads of the first `count` frames the client receives within timeout_s."""
    strings = []
    for frame in tcpros_frames(sock, timeout_s):
        strings.append(frame[4:4 + int.from_bytes(frame[:4], 'little')].decode())
        if len(strings) == count:
            break
    return strings


def wait_for_connections(publisher, count, timeout_s=20.0):
    deadline = time.monotonic() + timeout_s
    while publisher.get_num_connections() < count and time.monotonic() < deadline:
        time.sleep(0.05)
    return publisher.get_num_connections()


class DriverPublishers(unittest.TestCase):
    def test_messages_published_together_arrive_whole_in_order_and_numbered(self):
        topic = TOPIC + '_together'
        publisher = synchronous_publisher(topic, String)
        received = []
        rospy.Subscriber(topic, String, lambda message: received.append(message.data), queue_size=1000)
        self.assertEqual(wait_for_connections(publisher, 1), 1, 'the rospy subscriber never connected')
        raw = stalled_subscriber(topic)  # a raw client, read below
        self.assertEqual(wait_for_connections(publisher, 2), 2, 'the raw client never connected')
        sent = [str(i) for i in range(300)]
        try:
            for start in range(0, len(sent), 3):
                publish_together(publisher, [String(data=text) for text in sent[start:start + 3]])
                time.sleep(0.005)
            raw_received = read_strings(raw, len(sent), 20.0)
        finally:
            raw.close()
        deadline = time.monotonic() + 20.0
        while len(received) < len(sent) and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertEqual(received, sent)
        self.assertEqual(raw_received, sent)
        self.assertEqual(publisher.impl.seq, len(sent), 'sequence numbers as if published one by one')
        self.assertEqual(publisher.subscriber_guard.messages_skipped, 0)

    def test_stalled_subscriber_is_skipped_not_waited_for_and_served_again_when_it_reads(self):
        publisher = synchronous_publisher(TOPIC, String)
        received = []
        rospy.Subscriber(TOPIC, String, lambda message: received.append(time.monotonic()), queue_size=100)
        self.assertEqual(wait_for_connections(publisher, 1), 1, 'the healthy subscriber never connected')
        stalled = stalled_subscriber(TOPIC)
        self.assertEqual(wait_for_connections(publisher, 2), 2, 'the stalled subscriber never connected')
        guard = publisher.subscriber_guard
        self.assertEqual(guard.guarded, 2)

        longest_publish_s = 0.0
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline and guard.messages_skipped < 200:
            start = time.monotonic()
            publisher.publish(String(data=PAYLOAD))
            longest_publish_s = max(longest_publish_s, time.monotonic() - start)
            time.sleep(0.002)
        self.assertGreaterEqual(guard.messages_skipped, 200, 'the stalled subscriber\'s socket never filled')
        self.assertEqual(publisher.get_num_connections(), 2, 'the stalled subscriber was dropped')
        # No write waited for the stalled one (the bound is loose on purpose: a loaded machine).
        self.assertLess(longest_publish_s, 2.0)
        stalled_since = time.monotonic() - 1.0
        self.assertGreater(len([t for t in received if t > stalled_since]), 10,
                           'the healthy subscriber was not served while the other stalled')

        # It reads again: what was queued drains, then new messages keep coming, every frame whole.
        sending = [True]

        def keep_publishing():
            while sending[0]:
                publisher.publish(String(data=PAYLOAD))
                time.sleep(0.01)
        sender = threading.Thread(target=keep_publishing)
        sender.start()
        reading_from = time.monotonic()
        try:
            arrivals, bad = read_frames(stalled, len(PAYLOAD), 5.0)
        finally:
            sending[0] = False
            sender.join()
            stalled.close()
        self.assertEqual(bad, 0, 'a frame was cut')
        # What was queued drains within the first seconds; after them, fresh messages (100 a second sent).
        self.assertGreater(len([t for t in arrivals if t > reading_from + 3.0]), 50,
                           'no fresh messages once it read again')


if __name__ == '__main__':
    rospy.init_node('driver_publishers_test')
    junit_runner.run(DriverPublishers, 'driver_publishers')
