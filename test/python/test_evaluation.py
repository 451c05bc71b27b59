"""Scoring an estimate against ground truth, and the loop-closure table."""
import math

import numpy as np
import pytest

from wheelchair_localization.evaluation import loop_report, metrics
from wheelchair_localization.evaluation.trajectory import from_samples


def square(offset=(0.0, 0.0), rotation_rad=0.0, closure=(0.0, 0.0), n=400):
    t = np.linspace(0.0, 40.0, n)
    s = t / 10.0  # one side per 10 s, 4 m sides
    xy = []
    for value in s:
        side, along = int(min(value, 3.999)), (min(value, 3.999) % 1.0) * 4.0
        corners = [(0, 0), (4, 0), (4, 4), (0, 4)]
        directions = [(1, 0), (0, 1), (-1, 0), (0, -1)]
        cx, cy = corners[side]
        dx, dy = directions[side]
        xy.append((cx + dx * along, cy + dy * along))
    xy = np.array(xy)
    xy[-1] = (0.0, 0.0)
    xy += np.outer(t / t[-1], closure)  # a drift that ends at `closure`
    c, s_ = math.cos(rotation_rad), math.sin(rotation_rad)
    xy = xy @ np.array([[c, s_], [-s_, c]]) + offset
    return from_samples([(ti, x, y, 0.0) for ti, (x, y) in zip(t, xy)])


def test_a_perfect_estimate_in_another_frame_scores_zero():
    truth = square()
    estimate = square(offset=(3.0, -2.0), rotation_rad=0.7)
    result = metrics.score(estimate, truth)
    assert result.ate_rms_m == pytest.approx(0.0, abs=1e-9)
    assert result.loop_closure_m == pytest.approx(0.0, abs=1e-9)


def test_loop_closure_is_the_end_to_start_gap():
    truth = square()
    estimate = square(closure=(0.3, 0.4))
    assert metrics.loop_closure_error_m(estimate, truth) == pytest.approx(0.5, abs=1e-9)
    assert 0.0 < metrics.score(estimate, truth).ate_rms_m < 0.5


def test_alignment_recovers_a_known_rotation_and_translation():
    rng = np.random.default_rng(0)
    source = rng.normal(size=(50, 2))
    angle = 0.4
    rotation_true = np.array([[math.cos(angle), -math.sin(angle)], [math.sin(angle), math.cos(angle)]])
    target = source @ rotation_true.T + np.array([1.0, 2.0])
    rotation, translation = metrics.align_rigid_2d(source, target)
    assert np.allclose(rotation, rotation_true) and np.allclose(translation, [1.0, 2.0])


def test_too_short_an_overlap_is_an_error():
    truth = square()
    late = from_samples([(100.0, 0, 0, 0), (100.05, 0, 0, 0)])
    with pytest.raises(ValueError, match='overlap'):
        metrics.score(late, truth)


def test_table_reports_range_mean_sample_std_and_thesis_figures():
    def s(closure):
        return metrics.TrajectoryScore(closure, 0.5, 1.0, closure, 100, 16.0, 100 * closure / 16.0)
    results = [loop_report.TrialResult('indoor', i, i, '', {'dead reckoning': s(c)}) for i, c in
               enumerate((2.0, 3.0, 4.0), 1)]
    table = loop_report.format_table(results)
    row = [line for line in table.splitlines() if line.startswith('indoor')][0]
    assert '2.00-4.00' in row and ' 3.00 ' in row and ' 1.00 ' in row and '2.1-4.2' in row


def test_without_truth_the_closure_is_the_gap_between_first_and_last_pose():
    estimate = square(closure=(0.3, 0.4))
    result = metrics.score(estimate)
    assert result.loop_closure_m == pytest.approx(0.5, abs=1e-9)
    assert math.isnan(result.ate_rms_m)
    assert result.path_length_m == pytest.approx(16.0, abs=0.2)
    assert result.closure_percent == pytest.approx(100 * 0.5 / result.path_length_m)


def write_run_bag(path, with_truth=True, closure=(0.3, 0.4)):
    import rosbag
    import rospy
    from nav_msgs.msg import Odometry
    topics = {'/wheel/odom': square(closure=closure), '/odometry/filtered': square(closure=(0.0, 0.1))}
    if with_truth:
        topics['/ground_truth/odom'] = square()
    with rosbag.Bag(str(path), 'w') as bag:
        for topic, trajectory in topics.items():
            for t, x, y, yaw in zip(*trajectory):
                message = Odometry()
                message.header.stamp = rospy.Time(1000 + t)
                message.pose.pose.position.x, message.pose.pose.position.y = x, y
                message.pose.pose.orientation.w = 1.0
                bag.write(topic, message, message.header.stamp)


def test_loop_report_cli_tables_plots_and_tum(tmp_path, capsys):
    from wheelchair_localization.evaluation import loop_report_tool
    for index in (1, 2):
        write_run_bag(tmp_path / ('hall_%d.bag' % index))
    write_run_bag(tmp_path / 'yard.bag', with_truth=False)
    output = tmp_path / 'report'
    assert loop_report_tool.main([str(tmp_path / 'hall_1.bag'), str(tmp_path / 'hall_2.bag'),
                                  str(tmp_path / 'yard.bag'), '--output', str(output)]) == 0
    text = capsys.readouterr().out
    hall = [line for line in text.splitlines() if line.startswith('hall') and 'dead reckoning' in line][0]
    assert '0.50-0.50' in hall and '2' in hall.split()[3]  # two loops grouped, closure 0.5 m each
    yard = [line for line in text.splitlines() if line.startswith('yard') and 'dead reckoning' in line][0]
    assert yard.split()[-2] == '-'  # no truth, no ATE
    markdown = (output / 'loop_closure.md').read_text()
    assert markdown.startswith('| run | sensor set |') and 'hall' in markdown
    csv_text = (output / 'loop_closure.csv').read_text()
    assert csv_text.count('\n') == 1 + 3 * 2  # header, then 3 runs x 2 sensor sets
    assert (output / 'hall_1.png').stat().st_size > 10000
    tum = (output / 'hall_1.dead_reckoning.tum').read_text().splitlines()
    assert len(tum) == 400 and len(tum[0].split()) == 8


