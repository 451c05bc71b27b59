"""Slopes: the attitude on a plane, gravity and angular rates in the tilted body, the chair's motion
up a 1:12 ramp and along a cross-slope, and what the Orientus emulator sends there, read back with
the driver's own decoder (orientation and gravity in ENU/FLU)."""
import math

import numpy as np
import pytest

from wheelchair_localization.drivers.orientus_node import configuration_packets
from wheelchair_localization.imu.orientus_sample import OrientusSampleAssembler
from wheelchair_localization.protocols import anpp
from wheelchair_localization.sim import error_models, terrain
from wheelchair_localization.sim.chair_motion import ChairMotion, TruePose
from wheelchair_localization.sim.device_emulators import GRAVITY_MPS2, OrientusEmulator
from wheelchair_localization.sim.routes import RouteError, parse_route

RAMP = 1.0 / 12.0


def test_a_chair_facing_up_a_ramp_pitches_nose_up_and_one_across_it_rolls():
    uphill_east = terrain.world_gradient(RAMP, 0.0, 0.0)
    assert uphill_east == pytest.approx((RAMP, 0.0))
    roll, pitch = terrain.attitude(uphill_east, 0.0)
    assert pitch == pytest.approx(-math.atan(RAMP)) and roll == pytest.approx(0.0)  # nose up is negative (REP-103)
    roll, pitch = terrain.attitude(uphill_east, math.pi / 2)  # facing north: the ground rises to the right
    assert roll == pytest.approx(-math.atan(RAMP)) and pitch == pytest.approx(0.0, abs=1e-12)
    roll, _ = terrain.attitude(terrain.world_gradient(0.0, 0.02, 1.0), 1.0)  # rising 2% to the left
    assert roll == pytest.approx(math.atan(0.02))


@pytest.mark.parametrize('gradient, yaw', [((0.05, -0.03), 0.3), ((RAMP, 0.0), 2.0), ((-0.02, 0.08), -2.5)])
def test_the_body_axes_lie_in_the_plane_and_gravity_is_their_transpose(gradient, yaw):
    roll, pitch = terrain.attitude(gradient, yaw)
    rotation = terrain.body_to_world(roll, pitch, yaw)
    for axis in (0, 1):  # forward and left rise as the plane does
        direction = rotation[:, axis]
        assert direction[2] == pytest.approx(gradient[0] * direction[0] + gradient[1] * direction[1], abs=1e-12)
    assert rotation[:, 0][:2] / np.linalg.norm(rotation[:, 0][:2]) == pytest.approx([math.cos(yaw), math.sin(yaw)])
    assert terrain.gravity_in_body(roll, pitch, GRAVITY_MPS2) == pytest.approx(rotation.T.dot([0, 0, GRAVITY_MPS2]))


def test_body_rates_match_the_rotation_the_euler_rates_make():
    angles = np.array([0.1, -0.2, 0.7])
    rates = np.array([0.3, -0.1, 0.5])
    dt = 1e-6
    before = terrain.body_to_world(*angles)
    after = terrain.body_to_world(*(angles + rates * dt))
    skew = before.T.dot(after - before) / dt  # R^T dR/dt = [omega]x in the body
    omega = (skew[2, 1], skew[0, 2], skew[1, 0])
    assert terrain.body_rates(angles[0], angles[1], *rates) == pytest.approx(omega, abs=1e-5)


def drive(route):
    motion, samples = ChairMotion(route), []
    while not motion.finished:
        samples.append(motion.step(0.005))
    return motion, samples


def test_up_a_ramp_and_down_again_the_chair_climbs_its_rise_and_its_attitude_eases_in():
    route = parse_route({'segments': [{'forward_m': 5.0}, {'forward_m': 12.0, 'grade_pct': 100.0 * RAMP},
                                      {'forward_m': 5.0}, {'turn_deg': 180}, {'forward_m': 5.0},
                                      {'forward_m': 12.0, 'grade_pct': -100.0 * RAMP}, {'forward_m': 5.0}]})
    motion, samples = drive(route)
    top = max(s.pose.z_m for s in samples)
    # 12 m rolled on the ramp: the 0.6 m eased in at its foot is made up by the 0.6 m eased out at its top
    assert top == pytest.approx(12.0 * RAMP / math.sqrt(1.0 + RAMP ** 2), abs=1e-3)
    assert abs(motion.pose.z_m) < 1e-9 and abs(motion.pose.x_m) < 1e-9
    pitches = [s.pose.pitch_rad for s in samples]
    assert min(pitches) == pytest.approx(-math.atan(RAMP), rel=1e-9)
    # Eased over 0.6 m: a step of 5 ms at the route's 1 m/s changes the pitch by at most its share of it.
    per_step = 1.0 * 0.005 / terrain.TRANSITION_M * math.atan(RAMP)
    assert np.abs(np.diff(pitches)).max() < 1.1 * per_step
    climbing = [s for s in samples if s.segment.grade > 0 and s.pose.pitch_rad < -0.05]
    assert all(s.body_rates_radps is not None for s in climbing)


