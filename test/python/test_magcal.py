"""Magnetometer calibration: known hard and soft iron recovered under noise,
degenerate inputs refused with a reason, the CLI's YAML loaded by the driver,
and the calibration written into an (emulated) Orientus over a real pty and
read back."""
import math
import threading

import numpy as np
import pytest
import yaml

from wheelchair_localization.calibration import magcal, magcal_tool
from wheelchair_localization.calibration.calibration_file import apply_to_sample
from wheelchair_localization.calibration.magcal import CalibrationError, calibrate
from wheelchair_localization.drivers.orientus_node import load_magnetic_calibration
from wheelchair_localization.parameters import ParameterError
from wheelchair_localization.sim import error_models
from wheelchair_localization.sim.device_emulators import OrientusEmulator
from wheelchair_localization.sim.pty_device import PtyDevice

SOFT_TRUE = np.array([[1.1, 0.05, 0.02], [0.05, 0.9, -0.03], [0.02, -0.03, 1.05]])
HARD_TRUE = np.array([30.0, -20.0, 10.0])


def sphere_samples(count=600, noise=1.0, seed=0):
    rng = np.random.default_rng(seed)
    directions = rng.normal(size=(count, 3))
    directions /= np.linalg.norm(directions, axis=1)[:, None]
    return directions * 500.0 @ np.linalg.inv(SOFT_TRUE).T + HARD_TRUE + rng.normal(0.0, noise, (count, 3))


def circle_samples(count=300, arc_rad=2 * math.pi, noise=1.0, seed=1):
    rng = np.random.default_rng(seed)
    angles = rng.uniform(0.0, arc_rad, count)
    soft = np.array([[1.2, 0.1], [0.1, 0.8]])
    points = np.column_stack([np.cos(angles), np.sin(angles)]) * 300.0
    return points @ np.linalg.inv(soft).T + np.array([15.0, -5.0]) + rng.normal(0.0, noise, (count, 2)), soft


def test_ellipsoid_fit_recovers_hard_and_soft_iron_under_noise():
    result = calibrate(sphere_samples())
    assert np.allclose(result['hard_iron'], HARD_TRUE, atol=0.5)
    soft = np.array(result['soft_iron'])
    assert np.allclose(soft / soft[0, 0] * SOFT_TRUE[0, 0], SOFT_TRUE, atol=2e-3)  # W up to the field's scale
    assert np.allclose(soft, soft.T)
    assert result['magnitude_relative_spread_after'] < result['magnitude_relative_spread_before'] / 10
    assert result['magnitude_relative_spread_after'] < 0.005


def test_noise_free_fit_is_exact():
    result = calibrate(sphere_samples(noise=0.0))
    assert np.allclose(result['hard_iron'], HARD_TRUE, atol=1e-6)
    corrected = magcal.apply(result, sphere_samples(noise=0.0))
    assert np.ptp(np.linalg.norm(corrected, axis=1)) < 1e-6


def test_planar_ellipse_fit_recovers_offset_and_2x2_correction():
    samples, soft_true = circle_samples()
    result = calibrate(samples, planar=True)
    assert np.allclose(result['hard_iron'], [15.0, -5.0], atol=0.5)
    soft = np.array(result['soft_iron'])
    assert soft.shape == (2, 2)
    assert np.allclose(soft / soft[0, 0] * soft_true[0, 0], soft_true, atol=3e-3)
    corrected = magcal.apply(result, np.column_stack([samples, np.full(len(samples), 7.0)]))
    assert np.all(corrected[:, 2] == 7.0)  # z passes a planar calibration unchanged
    assert np.std(np.linalg.norm(corrected[:, :2], axis=1)) / result['field_radius'] < 0.01


@pytest.mark.parametrize('samples, planar, message', [
    (sphere_samples(count=5), False, 'at least 20'),
    (np.column_stack([np.linspace(0, 1, 50)] * 3), False, 'do not determine an ellipsoid'),
    (np.column_stack([np.linspace(0, 1, 50)] * 2), True, 'full turn'),
    (np.full((40, 3), np.nan), False, '40 not finite'),
    (circle_samples(arc_rad=math.pi / 2)[0], True, 'degrees of heading'),
    (np.column_stack([circle_samples()[0], np.zeros(300)]), False, 'use --planar'),
])
def test_degenerate_inputs_are_refused_with_a_reason(samples, planar, message):
    with pytest.raises(CalibrationError, match=message):
        calibrate(samples, planar=planar)


