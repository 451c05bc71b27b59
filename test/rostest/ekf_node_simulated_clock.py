#!/usr/bin/env python3
"""ekf_node under simulated time: its cycles and stamps follow /clock, read in
roscpp's network thread; a user's remapping of /clock is obeyed; with
reset_on_time_jump the filter starts afresh when the clock jumps back."""
import time
import unittest

import rosgraph
import rospy

import junit_runner
from nav_msgs.msg import Odometry
from rosgraph_msgs.msg import Clock

UNREAD_CLOCK_TOPIC = '/wheelchair_localization/clock_read_by_network_thread'
CLOCK_START_S = {'/clock': 1000.0, '/simulated_clock': 5000.0}
JUMP_BACK_TO_S = 900.0  # /clock, after FORWARD_TICKS: as a bag played again (rosbag play --loop)
TICK_S = 0.01
FORWARD_TICKS = 400
AFTER_JUMP_TICKS = 300
SPEED_M_S = 0.5


def tick_times(name):
    """Every tick each clock gives, in order: the test knows them all before it starts, so which
    stamps an output may carry does not depend on when the publishing thread ran."""
    start_s = CLOCK_START_S[name]
    forward = [start_s + TICK_S * i for i in range(FORWARD_TICKS)]
    if name != '/clock':
        return forward + [start_s + TICK_S * i for i in range(FORWARD_TICKS, FORWARD_TICKS + AFTER_JUMP_TICKS)]
    return forward + [JUMP_BACK_TO_S + TICK_S * i for i in range(AFTER_JUMP_TICKS)]


LAST_TICK_BEFORE_JUMP_S = tick_times('/clock')[FORWARD_TICKS - 1]
LAST_TICK_S = {name: tick_times(name)[-1] for name in CLOCK_START_S}


class TwoClocks(object):
    """/clock for /ekf_node and /simulated_clock for /remapped/ekf_node, 100 ticks per wall
    second along tick_times(), each tick with wheel odometry stamped at its own clock's time."""

    def __init__(self):
        self.clocks = {name: rospy.Publisher(name, Clock, queue_size=10) for name in CLOCK_START_S}
        self.odometry = {'/clock': rospy.Publisher('/wheel/odom', Odometry, queue_size=10),
                         '/simulated_clock': rospy.Publisher('/remapped/wheel/odom', Odometry, queue_size=10)}
        self.ticks = {name: tick_times(name) for name in CLOCK_START_S}

    def run(self):
        for index in range(FORWARD_TICKS + AFTER_JUMP_TICKS):
            if rospy.is_shutdown():
                return
            for name in CLOCK_START_S:
                stamp = rospy.Time.from_sec(self.ticks[name][index])
                self.clocks[name].publish(Clock(clock=stamp))
                odometry = Odometry()
                odometry.header.stamp = stamp
                odometry.header.frame_id = 'odom'
                odometry.child_frame_id = 'base_link'
                odometry.twist.twist.linear.x = SPEED_M_S
                odometry.twist.covariance[0] = odometry.twist.covariance[35] = 1e-4
                self.odometry[name].publish(odometry)
            time.sleep(TICK_S)


def subscriptions_of(node):
    _, subscribers, _ = rosgraph.Master('/ekf_node_simulated_clock_probe').getSystemState()
    return {topic for topic, nodes in subscribers if node in nodes}


