import json
import math

import pynmea2
import pytest

from wheelchair_localization.gps.fix_assembly import (COVARIANCE_TYPE_DIAGONAL_KNOWN, STATUS_FIX, STATUS_NO_FIX,
                                                      STATUS_SBAS_FIX, Fix, FixAssembler, GpsTime, Velocity)
from wheelchair_localization.protocols.nmea import NmeaStreamParser, sirf_switch_to_nmea_command
from wheelchair_localization.shared_data import shared_data_file


def sentence(body):
    return '$%s*%02X\r\n' % (body, pynmea2.NMEASentence.checksum(body))


def records(lines):
    parser, assembler = NmeaStreamParser(), FixAssembler()
    found = []
    for s in parser.feed(''.join(lines).encode('ascii')):
        found += assembler.feed(s)
    return found


def test_every_gpsd_fix_of_the_real_bu353_capture_is_reproduced():
    path, reason = shared_data_file('nmea', 'bu353s4.log.chk')
    if path is None:
        pytest.skip(reason)
    parser, assembler = NmeaStreamParser(), FixAssembler()
    last_fix = None
    compared = 0
    with open(path, 'rb') as check:
        for line in check:
            if line.startswith(b'{'):
                report = json.loads(line.decode('ascii'))
                if report['class'] == 'TPV' and 'lat' in report:
                    assert last_fix is not None
                    assert abs(last_fix.latitude_deg - report['lat']) < 1e-7
                    assert abs(last_fix.longitude_deg - report['lon']) < 1e-7
                    assert abs(last_fix.altitude_m - report['altHAE']) < 0.01
                    compared += 1
                continue
            for s in parser.feed(line):
                for record in assembler.feed(s):
                    if isinstance(record, Fix):
                        assert record.status == STATUS_FIX
                        last_fix = record
    assert compared == 27  # every TPV of the capture that carries a position
    assert parser.bad_checksums == 0


def test_an_epoch_whose_gga_is_spliced_gets_its_fix_from_rmc_as_gpsd_reports_it():
    log_path, reason = shared_data_file('nmea', 'bu353s4.log')
    check_path, check_reason = shared_data_file('nmea', 'bu353s4.log.chk')
    if log_path is None or check_path is None:
        pytest.skip(reason or check_reason)
    with open(log_path, 'rb') as log:
        lines = log.read().split(b'\n')
    # Every fifth GGA loses its end and runs into the next line, as when a byte is dropped: its
    # checksum cannot match, and the line is counted as spliced.
    broken = []
    gga_seen = 0
    for index, line in enumerate(lines):
        if line.startswith(b'$GPGGA'):
            gga_seen += 1
            if gga_seen % 5 == 3:
                broken.append(line.split(b',')[1].decode('ascii'))
                lines[index] = line[:30]
                lines[index + 1] = lines[index] + lines[index + 1]
                lines[index] = b''
    parser, assembler = NmeaStreamParser(), FixAssembler()
    fixes = []
    for s in parser.feed(b'\n'.join(lines)):
        fixes += [r for r in assembler.feed(s) if isinstance(r, Fix)]
    assert len(broken) >= 5 and parser.spliced_lines >= len(broken)
    by_time = {}
    for fix in fixes:
        assert fix.gga_time not in by_time, 'an epoch reported twice'
        by_time[fix.gga_time] = fix
    # gpsd's positions, epoch by epoch (its TPV follows the sentences of each epoch).
    expected = {}
    with open(check_path, 'rb') as check:
        for line in check:
            if line.startswith(b'{'):
                report = json.loads(line.decode('ascii'))
                if report['class'] == 'TPV' and 'lat' in report:
                    expected[report.get('time', len(expected))] = report
    from_rmc = [fix for fix in fixes if fix.source == 'RMC']
    assert len(from_rmc) == len(broken) == assembler.fixes_without_gga
    for fix in from_rmc:
        assert fix.gga_time.strftime('%H%M%S.000') in broken
        assert fix.status == STATUS_FIX
        # The last DOP seen (GSA 1.1) times the UERE, approximated; the last GGA's height.
        assert fix.covariance[0] == pytest.approx((1.1 * 4.0) ** 2)
        assert fix.covariance_type == 1
        assert math.isfinite(fix.altitude_m)
        assert any(abs(fix.latitude_deg - r['lat']) < 1e-7 and abs(fix.longitude_deg - r['lon']) < 1e-7
                   for r in expected.values())


