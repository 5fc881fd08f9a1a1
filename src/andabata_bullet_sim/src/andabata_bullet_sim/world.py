"""World files: schema, validation and the terrain they describe (no pybullet, no ROS).

The schema is documented in the package README. Every error is a WorldError whose message
names the file and the offending field, e.g. ``w.yaml: objects[3] (rock): size: ...``.
"""
import math
import os

import numpy as np
import yaml

# Default datum: the University of Malaga campus, where Andabata was built.
DEFAULT_DATUM = {'latitude': 36.7153, 'longitude': -4.4785, 'altitude': 0.0}


class WorldError(ValueError):
    """A world file that cannot be used; the message names the file and the field."""


# --- field checkers: each returns the normalised value or raises ValueError(reason) ---------
def _num(v):
    if isinstance(v, bool) or not isinstance(v, (int, float)) or not math.isfinite(v):
        raise ValueError('must be a finite number, got %r' % (v,))
    return float(v)


def _pos(v):
    v = _num(v)
    if v <= 0:
        raise ValueError('must be > 0, got %r' % v)
    return v


def _nonneg(v):
    v = _num(v)
    if v < 0:
        raise ValueError('must be >= 0, got %r' % v)
    return v


def _int(v):
    if isinstance(v, bool) or not isinstance(v, int):
        raise ValueError('must be an integer, got %r' % (v,))
    return v


def _str(v):
    if not isinstance(v, str) or not v:
        raise ValueError('must be a non-empty string, got %r' % (v,))
    return v


def _vec(n, elem):
    def check(v):
        if not isinstance(v, (list, tuple)) or len(v) != n:
            raise ValueError('must be a list of %d numbers, got %r' % (n, v))
        return [elem(x) for x in v]
    return check


def _points(v):
    if not isinstance(v, (list, tuple)) or len(v) < 2:
        raise ValueError('must be a list of at least two [x, y] points, got %r' % (v,))
    return [_vec(2, _num)(p) for p in v]


def _choice(*options):
    def check(v):
        if v not in options:
            raise ValueError('must be one of %s, got %r' % (', '.join(options), v))
        return v
    return check


REQ = object()  # marks a required field
WALKER_MODES = ('back_and_forth', 'loop')

# class -> {field: (checker, default)}
OBJECT_SCHEMA = {
    'rock': {'x': (_num, REQ), 'y': (_num, REQ), 'size': (_vec(3, _pos), REQ),
             'yaw': (_num, 0.0), 'seed': (_int, None)},
    'tree': {'x': (_num, REQ), 'y': (_num, REQ), 'trunk_radius': (_pos, 0.2),
             'trunk_height': (_pos, 3.0), 'canopy_radius': (_pos, 2.0),
             'canopy_height': (_pos, None), 'canopy_density': (_pos, 3.0)},
    'grass': {'x': (_num, REQ), 'y': (_num, REQ), 'radius': (_pos, REQ),
              'height': (_pos, 1.0), 'density': (_pos, 4.0)},
    'fence': {'points': (_points, REQ), 'height': (_pos, 1.2), 'thickness': (_pos, 0.05)},
    'barrier': {'points': (_points, REQ), 'height': (_pos, 1.0), 'thickness': (_pos, 0.3)},
    'puddle': {'x': (_num, REQ), 'y': (_num, REQ), 'radius': (_pos, REQ)},
    'ditch': {'x': (_num, REQ), 'y': (_num, REQ), 'length': (_pos, REQ), 'width': (_pos, REQ),
              'depth': (_pos, REQ), 'yaw': (_num, 0.0)},
    'box': {'x': (_num, REQ), 'y': (_num, REQ), 'size': (_vec(3, _pos), REQ),
            'z': (_num, 0.0), 'yaw': (_num, 0.0)},
    'cylinder': {'x': (_num, REQ), 'y': (_num, REQ), 'radius': (_pos, REQ),
                 'height': (_pos, REQ), 'z': (_num, 0.0)},
    # a person: a vertical capsule walking its polyline at `speed` from `start_delay` on
    'walker': {'points': (_points, REQ), 'speed': (_pos, REQ), 'radius': (_pos, 0.25),
               'height': (_pos, 1.75), 'mode': (_choice(*WALKER_MODES), 'back_and_forth'),
               'start_delay': (_nonneg, 0.0)},
}

TERRAIN_SCHEMA = {
    'flat': {'resolution': (_pos, 0.1)},
    'heightmap': {'file': (_str, REQ), 'resolution': (_pos, REQ), 'height_scale': (_pos, 1.0),
                  'offset': (_num, 0.0)},
    'procedural': {'seed': (_int, REQ), 'relief': (_pos, 2.5), 'hills': (_int, 14),
                   'sigma_min': (_pos, 5.0), 'sigma_max': (_pos, 10.0),
                   'resolution': (_pos, 0.1)},
}

