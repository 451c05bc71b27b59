import os

from wheelchair_localization import bag_replay


def test_proc_stat_parsing_handles_spaces_and_parentheses_in_the_command_name():
    # Fields after the name: state ppid pgrp session tty tpgid flags minflt cminflt majflt cmajflt utime stime ...
    line = '4242 (ekf (node) x) S 1 1 1 0 -1 4194560 10 0 0 0 250 50 0 0 20 0 3 0 100 1000 200\n'
    assert bag_replay.parse_proc_stat_cpu_s(line, 100) == 3.0


def test_own_cpu_time_is_read_and_grows():
    before = bag_replay.process_cpu_s(os.getpid())
    total = 0
    for i in range(3000000):
        total += i
    assert bag_replay.process_cpu_s(os.getpid()) > before


def test_input_topics_are_the_sensor_parameters_made_absolute():
    config = {'odom0': 'wheel/odom', 'imu0': '/imu/data', 'odom0_config': [True] * 15, 'frequency': 30,
              'pose12': 'fix_pose', 'imu0_queue_size': 10}
    assert bag_replay.input_topics(config) == ['/imu/data', '/wheel/odom', '/fix_pose']


def test_free_port_is_bindable():
    import socket
    port = bag_replay.free_port()
    with socket.socket() as s:
        s.bind(('127.0.0.1', port))


def test_clock_steps_are_half_a_filter_period_of_simulated_time():
    assert bag_replay.clock_hz(0.5, 50.0) == 100.0  # never below rosbag's own default
    assert bag_replay.clock_hz(2.0, 50.0) == 200.0
    assert bag_replay.clock_hz(8.0, 30.0) == 480.0
