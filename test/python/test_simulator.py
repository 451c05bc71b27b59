"""The simulator's ROS-free parts: routes, the chair's true motion, the error
models and the three device emulators, whose bytes are read back with the
drivers' own decoders."""
import glob
import math
import os

import numpy as np
import pytest
from geographiclib.geodesic import Geodesic

from wheelchair_localization.drivers.orientus_node import configuration_packets
from wheelchair_localization.gps.fix_assembly import STATUS_NO_FIX, Fix, FixAssembler, Velocity
from wheelchair_localization.imu.orientus_sample import OrientusSampleAssembler
from wheelchair_localization.protocols import anpp
from wheelchair_localization.protocols.galileo import BootFrame, GalileoDecoder
from wheelchair_localization.protocols.nmea import NmeaStreamParser
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.chair_motion import DEFAULT_LIMITS, ChairMotion
from wheelchair_localization.sim.chair_simulator import ChairSimulator
from wheelchair_localization.sim.device_emulators import EncoderBoardEmulator, OrientusEmulator
from wheelchair_localization.sim.gps_emulator import Bu353Emulator
from wheelchair_localization.sim.routes import RouteError, load_route, parse_route, route_length_m

from dead_reckoning_support import decode_dead_reckoning

ROUTES = os.path.join(os.path.dirname(__file__), '..', '..', 'config', 'routes')
PERFECT_WHEELS = error_models.DEFAULT_WHEEL_ERRORS._replace(
    left_diameter_ratio=1.0, right_diameter_ratio=1.0, wheel_base_ratio=1.0, noise_variance_per_m=0.0,
    turn_scrub_std=0.0)


def route(name):
    return load_route(os.path.join(ROUTES, name + '.yaml'))


def test_every_shipped_route_loads_and_the_outdoor_loop_is_about_150_m():
    names = sorted(os.path.basename(p)[:-5] for p in glob.glob(os.path.join(ROUTES, '*.yaml')))
    assert {'umbmark_cw', 'umbmark_ccw', 'corridor_loop', 'outdoor_quad', 'outdoor_long'} <= set(names)
    for name in names:
        assert route(name).segments
    assert 140 <= route_length_m(route('outdoor_quad')) <= 160
    assert route_length_m(route('outdoor_long')) >= 1000
    assert route('umbmark_cw').segments[1].amount == pytest.approx(-math.pi / 2)  # clockwise is negative


@pytest.mark.parametrize('document, message', [
    ({}, 'segments'),
    ({'segments': [{'forward_m': 1, 'turn_deg': 90}]}, 'exactly one'),
    ({'segments': [{'forward_m': 1, 'surface': 'ice'}]}, 'surface'),
    ({'segments': [{'forward_m': 1, 'speed': 3}]}, 'unknown keys'),
    ({'cruise_speed_mps': 3.0, 'segments': [{'forward_m': 1}]}, 'cruise_speed_mps'),  # above 7 km/h
    ({'environment': 'space', 'segments': [{'forward_m': 1}]}, 'environment'),
    ({'segments': [{'pause_s': -1}]}, 'pause_s'),
])
def test_bad_routes_are_refused_with_the_reason(document, message):
    with pytest.raises(RouteError, match=message):
        parse_route(document)


@pytest.mark.parametrize('name', ['umbmark_cw', 'umbmark_ccw', 'corridor_loop', 'outdoor_quad', 'outdoor_curves',
                                  'corridor_doorways'])
def test_the_chair_closes_each_loop_within_its_limits(name):
    the_route = route(name)
    motion = ChairMotion(the_route)
    dt = 0.005
    previous_speed, top_speed, distance = 0.0, 0.0, 0.0
    while not motion.finished:
        sample = motion.step(dt)
        speed = abs(sample.linear_velocity_mps)
        top_speed = max(top_speed, speed)
        if speed > 0 and previous_speed > 0:
            assert abs(speed - previous_speed) / dt <= DEFAULT_LIMITS.linear_acceleration_mps2 + 1e-6
        previous_speed = speed
        distance += abs(sample.distance_m)
        if not any(segment.kind == 'arc' for segment in the_route.segments):
            assert sample.distance_m == 0.0 or sample.heading_change_rad == 0.0  # straight or on the spot
    assert top_speed <= the_route.cruise_speed_mps + 1e-9
    assert distance == pytest.approx(route_length_m(the_route), abs=1e-9)
    assert math.hypot(motion.pose.x_m, motion.pose.y_m) < 1e-6  # arc lengths are given to 1 um
    assert abs(motion.pose.yaw_rad) < 1e-9


