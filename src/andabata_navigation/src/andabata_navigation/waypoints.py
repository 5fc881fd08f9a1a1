"""GPS waypoint missions: validation, local-to-geographic conversion, progress along the list.

Geodesy comes from geographiclib (WGS84 geodesics), never from hand-written formulas. Local
waypoints are metres east/north of a datum; they are turned into latitude/longitude once, then
every distance and goal direction is a geodesic from the GPS fix.
"""
import math
from dataclasses import dataclass

from geographiclib.geodesic import Geodesic

WGS84 = Geodesic.WGS84
MAX_LOCAL_RANGE = 100e3   # [m] a local waypoint farther from the datum is surely a typo


class MissionError(ValueError):
    """A mission that must be rejected; the message names the offending entry."""


@dataclass
class Geo:
    latitude: float   # [deg]
    longitude: float  # [deg]


def check_geo(lat, lon, what):
    if not (math.isfinite(lat) and math.isfinite(lon)):
        raise MissionError('%s: latitude/longitude must be finite, got %r, %r' % (what, lat, lon))
    if not -90.0 <= lat <= 90.0:
        raise MissionError('%s: latitude %r outside [-90, 90] deg' % (what, lat))
    if not -180.0 <= lon <= 180.0:
        raise MissionError('%s: longitude %r outside [-180, 180] deg' % (what, lon))


def local_to_geo(datum, east, north):
    """Latitude/longitude of a point east/north [m] of the datum (geodesic from the datum)."""
    dist = math.hypot(east, north)
    azimuth = math.degrees(math.atan2(east, north))  # clockwise from north
    g = WGS84.Direct(datum.latitude, datum.longitude, azimuth, dist)
    return Geo(g['lat2'], g['lon2'])


def geo_to_local(datum, point):
    """East/north [m] of a Geo point from the datum (geodesic from the datum): the inverse of
    local_to_geo."""
    g = WGS84.Inverse(datum.latitude, datum.longitude, point.latitude, point.longitude)
    azimuth = math.radians(g['azi1'])  # clockwise from north
    return g['s12'] * math.sin(azimuth), g['s12'] * math.cos(azimuth)


def range_and_direction(frm, to):
    """Geodesic distance [m] and direction [rad, ccw from east] from frm to to."""
    g = WGS84.Inverse(frm.latitude, frm.longitude, to.latitude, to.longitude)
    direction = math.radians(90.0 - g['azi1'])
    return g['s12'], (direction + math.pi) % (2.0 * math.pi) - math.pi


def resolve_waypoints(entries, datum):
    """entries: sequence of (frame, latitude, longitude, east, north) with frame 'geo'/'local'.

    Returns a list of Geo; raises MissionError naming the first bad entry (1-based)."""
    if len(entries) == 0:
        raise MissionError('empty waypoint list')
    out = []
    for k, (frame, lat, lon, east, north) in enumerate(entries, start=1):
        what = 'waypoint %d' % k
        if frame == 'geo':
            check_geo(lat, lon, what)
            out.append(Geo(float(lat), float(lon)))
        elif frame == 'local':
            if not (math.isfinite(east) and math.isfinite(north)):
                raise MissionError('%s: east/north must be finite, got %r, %r'
                                   % (what, east, north))
            if math.hypot(east, north) > MAX_LOCAL_RANGE:
                raise MissionError('%s: %.0f m from the datum (more than %.0f km)'
                                   % (what, math.hypot(east, north), MAX_LOCAL_RANGE / 1e3))
            if datum is None:
                raise MissionError('%s: local waypoint but the navigator has no datum' % what)
            out.append(local_to_geo(datum, east, north))
        else:
            raise MissionError('%s: unknown frame %r (geographic or local)' % (what, frame))
    return out


def check_radius_and_speed(proximity_radius, speed, default_radius, default_speed, v_max):
    """Resolved (radius [m], speed [m/s]); 0 means default; bad values raise MissionError."""
    if not math.isfinite(proximity_radius) or proximity_radius < 0.0:
        raise MissionError('proximity_radius %r must be >= 0 m (0 = default %.1f m)'
                           % (proximity_radius, default_radius))
    if not math.isfinite(speed) or speed < 0.0:
        raise MissionError('speed %r must be >= 0 m/s (0 = default %.2f m/s)'
                           % (speed, default_speed))
    if speed > v_max:
        raise MissionError('speed %.2f m/s exceeds v_max %.2f m/s' % (speed, v_max))
    return proximity_radius or default_radius, speed or default_speed


class Mission:
    """Progress along an ordered list of geographic waypoints."""

    def __init__(self, waypoints, proximity_radius):
        if not waypoints:
            raise MissionError('empty waypoint list')
        if not proximity_radius > 0.0:
            raise MissionError('proximity_radius must be > 0 m, got %r' % (proximity_radius,))
        self.waypoints = list(waypoints)
        self.radius = float(proximity_radius)
        self.index = 0
        self.distance = float('nan')
        self.direction = float('nan')

    @property
    def finished(self):
        return self.index >= len(self.waypoints)

    def update(self, fix):
        """New GPS position (Geo): advances past every waypoint within the proximity radius.

        Returns (distance [m], goal direction [rad]) to the current waypoint; NaN when finished.
        Raises MissionError for a fix that is no position: a NaN distance fails every `>`
        test, and would count every waypoint left as reached."""
        check_geo(fix.latitude, fix.longitude, 'GPS fix')
        while not self.finished:
            self.distance, self.direction = range_and_direction(fix, self.waypoints[self.index])
            if not math.isfinite(self.distance):
                raise MissionError('no distance from the fix %r to waypoint %d'
                                   % (fix, self.index + 1))
            if self.distance > self.radius:
                return self.distance, self.direction
            self.index += 1
        self.distance = self.direction = float('nan')
        return self.distance, self.direction


