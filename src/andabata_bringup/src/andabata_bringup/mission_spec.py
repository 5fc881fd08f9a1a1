"""run_mission's inputs checked before anything starts: world and mission files, rtf, seed.

Every problem raises InputError with a message naming the file, field or argument, so the tool
can say which and exit non-zero without launching a single process.
"""
import math
import os
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np
import yaml

from andabata_navigation.waypoints import Geo, geo_to_local


class InputError(ValueError):
    """Bad user input; the message says which."""


@dataclass
class MissionSpec:
    world_file: str
    mission_file: str
    waypoints: np.ndarray                  # (N, 2) east, north of the world origin [m]
    proximity_radius: float = 3.0          # [m]
    speed: float = 0.3                     # [m/s]
    start: Optional[Tuple[float, float, float]] = None  # x, y [m], yaw [rad] (mission override)
    seed: int = 0
    rtf: float = 1.0
    extra: List[str] = field(default_factory=list)


def _number(value, what):
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(value):
        raise InputError('%s must be a finite number, got %r' % (what, value))
    return float(value)


def load_mission(path, datum=None, default_radius=3.0, default_speed=0.3):
    """(waypoints (N, 2) local [m], radius [m], speed [m/s], start or None) of a mission file."""
    if not os.path.isfile(path):
        raise InputError('mission file not found: %s' % path)
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except yaml.YAMLError as err:
        raise InputError('mission file %s is not valid YAML: %s' % (path, err))
    if not isinstance(data, dict) or not isinstance(data.get('waypoints'), list):
        raise InputError('mission file %s: needs a top-level "waypoints" list' % path)
    if not data['waypoints']:
        raise InputError('mission file %s: "waypoints" is empty' % path)
    points = []
    for k, wp in enumerate(data['waypoints'], start=1):
        what = '%s: waypoint %d' % (path, k)
        if not isinstance(wp, dict):
            raise InputError('%s: expected a mapping, got %r' % (what, wp))
        if set(wp) == {'east', 'north'}:
            points.append((_number(wp['east'], what + ' east'),
                           _number(wp['north'], what + ' north')))
        elif set(wp) == {'latitude', 'longitude'}:
            lat = _number(wp['latitude'], what + ' latitude')
            lon = _number(wp['longitude'], what + ' longitude')
            if not (-90 <= lat <= 90 and -180 <= lon <= 180):
                raise InputError('%s: latitude/longitude out of range' % what)
            if datum is None:
                raise InputError('%s: geographic waypoint but the world has no GPS datum' % what)
            points.append(geo_to_local(Geo(datum[0], datum[1]), Geo(lat, lon)))
        else:
            raise InputError('%s: needs {east, north} or {latitude, longitude}, got %s'
                             % (what, sorted(wp)))
    radius = data.get('proximity_radius', 0) or default_radius
    radius = _number(radius, path + ': proximity_radius')
    if radius <= 0:
        raise InputError('%s: proximity_radius must be > 0 m, got %r' % (path, radius))
    speed = _number(data.get('speed', 0) or default_speed, path + ': speed')
    if speed <= 0:
        raise InputError('%s: speed must be > 0 m/s, got %r' % (path, speed))
    start = data.get('start')
    if start is not None:
        if not isinstance(start, dict) or not {'x', 'y'} <= set(start):
            raise InputError('%s: start needs x and y (and optional yaw), got %r' % (path, start))
        start = (_number(start['x'], path + ': start x'), _number(start['y'], path + ': start y'),
                 _number(start.get('yaw', 0.0), path + ': start yaw'))
    return np.array(points, dtype=float), radius, speed, start


def check_waypoints_in_world(waypoints, world, path='mission'):
    """A waypoint outside the world's extent or inside a solid obstacle (a rock, a trunk, a
    box ...: world_view's hazards) can never be reached: InputError naming it."""
    xmin, xmax, ymin, ymax = world.extent
    from andabata_bringup.world_view import points_in_polygon
    for k, (east, north) in enumerate(np.asarray(waypoints, dtype=float), start=1):
        what = '%s: waypoint %d (%.2f, %.2f)' % (path, k, east, north)
        if not (xmin <= east <= xmax and ymin <= north <= ymax):
            raise InputError('%s is outside the world (east %g..%g, north %g..%g m)'
                             % (what, xmin, xmax, ymin, ymax))
        for o in world.hazards():
            if o.cls != 'ditch' and points_in_polygon(np.array([[east, north]]), o.polygon)[0]:
                raise InputError('%s lies inside an obstacle (%s)' % (what, o.cls))


def check_rtf(value):
    try:
        rtf = float(value)
    except (TypeError, ValueError):
        raise InputError('--rtf must be a number (0 = as fast as possible), got %r' % (value,))
    if not math.isfinite(rtf) or rtf < 0:
        raise InputError('--rtf must be >= 0 (0 = as fast as possible), got %r' % (value,))
    return rtf


def check_seed(value):
    try:
        seed = int(value)
    except (TypeError, ValueError):
        raise InputError('--seed must be a non-negative integer, got %r' % (value,))
    if seed < 0 or str(seed) != str(value).strip():
        raise InputError('--seed must be a non-negative integer, got %r' % (value,))
    return seed


def check_out_dir(path):
    if os.path.exists(path) and not os.path.isdir(path):
        raise InputError('--out %s exists and is not a folder' % path)
    parent = os.path.dirname(os.path.abspath(path))
    while not os.path.exists(parent):
        parent = os.path.dirname(parent)
    if not os.access(parent if not os.path.isdir(path) else path, os.W_OK):
        raise InputError('--out %s is not writable' % path)
    return path


def declared_args(launch_file):
    """Names of the <arg> a launch file declares at its top level."""
    import xml.etree.ElementTree as ElementTree
    try:
        root = ElementTree.parse(launch_file).getroot()
    except (OSError, ElementTree.ParseError) as err:
        raise InputError('cannot read launch file %s: %s' % (launch_file, err))
    return {a.get('name') for a in root.findall('arg')}


def check_launch_args(extra, declared, reserved):
    """name:=value pairs for the launch file; each must be declared and not set by the tool."""
    out = []
    for item in extra:
        name, sep, value = item.partition(':=')
        if not sep or not name:
            raise InputError('launch argument %r is not name:=value' % item)
        if name in reserved:
            raise InputError('launch argument %r is set by run_mission itself (use its option)'
                             % name)
        if name not in declared:
            raise InputError('unknown launch argument %r (known: %s)'
                             % (name, ', '.join(sorted(declared - set(reserved)))))
        out.append('%s:=%s' % (name, value))
    return out
