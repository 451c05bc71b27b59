"""An in-process simulated run (sim/offline_run.py) filtered by ekf_offline: the drivers' rates, the
frames, the truth, and the odom filter's NEES against it (evaluation/offline_experiments.py)."""
import numpy as np
import pytest

from wheelchair_localization.evaluation import offline_experiments, trajectory
from wheelchair_localization.sim.offline_run import fixed_joints, simulate_to_bag

SQUARE = """name: test_square
environment: indoor
cruise_speed_mps: 1.0
turn_rate_dps: 45
segments:
  - {pause_s: 2.0}
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
  - {forward_m: 4.0}
  - {turn_deg: 90}
"""


@pytest.fixture(scope='module')
def square_run(tmp_path_factory):
    directory = tmp_path_factory.mktemp('offline_run')
    route = directory / 'square.yaml'
    route.write_text(SQUARE)
    return simulate_to_bag(str(directory / 'run.bag'), str(route), seed=1000003, world='randomized',
                           settle_s=2.0)


def test_the_drivers_rates_and_the_frames_are_those_of_the_live_chair(square_run):
    import rosbag
    with rosbag.Bag(square_run.bag) as bag:
        info = bag.get_type_and_topic_info().topics
        static = [m for _, m, _ in bag.read_messages(['/tf_static'])]
    assert square_run.distance_m == pytest.approx(16.0, abs=0.05)
    # The encoder board reports at 50 Hz and the Orientus is configured to 100 Hz of imu/data.
    assert info['/wheel/odom'].message_count == pytest.approx(50 * square_run.simulated_s, rel=0.03)
    assert info['/imu/data'].message_count == pytest.approx(100 * square_run.simulated_s, rel=0.03)
    assert info['/ground_truth/odom'].message_count == pytest.approx(50 * square_run.simulated_s, rel=0.03)
    assert '/fix' not in info  # indoors
    children = {t.child_frame_id for t in static[0].transforms}
    assert {'imu_link', 'gps_link', 'odom'} <= children


def test_the_urdf_fixed_joints_are_read():
    joints = fixed_joints('<robot name="r"><link name="a"/><link name="b"/><joint name="j" type="fixed">'
                          '<parent link="a"/><child link="b"/><origin xyz="1 2 3" rpy="0 0 0.5"/></joint></robot>')
    assert joints == [('a', 'b', (1.0, 2.0, 3.0), (0.0, 0.0, 0.5))]


def test_filtered_in_its_own_frame_the_estimate_meets_the_truth(square_run, tmp_path):
    from wheelchair_localization.bag_replay import replay_bag_offline
    output = str(tmp_path / 'filtered.bag')
    result = replay_bag_offline(square_run.bag, offline_experiments.filter_configurations('indoor')['chair'], output)
    assert result.output_messages > 20 * square_run.simulated_s  # 30 Hz cycles, each with new data
    truth = trajectory.read_bag(square_run.bag, [offline_experiments.TRUTH])[offline_experiments.TRUTH]
    states = offline_experiments.read_states(output)
    times = truth.t_s[0] + np.arange(5.0, square_run.simulated_s - 1.0, 2.0)
    position, heading = offline_experiments.nees_at(states, truth, square_run.start_xy_m, times)
    assert np.all(np.isfinite(position)) and np.all(np.isfinite(heading))
    # The estimate's frame is the truth's moved to the start (15.7 m away for this seed): no alignment. The
    # heading is the compass', disturbed indoors by up to 15 deg (0.26 rad) in a randomized world, so the
    # position may be off by up to the path (16 m) times that, 4.2 m; a frame mix-up is off by the start
    # offset or a rotation of the whole path.
    index = np.searchsorted(states[:, 0], times)
    at = states[index, 0]
    true_x = np.interp(at, truth.t_s, truth.x_m) - square_run.start_xy_m[0]
    true_y = np.interp(at, truth.t_s, truth.y_m) - square_run.start_xy_m[1]
    error_m = np.hypot(states[index, 1] - true_x, states[index, 2] - true_y)
    yaw_error = np.angle(np.exp(1j * (states[index, 3] - np.interp(at, truth.t_s, np.unwrap(truth.yaw_rad)))))
    assert error_m.max() < 4.2 and np.abs(yaw_error).max() < 0.35