def test_wheel_travel_counts_follow_the_diameter_and_wheelbase_errors():
    errors = PERFECT_WHEELS._replace(left_diameter_ratio=1.01, wheel_base_ratio=1.05)
    model = error_models.WheelTravelModel(errors, 0.56, 0.12446, 128, np.random.default_rng(0))
    per_m = 128 / (math.pi * 0.12446)
    left, right = model.counts(1.0, 0.0, None)
    assert left == pytest.approx(per_m / 1.01)
    assert right == pytest.approx(per_m)
    left, right = model.counts(0.0, math.pi, None)  # half a turn on the spot, true wheelbase 0.588 m
    assert right == pytest.approx(per_m * math.pi * 0.5 * 0.56 * 1.05)
    assert left == pytest.approx(-per_m * math.pi * 0.5 * 0.56 * 1.05 / 1.01)


def test_gauss_markov_has_its_stationary_spread_and_correlation():
    rng = np.random.default_rng(4)
    process = error_models.GaussMarkov(2.0, 10.0, rng, size=2000)
    values = []
    for _ in range(200):
        process.step(1.0)
        values.append(process.value)
    values = np.array(values)
    assert values.std() == pytest.approx(2.0, rel=0.05)
    lag = np.mean(values[1:] * values[:-1]) / np.mean(values * values)
    assert lag == pytest.approx(math.exp(-0.1), abs=0.02)


def test_encoder_board_frames_decode_to_the_whole_counts():
    board = EncoderBoardEmulator(128, 0.02)
    decoder = GalileoDecoder()
    frames = decoder.feed(board.output(0.0))
    assert isinstance(frames[0], BootFrame) and frames[0].counts_per_revolution == 128
    board.add_counts(np.array([10.7, -3.2]))
    counts = decoder.feed(board.output(0.05))
    assert [f.sequence for f in frames[1:] + counts] == [0, 1, 2]
    assert (counts[-1].left_count, counts[-1].right_count) == (10, -4)  # quantised as the board does
    assert counts[-1].board_time_us == 40000


def test_orientus_emulator_obeys_the_drivers_configuration_and_converts_to_enu():
    imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS._replace(
        gyro_noise_std_radps=0.0, gyro_bias_std_radps=0.0, gyro_bias_walk_radps_per_sqrt_s=0.0,
        heading_noise_std_rad=0.0, outdoor_disturbance_amplitude_rad=0.0), np.random.default_rng(1), indoor=False)
    for packet in configuration_packets(50.0, 1000):
        imu.receive(packet)
    assert imu.periods == {anpp.ID_STATUS: 20, anpp.ID_EULER: 20, anpp.ID_RAW_SENSORS: 20,
                           anpp.ID_EULER_STD_DEV: 200}
    decoder, interpreter = anpp.AnppDecoder(), anpp.PacketInterpreter()
    acknowledged = [interpreter.interpret(p) for p in decoder.feed(imu.output(0.0))]
    assert sum(isinstance(r, anpp.Acknowledge) and r.result == 0 for r in acknowledged) == 2
    assert any(isinstance(r, anpp.DeviceInformation) for r in acknowledged)
    from wheelchair_localization.sim.chair_motion import TruePose
    assembler = OrientusSampleAssembler(0.01, 0.02, 0.003, 0.05, 5e-7)
    samples = []
    for step in range(1, 201):  # one second facing yaw 30 deg, turning at 0.2 rad/s
        t = step * 0.005
        imu.update(0.005, TruePose(0.0, 0.0, math.radians(30.0)), 0.0, 0.2, 0.0, 'smooth')
        for packet in decoder.feed(imu.output(t)):
            sample, _ = assembler.feed(interpreter.interpret(packet))
            if sample is not None:
                samples.append(sample)
    assert 49 <= len(samples) <= 51  # 50 Hz as configured
    w, x, y, z = samples[-1].orientation_enu_flu
    assert math.degrees(2 * math.atan2(z, w)) == pytest.approx(30.0, abs=1e-3)
    assert samples[-1].angular_velocity_flu_radps[2] == pytest.approx(0.2, abs=1e-6)
    assert samples[-1].linear_acceleration_flu_mps2[2] == pytest.approx(9.80665, abs=0.3)
    assert interpreter.unknown_ids == 0 and decoder.crc_errors == 0


