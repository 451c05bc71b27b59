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
