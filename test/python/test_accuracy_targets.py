"""The randomized-world accuracy targets, judged from per-run ATE: medians, 90th percentiles, the
worst single run, and GPS against no GPS."""
import numpy as np
import pytest

from wheelchair_localization.evaluation import accuracy_targets as targets


def runs(chair, baseline, with_gps=None):
    out = []
    for i, (c, b) in enumerate(zip(chair, baseline)):
        run = {'chair': c, 'baseline': b}
        if with_gps is not None:
            run['chair + GPS'] = with_gps[i]
        out.append(run)
    return out


def test_a_chair_at_half_the_baseline_meets_every_ratio():
    family = runs([0.5 * x for x in range(1, 21)], [1.0 * x for x in range(1, 21)])
    checks = targets.chair_against_baseline('corridor', family)
    assert [c.met for c in checks] == [True, True, True]
    assert checks[0].value == pytest.approx(0.5)


def test_one_run_much_worse_than_the_baseline_fails_the_worst_run_target_alone():
    chair = [0.5] * 19 + [1.3]
    family = runs(chair, [1.0] * 20)
    median, p90, worst = targets.chair_against_baseline('quad', family)
    assert median.met and p90.met
    assert not worst.met and worst.value == pytest.approx(1.3)


def test_a_tail_of_bad_runs_fails_the_90th_percentile():
    chair = [0.4] * 16 + [1.1] * 4
    median, p90, _ = targets.chair_against_baseline('quad', runs(chair, [1.0] * 20))
    assert median.met and not p90.met


def test_gps_must_not_make_the_chair_worse_on_95_percent_of_runs():
    without = [1.0] * 40
    with_gps = [0.9] * 38 + [1.2] * 2  # 95%: met
    share, = targets.gps_against_no_gps('quad', runs(without, without, with_gps), long_routes=False)
    assert share.met and share.value == pytest.approx(0.95)
    with_gps = [0.9] * 37 + [1.2] * 3
    share, = targets.gps_against_no_gps('quad', runs(without, without, with_gps), long_routes=False)
    assert not share.met
    assert '>=' in targets.format_check(share) and 'NOT MET' in targets.format_check(share)


def test_the_share_counts_a_run_without_a_figure_as_worse_and_skips_runs_without_both():
    nan = float('nan')
    runs_ = [{'chair': 1.0, 'chair + GPS': 1.04}, {'chair': 1.0, 'chair + GPS': nan}, {'chair': 1.0}]
    assert targets.share_within_gps_limit(runs_) == pytest.approx(0.5)
    assert np.isnan(targets.share_within_gps_limit([{'chair': 1.0}]))


def test_on_long_routes_the_median_with_gps_must_halve():
    without = [4.0] * 30
    share, median = targets.gps_against_no_gps('long', runs(without, without, [1.5] * 30), long_routes=True)
    assert share.met and median.met and median.value == pytest.approx(0.375)
    _, median = targets.gps_against_no_gps('long', runs(without, without, [2.5] * 30), long_routes=True)
    assert not median.met


def test_no_runs_meet_nothing():
    assert not any(c.met for c in targets.chair_against_baseline('empty', []))
    assert targets.family_summary([], 'chair')['runs'] == 0
