import math
import struct

import numpy as np
import pytest

from wheelchair_localization.imu import ned_enu
from wheelchair_localization.imu.orientus_sample import OrientusSampleAssembler
from wheelchair_localization.protocols import anpp
from wheelchair_localization.shared_data import shared_data_file


def capture():
    path, reason = shared_data_file('anpp', 'boreas_d90.anpp')
    if path is None:
        pytest.skip(reason)
    with open(path, 'rb') as capture_file:
        return capture_file.read()


def test_real_capture_has_632_packets_no_crc_errors_and_a_truncated_tail():
    data = capture()
    decoder = anpp.AnppDecoder()
    packets = decoder.feed(data)
    assert len(packets) == 632
    assert decoder.crc_errors == 0 and decoder.lrc_errors == 0 and decoder.bytes_skipped == 0
    assert sum(p.packet_id == anpp.ID_SYSTEM_STATE for p in packets) == 283
    assert sum(p.packet_id == anpp.ID_RAW_SENSORS for p in packets) == 283
    # The last 104 bytes: a system state cut one byte short, kept waiting, never decoded.
    assert len(decoder._buffer) == 104
    assert decoder.feed(b'') == []


def test_real_capture_fed_byte_by_byte_gives_the_same_packets():
    data = capture()
    decoder = anpp.AnppDecoder()
    packets = [p for i in range(len(data)) for p in decoder.feed(data[i:i + 1])]
    assert len(packets) == 632


def test_real_capture_records_are_plausible():
    interpreter = anpp.PacketInterpreter()
    records = [interpreter.interpret(p) for p in anpp.AnppDecoder().feed(capture())]
    states = [r for r in records if isinstance(r, anpp.SystemState)]
    raws = [r for r in records if isinstance(r, anpp.RawSensors)]
    assert len(states) == 283 and len(raws) == 283
    assert all(s.system_status == 0x4000 for s in states)  # GNSS antenna disconnected
    assert anpp.active_status_flags(0x4000) == ['GNSS antenna disconnected']
    # Resting, roughly level: accelerometer z about -g in FRD.
    assert all(-10.0 < r.accelerometers_mps2[2] < -9.6 for r in raws)
    assert all(math.isnan(r.magnetometers_mgauss[0]) for r in raws)
    assert interpreter.bad_lengths == 0


def test_garbage_and_corruption_resynchronise():
    euler = anpp.encode_packet(anpp.ID_EULER, struct.pack('<3f', 0.1, 0.2, 0.3))
    corrupted = bytearray(euler)
    corrupted[7] ^= 1
    decoder = anpp.AnppDecoder()
    packets = decoder.feed(b'\x00\xff\x12' + bytes(corrupted) + euler + b'\x55')
    assert packets == [anpp.Packet(anpp.ID_EULER, euler[5:])]
    assert decoder.crc_errors == 1


def test_encoders_match_the_reference_layout():
    request = anpp.encode_request([20, 28])
    assert request[1:3] == b'\x01\x02' and request[5:] == b'\x14\x1c'
    assert anpp.AnppDecoder().feed(request)[0].data == b'\x14\x1c'
    timer = anpp.encode_packet_timer_period(1000)
    assert timer[5:] == struct.pack('<BBH', 0, 1, 1000)
    periods = anpp.encode_packet_periods({20: 10, 28: 10})
    assert periods[5:] == b'\x00\x01' + struct.pack('<BI', 20, 10) + struct.pack('<BI', 28, 10)
    calibration = anpp.encode_magnetic_calibration_values([1, 2, 3], np.eye(3).tolist())
    assert len(calibration) == 5 + 49 and calibration[1] == 189


def test_unknown_ids_and_wrong_lengths_are_counted():
    interpreter = anpp.PacketInterpreter()
    assert interpreter.interpret(anpp.Packet(250, b'abc')) is None
    assert interpreter.interpret(anpp.Packet(anpp.ID_EULER, b'abc')) is None
    assert (interpreter.unknown_ids, interpreter.bad_lengths) == (1, 1)