TOP_SCHEMA = {'name': (_str, 'world'), 'extent': (_vec(2, _pos), REQ), 'datum': (None, None),
              'terrain': (None, None), 'start': (None, None), 'goal': (None, None),
              'objects': (None, None)}
DATUM_SCHEMA = {'latitude': (_num, REQ), 'longitude': (_num, REQ), 'altitude': (_num, 0.0)}
START_SCHEMA = {'x': (_num, 0.0), 'y': (_num, 0.0), 'yaw': (_num, 0.0)}
GOAL_SCHEMA = {'x': (_num, REQ), 'y': (_num, REQ)}


def _check_fields(where, data, schema):
    """Validate a mapping against {field: (checker, default)}; raise ValueError naming it."""
    if not isinstance(data, dict):
        raise ValueError('%s: must be a mapping, got %r' % (where, data))
    unknown = sorted(set(data) - set(schema))
    if unknown:
        raise ValueError('%s: unknown field %r (known: %s)'
                         % (where, unknown[0], ', '.join(sorted(schema))))
    out = {}
    for field, (check, default) in schema.items():
        if field not in data or data[field] is None:
            if default is REQ:
                raise ValueError('%s.%s: missing required field' % (where, field))
            out[field] = default
            continue
        try:
            out[field] = check(data[field]) if check else data[field]
        except ValueError as e:
            raise ValueError('%s.%s: %s' % (where, field, e))
    return out


class World:
    """A validated world description; build_terrain() turns it into heights."""

    def __init__(self, path, name, extent, datum, terrain, start, objects, goal=None):
        self.path = path
        self.goal = goal   # {'x', 'y'} of a suggested mission goal (generated worlds), or None
        self.name = name
        self.extent = extent
        self.datum = datum
        self.terrain = terrain
        self.start = start
        self.objects = objects

    def objects_of(self, cls):
        return [o for o in self.objects if o['class'] == cls]


def parse_world(data, path='<world>'):
    """Validate a world mapping (as read from YAML). Raise WorldError naming path and field."""
    fname = os.path.basename(path)
    try:
        if not isinstance(data, dict):
            raise ValueError('top level: must be a mapping, got %r' % (data,))
        top = _check_fields('world', data, TOP_SCHEMA)
        datum = _check_fields('datum', top['datum'] if top['datum'] is not None
                              else DEFAULT_DATUM, DATUM_SCHEMA)
        if not -90 <= datum['latitude'] <= 90 or not -180 <= datum['longitude'] <= 180:
            raise ValueError('datum: latitude/longitude out of range')
        start = _check_fields('start', top['start'] or {}, START_SCHEMA)
        tdata = top['terrain'] if top['terrain'] is not None else {'type': 'flat'}
        if not isinstance(tdata, dict):
            raise ValueError('terrain: must be a mapping, got %r' % (tdata,))
        ttype = tdata.get('type', 'flat')
        if ttype not in TERRAIN_SCHEMA:
            raise ValueError('terrain.type: unknown type %r (known: %s)'
                             % (ttype, ', '.join(sorted(TERRAIN_SCHEMA))))
        terrain = _check_fields('terrain', {k: v for k, v in tdata.items() if k != 'type'},
                                TERRAIN_SCHEMA[ttype])
        terrain['type'] = ttype
        if ttype == 'heightmap':
            terrain['file'] = os.path.join(os.path.dirname(os.path.abspath(path)),
                                           terrain['file'])
        objs_in = top['objects'] or []
        if not isinstance(objs_in, list):
            raise ValueError('objects: must be a list, got %r' % (objs_in,))
        half = [e / 2.0 for e in top['extent']]
        objects = []
        for i, o in enumerate(objs_in):
            where = 'objects[%d]' % i
            if not isinstance(o, dict):
                raise ValueError('%s: must be a mapping, got %r' % (where, o))
            cls = o.get('class')
            if cls not in OBJECT_SCHEMA:
                raise ValueError('%s.class: unknown object class %r (known: %s)'
                                 % (where, cls, ', '.join(sorted(OBJECT_SCHEMA))))
            where = '%s (%s)' % (where, cls)
            schema = dict(OBJECT_SCHEMA[cls], name=(_str, '%s_%d' % (cls, i)))
            obj = _check_fields(where, {k: v for k, v in o.items() if k != 'class'}, schema)
            obj['class'] = cls
            pts = obj['points'] if 'points' in obj else [[obj['x'], obj['y']]]
            for p in pts:
                if abs(p[0]) > half[0] or abs(p[1]) > half[1]:
                    raise ValueError('%s: position %r is outside the extent %r'
                                     % (where, p, top['extent']))
            if cls == 'tree':
                if obj['canopy_height'] is None:
                    obj['canopy_height'] = obj['trunk_height']
            if cls == 'walker':
                if obj['height'] <= 2 * obj['radius']:
                    raise ValueError('%s.height: %g m must exceed the diameter 2 * radius = '
                                     '%g m (a capsule)' % (where, obj['height'], 2 * obj['radius']))
                if walker_path_length(obj) <= 0.0:
                    raise ValueError('%s.points: the polyline has zero length' % where)
            if cls == 'rock' and obj['seed'] is None:
                obj['seed'] = i
            objects.append(obj)
        if abs(start['x']) > half[0] or abs(start['y']) > half[1]:
            raise ValueError('start: (%g, %g) is outside the extent' % (start['x'], start['y']))
        goal = None
        if top['goal'] is not None:
            goal = _check_fields('goal', top['goal'], GOAL_SCHEMA)
            if abs(goal['x']) > half[0] or abs(goal['y']) > half[1]:
                raise ValueError('goal: (%g, %g) is outside the extent %r'
                                 % (goal['x'], goal['y'], top['extent']))
    except ValueError as e:
        raise WorldError('%s: %s' % (fname, e))
    return World(path, top['name'], top['extent'], datum, terrain, start, objects, goal)


