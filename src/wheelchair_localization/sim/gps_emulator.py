"""An emulated GlobalSat BU-353 (SiRF Star IV): once a second GGA, GSA, RMC and
VTG, as the receiver prints them, carrying the antenna's true position plus a
time-correlated error (Gauss-Markov, metres over minutes), white noise,
multipath jumps and outages under obstruction. Geodetic positions come from
GeographicLib's geodesic (no hand-written projection). ROS-free.
"""
import datetime
import math

import numpy as np
from geographiclib.geodesic import Geodesic

from wheelchair_localization.sim.error_models import EventProcess, GaussMarkov

KNOTS_PER_MPS = 3600.0 / 1852.0
GEOID_SEPARATION_M = 37.4  # illustrative; the driver adds it back to get the ellipsoid height
SATELLITES_OPEN = (2, 5, 7, 9, 13, 15, 18, 20, 26, 29)
SATELLITES_OBSTRUCTED = (5, 13, 15, 20, 29)


def nmea_sentence(body):
    checksum = 0
    for character in body.encode('ascii'):
        checksum ^= character
    return '$%s*%02X\r\n' % (body, checksum)


def _degrees_minutes(value_deg, degree_digits, positive, negative):
    """NMEA's dddmm.mmmm with SiRF's four decimals of minutes, and the hemisphere letter."""
    hemisphere = positive if value_deg >= 0 else negative
    degrees, minutes = divmod(abs(value_deg) * 60.0, 60.0)
    minutes = round(minutes, 4)
    if minutes >= 60.0:
        degrees, minutes = degrees + 1, 0.0
    return '%0*d%07.4f' % (degree_digits, degrees, minutes), hemisphere


def _latitude(latitude_deg):
    return _degrees_minutes(latitude_deg, 2, 'N', 'S')


def _longitude(longitude_deg):
    return _degrees_minutes(longitude_deg, 3, 'E', 'W')


