"""From NMEA sentences to fixes, velocities and times, with honest covariance.

A fix is made at each GGA. Its horizontal standard deviation per axis is HDOP
times the user equivalent range error (UERE) of its fix quality; the vertical one
is VDOP (from the epoch's GSA) times the UERE, or twice the horizontal when no
GSA came. A GST of the same epoch gives measured per-axis deviations, which win.
Altitude is height above the WGS-84 ellipsoid: GGA altitude (above the geoid)
plus the geoid separation. A GGA without a fix gives status NO_FIX and NaN
position: never a stale position presented as a fix.

An epoch whose GGA is missing or broken (a spliced line, a bad checksum) still
has a position when its RMC or GLL is good, as gpsd reports it: the fix is then
made from that sentence, its status from the RMC status or GLL mode, its
covariance from the last DOP seen (the epoch's GSA, else the last GGA), its
altitude the last GGA's, and it is marked with its source. That happens only
for a receiver that sends its GGA before its RMC and GLL (learnt from the
epochs it sends; the BU-353 does), or one that sends no GGA at all, so that an
epoch is never reported twice. ROS-free.
"""
import calendar
import datetime
import math
from collections import namedtuple

# sensor_msgs/NavSatStatus and NavSatFix constants, repeated so this module needs no ROS.
STATUS_NO_FIX, STATUS_FIX, STATUS_SBAS_FIX, STATUS_GBAS_FIX = -1, 0, 1, 2
COVARIANCE_TYPE_UNKNOWN, COVARIANCE_TYPE_APPROXIMATED, COVARIANCE_TYPE_DIAGONAL_KNOWN = 0, 1, 2

# source: the sentence the position came from, 'GGA', or 'RMC' / 'GLL' for an epoch without a good GGA.
Fix = namedtuple('Fix', 'status latitude_deg longitude_deg altitude_m covariance covariance_type gga_time source')
Velocity = namedtuple('Velocity', 'east_mps north_mps speed_mps variance_m2ps2 course_known')
GpsTime = namedtuple('GpsTime', 'unix_time_s')


class UereTable(object):
    """UERE (m, one sigma per axis at DOP 1) per GGA fix quality."""

    def __init__(self, gps_m=4.0, sbas_m=3.0, rtk_float_m=0.5, rtk_fixed_m=0.05):
        self.by_quality = {1: gps_m, 2: sbas_m, 3: gps_m, 4: rtk_fixed_m, 5: rtk_float_m}


# GGA fix quality -> NavSatStatus. 6 (dead reckoning), 7 (manual), 8 (simulator) are not fixes.
_STATUS_BY_QUALITY = {1: STATUS_FIX, 2: STATUS_SBAS_FIX, 3: STATUS_FIX, 4: STATUS_GBAS_FIX, 5: STATUS_GBAS_FIX}
# The NMEA 2.3 mode indicator of RMC and GLL -> the GGA quality it corresponds to (A autonomous,
# D differential, R RTK fixed, F RTK float; E estimated, M manual, S simulator and N are not fixes).
_QUALITY_BY_MODE = {'A': 1, 'D': 2, 'P': 1, 'R': 4, 'F': 5}
# Without a DOP seen yet, an RMC or GLL fix is taken at this HDOP (a poor but usable sky).
_HDOP_WITHOUT_DOP = 5.0


