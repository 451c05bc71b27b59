"""ClockGate: a driver's stamps are rospy's ROS time, on the wall clock and on simulated time, and nothing is
stamped while simulated time has not started."""
import rospy
import rospy.rostime

from wheelchair_localization.drivers.node_support import ClockGate


def setup_module():
    rospy.rostime.set_rostime_initialized(True)


def teardown_function():
    rospy.rostime._rostime_current = None  # back to the wall clock


def test_on_the_wall_clock_the_stamp_is_rospys_now():
    gate = ClockGate('test')
    for _ in range(100):
        before = rospy.Time.now()
        stamp = gate.stamp()
        after = rospy.Time.now()
        assert isinstance(stamp, rospy.Time)
        assert before <= stamp <= after and 0 <= stamp.nsecs < 1000000000
    assert gate.held == 0


def test_simulated_time_is_used_once_it_runs_and_nothing_is_stamped_before():
    gate = ClockGate('test')
    rospy.rostime._set_rostime(rospy.Time(0, 0))
    assert gate.stamp() is None and gate.stamp() is None
    assert gate.held == 2
    rospy.rostime._set_rostime(rospy.Time(1234, 5678))
    assert gate.stamp() == rospy.Time(1234, 5678)
    assert gate.held == 2