def _walker_vertices(obj):
    pts = np.asarray(obj['points'], float)
    return np.vstack([pts, pts[:1]]) if obj['mode'] == 'loop' else pts


def walker_path_length(obj):
    """Length [m] of one pass of a walker: its polyline, closed when it loops."""
    return float(np.sum(np.linalg.norm(np.diff(_walker_vertices(obj), axis=0), axis=1)))


def walker_position(obj, t):
    """Where a walker is at sim time t [s]: (x, y) [m]. It waits at its first point until
    start_delay, then walks at speed: a loop goes on from the last point to the first, back and
    forth turns round at either end."""
    verts = _walker_vertices(obj)
    seg = np.linalg.norm(np.diff(verts, axis=0), axis=1)
    length = float(seg.sum())
    s = max(0.0, t - obj['start_delay']) * obj['speed']
    if obj['mode'] == 'loop':
        s %= length
    else:
        s %= 2.0 * length
        if s > length:
            s = 2.0 * length - s
    ends = np.cumsum(seg)
    k = min(int(np.searchsorted(ends, s)), len(seg) - 1)
    while seg[k] == 0.0 and k > 0:  # repeated points
        k -= 1
    f = (s - (ends[k] - seg[k])) / seg[k] if seg[k] > 0 else 0.0
    p = verts[k] + min(max(f, 0.0), 1.0) * (verts[k + 1] - verts[k])
    return float(p[0]), float(p[1])


def load_world(path):
    """Read and validate a world YAML file."""
    try:
        with open(path) as f:
            data = yaml.safe_load(f)
    except OSError as e:
        raise WorldError('%s: cannot read world file: %s' % (path, e.strerror))
    except yaml.YAMLError as e:
        raise WorldError('%s: not valid YAML: %s' % (os.path.basename(path), e))
    return parse_world(data, path)


# --- terrain ---------------------------------------------------------------------------
class Terrain:
    """A height grid heights[j, i] at x = x0 + i * res (east), y = y0 + j * res (north).

    ``heights is None`` means an infinite flat plane at z = 0.
    """

    def __init__(self, heights, res, x0, y0):
        self.heights = heights
        self.res = res
        self.x0 = x0
        self.y0 = y0

    @property
    def is_plane(self):
        return self.heights is None

    def height_at(self, x, y):
        """Bilinear height [m] at (x, y) (arrays or scalars); clamped at the grid's edge."""
        if self.heights is None:
            return np.zeros(np.broadcast(np.asarray(x), np.asarray(y)).shape) + 0.0
        ny, nx = self.heights.shape
        fx = np.clip((np.asarray(x, float) - self.x0) / self.res, 0, nx - 1 - 1e-9)
        fy = np.clip((np.asarray(y, float) - self.y0) / self.res, 0, ny - 1 - 1e-9)
        i = np.floor(fx).astype(int)
        j = np.floor(fy).astype(int)
        tx, ty = fx - i, fy - j
        h = self.heights
        return ((1 - tx) * (1 - ty) * h[j, i] + tx * (1 - ty) * h[j, i + 1]
                + (1 - tx) * ty * h[j + 1, i] + tx * ty * h[j + 1, i + 1])

    def padded(self, margin):
        """This terrain continued `margin` [m] beyond its grid at the edge heights (which
        height_at() returns there already)."""
        if self.heights is None:
            return self
        n = int(math.ceil(margin / self.res))
        return Terrain(np.pad(self.heights, n, mode='edge'), self.res,
                       self.x0 - n * self.res, self.y0 - n * self.res)

    def z_range(self):
        if self.heights is None:
            return 0.0, 0.0
        return float(self.heights.min()), float(self.heights.max())


