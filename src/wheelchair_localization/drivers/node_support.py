"""What every driver node shares: start-up with validated parameters, the serial
link's diagnostics, and the read loop."""
import sys
import time

import diagnostic_updater
import rospy
from diagnostic_msgs.msg import DiagnosticStatus

from wheelchair_localization.parameters import ParameterError, ParameterReader
from wheelchair_localization.drivers.serial_link import SerialLink

# How often (wall s) the read loop runs its idle work: the diagnostics, published once a diagnostic_period
# (1 s by default), so late by at most a quarter of it. A quiet device wakes the loop this often and no more
# (a 10 Hz idle loop alone costs a rospy node 0.16% of a core here, against 0.07% asleep).
IDLE_PERIOD_S = 0.25


def run_driver(node_name, load_parameters, driver_class):
    """init_node, load and validate the parameters (a bad one stops the node with
    its name and accepted range), then run the driver until shutdown."""
    rospy.init_node(node_name)
    try:
        parameters = load_parameters(ParameterReader(rospy.get_param))
    except ParameterError as error:
        rospy.logfatal('%s: %s', rospy.get_name(), error)
        sys.exit(2)
    driver = driver_class(parameters)
    driver.spin()


# How often a driver looks for its absent device: it is opened within this of its return.
ABSENT_CHECK_S = 0.05


def open_link(port, baud, on_connect=None, fallback_port='', line_ends=b''):
    # A quiet device wakes the loop once per idle period (diagnostics), not more often.
    return SerialLink(port, baud, read_timeout_s=IDLE_PERIOD_S, on_connect=on_connect, log_info=rospy.loginfo,
                      log_warn=rospy.logwarn, fallback_port=fallback_port, line_ends=line_ends,
                      absent_check_s=ABSENT_CHECK_S)


class ClockJumpSafeUpdater(diagnostic_updater.Updater):
    """diagnostic_updater publishes once the clock has passed its last update plus a period: after the
    clock jumps back (a bag looped, a simulated clock restarted) that moment lies far ahead, and the
    node would fall silent until the clock caught up. This one publishes at once instead."""

    def update(self):
        if rospy.Time.now() < self.last_time:
            self.force_update()
        else:
            diagnostic_updater.Updater.update(self)


def _on_wall_clock():
    is_wallclock = getattr(rospy.rostime, 'is_wallclock', None)
    return is_wallclock is not None and is_wallclock()


class ClockGate(object):
    """Stamps for what a driver decodes. Simulated time that has not started (/use_sim_time set, no /clock
    heard yet) reads 0, and a message stamped 0 lies decades before the next one: a filter takes it for a
    clock jump or a stale sensor. Until the clock starts, data is decoded (its state kept) but not
    published; how much is counted for the diagnostics and said once in the log."""

    def __init__(self, what):
        self.what = what
        self.held = 0

    def stamp(self):
        """rospy.Time.now(), or None while simulated time has not started."""
        if _on_wall_clock():
            # Time.now()'s own value without its float round trip: a driver takes a stamp per read, from cold
            # caches, where rospy's conversions were a tenth of the read's CPU (py-spy).
            now_ns = time.time_ns()
            return rospy.Time(now_ns // 1000000000, now_ns % 1000000000)
        now = rospy.Time.now()
        if not now.is_zero():
            return now
        self.held += 1
        if self.held == 1:
            rospy.logwarn('%s: simulated time has not started (no /clock yet): not publishing until it does',
                          self.what)
        return None


# diagnostic_updater's default period (s), set where the node has none: it looks the parameter up in
# rospy's parameter cache four times a second, and the cache keeps nothing for an unset name, so each look
# was a subscribeParam call to the master (XML-RPC over TCP: 4 a second from every driver).
DEFAULT_DIAGNOSTIC_PERIOD_S = 1.0


def diagnostics_updater(hardware_id, task_name, task):
    if not rospy.has_param('~diagnostic_period'):
        rospy.set_param('~diagnostic_period', DEFAULT_DIAGNOSTIC_PERIOD_S)
    updater = ClockJumpSafeUpdater()
    updater.setHardwareID(hardware_id)
    updater.add(task_name, task)
    return updater


def add_counts(stat, counts):
    """Adds (name, value) pairs to a diagnostic status."""
    for name, value in counts:
        stat.add(name, value)


def report_link(stat, link, clock=None):
    """Adds the serial link's state to a diagnostic status; an absent device is an error."""
    if clock is not None:
        stat.add('reads before the clock started (not published)', clock.held)
    stat.add('port', link.port)
    stat.add('baud', link.baud)
    stat.add('connected', link.connected)
    stat.add('connects', link.connects)
    stat.add('disconnects', link.disconnects)
    stat.add('open failures', link.open_failures)
    stat.add('looks for an absent device', link.absent_checks)
    stat.add('bytes read', link.bytes_read)
    stat.add('reads', link.reads)
    if link.last_error:
        stat.add('last error', link.last_error)
    if not link.connected:
        stat.summary(DiagnosticStatus.ERROR, 'device not connected: %s' % (link.last_error or link.port))
        return False
    return True


def read_loop(link, on_bytes, updater, clock=time.monotonic):
    """Feeds the link's bytes to on_bytes until shutdown. The diagnostics (`updater`) are updated at most every
    IDLE_PERIOD_S, and published at once when the device is lost or found again (not a diagnostic period
    later). The link waits up to its read timeout, so this loop never spins when the device is quiet."""
    next_idle_s = clock()
    link_state = (link.connects, link.disconnects)
    while not rospy.is_shutdown():
        data = link.read()
        if data:
            on_bytes(data)
        if (link.connects, link.disconnects) != link_state:
            link_state = (link.connects, link.disconnects)
            updater.force_update()
        now_s = clock()
        if now_s >= next_idle_s:
            updater.update()
            next_idle_s = now_s + IDLE_PERIOD_S
    link.close()
