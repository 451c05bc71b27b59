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
        return metrics.TrajectoryScore(closure, 0.5, 1.0, closure, 100)
    results = [loop_report.TrialResult('indoor', i, i, '', {'dead reckoning': s(c)}) for i, c in
               enumerate((2.0, 3.0, 4.0), 1)]
    table = loop_report.format_table(results)
    row = [line for line in table.splitlines() if line.startswith('indoor')][0]
    assert '2.00-4.00' in row and ' 3.00 ' in row and ' 1.00 ' in row and '2.1-4.2' in row
