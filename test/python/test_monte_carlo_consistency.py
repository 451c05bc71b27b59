"""Monte-Carlo consistency: a consistent filter's NEES, averaged over runs at each time, stays within
the chi-square bounds at about 95% of the times; an overconfident or underconfident one does not."""
import numpy as np
import pytest

from wheelchair_localization.evaluation import monte_carlo_consistency as mc


def simulated_nees(runs, times, dof, scale, seed=11):
    rng = np.random.default_rng(seed)
    errors = rng.normal(0.0, 1.0, (runs, times, dof)) * np.sqrt(scale)  # the filter says unit variance
    return np.sum(errors ** 2, axis=2)


def test_the_bounds_are_those_of_chi_square_of_runs_times_dof():
    low, high = mc.average_bounds(50, 2)
    assert low == pytest.approx(74.2219 / 50, rel=0.01) and high == pytest.approx(129.561 / 50, rel=0.01)


@pytest.mark.parametrize('dof', [1, 2])
def test_a_consistent_filter_stays_within_the_bounds_at_about_95_percent_of_the_times(dof):
    result = mc.judge(simulated_nees(60, 200, dof, 1.0), dof)
    assert result.runs == 60 and result.times == 200
    assert 0.9 <= result.share_within <= 0.99 and mc.consistent(result)
    assert result.mean == pytest.approx(dof, rel=0.05)


def test_overconfidence_and_underconfidence_both_show():
    assert not mc.consistent(mc.judge(simulated_nees(60, 200, 2, 1.6), 2))  # errors 1.6 x the variance
    assert not mc.consistent(mc.judge(simulated_nees(60, 200, 2, 0.6), 2))


def test_nees_of_one_sample():
    assert mc.position_nees([1.0, 2.0], [[1.0, 0.0], [0.0, 4.0]]) == pytest.approx(2.0)
    assert mc.heading_nees(2 * np.pi + 0.1, 0.01) == pytest.approx(1.0)


def test_times_with_too_few_runs_are_left_out_and_one_run_is_refused():
    table = simulated_nees(10, 30, 1, 1.0)
    table[1:, -5:] = np.nan
    assert mc.judge(table, 1).times == 25
    with pytest.raises(ValueError, match='two runs'):
        mc.judge(table[:1], 1)