def test_loop_report_cli_names_a_bag_without_the_topics(tmp_path, capsys):
    import rosbag
    from wheelchair_localization.evaluation import loop_report_tool
    with rosbag.Bag(str(tmp_path / 'empty.bag'), 'w'):
        pass
    assert loop_report_tool.main([str(tmp_path / 'empty.bag'), '--output', str(tmp_path / 'out')]) == 2
    assert 'none of the topics' in capsys.readouterr().err


def test_chi_square_quantiles_match_the_tables():
    from wheelchair_localization.evaluation.consistency import chi_square_quantile
    assert chi_square_quantile(0.999, 1) == pytest.approx(10.828, rel=1e-3)
    assert chi_square_quantile(0.95, 1) == pytest.approx(3.841, rel=1e-3)
    assert chi_square_quantile(0.995, 10) == pytest.approx(25.188, rel=0.01)
    assert chi_square_quantile(0.005, 10) == pytest.approx(2.156, rel=0.03)
    assert chi_square_quantile(0.5, 50) == pytest.approx(49.335, rel=0.005)


def correlated_heading_runs(runs, samples, correlation, sigma, seed):
    """Consistent heading errors: each run an AR(1) sequence of unit-variance steps scaled by sigma."""
    rng = np.random.default_rng(seed)
    errors = np.empty((runs, samples))
    errors[:, 0] = rng.normal(size=runs)
    innovation = math.sqrt(1.0 - correlation ** 2)
    for i in range(1, samples):
        errors[:, i] = correlation * errors[:, i - 1] + innovation * rng.normal(size=runs)
    return sigma * errors


def test_one_runs_bound_holds_for_correlated_errors_where_independent_bounds_do_not():
    from wheelchair_localization.evaluation.consistency import independent_sample_bounds, single_run_upper_bound
    # 4000 consistent runs of 60 NEES samples correlated as a compass error is over a run (0.95 per
    # sample: a correlation length of 20 samples, 100 s at 5 s spacing). Fixed seed: the rates below are
    # a property of this sample of runs, with margins of several binomial standard deviations.
    runs, samples, sigma = 4000, 60, 0.05
    errors = correlated_heading_runs(runs, samples, 0.95, sigma, seed=14)
    means = np.mean(errors ** 2 / sigma ** 2, axis=1)
    low, high = independent_sample_bounds(samples, 0.99)
    bound = single_run_upper_bound(0.999)
    # Promised 1% outside, seen far more often: these bounds assume independent samples.
    assert np.mean((means < low) | (means > high)) > 0.2
    # The single-run bound: at most 0.1% above it (binomial sd at 4000 runs: 0.05%).
    assert np.mean(means > bound) <= 0.001 + 3 * math.sqrt(0.001 * 0.999 / runs)
    # The price of honesty on one run: an overconfident filter is caught in most runs only when its
    # sigma is a fifth of the error's (the indoor compass bug's NEES of 17 was a quarter); a third
    # (NEES 9) is caught in a quarter of runs. Finer checks need independent runs.
    assert np.mean(means * 25.0 > bound) > 0.7
    assert np.mean(means * 9.0 > bound) > 0.2


def test_heading_nees_of_a_run_against_its_truth():
    from wheelchair_localization.evaluation.consistency import heading_nees
    rng = np.random.default_rng(5)
    t = np.arange(0.0, 600.0, 0.1)
    truth = from_samples([(ti, 0.0, 0.0, 0.3) for ti in t])
    sigma = 0.02
    rows = np.column_stack([t, 0.3 + rng.normal(0.0, sigma, len(t)), np.full(len(t), sigma ** 2)])
    mean, bound, n = heading_nees(rows, truth)
    assert n > 100 and 0.5 < mean < 2.0 and bound == pytest.approx(10.83, abs=0.01)
    overconfident = rows.copy()
    overconfident[:, 2] = (sigma / 4) ** 2
    assert heading_nees(overconfident, truth)[0] > bound


def test_clock_jumps_are_unwrapped_by_arrival_order():
    from wheelchair_localization.evaluation.trajectory import unwrap_clock_jumps
    # 50 Hz, the clock jumps back 5 s at 105 s: the stamps 100-105 occur twice.
    before = [100.0 + 0.02 * i for i in range(251)]
    after = [100.02 + 0.02 * i for i in range(100)]
    unwrapped = unwrap_clock_jumps(before + after, [5.0])
    assert unwrapped[:251] == before
    assert unwrapped[251:] == pytest.approx([t + 5.0 for t in after])
    assert all(b > a for a, b in zip(unwrapped, unwrapped[1:]))
    # A stamp a little out of order (jitter) is no jump.
    assert unwrap_clock_jumps([1.0, 1.1, 1.05, 1.2], [5.0]) == [1.0, 1.1, 1.05, 1.2]
