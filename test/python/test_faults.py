"""The simulator's faults: the list is validated field by field, the timeline gives each start and end
once, and each emulator does what the real device does (reboot, cold start, power-up, over range)."""
import numpy as np
import pytest

from wheelchair_localization.protocols import anpp, galileo
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.device_emulators import EncoderBoardEmulator, OrientusEmulator
from wheelchair_localization.sim.faults import FaultError, FaultTimeline, parse_faults
from wheelchair_localization.sim.gps_emulator import Bu353Emulator
from wheelchair_localization.sim.routes import GeodeticOrigin


def test_faults_are_parsed_in_time_order_with_their_fields():
    faults = parse_faults([{'kind': 'clock_jump_back', 'at_s': 9, 'by_s': 2.5},
                           {'kind': 'unplug', 'at_s': 1.5, 'device': 'imu', 'for_s': 3},
                           {'kind': 'gps_cold_start', 'at_s': 4, 'for_s': 30}])
    assert [f.kind for f in faults] == ['unplug', 'gps_cold_start', 'clock_jump_back']
    assert faults[0].device == 'imu' and faults[0].for_s == 3.0
    assert faults[1].device == 'gps'  # the device a kind always concerns
    assert faults[2].by_s == 2.5 and faults[2].device is None
    assert parse_faults(None) == []


@pytest.mark.parametrize('entries, message', [
    ('unplug', 'must be a list'),
    ([{'kind': 'melt', 'at_s': 1}], r'faults\[0\]: kind must be one of'),
    ([{'kind': 'unplug', 'at_s': 1, 'device': 'radio', 'for_s': 1}], 'device must be one of'),
    ([{'kind': 'unplug', 'at_s': 1, 'device': 'imu'}], 'for_s must be a number'),
    ([{'kind': 'unplug', 'at_s': -1, 'device': 'imu', 'for_s': 1}], 'at_s must be >= 0'),
    ([{'kind': 'garbage', 'at_s': 1, 'device': 'gps', 'bytes': 2.5}], 'bytes must be a whole number'),
    ([{'kind': 'encoder_reboot', 'at_s': 1, 'for_s': 0}], 'for_s must be > 0'),
    ([{'kind': 'clock_jump_back', 'at_s': 1, 'by_s': 1, 'for_s': 2}], 'takes at_s, by_s, not for_s'),
    ([{'kind': 'imu_over_range', 'at_s': True, 'for_s': 1}], 'at_s must be a number'),
])
def test_a_bad_fault_is_named_with_its_field(entries, message):
    with pytest.raises(FaultError, match=message):
        parse_faults(entries)


def test_the_timeline_gives_each_start_and_end_once_in_order():
    timeline = FaultTimeline(parse_faults([{'kind': 'unplug', 'at_s': 1.0, 'device': 'gps', 'for_s': 2.0},
                                           {'kind': 'garbage', 'at_s': 2.0, 'device': 'imu', 'bytes': 10}]))
    assert timeline.due(0.5) == []
    assert [(phase, f.kind) for phase, f in timeline.due(2.0)] == [('start', 'unplug'), ('start', 'garbage')]
    assert timeline.due(2.5) == [] and not timeline.finished
    assert [(phase, f.kind) for phase, f in timeline.due(3.0)] == [('end', 'unplug')]
    assert timeline.finished


def frames(data):
    decoder = galileo.GalileoDecoder()
    return decoder.feed(data)


def test_an_encoder_board_reboot_is_silent_then_boots_and_counts_from_zero():
    board = EncoderBoardEmulator(128, period_s=0.02)
    board.output(0.0)
    board.add_counts(np.array([500.0, 480.0]))
    before = [f for f in frames(board.output(1.0)) if isinstance(f, galileo.CountsFrame)]
    assert before[-1].left_count == 500
    board.reboot(1.0, 0.5)
    board.add_counts(np.array([40.0, 40.0]))  # the wheels turn while the board resets: lost
    assert board.output(1.2) == b''
    board.add_counts(np.array([10.0, 12.0]))
    after = frames(board.output(1.55))
    assert isinstance(after[0], galileo.BootFrame)
    counts = [f for f in after if isinstance(f, galileo.CountsFrame)]
    assert counts[0].sequence == 0 and counts[0].board_time_us == 0
    assert (counts[-1].left_count, counts[-1].right_count) == (10, 12)


def test_a_gps_cold_start_sends_no_fix_epochs_until_it_ends():
    origin = GeodeticOrigin(-27.4975, 153.0137, 20.0)
    gps = Bu353Emulator(error_models.DEFAULT_GPS_ERRORS, np.random.default_rng(1), origin)
    gps.cold_start(until_s=3.5)
    text = gps.output(5.0, np.zeros(3), (0.0, 0.0), False).decode('ascii')
    ggas = [line for line in text.splitlines() if line.startswith('$GPGGA')]
    assert [line.split(',')[6] for line in ggas] == ['0', '0', '0', '1', '1']  # epochs 1-3 s, then 4 and 5 s
    assert gps.cold_start_epochs == 3 and gps.fixes == 2


def test_the_orientus_powers_up_unconfigured_and_flags_over_range_when_told():
    imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS, np.random.default_rng(2), indoor=False)
    imu.periods = {anpp.ID_RAW_SENSORS: 10}
    imu.power_cycle()
    assert imu.periods == {anpp.ID_SYSTEM_STATE: 20}  # factory output until the host configures it
    imu.force_over_range(until_s=0.05)
    pose = type('Pose', (), {'x_m': 0.0, 'y_m': 0.0, 'yaw_rad': 0.0})()
    statuses = []
    for _ in range(20):
        imu.update(0.005, pose, 0.0, 0.0, 0.0, 'smooth')
        statuses.append(imu._sample[0])
    assert all(s & (1 << 6) and s & (1 << 7) for s in statuses[:9])
    assert statuses[-1] == 0
    assert imu.samples_over_range >= 9