def test_nees_outside_the_estimate_is_not_a_number():
    truth = trajectory.Trajectory(np.array([0.0, 10.0]), np.zeros(2), np.zeros(2), np.zeros(2))
    states = np.array([[2.0, 0.1, 0.0, 0.0, 0.01, 0.0, 0.01, 0.01], [4.0, 0.1, 0.0, 0.0, 0.01, 0.0, 0.01, 0.01]])
    position, heading = offline_experiments.nees_at(states, truth, (0.0, 0.0), np.array([1.0, 3.0, 5.0]))
    assert np.isnan(position[0]) and np.isnan(position[2])
    assert position[1] == pytest.approx(0.1 ** 2 / 0.01)
    assert heading[1] == pytest.approx(0.0)


def test_the_unaligned_error_is_the_error_in_the_estimates_own_frame():
    """A path turned about its start by a constant heading error: ATE after rigid alignment is nil, the
    error where the estimate put the chair is not; estimates outside the truth's span do not count."""
    from wheelchair_localization.evaluation import metrics
    t = np.linspace(0.0, 20.0, 201)
    start = (3.0, -2.0)
    truth = trajectory.Trajectory(t, start[0] + t, start[1] + np.zeros_like(t), np.zeros_like(t))
    turned = 0.05  # rad
    x, y = t * np.cos(turned), t * np.sin(turned)
    estimate = trajectory.Trajectory(t, x, y, np.full_like(t, turned))
    states = np.column_stack((t, x, y, np.full_like(t, turned), np.ones((len(t), 4))))
    assert metrics.score(estimate, truth).ate_rms_m == pytest.approx(0.0, abs=1e-6)
    # |(x, y) - (t, 0)| = 2 t sin(turned / 2); its mean square over t uniform on [0, 20] is 4 sin^2 * 400 / 3.
    expected = np.sqrt(4.0 * np.sin(turned / 2.0) ** 2 * 20.0 ** 2 / 3.0)
    assert offline_experiments.position_error_rms_m(states, truth, start) == pytest.approx(expected, rel=0.01)
    late = states.copy()
    late[:, 0] += 30.0  # after the truth ends
    assert np.isnan(offline_experiments.position_error_rms_m(late, truth, start))
    beyond = np.vstack((states, [[25.0, 100.0, 100.0, 0.0, 1.0, 1.0, 1.0, 1.0]]))
    assert offline_experiments.position_error_rms_m(beyond, truth, start) == pytest.approx(expected, rel=0.01)


OUTDOOR_SQUARE = SQUARE.replace('environment: indoor', 'environment: outdoor').replace('4.0}', '12.0}')


def test_the_outdoor_pipeline_runs_both_configurations_with_gps(tmp_path):
    """The nodes of bench_filters.launch (odom filter, navsat, map filter per configuration) in one
    ekf_offline pipeline: every estimate is there, and navsat turned the fixes into map-frame odometry."""
    import rosbag
    import yaml
    from wheelchair_localization.bag_replay import replay_bag_offline
    route = tmp_path / 'square.yaml'
    route.write_text(OUTDOOR_SQUARE)
    run = simulate_to_bag(str(tmp_path / 'run.bag'), str(route), seed=1000004, world='randomized', settle_s=2.0)
    assert run.with_gps
    document, estimates = offline_experiments.pipeline(run.environment, run.with_gps)
    assert list(estimates) == ['baseline', 'chair', 'baseline + GPS', 'chair + GPS']
    pipeline_path = tmp_path / 'pipeline.yaml'
    pipeline_path.write_text(yaml.safe_dump(document))
    output = str(tmp_path / 'filtered.bag')
    replay_bag_offline(run.bag, None, output, pipeline_path=str(pipeline_path))
    with rosbag.Bag(output) as bag:
        counts = bag.get_type_and_topic_info().topics
    with rosbag.Bag(run.bag) as bag:
        fixes = bag.get_message_count(topic_filters=['/fix'])
    for topic in estimates.values():
        assert counts[topic].message_count > 20 * run.simulated_s, topic
    for namespace in ('/baseline', '/chair'):
        # One odometry/gps per fix from the first (the datum) on; a fix before the filter's first output waits.
        assert fixes - 2 <= counts[namespace + '/odometry/gps'].message_count <= fixes