def cap_samples(min_z, count=243, noise=3.0, seed=3):
    """Samples of directions with z above min_z only: a device that was not turned all the way over
    (the published hand-rotated HMC5883L set covers 47% of the sphere)."""
    rng = np.random.default_rng(seed)
    directions = np.zeros((0, 3))
    while len(directions) < count:
        candidates = rng.normal(size=(4 * count, 3))
        candidates /= np.linalg.norm(candidates, axis=1)[:, None]
        directions = np.vstack([directions, candidates[candidates[:, 2] > min_z]])
    directions = directions[:count]
    return directions * 500.0 @ np.linalg.inv(SOFT_TRUE).T + HARD_TRUE + rng.normal(0.0, noise, (count, 3))


def test_below_the_coverage_asked_for_a_good_fit_is_kept_with_a_warning():
    samples = cap_samples(min_z=0.0)
    strict = calibrate(samples, min_coverage=0.6)
    assert strict['coverage'] < 0.6
    assert len(strict['warnings']) == 1
    warning = strict['warnings'][0]
    assert '%.0f%% of the sphere' % (100 * strict['coverage']) in warning and '60%' in warning
    assert 'spread of %.2f%%' % (100 * strict['magnitude_relative_spread_after']) in warning
    # The fit itself is good: within 1% of the field on the hard iron.
    assert np.linalg.norm(np.array(strict['hard_iron']) - HARD_TRUE) < 5.0
    assert calibrate(samples, min_coverage=0.5)['warnings'] == []


def test_below_the_coverage_a_fit_the_samples_do_not_determine_is_refused():
    # Little more than a third of the sphere, few and noisier samples: half of them say otherwise.
    with pytest.raises(CalibrationError, match='do not determine the fit'):
        calibrate(cap_samples(min_z=0.45, count=40, noise=8.0), min_coverage=0.6)
    # A quarter (z > 0.6): the fit would hug the cap 15% of the field off while the residuals (0.7%) and
    # the halves (1.3%) look fine, so below the floor nothing is kept, whatever was asked for.
    with pytest.raises(CalibrationError, match='no fit is kept'):
        calibrate(cap_samples(min_z=0.6), min_coverage=0.0)
    # Noisy samples below the coverage: the residual spread decides.
    with pytest.raises(CalibrationError, match='field-magnitude spread'):
        calibrate(cap_samples(min_z=0.0, noise=20.0), min_coverage=0.8)
    with pytest.raises(CalibrationError, match='fraction'):
        calibrate(sphere_samples(), min_coverage=50)


def test_cli_takes_min_coverage_in_percent_and_writes_the_kept_calibration(tmp_path, capsys):
    csv_path = tmp_path / 'mag.csv'
    csv_path.write_text('x,y,z\n' + ''.join('%r,%r,%r\n' % tuple(row) for row in cap_samples(min_z=0.0)))
    output = tmp_path / 'magcal.yaml'
    assert magcal_tool.main(['--csv', str(csv_path), '--min-coverage', '60', '--output', str(output)]) == 0
    assert 'warning: the samples cover' in capsys.readouterr().err
    assert len(yaml.safe_load(output.read_text())['warnings']) == 1
    assert magcal_tool.main(['--csv', str(csv_path), '--min-coverage', '150', '--output', str(output)]) == 2
    assert 'percentage in [0, 100]' in capsys.readouterr().err


def test_non_finite_rows_are_dropped_and_counted():
    samples = sphere_samples()
    samples[::50] = np.nan
    result = calibrate(samples)
    assert result['rejected_not_finite'] == 12
    assert np.allclose(result['hard_iron'], HARD_TRUE, atol=0.5)