def test_rmc_and_gll_fall_back_only_when_the_receiver_sends_gga_first():
    gga = 'GPGGA,%s,4807.038,N,01131.000,E,1,08,0.9,545.4,M,46.9,M,,'
    rmc = 'GPRMC,%s,A,4807.040,N,01131.000,E,0.0,0.0,230394,,,%s'
    gll = 'GPGLL,4807.041,N,01131.000,E,%s,A,%s'
    # GGA first (as the BU-353): an epoch with only GLL and RMC is reported once, from the first of them.
    found = [r for r in records([sentence(gga % '120000'), sentence(rmc % ('120000', 'A')),
                                 sentence(gll % ('120001', 'D')), sentence(rmc % ('120001', 'D')),
                                 sentence(gga % '120002')]) if isinstance(r, Fix)]
    assert [(f.source, f.status) for f in found] == [('GGA', STATUS_FIX), ('GLL', STATUS_SBAS_FIX), ('GGA', STATUS_FIX)]
    assert found[1].altitude_m == pytest.approx(545.4 + 46.9)
    assert found[1].covariance[0] == pytest.approx((0.9 * 3.0) ** 2)  # the last GGA's HDOP, SBAS UERE
    # A receiver whose RMC comes before its GGA: never twice for one epoch, and then GGA only.
    found = [r for r in records([sentence(rmc % ('130000', 'A')), sentence(gga % '130000'),
                                 sentence(rmc % ('130001', 'A')), sentence(gga % '130001')]) if isinstance(r, Fix)]
    assert [f.source for f in found] == ['RMC', 'GGA']
    # An invalid RMC of an epoch without GGA says there is no fix; an estimated (dead-reckoning) mode too.
    found = [r for r in records([sentence(gga % '140000'), sentence(rmc % ('140000', 'A')),
                                 sentence(rmc.replace(',A,', ',V,') % ('140001', 'N')),
                                 sentence(rmc % ('140002', 'E'))]) if isinstance(r, Fix)]
    assert [f.status for f in found] == [STATUS_FIX, STATUS_NO_FIX, STATUS_NO_FIX]
    assert all(math.isnan(f.latitude_deg) for f in found[1:])


def test_real_capture_raw_log_parses_with_nothing_rejected_but_comments():
    path, reason = shared_data_file('nmea', 'bu353s4.log')
    if path is None:
        pytest.skip(reason)
    parser = NmeaStreamParser()
    with open(path, 'rb') as log:
        parsed = parser.feed(log.read())
    assert parser.bad_checksums == 0 and parser.parse_errors == 0 and parser.non_ascii_lines == 0
    assert parser.garbage_lines == 6  # the capture's '#' header
    assert {s.sentence_type for s in parsed} == {'GGA', 'GSA', 'RMC'}


def test_covariance_from_hdop_and_vdop_and_gst_wins():
    found = records([sentence('GPGSA,A,3,17,28,06,01,30,20,26,13,,,,,1.8,1.1,1.5'),
                     sentence('GPGGA,030719.000,3747.0873,S,17518.8938,E,2,08,1.1,59.9,M,23.7,M,,0000')])
    fix = found[0]
    assert fix.status == STATUS_SBAS_FIX
    assert fix.covariance[0] == pytest.approx((1.1 * 3.0) ** 2)
    assert fix.covariance[8] == pytest.approx((1.5 * 3.0) ** 2)
    found = records([sentence('GPGST,030719.000,2.1,1.5,1.2,45.0,1.4,1.3,2.5'),
                     sentence('GPGGA,030719.000,3747.0873,S,17518.8938,E,1,08,1.1,59.9,M,23.7,M,,0000')])
    fix = found[0]
    assert fix.covariance_type == COVARIANCE_TYPE_DIAGONAL_KNOWN
    assert fix.covariance[0] == pytest.approx(1.3 ** 2) and fix.covariance[4] == pytest.approx(1.4 ** 2)
    assert fix.covariance[8] == pytest.approx(2.5 ** 2)