def procedural_heights(spec, extent):
    """Smooth hills: a sum of Gaussians from a frozen RNG, scaled to the requested relief."""
    rng = np.random.RandomState(spec['seed'])  # RandomState streams are frozen across numpy
    res = spec['resolution']
    nx = int(round(extent[0] / res)) + 1
    ny = int(round(extent[1] / res)) + 1
    x = -extent[0] / 2 + res * np.arange(nx)
    y = -extent[1] / 2 + res * np.arange(ny)
    h = np.zeros((ny, nx))
    for _ in range(spec['hills']):
        cx = rng.uniform(-0.6, 0.6) * extent[0]
        cy = rng.uniform(-0.6, 0.6) * extent[1]
        s = rng.uniform(spec['sigma_min'], spec['sigma_max'])
        a = rng.uniform(-1.0, 1.0)
        gx = np.exp(-0.5 * ((x - cx) / s) ** 2)
        gy = np.exp(-0.5 * ((y - cy) / s) ** 2)
        h += a * np.outer(gy, gx)
    span = h.max() - h.min()
    if span > 0:
        h = (h - h.min()) * (spec['relief'] / span)
    return h - h[ny // 2, nx // 2]  # the origin is at z = 0


def heightmap_heights(spec, extent, fname):
    path = spec['file']
    if not os.path.isfile(path):
        raise WorldError('%s: terrain.file: heightmap %r not found' % (fname, path))
    try:
        if path.lower().endswith('.npy'):
            img = np.load(path, allow_pickle=False)
        elif path.lower().endswith('.png'):
            from PIL import Image
            with Image.open(path) as im:
                img = np.array(im)
        else:
            raise WorldError('%s: terrain.file: %r is neither .png nor .npy' % (fname, path))
    except WorldError:
        raise
    except Exception as e:  # PIL and numpy raise many kinds on broken files
        raise WorldError('%s: terrain.file: cannot read %r: %s' % (fname, path, e))
    if img.ndim == 3:
        raise WorldError('%s: terrain.file: %r must be single-channel (grey), has %d channels'
                         % (fname, path, img.shape[2]))
    if img.ndim != 2 or min(img.shape) < 2:
        raise WorldError('%s: terrain.file: %r must be a 2-D grid' % (fname, path))
    img = img.astype(float)
    if not np.all(np.isfinite(img)):
        raise WorldError('%s: terrain.file: %r holds NaN or Inf' % (fname, path))
    res = spec['resolution']
    size = ((img.shape[1] - 1) * res, (img.shape[0] - 1) * res)
    for k, (have, want) in enumerate(zip(size, extent)):
        if abs(have - want) > res:
            raise WorldError('%s: terrain.resolution: heightmap %dx%d at %g m covers %g x %g m, '
                             'extent is %g x %g m' % (fname, img.shape[1], img.shape[0], res,
                                                     size[0], size[1], extent[0], extent[1]))
    # image row 0 is the northern edge; the grid's row 0 is the southern one
    return spec['offset'] + spec['height_scale'] * img[::-1, :]


def inside_rect(x, y, obj, margin=0.0):
    """Whether (x, y) lies in the rotated rectangle of a ditch (length along its yaw)."""
    c, s = math.cos(obj['yaw']), math.sin(obj['yaw'])
    dx, dy = np.asarray(x) - obj['x'], np.asarray(y) - obj['y']
    u = c * dx + s * dy
    v = -s * dx + c * dy
    return (np.abs(u) <= obj['length'] / 2 + margin) & (np.abs(v) <= obj['width'] / 2 + margin)


def build_terrain(world):
    """Heights of the world's terrain with its ditches carved in (they are physical holes)."""
    spec = world.terrain
    fname = os.path.basename(world.path)
    ditches = world.objects_of('ditch')
    if spec['type'] == 'flat':
        if not ditches:
            return Terrain(None, spec['resolution'], 0.0, 0.0)
        res = spec['resolution']
        h = np.zeros((int(round(world.extent[1] / res)) + 1, int(round(world.extent[0] / res)) + 1))
    elif spec['type'] == 'procedural':
        res = spec['resolution']
        h = procedural_heights(spec, world.extent)
    else:
        res = spec['resolution']
        h = heightmap_heights(spec, world.extent, fname)
    ny, nx = h.shape
    x0 = -(nx - 1) * res / 2.0
    y0 = -(ny - 1) * res / 2.0
    if ditches:
        gx, gy = np.meshgrid(x0 + res * np.arange(nx), y0 + res * np.arange(ny))
        for d in ditches:
            h = np.where(inside_rect(gx, gy, d), h - d['depth'], h)
    return Terrain(h, res, x0, y0)