def rotation_matrix(q):
    w, x, y, z = q
    return np.array([[1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
                     [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
                     [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)]])


@pytest.mark.parametrize('roll, pitch, heading', [(0, 0, 0), (0.1, -0.2, 0.3), (0, 0, math.pi / 2),
                                                  (0.5, 0.4, -2.5), (-0.3, 1.2, 3.0)])
def test_ned_frd_to_enu_flu_against_matrices(roll, pitch, heading):
    r_ned_frd = rotation_matrix(ned_enu.quaternion_from_euler(roll, pitch, heading))
    r_enu_ned = np.array([[0, 1, 0], [1, 0, 0], [0, 0, -1]])
    r_frd_flu = np.diag([1, -1, -1])
    expected = r_enu_ned.dot(r_ned_frd).dot(r_frd_flu)
    from_euler = ned_enu.ned_frd_euler_to_enu_flu_quaternion(roll, pitch, heading)
    from_quaternion = ned_enu.ned_frd_to_enu_flu_quaternion(ned_enu.quaternion_from_euler(roll, pitch, heading))
    assert np.allclose(rotation_matrix(from_euler), expected)
    assert np.allclose(from_euler, from_quaternion)


def test_heading_north_is_enu_yaw_ninety_degrees_and_east_is_zero():
    q = ned_enu.ned_frd_euler_to_enu_flu_quaternion(0, 0, 0)
    assert 2 * math.atan2(q[3], q[0]) == pytest.approx(math.pi / 2)
    q = ned_enu.ned_frd_euler_to_enu_flu_quaternion(0, 0, math.pi / 2)
    assert 2 * math.atan2(q[3], q[0]) == pytest.approx(0.0)


def assembler():
    return OrientusSampleAssembler(math.radians(0.6), math.radians(1.0), 0.0035, 0.05, 5e-7)


def state(system_status=0, filter_status=0x5, heading=0.0):
    return anpp.SystemState(system_status, filter_status, 0, 0, 0.0, 0.0, 0.0, (0, 0, 0), (0, 0, 0), 0.0,
                            0.0, 0.0, heading, (0, 0, 0), (0, 0, 0))


RAW = anpp.RawSensors((0.1, 0.2, -9.8), (0.01, 0.02, 0.03), (200.0, -50.0, 400.0), 30.0, 101325.0, 30.0)


def test_resting_sample_reads_plus_g_up_in_flu_and_field_in_tesla():
    a = assembler()
    a.feed(state())
    sample, magnetic = a.feed(RAW)
    assert sample.linear_acceleration_flu_mps2 == pytest.approx((0.1, -0.2, 9.8))
    assert sample.angular_velocity_flu_radps == pytest.approx((0.01, -0.02, -0.03))
    assert sample.orientation_variance_rad2 == pytest.approx((math.radians(0.6) ** 2,) * 2 + (math.radians(1) ** 2,))
    assert magnetic.field_flu_tesla == pytest.approx((2e-5, 5e-6, -4e-5))


def test_device_std_dev_wins_over_the_datasheet():
    a = assembler()
    a.feed(state())
    a.feed(anpp.EulerStdDev(0.001, 0.002, 0.003))
    sample, _ = a.feed(RAW)
    assert sample.orientation_variance_rad2 == pytest.approx((1e-6, 4e-6, 9e-6))


@pytest.mark.parametrize('status, counter', [(1 << 7, 'dropped_over_range'), (1 << 6, 'dropped_over_range'),
                                             (1 << 2, 'dropped_failure'), (1 << 0, 'dropped_failure')])
def test_over_range_or_failed_samples_are_dropped_and_counted(status, counter):
    a = assembler()
    a.feed(state(system_status=status))
    sample, _ = a.feed(RAW)
    assert sample is None
    assert getattr(a, counter) == 1


def test_no_sample_before_the_orientation_filter_is_initialised_and_no_nan_field():
    a = assembler()
    a.feed(state(filter_status=0))
    assert a.feed(RAW)[0] is None and a.dropped_not_initialised == 1
    a.feed(state(filter_status=0x1))  # attitude only: heading published as unknown
    sample, _ = a.feed(RAW._replace(magnetometers_mgauss=(float('nan'),) * 3))
    assert sample.orientation_variance_rad2[2] >= math.pi ** 2
    assert a.magnetic_dropped == 1
