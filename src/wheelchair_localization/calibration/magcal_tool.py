"""`magcal`: magnetometer hard/soft-iron calibration from the command line.
Reads samples (CSV x,y,z or x,y, or sensor_msgs/MagneticField in a bag),
fits, prints the residual spread before and after, writes the YAML that
orientus_driver applies (~magnetic_calibration_file), plots raw and corrected
samples in the X-Y plane, and optionally writes the calibration into the
Orientus (packet 189) and reads it back to confirm."""
import argparse
import csv
import math
import sys
import time

import numpy as np
import yaml

from wheelchair_localization.calibration.calibration_file import TESLA_PER_UNIT, CalibrationError
from wheelchair_localization.calibration.magcal import apply, calibrate
from wheelchair_localization.protocols import anpp

FLU_TO_FRD = np.diag([1.0, -1.0, -1.0])


def read_csv(path, planar):
    with open(path) as handle:
        reader = csv.DictReader(handle)
        columns = ('x', 'y') if planar else ('x', 'y', 'z')
        missing = [c for c in columns if c not in (reader.fieldnames or [])]
        if missing:
            raise CalibrationError('%s: missing columns %s (header x,y,z or, planar, x,y)' % (path, ', '.join(missing)))
        rows = []
        for row in reader:
            try:
                rows.append([float(row[c]) for c in columns])
            except (TypeError, ValueError):
                rows.append([float('nan')] * len(columns))  # counted as not finite
        return np.array(rows) if rows else np.zeros((0, len(columns)))


def read_bag(path, topic):
    import rosbag
    rows = []
    with rosbag.Bag(path) as bag:
        for _, message, _ in bag.read_messages(topics=[topic]):
            field = message.magnetic_field
            rows.append((field.x, field.y, field.z))
    if not rows:
        raise CalibrationError('%s has no %s messages' % (path, topic))
    return np.array(rows)


def write_yaml(path, result):
    with open(path, 'w') as out:
        out.write('# Magnetometer calibration (wheelchair_localization magcal): '
                  'corrected = soft_iron (raw - hard_iron).\n'
                  '# orientus_driver applies it to imu/mag (~magnetic_calibration_file); unit is the samples\' unit,\n'
                  '# frame the samples\' frame (imu/mag: FLU).\n')
        yaml.safe_dump(dict(result), out, default_flow_style=None, sort_keys=False)


def device_values(result, unit):
    """The calibration as the Orientus takes it: FRD, hard iron in milligauss, a 3x3 soft iron."""
    hard = np.zeros(3)
    soft = np.eye(3)
    n = len(result['hard_iron'])
    hard[:n] = np.asarray(result['hard_iron']) * TESLA_PER_UNIT[unit] / TESLA_PER_UNIT['milligauss']
    soft[:n, :n] = np.asarray(result['soft_iron'])
    return FLU_TO_FRD @ hard, FLU_TO_FRD @ soft @ FLU_TO_FRD


def send_to_device(port, baud, hard_mgauss, soft, timeout_s=3.0, permanent=True):
    """Writes packet 189, waits for its acknowledgement, requests it back and compares."""
    import serial
    decoder, interpreter = anpp.AnppDecoder(), anpp.PacketInterpreter()
    packet = anpp.encode_magnetic_calibration_values(list(hard_mgauss), [list(r) for r in soft], permanent)
    with serial.Serial(port, baud, timeout=0.05) as link:
        link.reset_input_buffer()
        link.write(packet)
        acknowledged, echoed = None, None
        deadline = time.monotonic() + timeout_s
        requested = False
        while time.monotonic() < deadline and echoed is None:
            for found in decoder.feed(link.read(4096)):
                record = interpreter.interpret(found)
                if isinstance(record, anpp.Acknowledge) and record.packet_id == anpp.ID_MAGNETIC_CALIBRATION_VALUES:
                    acknowledged = record.result
                elif isinstance(record, anpp.MagneticCalibrationValues) and requested:
                    echoed = record
            if acknowledged is not None and acknowledged != 0:
                raise CalibrationError('the device refused the calibration (acknowledge result %d)' % acknowledged)
            if acknowledged == 0 and not requested:
                link.write(anpp.encode_request([anpp.ID_MAGNETIC_CALIBRATION_VALUES]))
                requested = True
    if acknowledged is None:
        raise CalibrationError('no acknowledgement from %s within %.0f s' % (port, timeout_s))
    if echoed is None:
        raise CalibrationError('the device acknowledged but did not send its calibration back')
    read_soft = np.array(echoed.soft_iron)
    if not (np.allclose(echoed.hard_iron_mgauss, hard_mgauss, rtol=1e-6, atol=1e-3) and
            np.allclose(read_soft, soft, rtol=1e-6, atol=1e-6)):
        raise CalibrationError('the device holds different values than were sent: %r' % (echoed,))
    return echoed