class Bu353Emulator(object):
    def __init__(self, errors, rng, origin, utc_start=datetime.datetime(2026, 12, 14, 1, 0, 0)):
        self.errors = errors
        self.rng = rng
        self.origin = origin
        self.utc_start = utc_start
        self.correlated = GaussMarkov(errors.correlated_std_m, errors.correlated_time_constant_s, rng, size=3)
        self.outage = EventProcess(errors.outage_duration_s, rng)
        jump = errors.multipath_jump_m

        def make_jump(generator):
            angle = generator.uniform(0.0, 2.0 * math.pi)
            size = generator.uniform(*jump)
            return np.array([size * math.cos(angle), size * math.sin(angle), 0.5 * size])
        self.multipath = EventProcess(errors.multipath_duration_s, rng, make_jump)
        self.hdop_wander = GaussMarkov(0.15, 60.0, rng)
        self.next_epoch_s = 1.0  # first fix a second after power-up
        self.no_fix_until_s = -1.0
        self.fixes = 0
        self.outage_epochs = 0
        self.cold_start_epochs = 0
        self.last_error_enu_m = np.zeros(3)
        self.held_course_deg = None
        self.held_position_enu_m = None  # static navigation's pinned (reported) antenna position
        self.static_epochs = 0

    def cold_start(self, until_s):
        """The receiver has lost its almanac and ephemeris: no-fix epochs until route time until_s."""
        self.no_fix_until_s = max(self.no_fix_until_s, until_s)

    def update(self, dt_s, obstructed):
        GaussMarkov.step_all((self.correlated, self.hdop_wander), dt_s, self.rng)
        self.outage.step(dt_s, self.errors.outage_rate_per_s if obstructed else 0.0)
        self.multipath.step(dt_s, self.errors.multipath_rate_per_s * (4.0 if obstructed else 1.0))

    def epoch_due(self, t_s):
        """Whether output(t_s, ...) prints an epoch (the next is due by route time t_s)."""
        return t_s + 1e-9 >= self.next_epoch_s

    def output(self, t_s, antenna_enu_m, velocity_enu_mps, obstructed):
        data = ''
        while self.epoch_due(t_s):
            data += self._epoch(self.next_epoch_s, antenna_enu_m, velocity_enu_mps, obstructed)
            self.next_epoch_s += 1.0
        return data.encode('ascii')

    def _epoch(self, epoch_s, antenna_enu_m, velocity_enu_mps, obstructed):
        utc = self.utc_start + datetime.timedelta(seconds=epoch_s)
        clock = utc.strftime('%H%M%S') + '.000'
        date = utc.strftime('%d%m%y')
        cold = epoch_s < self.no_fix_until_s
        if cold or self.outage.value is not None:
            if cold:
                self.cold_start_epochs += 1
            else:
                self.outage_epochs += 1
            return ''.join(nmea_sentence(body) for body in (
                'GPGGA,%s,,,,,0,00,,,M,,M,,0000' % clock, 'GPGSA,A,1,,,,,,,,,,,,,,,',
                'GPRMC,%s,V,,,,,,,%s,,,N' % (clock, date), 'GPVTG,,T,,M,,N,,K,N'))
        hdop = max(0.6, (self.errors.hdop_obstructed if obstructed else self.errors.hdop_open) +
                   float(self.hdop_wander.value[0]))
        error = self.correlated.value * np.array([1.0, 1.0, self.errors.vertical_factor]) + \
            self.rng.normal(0.0, self.errors.white_std_m, 3) * np.array([1.0, 1.0, self.errors.vertical_factor])
        error *= hdop / self.errors.hdop_open
        if self.multipath.value is not None:
            error = error + self.multipath.value
        self.last_error_enu_m = error
        reported_enu_m = np.asarray(antenna_enu_m) + error
        true_speed_mps = math.hypot(*velocity_enu_mps[:2])
        static = true_speed_mps < self.errors.static_speed_threshold_mps
        if static:
            self.static_epochs += 1
            if self.held_position_enu_m is None:
                self.held_position_enu_m = reported_enu_m
            reported_enu_m = self.held_position_enu_m
        else:
            self.held_position_enu_m = None
        east, north, up = reported_enu_m
        geodesic = Geodesic.WGS84.Direct(self.origin.latitude_deg, self.origin.longitude_deg,
                                         math.degrees(math.atan2(east, north)), math.hypot(east, north))
        latitude, north_south = _latitude(geodesic['lat2'])
        longitude, east_west = _longitude(geodesic['lon2'])
        altitude_msl = self.origin.altitude_m + up
        satellites = SATELLITES_OBSTRUCTED if obstructed else SATELLITES_OPEN
        vdop = 1.6 * hdop
        pdop = math.hypot(hdop, vdop)
        # Noise on the velocity vector, not on the speed: unbiased while moving, a small positive speed
        # when still (a receiver's speed is the length of its Doppler velocity).
        noise = self.rng.normal(0.0, self.errors.velocity_noise_std_mps, 2)
        east_mps, north_mps = np.asarray(velocity_enu_mps[:2]) + noise
        speed = math.hypot(east_mps, north_mps)
        course = math.degrees(math.atan2(east_mps, north_mps)) % 360.0
        if static:
            course = self.held_course_deg if self.held_course_deg is not None else course
            if self.errors.static_zero_speed_probability > 0.0 and \
                    self.rng.random() < self.errors.static_zero_speed_probability:
                speed = 0.0
        self.held_course_deg = course
        self.fixes += 1
        sats = ','.join('%02d' % s for s in satellites) + ',' * (12 - len(satellites))
        return ''.join(nmea_sentence(body) for body in (
            'GPGGA,%s,%s,%s,%s,%s,1,%02d,%.1f,%.1f,M,%.1f,M,,0000' % (
                clock, latitude, north_south, longitude, east_west, len(satellites), hdop, altitude_msl,
                GEOID_SEPARATION_M),
            'GPGSA,A,3,%s,%.1f,%.1f,%.1f' % (sats, pdop, hdop, vdop),
            'GPRMC,%s,A,%s,%s,%s,%s,%.2f,%.2f,%s,,,A' % (clock, latitude, north_south, longitude, east_west,
                                                         speed * KNOTS_PER_MPS, course, date),
            'GPVTG,%.2f,T,,M,%.2f,N,%.2f,K,A' % (course, speed * KNOTS_PER_MPS, speed * 3.6)))