def test_the_magnetometer_reaches_the_wheelchair_models_field_check(square_run, tmp_path):
    """With chair_magnetic_field_topic, every /imu/mag sample is rotated into base_link and judged."""
    import rosbag
    from wheelchair_localization.bag_replay import replay_bag_offline
    with rosbag.Bag(square_run.bag) as bag:
        magnetometer_samples = bag.get_message_count('/imu/mag')
    assert magnetometer_samples > 10 * square_run.simulated_s
    result = replay_bag_offline(square_run.bag, offline_experiments.filter_configurations('indoor')['chair'],
                                str(tmp_path / 'filtered.bag'), parameters=['chair_magnetic_field_topic=/imu/mag'])
    chair = result.summary['filters'][0]['chair']
    # Samples that arrive before the filter's first cycle are judged too: the check needs no filter state
    # beyond the roll and pitch.
    assert chair['magnetic_field_samples'] == magnetometer_samples
    without = replay_bag_offline(square_run.bag, offline_experiments.filter_configurations('indoor')['chair'],
                                 str(tmp_path / 'plain.bag'))
    assert without.summary['filters'][0]['chair']['magnetic_field_samples'] == 0


def test_each_sensors_nis_and_its_degrees_of_freedom_are_counted(square_run, tmp_path):
    from wheelchair_localization.bag_replay import replay_bag_offline
    result = replay_bag_offline(square_run.bag, offline_experiments.filter_configurations('indoor')['chair'],
                                str(tmp_path / 'filtered.bag'))
    sensors = result.summary['filters'][0]['sensors']
    for name in ('odom0', 'imu0'):
        # Every fused measurement counts its rows: at least one per message, at most the 15 elements.
        assert sensors[name]['fused'] <= sensors[name]['nis_rows'] <= 15 * sensors[name]['received']
        assert np.isfinite(sensors[name]['nis_sum']) and sensors[name]['nis_sum'] > 0.0


def test_pooled_nis_is_the_summed_nis_over_the_summed_degrees_of_freedom():
    def run(nis):
        return offline_experiments.FilterRun(0.0, 0.0, None, None, 0.0, None, nis, 0.0)
    pooled = offline_experiments.pooled_nis([run({'odom0': (6.0, 3), 'imu0': (0.0, 0)}),
                                             run({'odom0': (3.0, 6)})])
    assert pooled == {'odom0': 1.0}  # 9 over 9; a sensor with no degrees of freedom is left out


def test_without_the_magnetometer_the_other_topics_are_the_same(square_run, tmp_path):
    """magnetic_field False leaves /imu/mag out (as the live driver makes none while nobody subscribes) and
    changes nothing else."""
    import rosbag
    route = str(tmp_path / 'square.yaml')
    with open(route, 'w') as route_file:
        route_file.write(SQUARE)
    run = simulate_to_bag(str(tmp_path / 'run.bag'), route, seed=1000003, world='randomized', settle_s=2.0,
                          magnetic_field=False)

    def recorded(path):
        with rosbag.Bag(path) as bag:
            return [(topic, raw[1], t) for topic, raw, t in bag.read_messages(raw=True) if topic != '/imu/mag']

    with rosbag.Bag(run.bag) as bag:
        assert '/imu/mag' not in bag.get_type_and_topic_info().topics
    assert recorded(run.bag) == recorded(square_run.bag)


def test_the_benchmark_records_the_magnetometer_only_for_a_filter_that_reads_it():
    document, _ = offline_experiments.pipeline('outdoor', True)
    assert not offline_experiments.reads_magnetic_field(document)
    document['nodes'][1]['params']['chair_magnetic_field_topic'] = '/imu/mag'
    assert offline_experiments.reads_magnetic_field(document)


def test_a_map_only_parameter_reaches_the_chairs_map_filter_alone_and_wins_over_a_shared_one():
    document, _ = offline_experiments.pipeline('outdoor', True, {'compass_offset_std': 0.01, 'gps_bias_std': 3.0},
                                               {'compass_offset_std': 0.02})
    params = {(n['namespace'], n['name']): n.get('params') for n in document['nodes']}
    assert params[('/chair', 'ekf_map')] == {'publish_tf': False, 'compass_offset_std': 0.02, 'gps_bias_std': 3.0}
    assert params[('/chair', 'ekf_odom')] == {'publish_tf': False, 'compass_offset_std': 0.01, 'gps_bias_std': 3.0}
    assert params[('/baseline', 'ekf_map')] == {'publish_tf': False}
