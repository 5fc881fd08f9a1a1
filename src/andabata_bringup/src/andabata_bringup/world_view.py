"""What the report needs to know about a world: terrain heights and obstacle footprints.

The simulator owns the world file format; `from_sim_world` adapts its loaded world to this
small, plotting- and geometry-friendly view, so the metrics and figures can be tested on
hand-built worlds without pybullet.
"""
import math
from dataclasses import dataclass, field
from typing import List, Optional, Tuple

import numpy as np

# Classes the robot must not touch (clearance, collisions). Canopy overhangs the robot and puddles
# are harmless water, so they are drawn but do not count for clearance.
HAZARD_CLASSES = ('rock', 'tree', 'trunk', 'grass', 'fence', 'barrier', 'ditch', 'box',
                  'cylinder')


@dataclass
class Obstacle:
    """One object seen from above: a convex footprint polygon (counter-clockwise, metres)."""
    cls: str
    polygon: np.ndarray                  # (V, 2) east, north [m]
    height: float = 0.0                  # [m] above ground (negative: depth of a ditch)
    canopy: Optional[np.ndarray] = None  # (V, 2) canopy footprint for trees [m]

    @property
    def is_hazard(self):
        return self.cls in HAZARD_CLASSES


@dataclass
class WorldView:
    """Extent (xmin, xmax, ymin, ymax) [m], optional terrain grid, obstacles, GPS datum."""
    extent: Tuple[float, float, float, float]
    heights: Optional[np.ndarray] = None      # (rows, cols) [m]; row 0 at ymin
    obstacles: List[Obstacle] = field(default_factory=list)
    datum: Optional[Tuple[float, float]] = None  # latitude, longitude of the origin [deg]
    start: Optional[Tuple[float, float, float]] = None  # x, y [m], yaw [rad]
    goal: Optional[Tuple[float, float]] = None  # the world's own mission goal, x, y [m]

    def height_at(self, x, y):
        """Terrain height [m] at points (nearest grid cell; 0 on flat worlds)."""
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        if self.heights is None:
            return np.zeros(np.broadcast(x, y).shape)
        rows, cols = self.heights.shape
        xmin, xmax, ymin, ymax = self.extent
        c = np.clip(np.round((x - xmin) / (xmax - xmin) * (cols - 1)), 0, cols - 1).astype(int)
        r = np.clip(np.round((y - ymin) / (ymax - ymin) * (rows - 1)), 0, rows - 1).astype(int)
        return self.heights[r, c]

    def hazards(self):
        return [o for o in self.obstacles if o.is_hazard]

    def ditches(self):
        return [o for o in self.obstacles if o.cls == 'ditch']


def rectangle(cx, cy, length, width, yaw=0.0):
    """Counter-clockwise corners of a length x width rectangle centred at (cx, cy)."""
    half = np.array([[1, 1], [-1, 1], [-1, -1], [1, -1]], dtype=float) * [length / 2, width / 2]
    c, s = np.cos(yaw), np.sin(yaw)
    return half @ np.array([[c, s], [-s, c]]) + [cx, cy]


def circle(cx, cy, radius, vertices=24):
    """Counter-clockwise regular polygon circumscribing a circle (conservative footprint)."""
    a = np.linspace(0, 2 * np.pi, vertices, endpoint=False)
    r = radius / np.cos(np.pi / vertices)
    return np.column_stack([cx + r * np.cos(a), cy + r * np.sin(a)])


def ellipse(cx, cy, a, b, yaw=0.0, vertices=24):
    """Counter-clockwise polygon circumscribing an ellipse with semi-axes a (along yaw), b."""
    t = np.linspace(0, 2 * np.pi, vertices, endpoint=False)
    k = 1.0 / np.cos(np.pi / vertices)
    u, v = k * a * np.cos(t), k * b * np.sin(t)
    c, s = np.cos(yaw), np.sin(yaw)
    return np.column_stack([cx + c * u - s * v, cy + s * u + c * v])


def segment(x0, y0, x1, y1, thickness):
    """Footprint of a straight wall (fence, barrier) of the given thickness."""
    length = np.hypot(x1 - x0, y1 - y0)
    return rectangle((x0 + x1) / 2, (y0 + y1) / 2, length, thickness, np.arctan2(y1 - y0, x1 - x0))


def _edges(poly):
    """Edge start points and vectors, (..., V, 2) each."""
    return poly, np.roll(poly, -1, axis=-2) - poly


def points_in_polygon(points, poly):
    """Boolean per point: inside (or on) a convex counter-clockwise polygon."""
    points = np.atleast_2d(points)
    start, vec = _edges(poly)
    rel = points[:, None, :] - start[None, :, :]
    cross = vec[None, :, 0] * rel[..., 1] - vec[None, :, 1] * rel[..., 0]
    return np.all(cross >= -1e-12, axis=1)


def _point_segment_distance(p, a, d):
    """Distances between points p (..., P, 1, 2) and segments a + t d (..., 1, E, 2)."""
    dd = np.maximum(np.sum(d * d, axis=-1), 1e-18)
    t = np.clip(np.sum((p - a) * d, axis=-1) / dd, 0.0, 1.0)
    return np.linalg.norm(p - (a + t[..., None] * d), axis=-1)


