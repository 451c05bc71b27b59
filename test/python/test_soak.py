"""The soak benchmark's arithmetic: CPU per simulated minute from cumulative samples, the trend of a
series, RSS growth per hour, and a route repeated to last the soak."""
import os

import pytest

from wheelchair_localization.evaluation import soak

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def test_cpu_per_simulated_minute_is_interpolated_between_samples():
    # Samples every 10 simulated seconds; 0.3 CPU s per minute for 5 minutes.
    samples = [(10.0 * i, 0.005 * 10.0 * i, 40.0) for i in range(31)]
    assert soak.per_minute(samples) == pytest.approx([0.3] * 5)
    assert soak.per_minute(samples[:1]) == []


def test_trend_is_the_fitted_rise_over_the_run_in_percent_of_the_mean():
    assert soak.trend_percent([5.0] * 20) == pytest.approx(0.0, abs=1e-9)
    assert soak.trend_percent([10.0, 11.0, 12.0, 13.0]) == pytest.approx(100.0 * 3.0 / 11.5)
    assert soak.trend_percent([13.0, 12.0, 11.0, 10.0]) < 0


def test_rss_growth_is_measured_from_the_end_of_the_first_minute():
    # 100 MB at start-up, then 1 MB per simulated hour.
    samples = [(0.0, 0.0, 20.0)] + [(60.0 + 600.0 * i, 6.0 * i, 100.0 + i / 6.0) for i in range(13)]
    row = soak.summarize({'/node': samples}, 2.0)['/node']
    assert row['rss_start_mb'] == pytest.approx(100.0)
    assert row['growth_mb_per_h'] == pytest.approx(1.0)
    assert row['growth_second_half_mb_per_h'] == pytest.approx(1.0)
    assert '/node' in soak.format_table({'/node': row})


def test_a_cache_that_fills_early_shows_no_growth_in_the_second_half():
    # 10 MB gained in the first simulated 20 minutes, then flat: bounded, not a leak.
    samples = [(60.0 + 60.0 * i, 1.0 * i, 50.0 + min(i, 20) * 0.5) for i in range(120)]
    row = soak.summarize({'/node': samples}, 2.0)['/node']
    assert row['growth_mb_per_h'] > 5.0
    assert row['growth_second_half_mb_per_h'] == pytest.approx(0.0)


def test_the_cpu_trend_is_judged_against_the_machine_speed_of_the_same_minutes():
    # The host slows down by a quarter over the run: every process, the simulator too, costs more
    # per simulated minute; only the node whose own work grows shows a relative trend.
    slowdown = [1.0 + 0.25 * i / 59.0 for i in range(60)]

    def samples(cost_per_minute):
        cpu, out = 0.0, [(0.0, 0.0, 10.0)]
        for minute, cost in enumerate(cost_per_minute):
            cpu += cost
            out.append((60.0 * (minute + 1), cpu, 10.0))
        return out
    rows = soak.summarize({
        soak.SPEED_REFERENCE: samples([5.0 * f for f in slowdown]),
        '/steady': samples([1.0 * f for f in slowdown]),
        '/growing': samples([1.0 * f * (1.0 + 0.3 * i / 59.0) for i, f in enumerate(slowdown)]),
    }, 1.0)
    assert rows['/steady']['cpu_trend_percent'] > 20.0
    assert rows['/steady']['cpu_trend_relative_percent'] == pytest.approx(0.0, abs=1e-6)
    assert rows['/growing']['cpu_trend_relative_percent'] > soak.CPU_TREND_LIMIT_PERCENT
    assert rows[soak.SPEED_REFERENCE]['cpu_trend_relative_percent'] != rows[soak.SPEED_REFERENCE][
        'cpu_trend_relative_percent']  # NaN: the reference is not judged against itself
    assert '(reference)' in soak.format_table(rows)


def test_wakes_per_simulated_minute_are_summarized_beside_the_cpu():
    # 600 wake-ups per simulated minute at first, rising to 900: the work per minute grew.
    samples, wakes = [], 0.0
    for minute in range(60):
        samples.append((60.0 * minute, 0.1 * minute, 20.0, wakes))
        wakes += 600.0 + 300.0 * minute / 59.0
    row = soak.summarize({'/node': samples}, 1.0)['/node']
    assert row['wakes_per_min_first'] == pytest.approx(600.0 + 300.0 * 4.5 / 59.0)
    assert row['wakes_trend_percent'] > 30.0
    assert 'wakes' in soak.format_table({'/node': row})
    assert 'wakes_trend_percent' not in soak.summarize({'/node': [s[:3] for s in samples]}, 1.0)['/node']


def test_a_route_is_repeated_until_it_lasts_the_soak(tmp_path):
    path, duration_s = soak.route_lasting(os.path.join(ROOT, 'config', 'routes', 'outdoor_quad.yaml'), 600.0,
                                          str(tmp_path))
    assert 600.0 <= duration_s < 600.0 + 130.0  # a lap of the quad is about 127 s
    with open(path) as handle:
        assert 'repeat: 5' in handle.read()
