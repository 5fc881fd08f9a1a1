"""The robot's footprint, costmap-style: a polygon in base_link (x forward, y left) [m].

Derived from the URDF's collision geometry (the one description of the robot), never typed
in: every collision shape of every link, placed by the chain of joint origins at q = 0, is
projected onto the ground plane and the footprint is the bounding rectangle of them all. On
Andabata that is the chassis box (0.67 m long) and the wheels, which collide as spheres of the
wheel radius at y = +-0.23 m, hence 0.66 m wide: what touches a post in the simulator.
The same joint chain gives the scanner's height (link_origin_from_urdf).
"""
import math
import xml.etree.ElementTree as ET

import numpy as np


class FootprintError(ValueError):
    """A URDF or footprint that cannot be used; the message says what is wrong."""


def _floats(text, n, what):
    try:
        values = [float(v) for v in (text or '').split()]
    except ValueError:
        values = []
    if len(values) != n or not all(math.isfinite(v) for v in values):
        raise FootprintError('%s: expected %d numbers, got %r' % (what, n, text))
    return values


def _transform(origin):
    """4x4 transform of a URDF <origin xyz rpy> element (None = identity)."""
    xyz = [0.0, 0.0, 0.0] if origin is None or origin.get('xyz') is None else \
        _floats(origin.get('xyz'), 3, 'origin xyz')
    rpy = [0.0, 0.0, 0.0] if origin is None or origin.get('rpy') is None else \
        _floats(origin.get('rpy'), 3, 'origin rpy')
    cr, sr = math.cos(rpy[0]), math.sin(rpy[0])
    cp, sp = math.cos(rpy[1]), math.sin(rpy[1])
    cy, sy = math.cos(rpy[2]), math.sin(rpy[2])
    rot = np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                    [-sp, cp * sr, cp * cr]])
    t = np.eye(4)
    t[:3, :3], t[:3, 3] = rot, xyz
    return t


def _shape_corners(geometry):
    """Corners of the axis-aligned box around one URDF geometry, in its own frame."""
    box, cyl, sph = geometry.find('box'), geometry.find('cylinder'), geometry.find('sphere')
    if box is not None:
        half = np.array(_floats(box.get('size'), 3, 'box size')) / 2.0
    elif cyl is not None:
        r = _floats(cyl.get('radius'), 1, 'cylinder radius')[0]
        half = np.array([r, r, _floats(cyl.get('length'), 1, 'cylinder length')[0] / 2.0])
    elif sph is not None:
        r = _floats(sph.get('radius'), 1, 'sphere radius')[0]
        half = np.array([r, r, r])
    else:
        raise FootprintError('collision geometry without box, cylinder or sphere (meshes '
                             'are not supported)')
    signs = np.array([[sx, sy, sz] for sx in (-1, 1) for sy in (-1, 1) for sz in (-1, 1)])
    return signs * half


def _link_poses(urdf_text, base_link):
    """(links by name, [(link name, 4x4 pose in base_link at q = 0)] of base_link and every
    link below it) of a URDF text."""
    try:
        root = ET.fromstring(urdf_text)
    except ET.ParseError as err:
        raise FootprintError('robot description is not valid XML: %s' % err)
    links = {link.get('name'): link for link in root.findall('link')}
    if base_link not in links:
        raise FootprintError('robot description has no link %r' % base_link)
    children = {}
    for joint in root.findall('joint'):
        parent, child = joint.find('parent'), joint.find('child')
        if parent is None or child is None:
            raise FootprintError('joint %r without parent or child' % joint.get('name'))
        children.setdefault(parent.get('link'), []).append(
            (child.get('link'), _transform(joint.find('origin'))))
    poses = []
    stack = [(base_link, np.eye(4))]
    while stack:
        name, pose = stack.pop()
        poses.append((name, pose))
        stack.extend((child, pose @ t) for child, t in children.get(name, []))
    return links, poses


def footprint_from_urdf(urdf_text, base_link='base_link'):
    """Bounding rectangle of the collision geometry of every link below base_link, projected
    onto the ground: counter-clockwise (4, 2) array [m] in base_link."""
    links, poses = _link_poses(urdf_text, base_link)
    points = []
    for name, pose in poses:
        for collision in links[name].findall('collision') if name in links else []:
            geometry = collision.find('geometry')
            if geometry is None:
                raise FootprintError('link %r: collision without geometry' % name)
            t = pose @ _transform(collision.find('origin'))
            corners = _shape_corners(geometry)
            points.append((t[:3, :3] @ corners.T).T + t[:3, 3])
    if not points:
        raise FootprintError('no collision geometry below link %r' % base_link)
    xy = np.concatenate(points)[:, :2]
    (x0, y0), (x1, y1) = xy.min(axis=0), xy.max(axis=0)
    return np.array([[x1, y1], [x0, y1], [x0, y0], [x1, y0]])


def link_origin_from_urdf(urdf_text, link, base_link='base_link'):
    """Origin (x, y, z) [m] of link in base_link at q = 0 (e.g. the scanner's optical centre)."""
    for name, pose in _link_poses(urdf_text, base_link)[1]:
        if name == link:
            return pose[:3, 3].copy()
    raise FootprintError('robot description has no link %r below %r' % (link, base_link))


def sensor_height(urdf_text, sensor_frame, base_link='base_link'):
    """Height [m] of link sensor_frame above base_link (the polar map's `sensor_height`);
    0 (unknown) for an empty sensor_frame."""
    return float(link_origin_from_urdf(urdf_text, sensor_frame, base_link)[2]) \
        if sensor_frame else 0.0


def check_footprint(polygon):
    """A costmap-style footprint [[x, y], ...] (>= 3 points, metres, around the origin) as a
    (V, 2) float array; FootprintError names the problem."""
    try:
        poly = np.asarray(polygon, dtype=float)
    except (TypeError, ValueError):
        raise FootprintError('footprint must be a list of [x, y] points, got %r' % (polygon,))
    if poly.ndim != 2 or poly.shape[1] != 2 or poly.shape[0] < 3:
        raise FootprintError('footprint must be at least 3 [x, y] points, got %r' % (polygon,))
    if not np.all(np.isfinite(poly)):
        raise FootprintError('footprint must be finite, got %r' % (polygon,))
    if not (poly[:, 0].min() < 0.0 < poly[:, 0].max() and poly[:, 1].min() < 0.0 <
            poly[:, 1].max()):
        raise FootprintError('footprint must surround base_link (the origin), got %r'
                             % (polygon,))
    return poly



def footprint_param(value, robot_description):
    """A `footprint` parameter: a polygon [[x, y], ...] [m], or 'robot_description' for the
    URDF's collision geometry; robot_description() gives the URDF text (read only then)."""
    if value == 'robot_description':
        return footprint_from_urdf(robot_description())
    return check_footprint(value)

def half_width(polygon):
    """Largest lateral reach |y| of the footprint [m]: half the corridor it sweeps forward."""
    return float(np.abs(check_footprint(polygon)[:, 1]).max())


def circumradius(polygon):
    """Farthest footprint point from base_link [m]: the circle it sweeps turning in place."""
    return float(np.hypot(*check_footprint(polygon).T).max())


def front_reach(polygon):
    """Farthest forward point of the footprint [m]."""
    return float(check_footprint(polygon)[:, 0].max())