def polygon_distances(polys, obstacle):
    """Distance [m] from each convex polygon in polys (S, V, 2) to one convex polygon (W, 2).

    Zero where they overlap (separating-axis test), else the smallest vertex-to-edge distance.
    """
    polys = np.asarray(polys, dtype=float)
    obstacle = np.asarray(obstacle, dtype=float)
    a_start, a_vec = _edges(polys)                       # (S, V, 2)
    b_start, b_vec = _edges(obstacle)                    # (W, 2)
    # a's vertices to b's edges and b's vertices to a's edges.
    d1 = _point_segment_distance(polys[:, :, None, :], b_start[None, None], b_vec[None, None])
    d2 = _point_segment_distance(obstacle[None, :, None, :], a_start[:, None], a_vec[:, None])
    dist = np.minimum(d1.min(axis=(1, 2)), d2.min(axis=(1, 2)))
    # Separating axes: the edge normals of both polygons.
    normals = np.concatenate([
        np.stack([a_vec[..., 1], -a_vec[..., 0]], axis=-1),
        np.broadcast_to(np.stack([b_vec[:, 1], -b_vec[:, 0]], axis=-1),
                        (polys.shape[0],) + b_vec.shape)], axis=1)     # (S, V+W, 2)
    pa = np.einsum('svd,snd->snv', polys, normals)
    pb = np.einsum('wd,snd->snw', obstacle, normals)
    separated = (pa.max(axis=2) < pb.min(axis=2)) | (pb.max(axis=2) < pa.min(axis=2))
    overlap = ~np.any(separated, axis=1)
    dist[overlap] = 0.0
    return dist


def _polyline(points, thickness):
    return [segment(a[0], a[1], b[0], b[1], thickness) for a, b in zip(points[:-1], points[1:])]


def from_sim_world(world, terrain=None):
    """WorldView of a world loaded by andabata_bullet_sim.world (schema in its README)."""
    obstacles = []
    for o in world.objects:
        cls = o['class']
        if cls == 'rock':
            # The simulator's rock is the hull of points at 0.8-1.1 x the half size in every
            # direction: the ellipse at 1.1 x holds it (a conservative footprint).
            obstacles.append(Obstacle(cls, ellipse(o['x'], o['y'], 0.55 * o['size'][0],
                                                   0.55 * o['size'][1], o['yaw']), o['size'][2]))
        elif cls == 'box':
            obstacles.append(Obstacle(cls, rectangle(o['x'], o['y'], o['size'][0], o['size'][1],
                                                     o['yaw']), o['size'][2]))
        elif cls == 'tree':
            obstacles.append(Obstacle('tree', circle(o['x'], o['y'], o['trunk_radius']),
                                      o['trunk_height'],
                                      canopy=circle(o['x'], o['y'], o['canopy_radius'])))
        elif cls in ('grass', 'puddle'):
            obstacles.append(Obstacle(cls, circle(o['x'], o['y'], o['radius']),
                                      o.get('height', 0.0)))
        elif cls == 'cylinder':
            obstacles.append(Obstacle(cls, circle(o['x'], o['y'], o['radius']), o['height']))
        elif cls in ('fence', 'barrier'):
            obstacles += [Obstacle(cls, poly, o['height'])
                          for poly in _polyline(o['points'], o['thickness'])]
        elif cls == 'ditch':
            obstacles.append(Obstacle('ditch', rectangle(o['x'], o['y'], o['length'], o['width'],
                                                         o['yaw']), -o['depth']))
    half_x, half_y = world.extent[0] / 2.0, world.extent[1] / 2.0
    extent = (-half_x, half_x, -half_y, half_y)
    heights = None
    if terrain is not None and terrain.heights is not None:
        ny, nx = terrain.heights.shape
        heights = terrain.heights
        extent = (terrain.x0, terrain.x0 + (nx - 1) * terrain.res,
                  terrain.y0, terrain.y0 + (ny - 1) * terrain.res)
    start = world.start
    goal = None if world.goal is None else (world.goal['x'], world.goal['y'])
    return WorldView(extent=extent, heights=heights, obstacles=obstacles,
                     datum=(world.datum['latitude'], world.datum['longitude']),
                     start=(start['x'], start['y'], start['yaw']), goal=goal)


def load_world_view(path):
    """Loads and validates a world file with the simulator's own loader.

    Raises mission_spec.InputError naming the file and field (the simulator's message).
    """
    from andabata_bringup.mission_spec import InputError
    from andabata_bullet_sim import world as sim_world
    try:
        world = sim_world.load_world(path)
        terrain = sim_world.build_terrain(world)
    except sim_world.WorldError as err:
        raise InputError('world file %s' % err)
    return from_sim_world(world, terrain)


def free_goal(world, distance, clearance=2.5):
    """A goal `distance` m from the start, `clearance` m from every hazard and 3 m inside the
    extent: straight ahead first, then alternately left and right of it by pi/8; None if none.
    """
    x0, y0, yaw = world.start or (0.0, 0.0, 0.0)
    xmin, xmax, ymin, ymax = world.extent
    for k in range(16):
        angle = yaw + (k + 1) // 2 * (math.pi / 8) * (1 if k % 2 else -1)
        goal = np.array([x0 + distance * math.cos(angle), y0 + distance * math.sin(angle)])
        if not (xmin + 3 < goal[0] < xmax - 3 and ymin + 3 < goal[1] < ymax - 3):
            continue
        if not any(points_in_polygon(goal[None], _grown(o.polygon, clearance))[0]
                   for o in world.obstacles if o.cls != 'puddle'):
            return goal
    return None


def _grown(polygon, margin):
    """The polygon with each vertex moved `margin` m away from its centroid."""
    out = polygon - polygon.mean(axis=0)
    return polygon + margin * out / np.maximum(np.linalg.norm(out, axis=1, keepdims=True), 1e-9)


def mission_goal(world, distance):
    """(x, y) [m] of a one-waypoint mission in a world: its own goal (generated clutter and
    forest worlds have one), else `free_goal`'s; None if there is neither."""
    if world.goal is not None:
        return np.array(world.goal, dtype=float)
    return free_goal(world, distance)
