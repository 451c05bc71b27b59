#!/usr/bin/env python3
"""The drivers' synchronous publishers over a real master: a subscriber that connects and then never
reads (a raw TCPROS client with a small receive buffer) is dropped once its socket is full and a write
has waited the send timeout; a healthy subscriber keeps receiving throughout, and no publish() is held
up for long. Without the timeout the publishing loop would block for good (the test's deadline)."""
import socket
import time
import unittest
import xmlrpc.client

import rosgraph.network
import rospy
from std_msgs.msg import String

import junit_runner
from wheelchair_localization.drivers.publishers import SEND_TIMEOUT_S, synchronous_publisher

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


class StalledSubscriberIsDropped(unittest.TestCase):
    def test_stalled_subscriber_is_dropped_and_the_healthy_one_served(self):
        publisher = synchronous_publisher(TOPIC, String)
        received = []
        rospy.Subscriber(TOPIC, String, lambda message: received.append(time.monotonic()), queue_size=100)
        deadline = time.monotonic() + 20.0
        while publisher.get_num_connections() < 1 and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertEqual(publisher.get_num_connections(), 1, 'the healthy subscriber never connected')
        stalled = stalled_subscriber(TOPIC)
        while publisher.get_num_connections() < 2 and time.monotonic() < deadline:
            time.sleep(0.05)
        self.assertEqual(publisher.get_num_connections(), 2, 'the stalled subscriber never connected')
        self.assertEqual(publisher.send_timeout_listener.sockets_timed, 2)

        longest_publish_s, dropped_at = 0.0, None
        deadline = time.monotonic() + 30.0
        while time.monotonic() < deadline:
            start = time.monotonic()
            publisher.publish(String(data=PAYLOAD))
            longest_publish_s = max(longest_publish_s, time.monotonic() - start)
            if dropped_at is None and publisher.get_num_connections() == 1:
                dropped_at = time.monotonic()
            if dropped_at is not None and time.monotonic() > dropped_at + 1.0:
                break
            time.sleep(0.002)
        stalled.close()
        self.assertIsNotNone(dropped_at, 'the stalled subscriber was never dropped')
        # One write waited the timeout; the bound is loose on purpose (a loaded machine), but far below
        # "for good".
        self.assertLess(longest_publish_s, SEND_TIMEOUT_S + 5.0)
        served_after = [t for t in received if t > dropped_at + 0.2]
        self.assertGreater(len(served_after), 10, 'the healthy subscriber was not served after the drop')


if __name__ == '__main__':
    rospy.init_node('driver_publishers_test')
    junit_runner.run(StalledSubscriberIsDropped, 'driver_publishers')
