"""Scripted routes for the simulated chair, loaded from YAML (config/routes/).

A route is a list of segments, each `forward_m: d` (drive straight d metres,
negative reverses), `turn_deg: a` (turn on the spot, positive is
counter-clockwise), `arc_m: d` with `turn_deg: a` (drive d metres while turning
by a, on a circle: bends, S-bends and figure eights are arcs in turn) or
`pause_s: t` (stand still, as a rider does), optionally tagged with the ground
`surface` (smooth, carpet, brick) and the GPS sky view (`gps: open |
obstructed`); straights and arcs may lie on a slope, `grade_pct` rising
ahead (8.3 is a 1:12 ramp, negative descends) and `cross_slope_pct` rising to
the left, taken as a plane from the heading where the segment starts (turns
and pauses stay on the plane they are on), and may cap the chair's speed with
`speed_mps` (a doorway, a crowd). `repeat` drives the segment list several times. `start: {x_m, y_m,
yaw_deg}` places the chair in the world (ENU, yaw from east; default the
origin, facing east). ROS-free.
"""
import math
from collections import namedtuple

import yaml

SURFACES = ('smooth', 'carpet', 'brick')
GPS_VIEWS = ('open', 'obstructed')
ENVIRONMENTS = ('indoor', 'outdoor')

# kind 'forward' (m), 'turn' (rad), 'pause' (s) or 'arc' (m, turning by curvature_per_m rad per metre).
# grade and cross_slope: rise per metre ahead and to the left where the segment starts (forward and arc).
# speed_mps: a cap on the route's cruise speed along this segment (0: none).
Segment = namedtuple('Segment', 'kind amount surface gps_view curvature_per_m grade cross_slope speed_mps',
                     defaults=(0.0, 0.0, 0.0, 0.0))
MIN_ARC_RADIUS_M = 0.5  # a C300 turning about a point half a metre beside its axle centre
# Steeper than a C300 is rated to climb, and than any cross-slope a footpath is built with.
MAX_GRADE_PCT = 20.0
MAX_CROSS_SLOPE_PCT = 10.0
GeodeticOrigin = namedtuple('GeodeticOrigin', 'latitude_deg longitude_deg altitude_m')
StartPose = namedtuple('StartPose', 'x_m y_m yaw_rad')
Route = namedtuple('Route', 'name environment origin cruise_speed_mps turn_rate_radps segments start',
                   defaults=(StartPose(0.0, 0.0, 0.0),))

# Where an indoor route is on Earth does not matter, but the IMU's magnetic model needs a place.
DEFAULT_ORIGIN = GeodeticOrigin(-27.4975, 153.0137, 20.0)


class RouteError(ValueError):
    pass


def _number(mapping, key, default, minimum, maximum, where):
    value = mapping.get(key, default)
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value) \
            or not minimum <= value <= maximum:
        raise RouteError('%s: %s must be a number in [%g, %g], got %r' % (where, key, minimum, maximum, value))
    return float(value)


def _choice(mapping, key, default, choices, where):
    value = mapping.get(key, default)
    if value not in choices:
        raise RouteError('%s: %s must be one of %s, got %r' % (where, key, ', '.join(choices), value))
    return value