@pytest.mark.parametrize('gga', [
    'GPGGA,030719.000,,,,,0,00,,,M,,M,,',
    'GPGGA,030719.000,3747.0873,S,17518.8938,E,0,00,99.9,59.9,M,23.7,M,,',
    'GPGGA,030719.000,3747.0873,S,17518.8938,E,1,08,,59.9,M,23.7,M,,0000',
    'GPGGA,030719.000,,,,,1,08,1.1,59.9,M,23.7,M,,0000',
    'GPGGA,030719.000,3747.0873,S,17518.8938,E,6,08,1.1,59.9,M,23.7,M,,0000',
])
def test_no_fix_is_never_a_position(gga):
    (fix,) = records([sentence(gga)])
    assert fix.status == STATUS_NO_FIX
    assert math.isnan(fix.latitude_deg)


def test_velocity_east_north_and_course_ignored_when_slow():
    found = records([sentence('GPRMC,030720.000,A,3747.0875,S,17518.8938,E,10.0,90.0,311214,,,A'),
                     sentence('GPVTG,180.0,T,,M,1.0,N,1.852,K,A'),
                     sentence('GPRMC,030721.000,A,3747.0875,S,17518.8938,E,0.2,45.0,311214,,,A')])
    fast, time, south, slow = [r for r in found if isinstance(r, (Velocity, GpsTime))][:4]
    assert fast.east_mps == pytest.approx(10 * 1852 / 3600) and abs(fast.north_mps) < 1e-9
    assert time.unix_time_s == pytest.approx(1419995240.0)
    assert south.north_mps == pytest.approx(-0.5144, abs=1e-4)
    assert not slow.course_known and slow.east_mps == 0.0
    assert slow.variance_m2ps2 > (0.2 * 1852 / 3600) ** 2


def test_what_real_receivers_send_is_counted_not_raised():
    good = sentence('GNGGA,030719.000,3747.0873,S,17518.8938,E,1,08,1.1,59.9,M,23.7,M,,0000')
    stream = (b'$GPGGA,030719.000,3747.0873,S,17518.8938,E,1,08,1.1,59.9,M,23.7,M,,0000*00\r\n'  # bad checksum
              b'$PSRF150,1*3E\r\n'  # proprietary
              b'$GPGGA,0307\xff\xfe19.000*12\r\n'  # non-ASCII
              b'$GPRMC,0307' + good.encode() +  # spliced: a truncated RMC, then a whole GGA
              b'\xa0\xa2\x00\x02\x02\x00\x00\x02\xb0\xb3\r\n'  # SiRF binary
              + sentence('GPGSV,3,1,12,17,72,207,32').encode()  # not used
              + b'x' * 300 + b'\r\n' + good.encode())
    parser = NmeaStreamParser()
    parsed = parser.feed(stream)
    assert [s.talker for s in parsed] == ['GN', 'GN']
    assert parser.bad_checksums == 1 and parser.proprietary == 1 and parser.non_ascii_lines == 1
    assert parser.spliced_lines == 1 and parser.sirf_binary == 1 and parser.overlong_lines == 1
    assert parser.other_talkers == 2 and parser.ignored == 1


def test_sirf_switch_to_nmea_frame():
    command = sirf_switch_to_nmea_command(4800)
    assert command[:2] == b'\xa0\xa2' and command[-2:] == b'\xb0\xb3'
    length = int.from_bytes(command[2:4], 'big')
    payload = command[4:4 + length]
    assert length == 24 and payload[0] == 129
    assert int.from_bytes(payload[-2:], 'big') == 4800
    assert int.from_bytes(command[4 + length:6 + length], 'big') == sum(payload) & 0x7FFF