def test_orientus_over_range_on_brick_is_flagged_and_the_driver_drops_it():
    imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS._replace(dropout_rate_per_s=1000.0,
                                                                    dropout_duration_s=(5.0, 5.0)),
                           np.random.default_rng(2))
    from wheelchair_localization.sim.chair_motion import TruePose
    imu.periods = {anpp.ID_STATUS: 10, anpp.ID_EULER: 10, anpp.ID_RAW_SENSORS: 10}
    decoder, interpreter = anpp.AnppDecoder(), anpp.PacketInterpreter()
    assembler = OrientusSampleAssembler(0.01, 0.02, 0.003, 0.05, 5e-7)
    for step in range(1, 101):
        imu.update(0.005, TruePose(0.0, 0.0, 0.0), 1.0, 0.0, 0.0, 'brick')
        for packet in decoder.feed(imu.output(step * 0.005)):
            assembler.feed(interpreter.interpret(packet))
    assert imu.samples_over_range > 90
    assert assembler.samples == 0 and assembler.dropped_over_range >= 40


def drive_gps_east(seed, seconds, start_east_m, speed_mps, record_type):
    """The BU-353 emulator (in the open, one epoch a second) on an antenna driving east at 5 m north,
    and its decoded records of one type."""
    gps = Bu353Emulator(error_models.DEFAULT_GPS_ERRORS, np.random.default_rng(seed), route('outdoor_quad').origin)
    parser, assembler = NmeaStreamParser(), FixAssembler()
    records = []
    for second in range(1, seconds + 1):
        gps.update(1.0, obstructed=False)
        antenna = np.array([start_east_m + speed_mps * second, 5.0, 1.1])
        for sentence in parser.feed(gps.output(float(second), antenna, (speed_mps, 0.0), False)):
            records += [r for r in assembler.feed(sentence) if isinstance(r, record_type)]
    return gps, parser, assembler, records


def test_gps_emulator_sentences_parse_to_fixes_near_the_truth_and_outages_to_no_fix():
    origin = route('outdoor_quad').origin
    gps, parser, assembler, fixes = drive_gps_east(3, 60, 10.0, 1.0, Fix)
    assert len(fixes) == 60 and parser.bad_checksums == 0 and parser.parse_errors == 0
    for second, fix in zip(range(1, 61), fixes):
        inverse = Geodesic.WGS84.Inverse(origin.latitude_deg, origin.longitude_deg, fix.latitude_deg,
                                         fix.longitude_deg)
        east = inverse['s12'] * math.sin(math.radians(inverse['azi1']))
        north = inverse['s12'] * math.cos(math.radians(inverse['azi1']))
        assert math.hypot(east - (10.0 + second), north - 5.0) < 25.0  # a few sigma, multipath included
    gps.outage.value, gps.outage.remaining_s = True, 10.0
    records = []
    for sentence in parser.feed(gps.output(61.0, np.zeros(3), (0.0, 0.0), True)):
        records += assembler.feed(sentence)
    assert [r.status for r in records if isinstance(r, Fix)] == [STATUS_NO_FIX]


def test_gps_emulator_ground_speed_is_unbiased_while_moving():
    _, _, _, velocities = drive_gps_east(5, 400, 0.0, 1.5, Velocity)
    speeds = [v.speed_mps for v in velocities]
    assert len(speeds) >= 390
    # 0.05 m/s per axis: the mean of 400 speeds is within 0.01 m/s of the truth (it was 0.04 m/s high
    # when the noise was added to the speed's magnitude).
    assert abs(np.mean(speeds) - 1.5) < 0.01
    assert 0.03 < np.std(speeds) < 0.07


def test_perfect_wheels_dead_reckon_the_square_to_quantisation_and_errors_are_reproducible():
    square = route('umbmark_cw')
    perfect = decode_dead_reckoning(ChairSimulator(square, 1, PERFECT_WHEELS, error_models.DEFAULT_IMU_ERRORS,
                                                   error_models.DEFAULT_GPS_ERRORS, settle_s=0.5))
    assert math.hypot(perfect.x_m, perfect.y_m) < 0.05
    runs = [decode_dead_reckoning(ChairSimulator(square, seed, error_models.DEFAULT_WHEEL_ERRORS,
                                                 error_models.DEFAULT_IMU_ERRORS, error_models.DEFAULT_GPS_ERRORS,
                                                 settle_s=0.5)) for seed in (7, 7, 8)]
    assert (runs[0].x_m, runs[0].y_m) == (runs[1].x_m, runs[1].y_m)
    assert (runs[0].x_m, runs[0].y_m) != (runs[2].x_m, runs[2].y_m)
    assert math.hypot(runs[0].x_m, runs[0].y_m) > 0.05  # the systematic errors show


