"""UMBmark: a hand-computed example checks every number; the simulated chair's
known systematic errors are recovered and their correction shrinks E_max,syst
at least tenfold; the CLI reads CSV and bags and writes what encoder_odometry loads."""
import math
import os

import pytest
import yaml

from wheelchair_localization.calibration import umbmark, umbmark_tool
from wheelchair_localization.calibration.umbmark import RunEnd, analyse
from wheelchair_localization.drivers.encoder_odometry_node import load_calibration
from wheelchair_localization.kinematics.diff_drive import DiffDriveGeometry, DiffDriveOdometry
from wheelchair_localization.protocols.encoder_counts import EncoderCountTracker
from wheelchair_localization.protocols.galileo import GalileoDecoder
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.chair_simulator import ChairSimulator
from wheelchair_localization.sim.routes import load_route

ROUTES = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'routes')

# Hand-computed: L = 4 m, b = 0.5 m; errors (true - odometry) cw (-0.09,-0.05), (-0.07,-0.07) and
# ccw (0.03,-0.04), (0.01,-0.04): centres (-0.08,-0.06) and (0.02,-0.04).
HAND_RUNS = [RunEnd('cw', 0, 0, 0, -0.09, -0.05, 0), RunEnd('cw', 0, 0, 0, -0.07, -0.07, 0),
             RunEnd('ccw', 0, 0, 0, 0.03, -0.04, 0), RunEnd('ccw', 0, 0, 0, 0.01, -0.04, 0)]


def test_hand_computed_example():
    r = analyse(HAND_RUNS, side_m=4.0, wheel_base_m=0.5)
    assert (r['x_cg_cw_m'], r['y_cg_cw_m']) == pytest.approx((-0.08, -0.06))
    assert (r['x_cg_ccw_m'], r['y_cg_ccw_m']) == pytest.approx((0.02, -0.04))
    assert r['r_cg_cw_m'] == pytest.approx(0.1)
    assert r['r_cg_ccw_m'] == pytest.approx(math.sqrt(0.002))
    assert r['E_max_syst'] == pytest.approx(0.1)
    # alpha: (x_cw + x_ccw)/(-4L) = 0.00375 rad, (y_cw - y_ccw)/(-4L) = 0.00125 rad; mean 0.0025 rad.
    assert r['alpha_deg_from_x'] == pytest.approx(math.degrees(0.00375))
    assert r['alpha_deg_from_y'] == pytest.approx(math.degrees(0.00125))
    assert r['alpha_deg'] == pytest.approx(0.1432394488)
    # beta: (x_cw - x_ccw)/(-4L) = (y_cw + y_ccw)/(-4L) = 0.00625 rad.
    assert r['beta_deg_from_x'] == pytest.approx(math.degrees(0.00625))
    assert r['beta_deg_from_y'] == pytest.approx(math.degrees(0.00625))
    assert r['R_m'] == pytest.approx(2.0 / math.sin(0.003125))  # 640.00104 m
    assert r['R_m'] == pytest.approx(640.00104, abs=1e-5)
    assert r['E_d'] == pytest.approx(640.25104 / 639.75104, rel=1e-8)  # 1.000781554
    assert r['E_b'] == pytest.approx(90.0 / (90.0 - 0.1432394488))  # 1.0015940865
    assert r['E_b'] == pytest.approx(1.0015940865, abs=1e-9)
    assert r['c_L'] == pytest.approx(0.99960938, abs=1e-8)
    assert r['c_R'] == pytest.approx(1.00039063, abs=1e-8)
    assert r['std_x_cw_m'] == pytest.approx(math.sqrt(0.0002))  # sample std of -0.09, -0.07
    assert r['std_y_ccw_m'] == pytest.approx(0.0)
    assert r['variance_x_cw_m2'] == pytest.approx(0.0002)
    assert r['warnings'] == []


def test_disagreeing_angles_warn_of_non_systematic_error():
    runs = HAND_RUNS[:2] + [RunEnd('ccw', 0, 0, 0, 0.03, 0.2, 0), RunEnd('ccw', 0, 0, 0, 0.01, 0.2, 0)]
    assert any('non-systematic' in warning for warning in analyse(runs)['warnings'])


@pytest.mark.parametrize('runs, message', [
    (HAND_RUNS[:2], 'ccw runs'),
    ([RunEnd('up', 0, 0, 0, 0, 0, 0)] + HAND_RUNS, 'cw or ccw'),
    ([RunEnd('cw', float('nan'), 0, 0, 0, 0, 0)] + HAND_RUNS, 'finite'),
])
def test_bad_runs_are_refused(runs, message):
    with pytest.raises(umbmark.UmbmarkError, match=message):
        analyse(runs)


def test_thesis_table_spread():
    cw, ccw = umbmark.thesis_spread(umbmark_tool.THESIS_CW_M), umbmark.thesis_spread(umbmark_tool.THESIS_CCW_M)
    assert cw['sample_std_m'] == pytest.approx(0.7489, abs=1e-4)
    assert cw['population_std_m'] == pytest.approx(0.6698, abs=1e-4)
    assert ccw['sample_std_m'] == pytest.approx(0.7126, abs=1e-4)
    assert ccw['population_std_m'] == pytest.approx(0.6373, abs=1e-4)
    report = umbmark_tool.thesis_report()
    assert 'Neither matches exactly' in report and '0.798' in report and '0.722' in report


