"""How the drivers publish: synchronously, in the read loop, with a send timeout on every subscriber.

rospy's queued publishing (queue_size=N) hands each message to a sending thread per subscriber and then
calls time.sleep(0) to let it run: per message and subscriber a thread switch and a system call. For a
driver that publishes at 50 Hz to 1 kHz that was most of its CPU: 375 against 140-180 us per IMU message
with two C++ subscribers at 100 Hz, 203 against 74-83 us at 1 kHz (bench figures in the README).
Synchronous publishing (queue_size=None) writes to each subscriber's socket in the caller's thread.

Its risk is a subscriber that stops reading (a process stopped in a debugger, a laptop's rviz on a
wireless link that went away): once the socket's buffers are full (a few hundred kB at least: seconds
of IMU data), a blocking write would hold up the read loop and with it every other subscriber. So each
subscriber's socket gets a send timeout: a write that cannot complete within SEND_TIMEOUT_S raises, and
rospy closes and drops that one connection (its subscriber reconnects by itself, as roscpp and rospy
subscribers do); the read loop has been held up at most SEND_TIMEOUT_S, within what the kernel buffers
of a serial port (a tty keeps some 64 kB: 0.8 s of the Orientus at 1 kHz), so no byte is lost.

This reaches into rospy's publisher internals (the connections' sockets) in one place, guarded: where
they are not found, publishing stays synchronous without the timeout, and the node says so once."""
import warnings

import rospy

# The longest a stalled subscriber may hold up a driver's read loop (see above).
SEND_TIMEOUT_S = 0.2


class _SendTimeoutListener(rospy.SubscribeListener):
    """Gives each new subscriber connection's socket the send timeout."""

    def __init__(self, timeout_s):
        self.timeout_s = timeout_s
        self.sockets_timed = 0
        self._warned = False

    def peer_subscribe(self, topic_name, topic_publish, peer_publish):
        # topic_publish is the topic implementation's bound publish(): its object holds the connections.
        self.apply(getattr(topic_publish, '__self__', None), topic_name)

    def peer_unsubscribe(self, topic_name, num_peers):
        rospy.loginfo('%s: a subscriber went (%d left)', topic_name, num_peers)

    def apply(self, topic_impl, topic_name):
        connections = getattr(topic_impl, 'connections', None)
        if connections is None:
            self._warn(topic_name)
            return
        for connection in list(connections):
            sock = getattr(connection, 'socket', None)
            if sock is None or not hasattr(sock, 'settimeout'):
                self._warn(topic_name)
                continue
            if sock.gettimeout() is None:
                sock.settimeout(self.timeout_s)
                self.sockets_timed += 1

    def _warn(self, topic_name):
        if not self._warned:
            self._warned = True
            rospy.logwarn('%s: cannot give subscriber connections a send timeout in this rospy; a subscriber '
                          'that stops reading will hold up this driver once its socket is full', topic_name)


def synchronous_publisher(topic, message_class, send_timeout_s=SEND_TIMEOUT_S):
    """A rospy Publisher that writes in the caller's thread, each subscriber's socket with a send timeout."""
    listener = _SendTimeoutListener(send_timeout_s)
    with warnings.catch_warnings():
        # rospy warns about queue_size=None as if it had been forgotten; here it is chosen (see above).
        warnings.simplefilter('ignore', SyntaxWarning)
        publisher = rospy.Publisher(topic, message_class, queue_size=None, subscriber_listener=listener)
    listener.apply(publisher.impl, publisher.resolved_name)  # any that connected before the listener was added
    publisher.send_timeout_listener = listener
    return publisher
