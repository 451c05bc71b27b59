"""`rosrun wheelchair_localization check_devices`: which serial port carries which of the chair's
devices. Opens each port it can see (or the ones named), listens at each device's baud rates, names
each device by the checksummed frames of its protocol (device_identification), prints a table and the
launch arguments that would use them, and exits 1 when one of the devices asked for is missing. It
writes nothing to any port unless --configure is given (then it asks the Orientus for its device
information and switches a BU-353 left in SiRF binary mode back to NMEA). No ROS master needed.
"""
import argparse
import glob
import os
import sys
import time

import serial

from wheelchair_localization.bringup import device_identification as ident
from wheelchair_localization.protocols import anpp, nmea

STABLE_NAMES = {ident.ENCODERS: '/dev/wheelchair/encoders', ident.IMU: '/dev/wheelchair/imu',
                ident.GPS: '/dev/wheelchair/gps'}
LAUNCH_ARGUMENTS = {ident.ENCODERS: 'encoder_port', ident.IMU: 'imu_port', ident.GPS: 'gps_port'}
DEFAULT_PATTERNS = ('/dev/ttyUSB*', '/dev/ttyACM*', '/dev/wheelchair/*')


def discover(patterns=DEFAULT_PATTERNS):
    """Ports matching the patterns, one per device node (a stable name is listed as an alias of the
    node it leads to)."""
    by_node = {}
    for pattern in patterns:
        for path in sorted(glob.glob(pattern)):
            node = os.path.realpath(path)
            by_node.setdefault(node, []).append(path)
    ports = []
    for node, names in sorted(by_node.items()):
        plain = [n for n in names if os.path.realpath(n) == n] or [names[0]]
        ports.append((plain[0], sorted(set(names) - {plain[0]})))
    return ports


# The binary devices' rate first, then the NMEA rates (115200 not twice).
BAUDS_TO_TRY = ident.BINARY_BAUDS + tuple(b for b in ident.NMEA_BAUDS if b not in ident.BINARY_BAUDS)


def listen(port, baud, duration_s, configure, clock=time.monotonic):
    """What one port says at one baud rate over duration_s: (identification or None, sniffer)."""
    sniffer = ident.ProtocolSniffer()
    with serial.Serial(port, baud, timeout=0.05, exclusive=True) as line:
        line.reset_input_buffer()  # what waited in the buffer was received at the previous baud rate
        start = clock()
        asked = False
        while clock() - start < duration_s:
            sniffer.feed(line.read(max(1, line.in_waiting)))
            found = sniffer.identify(clock() - start)
            if configure and not asked and found is not None:
                asked = True
                if found.device == ident.IMU and sniffer.device_information is None:
                    line.write(anpp.encode_request([anpp.ID_DEVICE_INFORMATION]))
                elif found.device == ident.GPS and found.evidence.startswith('SiRF binary'):
                    line.write(nmea.sirf_switch_to_nmea_command(ident.EXPECTED_BAUD[ident.GPS]))
        return sniffer.identify(duration_s), sniffer


def check_port(port, bauds, duration_s, configure):
    row = dict(port=port, device='', baud='', evidence='', rate_hz=0.0, errors=0, note='')
    heard = []
    for baud in bauds:
        try:
            found, sniffer = listen(port, baud, duration_s, configure)
        except serial.SerialException as error:
            text = str(error)
            if 'lock' in text.lower():
                row['evidence'] = 'busy: another process holds it (stop the drivers first)'
            elif 'ermission' in text:
                row['evidence'] = 'no permission: join the dialout group (see docs/bringup.md)'
            else:
                row['evidence'] = 'cannot open: %s' % text
            return row
        if found is not None and found.device == ident.GPS and found.evidence.startswith('SiRF binary') and configure:
            found, sniffer = listen(port, ident.EXPECTED_BAUD[ident.GPS], duration_s, False)
            baud = ident.EXPECTED_BAUD[ident.GPS]
        if found is not None:
            row.update(device=found.device, baud=baud, evidence=found.evidence, rate_hz=found.rate_hz,
                       errors=found.errors)
            if baud != ident.EXPECTED_BAUD[found.device]:
                row['note'] = 'not the usual %d baud' % ident.EXPECTED_BAUD[found.device]
            return row
        heard.append((baud, sniffer.bytes_seen))
    tried = '/'.join(str(baud) for baud, _ in heard)
    loudest = max(heard, key=lambda entry: entry[1])
    if loudest[1] == 0:
        row['evidence'] = 'silent at %s baud' % tried
    else:
        row['evidence'] = 'no valid frame at %s baud (%d bytes at %d)' % (tried, loudest[1], loudest[0])
    return row