def test_cli_writes_yaml_and_plot_and_the_driver_loads_it(tmp_path, capsys):
    samples = sphere_samples() * 1e-3  # microtesla-sized values, given in microtesla
    csv_path = tmp_path / 'mag.csv'
    csv_path.write_text('x,y,z\n' + ''.join('%r,%r,%r\n' % tuple(row) for row in samples))
    output = tmp_path / 'magcal.yaml'
    assert magcal_tool.main(['--csv', str(csv_path), '--unit', 'microtesla', '--output', str(output)]) == 0
    written = yaml.safe_load(output.read_text())
    assert written['unit'] == 'microtesla' and len(written['hard_iron']) == 3 and len(written['soft_iron']) == 3
    assert (tmp_path / 'magcal.png').stat().st_size > 10000
    assert 'before' in capsys.readouterr().out
    loaded = load_magnetic_calibration(str(output))
    assert np.allclose(loaded['hard_iron'], HARD_TRUE * 1e-3 * 1e-6, rtol=0.02)  # converted to tesla
    corrected = magcal.apply(loaded, samples[0] * 1e-6)
    assert np.linalg.norm(corrected) == pytest.approx(written['field_radius'] * 1e-6, rel=0.01)
    # The driver's numpy-free correction of one sample is magcal's.
    for sample in samples[:20] * 1e-6:
        assert np.allclose(apply_to_sample(loaded, tuple(sample)), magcal.apply(loaded, sample), rtol=1e-12)
    planar = {'hard_iron': [1e-6, -2e-6], 'soft_iron': [[1.1, 0.05], [0.05, 0.9]]}
    assert np.allclose(apply_to_sample(planar, (3e-6, 4e-6, 5e-6)), magcal.apply(planar, (3e-6, 4e-6, 5e-6)))


def test_driver_refuses_a_bad_calibration_file(tmp_path):
    bad = tmp_path / 'bad.yaml'
    bad.write_text('hard_iron: [1, 2]\nsoft_iron: [[1, 0, 0]]\n')
    with pytest.raises(ParameterError, match='magnetic_calibration_file'):
        load_magnetic_calibration(str(bad))
    with pytest.raises(ParameterError, match='magnetic_calibration_file'):
        load_magnetic_calibration(str(tmp_path / 'absent.yaml'))


def test_cli_reads_magnetic_fields_from_a_bag(tmp_path):
    import rosbag
    import rospy
    from sensor_msgs.msg import MagneticField
    path = tmp_path / 'mag.bag'
    with rosbag.Bag(str(path), 'w') as bag:
        for index, row in enumerate(sphere_samples() * 1e-9):
            message = MagneticField()
            message.header.stamp = rospy.Time(1 + index * 0.01)
            message.magnetic_field.x, message.magnetic_field.y, message.magnetic_field.z = row
            bag.write('/imu/mag', message, message.header.stamp)
    assert magcal_tool.main(['--bag', str(path), '--output', str(tmp_path / 'out.yaml')]) == 0
    assert np.allclose(yaml.safe_load((tmp_path / 'out.yaml').read_text())['hard_iron'], HARD_TRUE * 1e-9,
                       rtol=0.02)


class EmulatedOrientus(object):
    """An emulated Orientus answering on a pseudo-terminal, in a thread."""

    def __init__(self, path, answer=True):
        self.device = PtyDevice(path)
        self.imu = OrientusEmulator(error_models.DEFAULT_IMU_ERRORS, np.random.default_rng(0))
        self.answer = answer
        self.running = True
        self.thread = threading.Thread(target=self.run)
        self.thread.start()

    def run(self):
        while self.running:
            data = self.device.read(0.02)
            if data and self.answer:
                self.imu.receive(data)
                self.device.write(self.imu.output(0.0))

    def close(self):
        self.running = False
        self.thread.join()
        self.device.close()


def test_calibration_is_written_into_the_orientus_and_read_back(tmp_path):
    orientus = EmulatedOrientus(str(tmp_path / 'orientus'))
    try:
        result = calibrate(sphere_samples() * 1e-3)
        hard, soft = magcal_tool.device_values(dict(result, unit='microtesla'), 'microtesla')
        echoed = magcal_tool.send_to_device(str(tmp_path / 'orientus'), 115200, hard, soft)
        stored = orientus.imu.magnetic_calibration
        # Microtesla -> milligauss (x10) and FLU -> FRD (y and z flip).
        assert stored.hard_iron_mgauss == pytest.approx(
            (result['hard_iron'][0] * 10, -result['hard_iron'][1] * 10, -result['hard_iron'][2] * 10), rel=1e-5)
        assert echoed == stored
    finally:
        orientus.close()


def test_a_silent_device_is_reported(tmp_path):
    orientus = EmulatedOrientus(str(tmp_path / 'orientus'), answer=False)
    try:
        with pytest.raises(CalibrationError, match='no acknowledgement'):
            magcal_tool.send_to_device(str(tmp_path / 'orientus'), 115200, np.zeros(3), np.eye(3), timeout_s=0.5)
    finally:
        orientus.close()