# A chair with known systematic errors on a clean floor (little random error, as UMBmark presumes).
LEFT, RIGHT, WHEEL_BASE = 1.0015, 0.9985, 1.01
CLEAN_FLOOR = error_models.DEFAULT_WHEEL_ERRORS._replace(
    left_diameter_ratio=LEFT, right_diameter_ratio=RIGHT, wheel_base_ratio=WHEEL_BASE, noise_variance_per_m=1e-7,
    turn_scrub_std=0.0005)


def drive_square(direction, seed, c_l=1.0, c_r=1.0, e_b=1.0):
    simulator = ChairSimulator(load_route(os.path.join(ROUTES, 'umbmark_%s.yaml' % direction)), seed, CLEAN_FLOOR,
                               error_models.DEFAULT_IMU_ERRORS, error_models.DEFAULT_GPS_ERRORS, settle_s=0.2)
    decoder, tracker = GalileoDecoder(), EncoderCountTracker(1e5, 1.0)
    odometry = DiffDriveOdometry(DiffDriveGeometry(128, 0.12446, 0.56, c_l, c_r, e_b))
    while not simulator.finished:
        for frame in decoder.feed(simulator.step().encoders):
            delta = tracker.update(frame)
            if delta is not None:
                odometry.update(delta.left_counts, delta.right_counts, delta.dt_s)
    pose = simulator.motion.pose
    return RunEnd(direction, odometry.x_m, odometry.y_m, odometry.heading_rad, pose.x_m, pose.y_m, pose.yaw_rad)


def test_simulated_chair_errors_are_recovered_and_corrected_tenfold():
    before = analyse([drive_square(d, seed) for d in ('cw', 'ccw') for seed in range(5)], 4.0, 0.56)
    assert before['E_d'] == pytest.approx(RIGHT / LEFT, abs=3e-4)
    assert before['E_b'] == pytest.approx(WHEEL_BASE, abs=1e-3)
    after = analyse([drive_square(d, seed + 10, before['c_L'], before['c_R'], before['E_b'])
                     for d in ('cw', 'ccw') for seed in range(5)], 4.0, 0.56)
    assert after['E_max_syst'] * 10 <= before['E_max_syst'], (before['E_max_syst'], after['E_max_syst'])
    # The random-error coefficient is of the simulated floor's order (1e-7 m^2/m, plus scrub and quantisation).
    assert 5e-8 < before['left_variance_per_m'] < 1e-6


def test_cli_reads_csv_writes_yaml_plot_and_the_odometry_node_loads_it(tmp_path, capsys):
    runs_csv = tmp_path / 'runs.csv'
    runs_csv.write_text('direction,odom_x,odom_y,odom_theta,true_x,true_y,true_theta\n' + ''.join(
        '%s,%r,%r,%r,%r,%r,%r\n' % tuple(run) for run in HAND_RUNS))
    output = tmp_path / 'out.yaml'
    installed = tmp_path / 'umbmark_calibration.yaml'
    assert umbmark_tool.main(['--runs', str(runs_csv), '--side', '4', '--wheelbase', '0.5', '--output',
                              str(output), '--install', str(installed)]) == 0
    written = yaml.safe_load(output.read_text())
    for key in ('E_max_syst', 'alpha_deg', 'beta_deg', 'E_b', 'E_d', 'c_L', 'c_R', 'left_variance_per_m',
                'alpha_deg_from_x', 'beta_deg_from_y', 'std_x_cw_m'):
        assert key in written
    assert written['E_b'] == pytest.approx(1.0015940865, abs=1e-9)
    assert (tmp_path / 'out.png').stat().st_size > 10000
    loaded = load_calibration(str(installed))
    assert loaded['left_diameter_factor'] == pytest.approx(0.99960938, abs=1e-8)
    assert loaded['wheel_base_factor'] == pytest.approx(1.0015940865, abs=1e-9)
    assert 'E_max_syst' in capsys.readouterr().out


def test_cli_reads_bags_of_wheel_odometry(tmp_path):
    import rosbag
    import rospy
    from nav_msgs.msg import Odometry
    rows = []
    for index, run in enumerate(HAND_RUNS):
        path = tmp_path / ('run%d.bag' % index)
        with rosbag.Bag(str(path), 'w') as bag:
            # The odometry starts at (1, 2) facing +y: its end is read in the run's start frame.
            for t, (x, y) in enumerate(((1.0, 2.0), (1.0 - run.odom_y, 2.0 + run.odom_x))):
                message = Odometry()
                message.header.stamp = rospy.Time(10 + t)
                message.pose.pose.position.x, message.pose.pose.position.y = x, y
                message.pose.pose.orientation.z = message.pose.pose.orientation.w = math.sqrt(0.5)
                bag.write('/wheel/odom', message, message.header.stamp)
        rows.append('%s,%s,%r,%r,%r\n' % (run.direction, path.name, run.true_x, run.true_y, run.true_theta))
    bag_runs = tmp_path / 'bags.csv'
    bag_runs.write_text('direction,bag,true_x,true_y,true_theta\n' + ''.join(rows))
    runs = umbmark_tool.read_bag_runs(str(bag_runs), '/wheel/odom')
    for read, expected in zip(runs, HAND_RUNS):
        assert read.odom_x == pytest.approx(expected.odom_x, abs=1e-9)
        assert read.odom_y == pytest.approx(expected.odom_y, abs=1e-9)


def test_cli_names_a_bad_csv(tmp_path, capsys):
    bad = tmp_path / 'bad.csv'
    bad.write_text('direction,odom_x\ncw,1\n')
    assert umbmark_tool.main(['--runs', str(bad), '--output', str(tmp_path / 'o.yaml')]) == 2
    assert 'missing columns' in capsys.readouterr().err
