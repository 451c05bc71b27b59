"""The BU-353 emulator's static navigation (SiRF): below a speed threshold the receiver holds its
position and course, and reports some epochs at speed zero, as the real capture in ../shared/data
does; read back through the driver's own NMEA parser and fix assembler."""
import numpy as np

from wheelchair_localization.gps.fix_assembly import Fix, FixAssembler, Velocity
from wheelchair_localization.protocols.nmea import NmeaStreamParser
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.gps_emulator import Bu353Emulator
from wheelchair_localization.sim.routes import DEFAULT_ORIGIN

STATIC = error_models.DEFAULT_GPS_ERRORS._replace(static_speed_threshold_mps=0.5, static_zero_speed_probability=0.3,
                                                  velocity_noise_std_mps=0.2)


def epochs(errors, speeds_mps, seed=4):
    """One epoch per second on an antenna driving north-east at the given speeds; the emulator, the
    driver's fixes and velocities, and the RMC sentences as sent (their course, before the driver drops
    the course of a slow receiver)."""
    gps = Bu353Emulator(errors, np.random.default_rng(seed), DEFAULT_ORIGIN)
    parser, assembler = NmeaStreamParser(), FixAssembler()
    fixes, velocities, rmc, position = [], [], [], np.array([0.0, 0.0, 1.1])
    direction = np.array([1.0, 1.0]) / np.sqrt(2.0)
    for second, speed in enumerate(speeds_mps, start=1):
        gps.update(1.0, obstructed=False)
        position[:2] += speed * direction
        for sentence in parser.feed(gps.output(float(second), position, tuple(speed * direction), False)):
            if sentence.sentence_type == 'RMC':
                rmc.append(sentence)
            for record in assembler.feed(sentence):
                if isinstance(record, Fix):
                    fixes.append(record)
                elif isinstance(record, Velocity) and sentence.sentence_type == 'RMC':  # VTG repeats it
                    velocities.append(record)
    return gps, fixes, velocities, rmc


def test_a_still_receiver_holds_its_position_and_course_and_reports_some_zero_speeds():
    gps, fixes, velocities, rmc = epochs(STATIC, [1.0] * 10 + [0.0] * 40)
    still_fixes = fixes[10:]
    assert len({(f.latitude_deg, f.longitude_deg) for f in still_fixes}) == 1
    zeros = sum(v.speed_mps == 0.0 for v in velocities[10:])
    assert 4 <= zeros <= 22  # 30% of 40
    assert {float(sentence.true_course) for sentence in rmc[10:]} == {float(rmc[9].true_course)}
    assert gps.static_epochs == 40


def test_moving_again_the_receiver_lets_go():
    _, fixes, _, _ = epochs(STATIC, [0.0] * 5 + [1.2] * 10)
    assert len({(f.latitude_deg, f.longitude_deg) for f in fixes[:5]}) == 1
    assert len({(f.latitude_deg, f.longitude_deg) for f in fixes[5:]}) == 10


def test_without_static_navigation_a_still_receiver_wanders():
    _, fixes, velocities, rmc = epochs(error_models.DEFAULT_GPS_ERRORS, [0.0] * 20)
    assert len({(f.latitude_deg, f.longitude_deg) for f in fixes}) == 20
    assert all(v.speed_mps > 0.0 for v in velocities)
    assert len({sentence.true_course for sentence in rmc}) > 10