def test_error_model_overrides_name_unknown_fields():
    with pytest.raises(ValueError, match='gyro_nosie'):
        error_models.merge(error_models.DEFAULT_IMU_ERRORS, {'gyro_nosie': 1.0}, 'imu_errors')
    merged = error_models.merge(error_models.DEFAULT_IMU_ERRORS, {'dropout_duration_s': [1, 2]}, 'imu_errors')
    assert merged.dropout_duration_s == (1, 2)


def test_the_mount_offset_may_turn_either_way_and_magnitudes_may_not_be_negative():
    from wheelchair_localization.parameters import ParameterError
    from wheelchair_localization.sim import simulator_node

    def load(overrides):
        return simulator_node._error_model('imu_errors', error_models.DEFAULT_IMU_ERRORS,
                                           lambda name, default=None: overrides)

    assert load({'compass_mount_offset_rad': -0.02}).compass_mount_offset_rad == -0.02
    with pytest.raises(ParameterError, match=r'~imu_errors/gyro_noise_std_radps must be a non-negative number'):
        load({'gyro_noise_std_radps': -0.001})
    with pytest.raises(ParameterError, match=r'~imu_errors/compass_mount_offset_rad must be a number'):
        load({'compass_mount_offset_rad': float('nan')})


def test_a_pause_keeps_the_chair_still_for_its_time():
    pausing = parse_route({'segments': [{'pause_s': 2.0}, {'forward_m': 1.0}]})
    motion = ChairMotion(pausing)
    still_steps = 0
    while motion.segment is not None and motion.segment.kind == 'pause':
        sample = motion.step(0.01)
        assert sample.linear_velocity_mps == 0.0 and sample.distance_m == 0.0
        still_steps += 1
    assert still_steps == pytest.approx(200, abs=1)
    while not motion.finished:
        motion.step(0.01)
    assert motion.pose.x_m == pytest.approx(1.0)


def test_a_compass_mounted_off_turns_the_heading_and_the_field_and_nothing_else():
    from wheelchair_localization.sim.chair_motion import TruePose

    def last_sample(mount_rad):
        imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS._replace(compass_mount_offset_rad=mount_rad),
                               np.random.default_rng(4), indoor=False)
        for packet in configuration_packets(100.0, 1000):
            imu.receive(packet)
        decoder, interpreter = anpp.AnppDecoder(), anpp.PacketInterpreter()
        decoder.feed(imu.output(0.0))
        assembler = OrientusSampleAssembler(0.01, 0.02, 0.003, 0.05, 5e-7)
        sample = magnetic = None
        for step in range(1, 101):
            imu.update(0.01, TruePose(3.0, 4.0, math.radians(30.0)), 1.0, 0.0, 0.0, 'smooth')
            for packet in decoder.feed(imu.output(step * 0.01)):
                found, field = assembler.feed(interpreter.interpret(packet))
                sample, magnetic = found or sample, field or magnetic
        return sample, magnetic

    straight, straight_field = last_sample(0.0)
    turned, turned_field = last_sample(0.02)

    def yaw(s):
        w, x, y, z = s.orientation_enu_flu
        return 2 * math.atan2(z, w)

    # NED heading + 0.02 (clockwise seen from above) is ENU yaw - 0.02; the field, fixed in the world, turns
    # the other way in the device's frame; the rates and accelerations are the same draws, unchanged.
    assert yaw(turned) - yaw(straight) == pytest.approx(-0.02, abs=1e-5)
    field_turn = math.atan2(turned_field.field_flu_tesla[1], turned_field.field_flu_tesla[0]) - math.atan2(
        straight_field.field_flu_tesla[1], straight_field.field_flu_tesla[0])
    assert field_turn == pytest.approx(0.02, abs=1e-3)
    assert turned.angular_velocity_flu_radps == straight.angular_velocity_flu_radps
    assert turned.linear_acceleration_flu_mps2 == straight.linear_acceleration_flu_mps2