def plot(path, raw, result):
    import matplotlib
    matplotlib.use('Agg')
    import matplotlib.pyplot as plt
    corrected = apply(result, raw)
    figure, axes = plt.subplots(figsize=(7, 7))
    axes.plot(raw[:, 0], raw[:, 1], '.', markersize=3, color='#d62728', label='raw (offset ellipse)')
    axes.plot(corrected[:, 0], corrected[:, 1], '.', markersize=3, color='#1f77b4', label='corrected (centred circle)')
    angle = np.linspace(0, 2 * math.pi, 200)
    axes.plot(result['field_radius'] * np.cos(angle), result['field_radius'] * np.sin(angle), ':', color='grey')
    axes.plot([0], [0], '+', color='black')
    axes.set_aspect('equal', adjustable='datalim')
    axes.grid(True, alpha=0.3)
    axes.set_xlabel('x (%s)' % result['unit'])
    axes.set_ylabel('y (%s)' % result['unit'])
    axes.set_title('magnetometer calibration: |B| spread %.1f%% -> %.2f%%' % (
        100 * result['magnitude_relative_spread_before'], 100 * result['magnitude_relative_spread_after']))
    axes.legend(fontsize=8)
    figure.tight_layout()
    figure.savefig(path, dpi=110)
    plt.close(figure)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='magcal', description=__doc__.split('\n\n')[0])
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument('--csv', help='samples with header x,y,z (or x,y with --planar)')
    source.add_argument('--bag', help='a bag with sensor_msgs/MagneticField (orientus_driver imu/mag, tesla)')
    parser.add_argument('--topic', default='/imu/mag')
    parser.add_argument('--planar', action='store_true', help='fit the horizontal ellipse only (chair turning)')
    parser.add_argument('--min-coverage', type=float, metavar='PERCENT',
                        help='share of the sphere of directions (default 50) or, with --planar, of a full turn '
                             '(default 75) the samples should cover; below it the fit is kept, with a warning, '
                             'only if its residual field-magnitude spread is at most 2%%')
    parser.add_argument('--unit', choices=sorted(TESLA_PER_UNIT), help='the samples\' unit (bags: tesla)')
    parser.add_argument('--output', default='magcal.yaml')
    parser.add_argument('--plot', help='PNG of raw and corrected samples (default: next to --output)')
    parser.add_argument('--send', metavar='PORT', help='write the calibration into the Orientus on PORT (packet 189)')
    parser.add_argument('--baud', type=int, default=115200)
    arguments = parser.parse_args(argv)
    unit = arguments.unit or 'tesla'
    if arguments.min_coverage is not None and not 0.0 <= arguments.min_coverage <= 100.0:
        print('magcal: --min-coverage must be a percentage in [0, 100], got %g' % arguments.min_coverage,
              file=sys.stderr)
        return 2
    min_coverage = None if arguments.min_coverage is None else arguments.min_coverage / 100.0
    try:
        raw = read_csv(arguments.csv, arguments.planar) if arguments.csv else read_bag(arguments.bag, arguments.topic)
        result = calibrate(raw, planar=arguments.planar, min_coverage=min_coverage)
    except (CalibrationError, OSError) as error:
        print('magcal: %s' % error, file=sys.stderr)
        return 2
    for warning in result['warnings']:
        print('magcal: warning: %s' % warning, file=sys.stderr)
    result['unit'] = unit
    print('hard iron %s %s; soft iron %s' % (np.round(result['hard_iron'], 9).tolist(), unit,
                                             np.round(result['soft_iron'], 5).tolist()))
    print('field magnitude spread: %.3g %s (%.2f%%) before, %.3g %s (%.2f%%) after; %d samples, %d not finite, '
          'coverage %.0f%%' % (result['magnitude_std_before'], unit, 100 * result['magnitude_relative_spread_before'],
                               result['magnitude_std_after'], unit, 100 * result['magnitude_relative_spread_after'],
                               result['samples'], result['rejected_not_finite'], 100 * result['coverage']))
    write_yaml(arguments.output, result)
    finite = raw[np.all(np.isfinite(raw), axis=1)]
    plot_path = arguments.plot or arguments.output.rsplit('.', 1)[0] + '.png'
    plot(plot_path, finite, result)
    print('wrote %s and %s' % (arguments.output, plot_path))
    if arguments.send:
        try:
            hard, soft = device_values(result, unit)
            send_to_device(arguments.send, arguments.baud, hard, soft)
        except (CalibrationError, OSError) as error:
            print('magcal: sending to %s failed: %s' % (arguments.send, error), file=sys.stderr)
            return 3
        print('the Orientus on %s acknowledged the calibration and sent it back unchanged' % arguments.send)
    return 0
