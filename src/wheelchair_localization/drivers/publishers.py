"""How the drivers publish: synchronously, in the read loop, never waiting for a subscriber that does not read.

rospy's queued publishing (queue_size=N) hands each message to a sending thread per subscriber and then
calls time.sleep(0) to let it run: per message and subscriber a thread switch and a system call. For a
driver that publishes at 50 Hz to 1 kHz that was most of its CPU (bench/publish: 278 against 149 us per IMU
message with two C++ subscribers at 100 Hz, 147 against 69 us at 1 kHz; docs/results.md). Synchronous publishing
(queue_size=None) writes to each subscriber's socket in the caller's thread.

Its risk is a subscriber that stops reading (a process stopped in a debugger, a laptop's rviz on a
wireless link that went away): once its socket's buffers are full (hundreds of kB: seconds of IMU data),
a blocking write would hold up the read loop and with it every other subscriber. So each subscriber's
socket is written without waiting (MSG_DONTWAIT): a message that finds no room at all is skipped for that
subscriber (counted: `messages_skipped`), as rospy's queue would have dropped its oldest; the rest of a
message only partly taken is kept and sent first next time (the stream stays whole TCPROS frames), and
while it waits, new messages are skipped. The connection stays: rospy subscribers never reconnect to a
publisher that closed on them (roscpp's do), so closing it would leave a rospy subscriber blind for good.
Once the subscriber reads again it gets every message from then on.

Messages decoded from one read (several samples, SerialLink.wake_after) are published together
(`publish_together`): one write per subscriber for all of them, so a subscriber's socket is written and
woken once per read, not once per message.

This reaches into rospy's publisher internals (each connection's socket and write_data) in one place,
guarded: where they are not found, publishing stays synchronous without the guard, and the node says so."""
import socket
import warnings

import genpy
import rospy
from rospy.msg import serialize_message

from wheelchair_localization.drivers.wire_messages import as_genpy


class _SubscriberGuard(rospy.SubscribeListener):
    """Gives each new subscriber connection a write that never waits (see above)."""

    def __init__(self, topic):
        self.topic = topic
        self.guarded = 0
        self.messages_skipped = 0
        self.messages_per_write = 1  # publish_together() sends several in one write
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
            if getattr(connection, '_wheelchair_guarded', False):
                continue
            sock = getattr(connection, 'socket', None)
            if sock is None or not hasattr(sock, 'send') or not hasattr(connection, 'write_data'):
                self._warn(topic_name)
                continue
            connection.write_data = self._write_without_waiting(connection, sock)
            connection._wheelchair_guarded = True
            self.guarded += 1

    def _write_without_waiting(self, connection, sock):
        pending = [b'']  # the unsent rest of a message the socket took only part of

        def send_what_fits(data):
            try:
                return sock.send(data, socket.MSG_DONTWAIT)
            except (BlockingIOError, InterruptedError):
                return 0

        def write_data(data):
            # Errors other than a full socket (the subscriber went: EPIPE, ECONNRESET) propagate, and
            # rospy closes and removes this connection, as its own write would.
            if pending[0]:
                pending[0] = pending[0][send_what_fits(pending[0]):]
                if pending[0]:
                    self._skipped()
                    return True
            sent = send_what_fits(data)
            if sent == 0:
                self._skipped()
                return True
            pending[0] = data[sent:]
            connection.stat_bytes = getattr(connection, 'stat_bytes', 0) + len(data)
            connection.stat_num_msg = getattr(connection, 'stat_num_msg', 0) + self.messages_per_write
            return True
        return write_data

    def _skipped(self):
        self.messages_skipped += self.messages_per_write
        rospy.logwarn_throttle(10.0, '%s: a subscriber is not reading; %d messages skipped for it so far' % (
            self.topic, self.messages_skipped))

    def _warn(self, topic_name):
        if not self._warned:
            self._warned = True
            rospy.logwarn('%s: cannot guard subscriber connections in this rospy; a subscriber that stops '
                          'reading will hold up this driver once its socket is full', topic_name)


def synchronous_publisher(topic, message_class):
    """A rospy Publisher that writes in the caller's thread and skips subscribers that cannot take more."""
    guard = _SubscriberGuard(topic)
    with warnings.catch_warnings():
        # rospy warns about queue_size=None as if it had been forgotten; here it is chosen (see above).
        warnings.simplefilter('ignore', SyntaxWarning)
        publisher = rospy.Publisher(topic, message_class, queue_size=None, subscriber_listener=guard)
    guard.apply(publisher.impl, publisher.resolved_name)  # any that connected before the listener was added
    publisher.subscriber_guard = guard
    # The rospy internals publish_together() uses, looked for once.
    publisher.can_publish_together = all(hasattr(publisher.impl, name) for name in (
        'buff', 'seq', 'connections', 'closed', 'is_latch', 'acquire', 'release', 'message_data_sent'))
    return publisher


def publish_together(publisher, messages):
    """Publishes `messages` (genpy or wire_messages' messages) in order, all of them in one write to each
    subscriber: what rospy's publish() does for one message (its _PublisherImpl.publish), for a batch.
    `publisher`: a synchronous_publisher. A latched topic, or a rospy without those internals: publish() for
    each (as genpy messages)."""
    if not messages:
        return
    impl = publisher.impl
    if not publisher.can_publish_together or impl.is_latch:
        for message in messages:
            publisher.publish(as_genpy(message))
        return
    guard = publisher.subscriber_guard
    failed = []
    impl.acquire()
    try:
        if impl.closed:
            if not rospy.is_shutdown():
                raise rospy.ROSException('publish() to a closed topic')
            return
        if not impl.connections:
            return
        buffer = impl.buff
        try:
            for message in messages:
                impl.seq += 1
                serialize_message(buffer, impl.seq, message)
            data = buffer.getvalue()
        except genpy.SerializationError as error:
            raise rospy.ROSSerializationException(str(error))
        finally:
            buffer.seek(0)
            buffer.truncate(0)
        impl.message_data_sent += len(data)
        guard.messages_per_write = len(messages)
        try:
            for connection in list(impl.connections):
                try:
                    if not rospy.is_shutdown():
                        connection.write_data(data)
                except Exception:  # as rospy: the subscriber went; its connection is closed below
                    failed.append(connection)
        finally:
            guard.messages_per_write = 1
    finally:
        impl.release()
    for connection in failed:
        try:
            connection.close()  # rospy's connection then removes itself from the topic
        except Exception:
            pass


def skipped_counts(publishers):
    """(name, count) for the diagnostics: the messages each publisher skipped for subscribers not reading."""
    return [('messages skipped for a subscriber not reading (%s)' % p.resolved_name,
             p.subscriber_guard.messages_skipped) for p in publishers]
