"""How many bytes a driver lets gather before a read (read_batching), and the stamps of messages read
together: the last at the read's time, the earlier ones from the device's period (Orientus) or clock
(encoder board)."""

import genpy
import pytest

from wheelchair_localization.drivers import read_batching
from wheelchair_localization.drivers.encoder_odometry_converter import EncoderOdometryConverter
from wheelchair_localization.drivers.encoder_odometry_node import load_parameters as load_encoder_parameters
from wheelchair_localization.drivers.orientus_converter import OrientusConverter
from wheelchair_localization.drivers.orientus_node import load_parameters as load_orientus_parameters
from wheelchair_localization.parameters import ParameterError, ParameterReader
from wheelchair_localization.protocols import anpp_device, galileo
from wheelchair_localization.protocols.anpp import RawSensors


def reader(values):
    return ParameterReader(lambda name, default=None: values.get(name.lstrip('~'), default))


def orientus_sample():
    return (anpp_device.encode_status(0, 0x1ff) + anpp_device.encode_euler(0.01, 0.02, 1.0) +
            anpp_device.encode_raw_sensors(RawSensors((0.1, 0.2, -9.8), (0.01, 0.02, 0.03), (200.0, 10.0, 400.0),
                                                      31.0, 101325.0, 31.0)))


def test_the_rest_of_the_message_in_progress_and_the_ones_within_the_delay():
    # 100 Hz, 79-byte samples, 0.02 s: this one and two more; 30 of this one already there.
    assert read_batching.wake_bytes(0.02, 0.01, 79, 30) == (3 * 79 - 30, pytest.approx(0.035))
    assert read_batching.wake_bytes(0.02, 0.02, 22, 0) == (44, pytest.approx(0.05))  # encoders at 50 Hz


def test_each_message_at_once_when_off_unknown_or_too_slow_to_batch():
    assert read_batching.wake_bytes(0.0, 0.01, 79, 0) == (1, None)
    assert read_batching.wake_bytes(0.02, 0.0, 79, 0) == (1, None)  # period not known yet
    assert read_batching.wake_bytes(0.02, 0.01, 0, 0) == (1, None)  # size not known yet
    assert read_batching.wake_bytes(0.02, 0.05, 79, 0) == (1, None)  # 20 Hz: the next is 50 ms away


def test_the_port_limit_bounds_the_batch():
    # 1 kHz: 21 samples within 0.02 s, but VMIN holds at most 255 bytes: 3 samples of 79.
    count, timeout_s = read_batching.wake_bytes(0.02, 0.001, 79, 0)
    assert count == 3 * 79 and timeout_s == pytest.approx(0.0035)
    # A message in progress longer than its kind (another packet came in between): read what comes.
    assert read_batching.wake_bytes(0.02, 0.01, 20, 45) == (15, pytest.approx(0.035))
    assert read_batching.wake_bytes(0.02, 0.01, 20, 60) == (1, None)


def test_the_delay_parameter_is_checked():
    assert read_batching.read_batch_delay(reader({})) == read_batching.DEFAULT_BATCH_DELAY_S
    assert read_batching.read_batch_delay(reader({'batch_delay_s': 0})) == 0
    with pytest.raises(ParameterError, match='batch_delay_s'):
        read_batching.read_batch_delay(reader({'batch_delay_s': 0.5}))


def test_orientus_samples_read_together_are_stamped_a_period_apart():
    converter = OrientusConverter(load_orientus_parameters(reader({'rate_hz': 100.0})))
    sample = orientus_sample()
    stamp = genpy.Time(100, 0)
    imu, magnetic = converter.feed(sample * 3 + sample[:30], stamp)
    assert [m.header.stamp.to_sec() for m in imu] == pytest.approx([99.98, 99.99, 100.0])
    assert [m.header.stamp.to_sec() for m in magnetic] == pytest.approx([99.98, 99.99, 100.0])
    assert converter.bytes_per_sample == len(sample)
    assert converter.bytes_into_next_sample == 30
    imu, _ = converter.feed(sample[30:], genpy.Time(100, 10000000))
    assert [m.header.stamp.to_sec() for m in imu] == pytest.approx([100.01])
    assert converter.bytes_into_next_sample == 0
    # A sample's packets split anywhere: still counted from the start of its first packet.
    converter.feed(sample[:12], stamp)
    assert converter.bytes_into_next_sample == 12


def test_encoder_frames_read_together_are_stamped_by_the_board_clock():
    converter = EncoderOdometryConverter(load_encoder_parameters(reader({})))
    frames = b''.join(galileo.encode_counts(i, 20000 * i + (3000 if i == 3 else 0), 10 * i, 12 * i)
                      for i in range(4))
    messages = converter.feed(frames + frames[:5], genpy.Time(50, 0))
    # The first frame sets the baseline; the next three are 20, 20 and 23 ms of board time apart.
    assert [m.header.stamp.to_sec() for m in messages] == pytest.approx([49.957, 49.977, 50.0])
    assert converter.frame_period_s == pytest.approx(0.023)
    assert converter.bytes_into_next_frame == 5
    assert galileo.COUNTS_FRAME_SIZE == len(galileo.encode_counts(0, 0, 0, 0))
    assert messages[-1].to_message().pose.pose.position.x > 0.0  # both wheels forward


def test_the_orientus_period_is_learnt_from_the_reads():
    # A device left at 50 Hz by someone else while ~rate_hz says 100: the period follows the reads.
    converter = OrientusConverter(load_orientus_parameters(reader({'rate_hz': 100.0, 'configure_device': False})))
    sample = orientus_sample()
    for i in range(200):
        converter.feed(sample, genpy.Time.from_sec(100.0 + 0.02 * i))
    assert converter.sample_period_s == pytest.approx(0.02, rel=0.01)
    imu, _ = converter.feed(sample * 2, genpy.Time.from_sec(104.02))  # two periods after the last read
    assert [m.header.stamp.to_sec() for m in imu] == pytest.approx([104.0, 104.02], abs=1e-4)
