import pytest

from wheelchair_localization.imu.burst_stamps import BurstStamper


def test_a_burst_is_laid_out_backwards_from_the_read_at_the_sample_period():
    stamper = BurstStamper(0.005)
    assert stamper.stamps(10.0, 1) == [10.0]
    assert stamper.stamps(10.02, 4) == pytest.approx([10.005, 10.01, 10.015, 10.02])


def test_an_overlapping_burst_is_squeezed_after_the_previous_one():
    stamper = BurstStamper(0.005)
    stamper.stamps(10.0, 1)
    # Four samples 2 ms after the last one: they cannot all be 5 ms apart.
    stamps = stamper.stamps(10.002, 4)
    assert stamps[-1] == 10.002
    assert all(later > earlier for earlier, later in zip([10.0] + stamps, stamps))
    assert stamps[0] == pytest.approx(10.0 + 0.002 / 5.0)


def test_stamps_never_lie_in_the_future_or_repeat():
    stamper = BurstStamper(0.001)
    previous = None
    for i, count in enumerate([3, 1, 7, 2, 1, 5]):
        receive_s = 5.0 + 0.004 * i
        stamps = stamper.stamps(receive_s, count)
        assert len(stamps) == count and max(stamps) == receive_s
        if previous is not None:
            assert stamps[0] > previous
        assert stamps == sorted(set(stamps))
        previous = stamps[-1]


def test_a_clock_jump_back_starts_afresh():
    stamper = BurstStamper(0.01)
    stamper.stamps(100.0, 2)
    assert stamper.stamps(1.0, 2) == pytest.approx([0.99, 1.0])


def test_no_samples_and_a_bad_period():
    assert BurstStamper(0.01).stamps(1.0, 0) == []
    with pytest.raises(ValueError):
        BurstStamper(0.0)
