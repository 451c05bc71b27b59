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


def write_wheel_bag(path, seconds=5.0):
    """A chair driving straight at 0.5 m/s, its wheel odometry at 50 Hz (no /clock: ticks are made)."""
    import rosbag
    import rospy
    from nav_msgs.msg import Odometry
    with rosbag.Bag(path, 'w') as bag:
        for k in range(int(seconds * 50) + 1):
            message = Odometry()
            message.header.stamp = rospy.Time.from_sec(10.0 + 0.02 * k)
            message.header.frame_id, message.child_frame_id = 'odom', 'base_link'
            message.twist.twist.linear.x = 0.5
            message.twist.covariance = [1e-4 if i % 7 == 0 else 0.0 for i in range(36)]
            bag.write('/wheel/odom', message, message.header.stamp)


def test_offline_replay_fuses_a_bag_without_a_master(tmp_path):
    import rosbag
    config = tmp_path / 'ekf.yaml'
    config.write_text('frequency: 30\nodom0: wheel/odom\n'
                      'odom0_config: [false, false, false, false, false, false,\n'
                      '               true, true, false, false, false, true, false, false, false]\n')
    bag_path, output = str(tmp_path / 'in.bag'), str(tmp_path / 'out.bag')
    write_wheel_bag(bag_path)
    result = bag_replay.replay_bag_offline(bag_path, str(config), output)
    assert result.input_messages == 251
    assert result.output_messages > 100
    assert abs(result.final_odometry.pose.pose.position.x - 2.5) < 0.05  # 5 s at 0.5 m/s
    with rosbag.Bag(output) as bag:
        assert bag.get_message_count(topic_filters=['/odometry/filtered']) == result.output_messages
        assert bag.get_message_count(topic_filters=['/tf']) > 0


def test_offline_replay_reports_a_bad_parameter(tmp_path):
    config = tmp_path / 'ekf.yaml'
    config.write_text('frequency: -3\n')
    bag_path = str(tmp_path / 'in.bag')
    write_wheel_bag(bag_path, 0.5)
    try:
        bag_replay.replay_bag_offline(bag_path, str(config))
    except RuntimeError as error:
        assert "'frequency'" in str(error)
    else:
        raise AssertionError('a negative frequency was accepted')


def test_ekf_offline_says_what_is_wrong_with_its_inputs(tmp_path):
    """A missing bag, a pipeline that is not one, a node type it does not know: a message and an exit code,
    never a crash."""
    import subprocess
    config = tmp_path / 'ekf.yaml'
    config.write_text('frequency: 30\n')
    bag_path = str(tmp_path / 'in.bag')
    write_wheel_bag(bag_path, 0.5)
    command = list(bag_replay.ekf_offline_command())

    def run(*arguments):
        return subprocess.run(command + list(arguments), stdout=subprocess.PIPE, stderr=subprocess.PIPE,
                              universal_newlines=True)
    missing = run('--config', str(config), '--output', str(tmp_path / 'out.bag'), str(tmp_path / 'nope.bag'))
    assert missing.returncode == 1 and 'nope.bag' in missing.stderr
    pipeline = tmp_path / 'pipeline.yaml'
    pipeline.write_text('nodes: {a: 1}\n')
    not_a_list = run('--pipeline', str(pipeline), '--output', str(tmp_path / 'out.bag'), bag_path)
    assert not_a_list.returncode == 2 and "a list 'nodes'" in not_a_list.stderr
    pipeline.write_text('nodes:\n  - {type: ukf}\n')
    unknown = run('--pipeline', str(pipeline), '--output', str(tmp_path / 'out.bag'), bag_path)
    assert unknown.returncode == 2 and "must be ekf or navsat" in unknown.stderr
    both = run('--pipeline', str(pipeline), '--config', str(config), '--output', str(tmp_path / 'o.bag'), bag_path)
    assert both.returncode == 2 and 'either --config files or one --pipeline' in both.stderr