def parse_route(document, where='route'):
    if not isinstance(document, dict):
        raise RouteError('%s: a route is a mapping with a segments list' % where)
    name = str(document.get('name', where))
    environment = _choice(document, 'environment', 'indoor', ENVIRONMENTS, where)
    origin_doc = document.get('origin', {}) or {}
    origin = GeodeticOrigin(
        _number(origin_doc, 'latitude_deg', DEFAULT_ORIGIN.latitude_deg, -84.0, 84.0, where + ' origin'),
        _number(origin_doc, 'longitude_deg', DEFAULT_ORIGIN.longitude_deg, -180.0, 180.0, where + ' origin'),
        _number(origin_doc, 'altitude_m', DEFAULT_ORIGIN.altitude_m, -500.0, 9000.0, where + ' origin'))
    cruise = _number(document, 'cruise_speed_mps', 1.0, 0.05, 7.0 / 3.6, where)
    turn_rate = math.radians(_number(document, 'turn_rate_dps', 40.0, 1.0, 180.0, where))
    repeat = int(_number(document, 'repeat', 1, 1, 1000, where))
    start_doc = document.get('start', {}) or {}
    if not isinstance(start_doc, dict) or set(start_doc) - {'x_m', 'y_m', 'yaw_deg'}:
        raise RouteError('%s: start must be a mapping of x_m, y_m, yaw_deg' % where)
    start = StartPose(_number(start_doc, 'x_m', 0.0, -1e5, 1e5, where + ' start'),
                      _number(start_doc, 'y_m', 0.0, -1e5, 1e5, where + ' start'),
                      math.radians(_number(start_doc, 'yaw_deg', 0.0, -360.0, 360.0, where + ' start')))
    raw_segments = document.get('segments')
    if not isinstance(raw_segments, list) or not raw_segments:
        raise RouteError('%s: segments must be a non-empty list' % where)
    segments = []
    for index, raw in enumerate(raw_segments):
        at = '%s segment %d' % (where, index + 1)
        kinds = {'forward_m', 'turn_deg', 'pause_s', 'arc_m'} & set(raw) if isinstance(raw, dict) else set()
        if not (len(kinds) == 1 or kinds == {'arc_m', 'turn_deg'}):
            raise RouteError('%s: needs exactly one of forward_m, turn_deg or pause_s, or arc_m with turn_deg' % at)
        unknown = set(raw) - {'forward_m', 'turn_deg', 'pause_s', 'arc_m', 'surface', 'gps', 'grade_pct',
                              'cross_slope_pct', 'speed_mps'}
        if unknown:
            raise RouteError('%s: unknown keys %s' % (at, ', '.join(sorted(unknown))))
        surface = _choice(raw, 'surface', 'smooth', SURFACES, at)
        gps_view = _choice(raw, 'gps', 'open', GPS_VIEWS, at)
        slope = (_number(raw, 'grade_pct', 0.0, -MAX_GRADE_PCT, MAX_GRADE_PCT, at) / 100.0,
                 _number(raw, 'cross_slope_pct', 0.0, -MAX_CROSS_SLOPE_PCT, MAX_CROSS_SLOPE_PCT, at) / 100.0)
        if slope != (0.0, 0.0) and not ({'forward_m', 'arc_m'} & set(raw)):
            raise RouteError('%s: grade_pct and cross_slope_pct belong to forward_m or arc_m segments (a turn or '
                             'a pause stays on the plane it is on)' % at)
        speed_cap = _number(raw, 'speed_mps', 0.0, 0.05, 7.0 / 3.6, at) if 'speed_mps' in raw else 0.0
        if speed_cap and not ({'forward_m', 'arc_m'} & set(raw)):
            raise RouteError('%s: speed_mps belongs to forward_m or arc_m segments' % at)
        if 'arc_m' in raw:
            length_m = _number(raw, 'arc_m', 0, -1e5, 1e5, at)
            turn_rad = math.radians(_number(raw, 'turn_deg', 0, -3600, 3600, at))
            if length_m == 0 or abs(turn_rad) * MIN_ARC_RADIUS_M > abs(length_m):
                raise RouteError('%s: an arc needs arc_m != 0 and a radius arc_m / turn of at least %g m' % (
                    at, MIN_ARC_RADIUS_M))
            segments.append(Segment('arc', length_m, surface, gps_view, turn_rad / abs(length_m), *slope,
                                    speed_cap))
        elif 'forward_m' in raw:
            segments.append(Segment('forward', _number(raw, 'forward_m', 0, -1e5, 1e5, at), surface, gps_view, 0.0,
                                    *slope, speed_cap))
        elif 'pause_s' in raw:
            segments.append(Segment('pause', _number(raw, 'pause_s', 0, 0, 3600, at), surface, gps_view))
        else:
            segments.append(Segment('turn', math.radians(_number(raw, 'turn_deg', 0, -3600, 3600, at)), surface,
                                    gps_view))
    return Route(name, environment, origin, cruise, turn_rate, tuple(segments * repeat), start)


def load_route(path):
    try:
        with open(path) as route_file:
            document = yaml.safe_load(route_file)
    except (OSError, yaml.YAMLError) as error:
        raise RouteError('cannot read route %s: %s' % (path, error))
    return parse_route(document, where=path)


def route_length_m(route):
    return sum(abs(segment.amount) for segment in route.segments if segment.kind in ('forward', 'arc'))
