"""From NMEA sentences to fixes, velocities and times, with honest covariance.

A fix is made at each GGA. Its horizontal standard deviation per axis is HDOP
times the user equivalent range error (UERE) of its fix quality; the vertical one
is VDOP (from the epoch's GSA) times the UERE, or twice the horizontal when no
GSA came. A GST of the same epoch gives measured per-axis deviations, which win.
Altitude is height above the WGS-84 ellipsoid: GGA altitude (above the geoid)
plus the geoid separation. A GGA without a fix gives status NO_FIX and NaN
position: never a stale position presented as a fix. ROS-free.
"""
import calendar
import datetime
import math
from collections import namedtuple

# sensor_msgs/NavSatStatus and NavSatFix constants, repeated so this module needs no ROS.
STATUS_NO_FIX, STATUS_FIX, STATUS_SBAS_FIX, STATUS_GBAS_FIX = -1, 0, 1, 2
COVARIANCE_TYPE_UNKNOWN, COVARIANCE_TYPE_APPROXIMATED, COVARIANCE_TYPE_DIAGONAL_KNOWN = 0, 1, 2

Fix = namedtuple('Fix', 'status latitude_deg longitude_deg altitude_m covariance covariance_type gga_time')
Velocity = namedtuple('Velocity', 'east_mps north_mps speed_mps variance_m2ps2 course_known')
GpsTime = namedtuple('GpsTime', 'unix_time_s')


class UereTable(object):
    """UERE (m, one sigma per axis at DOP 1) per GGA fix quality."""

    def __init__(self, gps_m=4.0, sbas_m=3.0, rtk_float_m=0.5, rtk_fixed_m=0.05):
        self.by_quality = {1: gps_m, 2: sbas_m, 3: gps_m, 4: rtk_fixed_m, 5: rtk_float_m}


# GGA fix quality -> NavSatStatus. 6 (dead reckoning), 7 (manual), 8 (simulator) are not fixes.
_STATUS_BY_QUALITY = {1: STATUS_FIX, 2: STATUS_SBAS_FIX, 3: STATUS_FIX, 4: STATUS_GBAS_FIX, 5: STATUS_GBAS_FIX}


def _float_or_none(value):
    try:
        number = float(value)
    except (TypeError, ValueError):
        return None
    return number if math.isfinite(number) else None


class FixAssembler(object):
    def __init__(self, uere=None, velocity_std_dev_mps=0.2, min_speed_for_course_mps=0.5):
        self.uere = uere or UereTable()
        self.velocity_std_dev_mps = velocity_std_dev_mps
        self.min_speed_for_course_mps = min_speed_for_course_mps
        self._gsa_vdop = None
        self._gst = None
        self.fixes = 0
        self.no_fixes = 0
        self.invalid_fixes = 0

    def feed(self, sentence):
        """Returns a list of Fix, Velocity and GpsTime records made by this sentence."""
        kind = sentence.sentence_type
        if kind == 'GGA':
            return [self._fix(sentence)]
        if kind == 'GSA':
            self._gsa_vdop = _float_or_none(sentence.vdop) if str(sentence.mode_fix_type) in ('2', '3') else None
            return []
        if kind == 'GST':
            self._gst = sentence
            return []
        if kind == 'RMC':
            return self._rmc(sentence)
        if kind == 'VTG':
            speed_kmh = _float_or_none(sentence.spd_over_grnd_kmph)
            if speed_kmh is None:
                return []
            return [self._velocity(speed_kmh / 3.6, _float_or_none(sentence.true_track))]
        return []

    def _no_fix(self, sentence):
        nan = float('nan')
        return Fix(STATUS_NO_FIX, nan, nan, nan, (0.0,) * 9, COVARIANCE_TYPE_UNKNOWN, sentence.timestamp)

    def _fix(self, gga):
        try:
            quality = int(gga.gps_qual or 0)
        except (TypeError, ValueError):
            quality = 0
        status = _STATUS_BY_QUALITY.get(quality)
        hdop = _float_or_none(gga.horizontal_dil)
        try:
            latitude, longitude = gga.latitude, gga.longitude
        except (TypeError, ValueError):
            latitude = longitude = None
        if status is None or not gga.lat or not gga.lon or hdop is None or latitude is None:
            if status is not None:
                self.invalid_fixes += 1  # says fix, but lacks position or HDOP
            self.no_fixes += 1
            return self._no_fix(gga)
        if not (-90.0 <= latitude <= 90.0 and -180.0 <= longitude <= 180.0):
            self.invalid_fixes += 1
            self.no_fixes += 1
            return self._no_fix(gga)
        altitude = _float_or_none(gga.altitude)
        separation = _float_or_none(gga.geo_sep)
        height_m = float('nan') if altitude is None else altitude + (separation or 0.0)
        uere_m = self.uere.by_quality[quality]
        horizontal_variance = (hdop * uere_m) ** 2
        vertical_variance = ((self._gsa_vdop * uere_m) ** 2 if self._gsa_vdop is not None
                             else 4.0 * horizontal_variance)
        covariance_type = COVARIANCE_TYPE_APPROXIMATED
        east_variance = north_variance = horizontal_variance
        gst = self._gst
        if gst is not None and gst.timestamp == gga.timestamp:
            deviations = [_float_or_none(v) for v in (gst.std_dev_longitude, gst.std_dev_latitude,
                                                      gst.std_dev_altitude)]
            if all(d is not None and d > 0 for d in deviations):
                east_variance, north_variance, vertical_variance = (d * d for d in deviations)
                covariance_type = COVARIANCE_TYPE_DIAGONAL_KNOWN
        self.fixes += 1
        covariance = (east_variance, 0.0, 0.0, 0.0, north_variance, 0.0, 0.0, 0.0, vertical_variance)
        return Fix(status, latitude, longitude, height_m, covariance, covariance_type, gga.timestamp)

    def _velocity(self, speed_mps, course_deg):
        variance = self.velocity_std_dev_mps ** 2
        if course_deg is None or speed_mps < self.min_speed_for_course_mps:
            # A stationary receiver's course is noise (the BU-353 freezes it): report
            # no direction, and the speed as uncertainty of both components.
            return Velocity(0.0, 0.0, speed_mps, variance + speed_mps ** 2, False)
        course_rad = math.radians(course_deg)
        return Velocity(speed_mps * math.sin(course_rad), speed_mps * math.cos(course_rad), speed_mps, variance,
                        True)

    def _rmc(self, rmc):
        if rmc.status != 'A':
            return []
        records = []
        speed_knots = _float_or_none(rmc.spd_over_grnd)
        if speed_knots is not None:
            records.append(self._velocity(speed_knots * 1852.0 / 3600.0, _float_or_none(rmc.true_course)))
        if rmc.datestamp and rmc.timestamp:
            moment = datetime.datetime.combine(rmc.datestamp, rmc.timestamp)
            unix_s = calendar.timegm(moment.utctimetuple()) + moment.microsecond * 1e-6
            records.append(GpsTime(unix_s))
        return records