def launch_command(found, launch_file):
    arguments = ['%s:=%s' % (LAUNCH_ARGUMENTS[d], found[d]['port']) for d in ident.DEVICES if d in found]
    gps = found.get(ident.GPS)
    if gps is not None and gps['baud'] != ident.EXPECTED_BAUD[ident.GPS]:
        arguments.append('gps_baud:=%d' % gps['baud'])
    return 'roslaunch wheelchair_localization %s %s' % (launch_file, ' '.join(arguments))


def format_table(rows):
    header = ('port', 'device', 'baud', 'evidence', 'rate', 'errors')
    lines = [header]
    for row in rows:
        port = row['port'] + (' (%s)' % ', '.join(row['aliases']) if row.get('aliases') else '')
        device = ident.DEVICE_NAMES.get(row['device'], '-') if row['device'] else '-'
        evidence = row['evidence'] + ('; %s' % row['note'] if row['note'] else '')
        found = bool(row['device'])
        lines.append((port, device, str(row['baud'] or '-'), evidence, '%.1f/s' % row['rate_hz'] if found else '-',
                      str(row['errors']) if found else '-'))
    widths = [max(len(line[i]) for line in lines) for i in range(len(header) - 1)]
    return '\n'.join('  '.join(cell.ljust(width) for cell, width in zip(line[:-1], widths)) + '  ' + line[-1]
                     for line in lines)


def main(argv=None):
    parser = argparse.ArgumentParser(prog='check_devices', description=__doc__.split('\n\n')[0])
    parser.add_argument('ports', nargs='*', help='ports to check (default: %s)' % ' '.join(DEFAULT_PATTERNS))
    parser.add_argument('--listen', type=float, default=2.5, metavar='S',
                        help='seconds to listen at each baud rate (default 2.5: the GPS sends once a second)')
    parser.add_argument('--require', default=','.join(ident.DEVICES),
                        help='devices that must be found (default encoders,imu,gps; indoors: encoders,imu)')
    parser.add_argument('--configure', action='store_true',
                        help='may write to the devices: ask the Orientus for its device id, switch a BU-353 '
                             'in SiRF binary mode to NMEA')
    args = parser.parse_args(argv)
    required = [d.strip() for d in args.require.split(',') if d.strip()]
    unknown = [d for d in required if d not in ident.DEVICES]
    if unknown or not args.listen > 0:
        parser.error('--require takes %s; --listen a positive number of seconds' % ','.join(ident.DEVICES))
    ports = [(p, []) for p in args.ports] if args.ports else discover()
    if not ports:
        print('check_devices: no serial ports (%s); are the devices plugged in?' % ' '.join(DEFAULT_PATTERNS))
    rows = []
    for port, aliases in ports:
        row = check_port(port, BAUDS_TO_TRY, args.listen, args.configure)
        row['aliases'] = aliases
        rows.append(row)
        sys.stdout.flush()
    found = {}
    for row in rows:
        if row['device'] and row['device'] not in found:
            found[row['device']] = row
        elif row['device']:
            row['note'] = (row['note'] + '; ' if row['note'] else '') + 'a second %s' % row['device']
    print(format_table(rows))
    missing = [d for d in required if d not in found]
    for device in ident.DEVICES:
        row = found.get(device)
        if row is not None and STABLE_NAMES[device] not in row['aliases']:
            print('%s is on %s without its stable name %s: tools/install-udev-rules (docs/bringup.md)' % (
                ident.DEVICE_NAMES[device], row['port'], STABLE_NAMES[device]))
    print('')
    print(launch_command(found, 'outdoor.launch' if ident.GPS in found else 'indoor.launch'))
    if missing:
        print('check_devices: missing: %s' % ', '.join(ident.DEVICE_NAMES[d] for d in missing))
        return 1
    return 0


if __name__ == '__main__':
    sys.exit(main())