def _mode_of(sentence, index):
    """The NMEA 2.3 mode indicator at data[index], or None for older receivers that send none."""
    data = getattr(sentence, 'data', [])
    mode = data[index].strip() if len(data) > index else ''
    return mode[:1] or None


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
        self.forget_receiver()
        self.fixes = 0
        self.no_fixes = 0
        self.invalid_fixes = 0
        self.fixes_without_gga = 0

    def forget_receiver(self):
        """On every (re)connect: what was learnt of the receiver and its last epoch may not hold for the
        device that is there now."""
        self._gsa_vdop = None
        self._gsa_hdop = None
        self._gga_hdop = None
        self._gga_height_m = float('nan')
        self._gst = None
        self._last_fix_time = None  # the UTC time of the epoch last reported (any source)
        self._gga_seen = False
        # Learnt from the stream: True once a GGA came before an RMC/GLL of its epoch, False once after.
        self._gga_first = None
        self._last_gga_time = None
        self._fallback_time = None

    def feed(self, sentence):
        """Returns a list of Fix, Velocity and GpsTime records made by this sentence."""
        kind = sentence.sentence_type
        if kind == 'GGA':
            return self._gga(sentence)
        if kind == 'GSA':
            fixed = str(sentence.mode_fix_type) in ('2', '3')
            self._gsa_vdop = _float_or_none(sentence.vdop) if fixed else None
            self._gsa_hdop = _float_or_none(sentence.hdop) if fixed else None
            return []
        if kind == 'GLL':
            fix = self._fallback(sentence, sentence.status == 'A', _mode_of(sentence, 6))
            return [fix] if fix is not None else []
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

    def _no_fix(self, sentence, source='GGA'):
        nan = float('nan')
        return Fix(STATUS_NO_FIX, nan, nan, nan, (0.0,) * 9, COVARIANCE_TYPE_UNKNOWN, sentence.timestamp, source)

    def _gga(self, gga):
        self._gga_seen = True
        self._last_gga_time = gga.timestamp
        if self._fallback_time is not None and self._fallback_time == gga.timestamp:
            # This receiver's GGA comes after its RMC/GLL: the epoch was reported already, and from now
            # on only the GGA makes fixes.
            self._gga_first = False
            return []
        fix = self._fix(gga)
        self._last_fix_time = gga.timestamp
        return [fix]

    def _fallback(self, sentence, valid, mode):
        """A fix from RMC or GLL for an epoch whose GGA did not come, or None."""
        time = sentence.timestamp
        if time is None:
            return None
        if self._last_gga_time is not None and self._last_gga_time == time:
            if self._gga_first is None:
                self._gga_first = True
            return None  # the epoch's GGA came first and made its fix (or said there was none)
        if self._gga_seen and self._gga_first is not True:
            return None  # not yet known that this receiver's GGA comes first: it may still come
        if self._last_fix_time is not None and self._last_fix_time == time:
            return None  # GLL and RMC of one epoch: one fix
        self._last_fix_time = self._fallback_time = time
        quality = _QUALITY_BY_MODE.get(mode, 0) if mode is not None else (1 if valid else 0)
        kind = sentence.sentence_type
        try:
            latitude, longitude = sentence.latitude, sentence.longitude
        except (TypeError, ValueError):
            latitude = longitude = None
        if not valid or quality == 0 or latitude is None or not sentence.lat or not sentence.lon or not (
                -90.0 <= latitude <= 90.0 and -180.0 <= longitude <= 180.0):
            self.no_fixes += 1
            return self._no_fix(sentence, kind)
        hdop = self._gsa_hdop if self._gsa_hdop is not None else self._gga_hdop
        uere_m = self.uere.by_quality[quality]
        horizontal_variance = ((hdop if hdop is not None else _HDOP_WITHOUT_DOP) * uere_m) ** 2
        vertical_variance = ((self._gsa_vdop * uere_m) ** 2 if self._gsa_vdop is not None
                             else 4.0 * horizontal_variance)
        self.fixes += 1
        self.fixes_without_gga += 1
        covariance = (horizontal_variance, 0.0, 0.0, 0.0, horizontal_variance, 0.0, 0.0, 0.0, vertical_variance)
        return Fix(_STATUS_BY_QUALITY[quality], latitude, longitude, self._gga_height_m, covariance,
                   COVARIANCE_TYPE_APPROXIMATED, time, kind)

    def _fix(self, gga):
        try:
            quality = int(gga.gps_qual or 0)
        except (TypeError, ValueError):
            quality = 0
        status = _STATUS_BY_QUALITY.get(quality)
        hdop = _float_or_none(gga.horizontal_dil)
        if status is not None and hdop is not None:
            self._gga_hdop = hdop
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
        if altitude is not None:
            self._gga_height_m = height_m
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
        return Fix(status, latitude, longitude, height_m, covariance, covariance_type, gga.timestamp, 'GGA')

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
        fix = self._fallback(rmc, rmc.status == 'A', _mode_of(rmc, 11))
        records = [fix] if fix is not None else []
        if rmc.status != 'A':
            return records
        speed_knots = _float_or_none(rmc.spd_over_grnd)
        if speed_knots is not None:
            records.append(self._velocity(speed_knots * 1852.0 / 3600.0, _float_or_none(rmc.true_course)))
        if rmc.datestamp and rmc.timestamp:
            moment = datetime.datetime.combine(rmc.datestamp, rmc.timestamp)
            unix_s = calendar.timegm(moment.utctimetuple()) + moment.microsecond * 1e-6
            records.append(GpsTime(unix_s))
        return records