MISSION_KEYS = ('waypoints', 'proximity_radius', 'speed')


def _number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise MissionError('%s must be a finite number, got %r' % (what, value))
    return float(value)


def parse_mission_file(data):
    """A mission YAML already loaded: {waypoints: [{east, north} | {latitude, longitude}],
    proximity_radius?, speed?} -> (entries for resolve_waypoints, radius, speed, ignored keys).

    Other top-level keys (e.g. the simulator's `start` pose) are returned as ignored. Raises
    MissionError naming the entry; 0 or absent radius/speed mean the navigator's defaults."""
    if not isinstance(data, dict) or 'waypoints' not in data:
        raise MissionError('mission file needs a top-level "waypoints" list')
    ignored = sorted(str(k) for k in data if k not in MISSION_KEYS)
    wps = data['waypoints']
    if not isinstance(wps, list) or not wps:
        raise MissionError('empty waypoint list')
    entries = []
    for k, wp in enumerate(wps, start=1):
        what = 'waypoint %d' % k
        if not isinstance(wp, dict):
            raise MissionError('%s: expected a mapping, got %r' % (what, wp))
        keys = set(wp)
        if keys == {'east', 'north'}:
            entries.append(('local', 0.0, 0.0, _number(wp['east'], what + ' east'),
                            _number(wp['north'], what + ' north')))
        elif keys == {'latitude', 'longitude'}:
            entries.append(('geo', _number(wp['latitude'], what + ' latitude'),
                            _number(wp['longitude'], what + ' longitude'), 0.0, 0.0))
        else:
            raise MissionError('%s: needs exactly {east, north} or {latitude, longitude}, got %s'
                               % (what, sorted(keys)))
    radius = _number(data.get('proximity_radius', 0.0), 'proximity_radius')
    speed = _number(data.get('speed', 0.0), 'speed')
    return entries, radius, speed, ignored


def transform_point(translation, rotation, point):
    """A point (x, y, z) moved by a transform: rotation (x, y, z, w) unit quaternion, then
    translation (x, y, z) (what tf2 does to a geometry_msgs/PointStamped)."""
    qx, qy, qz, qw = rotation
    px, py, pz = point
    # v' = v + 2 w (q x v) + 2 q x (q x v)
    cx, cy, cz = qy * pz - qz * py, qz * px - qx * pz, qx * py - qy * px
    dx, dy, dz = qy * cz - qz * cy, qz * cx - qx * cz, qx * cy - qy * cx
    return (px + 2.0 * (qw * cx + dx) + translation[0],
            py + 2.0 * (qw * cy + dy) + translation[1],
            pz + 2.0 * (qw * cz + dz) + translation[2])


def goal_from_offset(fix, east, north):
    """A goal east/north [m] of the robot (e.g. an rviz goal brought to odom, less the robot's
    odom position) placed at the robot's GPS fix: odom is x east, y north (REP 105), so the
    offset is the same in both; only the robot's own position comes from GPS."""
    check_geo(fix.latitude, fix.longitude, 'GPS fix')
    if not (math.isfinite(east) and math.isfinite(north)):
        raise MissionError('goal offset must be finite, got %r, %r' % (east, north))
    if math.hypot(east, north) > MAX_LOCAL_RANGE:
        raise MissionError('goal %.0f m away (more than %.0f km)'
                           % (math.hypot(east, north), MAX_LOCAL_RANGE / 1e3))
    return local_to_geo(fix, east, north)


def geo_goal(has_fix, latitude, longitude):
    """A sensor_msgs/NavSatFix goal (whether its status says fix, latitude, longitude) -> Geo;
    MissionError for a goal that says it is no fix or names no place on Earth."""
    if not has_fix:
        raise MissionError('goal fix has status NO_FIX')
    check_geo(latitude, longitude, 'goal')
    return Geo(float(latitude), float(longitude))


class ProgressMonitor:
    """No-progress detection (our rule, the paper has none): the mission is stuck when the
    distance to the current waypoint has not fallen at least `min_progress` [m] below its best
    value for `window` [s]. A reactive navigator can circle in front of a closed fence forever;
    this ends such a mission with a reason instead of at its time limit. window 0 = off."""

    def __init__(self, window, min_progress):
        if not (math.isfinite(window) and window >= 0.0):
            raise ValueError('no-progress window must be >= 0 s, got %r' % (window,))
        if not (math.isfinite(min_progress) and min_progress > 0.0):
            raise ValueError('no-progress distance must be > 0 m, got %r' % (min_progress,))
        self.window = float(window)
        self.min_progress = float(min_progress)
        self.best = None
        self.since = None
        self.index = None

    def update(self, t, index, distance):
        """t [s], current waypoint index, distance to it [m] -> seconds without progress, or
        None while the mission progresses (or the monitor is off)."""
        if self.window <= 0.0 or not math.isfinite(distance):
            return None
        if index != self.index or distance < self.best - self.min_progress:
            self.index, self.best, self.since = index, distance, t
            return None
        idle = t - self.since
        return idle if idle > self.window else None