def test_a_cross_slope_rolls_the_chair_and_a_turn_on_it_swaps_roll_for_pitch():
    route = parse_route({'segments': [{'forward_m': 3.0, 'cross_slope_pct': 4.0}, {'turn_deg': 90}]})
    motion, samples = drive(route)
    along = [s for s in samples if s.segment.kind == 'forward'][-1]
    assert along.pose.roll_rad == pytest.approx(math.atan(0.04))
    # Turned to face up the slope (it rose to the left): nose up, level sideways.
    assert motion.pose.pitch_rad == pytest.approx(-math.atan(0.04))
    assert motion.pose.roll_rad == pytest.approx(0.0, abs=1e-12)
    turning = [s for s in samples if s.segment.kind == 'turn' and s.body_rates_radps is not None]
    assert turning and max(abs(s.body_rates_radps[0]) for s in turning) > 0.0  # the turn rolls the body


def test_slopes_belong_to_straights_and_arcs_and_stay_within_reason():
    with pytest.raises(RouteError, match='belong to forward_m or arc_m'):
        parse_route({'segments': [{'turn_deg': 90, 'grade_pct': 5.0}]})
    with pytest.raises(RouteError, match='grade_pct'):
        parse_route({'segments': [{'forward_m': 1.0, 'grade_pct': 35.0}]})


def test_on_a_ramp_the_orientus_reports_its_tilt_and_gravity_through_the_drivers_decoder():
    imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS._replace(
        gyro_noise_std_radps=0.0, gyro_bias_std_radps=0.0, gyro_bias_walk_radps_per_sqrt_s=0.0,
        heading_noise_std_rad=0.0, outdoor_disturbance_amplitude_rad=0.0, accel_noise_std_mps2=0.0),
        np.random.default_rng(1), indoor=False)
    for packet in configuration_packets(50.0, 1000):
        imu.receive(packet)
    decoder, interpreter = anpp.AnppDecoder(), anpp.PacketInterpreter()
    decoder.feed(imu.output(0.0))
    roll, pitch = terrain.attitude(terrain.world_gradient(RAMP, 0.03, 0.4), 0.4)
    assembler = OrientusSampleAssembler(0.01, 0.02, 0.003, 0.05, 5e-7)
    samples = []
    for step in range(1, 101):  # parked on the ramp, facing up it, yaw 0.4 rad
        imu.update(0.005, TruePose(0.0, 0.0, 0.4, 1.0, roll, pitch), 0.0, 0.0, 0.0, 'smooth', (0.0, 0.0, 0.0))
        for packet in decoder.feed(imu.output(step * 0.005)):
            sample, _ = assembler.feed(interpreter.interpret(packet))
            if sample is not None:
                samples.append(sample)
    assert samples
    w, x, y, z = samples[-1].orientation_enu_flu
    decoded = terrain.body_to_world(0.0, 0.0, 0.0)  # rebuild the rotation from the quaternion
    decoded = np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - z * w), 2 * (x * z + y * w)],
                        [2 * (x * y + z * w), 1 - 2 * (x * x + z * z), 2 * (y * z - x * w)],
                        [2 * (x * z - y * w), 2 * (y * z + x * w), 1 - 2 * (x * x + y * y)]])
    assert decoded == pytest.approx(terrain.body_to_world(roll, pitch, 0.4), abs=1e-5)
    assert samples[-1].linear_acceleration_flu_mps2 == pytest.approx(
        terrain.gravity_in_body(roll, pitch, GRAVITY_MPS2), abs=1e-4)