class SimulatedClock(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.outputs = {'/clock': [], '/simulated_clock': [], 'kept': []}
        rospy.Subscriber('/kept/odometry/filtered', Odometry, cls.outputs['kept'].append, queue_size=1000)
        rospy.Subscriber('/odometry/filtered', Odometry, cls.outputs['/clock'].append, queue_size=1000)
        rospy.Subscriber('/remapped/odometry/filtered', Odometry, cls.outputs['/simulated_clock'].append,
                         queue_size=1000)
        deadline = time.time() + 30.0
        while time.time() < deadline and not ('/wheel/odom' in subscriptions_of('/ekf_node') and
                                              '/wheel/odom' in subscriptions_of('/kept/ekf_node') and
                                              '/remapped/wheel/odom' in subscriptions_of('/remapped/ekf_node')):
            time.sleep(0.1)
        TwoClocks().run()
        time.sleep(0.5)

    def outputs_stamped(self, clock, from_s, to_s):
        return [output for output in self.outputs[clock] if from_s <= output.header.stamp.to_sec() <= to_s]

    def check_outputs_follow(self, outputs, latest_tick_s, what):
        # A wall second of ticks at 100 Hz is a simulated second: some 30 cycles.
        self.assertGreater(len(outputs), 45, 'too few outputs %s' % what)
        stamps = [output.header.stamp.to_sec() for output in outputs]
        self.assertGreater(stamps[-1], latest_tick_s - 0.5, 'cycles fell behind the clock %s' % what)
        self.assertEqual(stamps, sorted(stamps), what)
        # The filter moved at the odometry's speed over the simulated span.
        span_s = stamps[-1] - stamps[0]
        travelled_m = outputs[-1].pose.pose.position.x - outputs[0].pose.pose.position.x
        self.assertAlmostEqual(travelled_m, SPEED_M_S * span_s, delta=0.1 + 0.1 * span_s, msg=what)

    def test_clock_read_in_network_thread(self):
        subscriptions = subscriptions_of('/ekf_node')
        self.assertIn('/clock', subscriptions)
        # roscpp's own /clock subscription, pointed away so that its thread is not woken by every tick.
        self.assertIn(UNREAD_CLOCK_TOPIC, subscriptions)
        stamps = [output.header.stamp.to_sec() for output in self.outputs['/clock']]
        outside = [stamp for stamp in stamps if not (JUMP_BACK_TO_S <= stamp <= LAST_TICK_S['/clock'] or
                                                     CLOCK_START_S['/clock'] <= stamp <= LAST_TICK_BEFORE_JUMP_S)]
        self.assertEqual(outside, [], 'outputs stamped outside the times /clock gave')
        before_jump = self.outputs_stamped('/clock', CLOCK_START_S['/clock'], LAST_TICK_BEFORE_JUMP_S)
        self.check_outputs_follow(before_jump, LAST_TICK_BEFORE_JUMP_S, 'on /clock before it jumped back')

    def test_reset_on_time_jump_starts_afresh_at_the_earlier_time(self):
        after_jump = self.outputs_stamped('/clock', JUMP_BACK_TO_S, CLOCK_START_S['/clock'] - 1.0)
        self.check_outputs_follow(after_jump, LAST_TICK_S['/clock'], 'on /clock after it jumped back')
        # Without the reset the filter would keep its later state, and its position, and reject the
        # earlier measurements: here it starts again from the initial state.
        before_jump = self.outputs_stamped('/clock', CLOCK_START_S['/clock'], LAST_TICK_BEFORE_JUMP_S)
        self.assertGreater(before_jump[-1].pose.pose.position.x, 1.5)
        first_x = after_jump[0].pose.pose.position.x
        self.assertLess(abs(first_x), SPEED_M_S * (after_jump[0].header.stamp.to_sec() - JUMP_BACK_TO_S) + 0.2)

    def test_without_reset_the_estimate_is_kept_across_the_jump_back(self):
        outputs = self.outputs['kept']
        stamps = [output.header.stamp.to_sec() for output in outputs]
        jump = next(i for i in range(1, len(stamps)) if stamps[i] < stamps[i - 1])
        before, after = outputs[:jump], outputs[jump:]
        self.check_outputs_follow(before, LAST_TICK_BEFORE_JUMP_S, 'kept, before the jump')
        self.check_outputs_follow(after, LAST_TICK_S['/clock'], 'kept, after the jump')
        # No output from the old times after the jump, and the chair does not teleport: it drives on
        # from where it was, at the odometry's speed.
        self.assertTrue(all(JUMP_BACK_TO_S <= stamp <= LAST_TICK_S['/clock'] for stamp in stamps[jump:]))
        steps = [abs(b.pose.pose.position.x - a.pose.pose.position.x) for a, b in zip(outputs, outputs[1:])]
        self.assertLess(max(steps), 0.1)
        self.assertGreater(after[-1].pose.pose.position.x, before[-1].pose.pose.position.x + 1.0)

    def test_user_remapping_of_the_clock_is_obeyed(self):
        subscriptions = subscriptions_of('/remapped/ekf_node')
        self.assertIn('/simulated_clock', subscriptions)
        self.assertNotIn('/clock', subscriptions)
        self.assertNotIn(UNREAD_CLOCK_TOPIC, subscriptions)
        self.check_outputs_follow(self.outputs['/simulated_clock'], LAST_TICK_S['/simulated_clock'],
                                  'on /simulated_clock')
        self.assertGreaterEqual(self.outputs['/simulated_clock'][0].header.stamp.to_sec(),
                                CLOCK_START_S['/simulated_clock'])


if __name__ == '__main__':
    rospy.init_node('ekf_node_simulated_clock')
    junit_runner.run(SimulatedClock, 'ekf_node_simulated_clock')
