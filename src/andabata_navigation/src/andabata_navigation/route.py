"""A route to the goal round the obstacles seen so far: the global hint of the reactive choice
(ours; the paper steers straight at the goal).

The polar map's choice J = G / T has no memory: G pulls toward the straight goal bearing, so in
front of a baffle whose way round lies behind the robot it swings back and forth. The route
planner keeps the obstacle points of past scans in the fixed frame (an
obstacle_memory.ObstacleMemory with a long max_age: one point store), rasterises those within
a square `window` around the robot into a grid of `resolution` cells, blocks every cell within
the footprint's half width + padding of one (the robot's centre cannot go there) and runs
Dijkstra (scipy.sparse.csgraph, 8-connected) from the robot's cell; unknown cells are free.
Like costmap_2d's inflation, a step into a cell within the footprint's circumradius + padding
of an obstacle (where the local rules forbid turning in place) costs 1 + `near_cost` times its
length: the path keeps to the middle of corridors and off corners where the polar map's rules
would leave no line, and still takes a gap narrower than the turning circle when it is the
only way. The target is the goal's cell; with the goal outside the window, the reachable cell
of the window's edge that minimises path length + straight distance to the goal. The bearing
to a carrot `lookahead` metres along the path replaces the straight goal bearing in G: the
polar map and its admissibility rules still decide where the robot can drive (like
move_base's global and local planners).

A visible carrot: where the path bends round an obstacle close by (a zigzag through a gap),
the straight chord to the carrot cuts the corner through blocked cells, and no straight line
of the polar map's `clearance_reach` fits the bend. Then the carrot is the farthest path point
before it whose chord keeps the clearance (no blocked cell), and the route's `reach` is its
distance (at least the turning circle's): the lines within `carrot_band` of its bearing need
be clear of obstacle points only that far (DirectionChooser.choose), so the robot takes the
bend one leg at a time, re-planned at every map. A clear chord leaves reach infinite: nothing
changes in the open.

No route (the goal's cell cannot be reached, or lies in a blocked cell) gives the straight
bearing and a reason: the local rules and the recovery chain then act as without the route.
"""
import math
from dataclasses import dataclass

import cv2
import numpy as np
from scipy.sparse import csr_matrix
from scipy.sparse.csgraph import dijkstra

from andabata_navigation.obstacle_memory import ObstacleMemory

NAMES = ('enabled', 'max_age', 'range', 'resolution', 'window', 'lookahead', 'near_cost',
         'carrot_band')
# 8-connected grid: (row, col) offsets, one per pair of opposite neighbours
STEPS = ((0, 1), (1, 0), (1, 1), (1, -1))


@dataclass
class RouteParams:
    enabled: bool
    max_age: float      # [s] sim time obstacle points are remembered
    range: float        # [m] obstacle points of a map this close to its centre are remembered
    resolution: float   # [m] grid cell side (and one remembered point per cell and scan)
    window: float       # [m] half side of the square grid around the robot
    lookahead: float    # [m] along the path to the carrot
    near_cost: float    # [-] extra cost per metre within the turning circle's reach
    carrot_band: float  # [rad] lines this close to a visible carrot's bearing use its reach

    @classmethod
    def from_dict(cls, d):
        """From the parameter mapping (NAMES); a missing, unknown or bad value is an error."""
        if not isinstance(d, dict) or set(d) != set(NAMES):
            have = set(d) if isinstance(d, dict) else set()
            raise ValueError('route parameters: missing %s, unknown %s'
                             % (sorted(set(NAMES) - have) or 'none',
                                sorted(have - set(NAMES)) or 'none'))
        p = cls(bool(d['enabled']), *(float(d[k]) for k in NAMES[1:]))
        if not (p.max_age > 0.0 and p.range > 0.0 and p.resolution > 0.0
                and p.window > p.resolution and p.lookahead > 0.0 and p.near_cost >= 0.0
                and 0.0 <= p.carrot_band < math.pi):
            raise ValueError('route: need max_age > 0 s, range > 0 m, resolution > 0 m, '
                             'window > resolution, lookahead > 0 m, near_cost >= 0, '
                             'carrot_band in [0, pi) rad, got %r' % (d,))
        return p


@dataclass
class Route:
    bearing: float        # [rad] toward the carrot, or the straight goal bearing without a route
    reason: str           # '' with a route, else why there is none
    path: np.ndarray      # (K, 2) fixed-frame points from the robot to the target [m]
    reach: float = math.inf   # [m] a visible carrot's distance (module docstring), else inf


class RoutePlanner:

    def __init__(self, params, clearance, turn_clearance):
        """params: RouteParams; clearance: footprint half width + padding [m] (footprint.py),
        the distance the robot's centre keeps from an obstacle point; turn_clearance:
        circumradius + padding [m], within which a step costs 1 + near_cost per metre (and
        the least reach of a visible carrot)."""
        if not 0.0 <= clearance <= turn_clearance:
            raise ValueError('route clearance must satisfy 0 <= clearance <= turn_clearance '
                             '[m], got %r, %r' % (clearance, turn_clearance))
        self.params, self.clearance = params, float(clearance)
        self.turn_clearance = float(turn_clearance)
        self.memory = ObstacleMemory(params.max_age, params.range, params.resolution)
        self.disc, self.turn_disc = (self.disc_of(r) for r in (clearance, turn_clearance))

    def disc_of(self, radius):
        """Structuring element: the cells within radius [m] of the centre cell."""
        r = int(math.floor(radius / self.params.resolution))
        yy, xx = np.mgrid[-r:r + 1, -r:r + 1]
        return ((xx ** 2 + yy ** 2) * self.params.resolution ** 2 <= radius ** 2).astype(np.uint8)

    def remember(self, scan_id, stamp, now, center, obstacles):
        """Stores the obstacle points (N, 2) of a map relative to center (x, y) [m] within range
        the first time its scan is seen (ObstacleMemory.remember)."""
        pts = np.asarray(obstacles, dtype=float).reshape(-1, 2)
        pts = pts[np.einsum('ij,ij->i', pts, pts) <= self.params.range ** 2]
        self.memory.remember(scan_id, stamp, now, center, pts)

    def grid(self, robot):
        """(origin (x, y) [m] of cell (0, 0), blocked, near): (n, n) bool grids (row = y,
        col = x) of the window centred on the robot's cell: cells within clearance, and within
        turn_clearance, of a remembered obstacle point."""
        res, half = self.params.resolution, int(round(self.params.window / self.params.resolution))
        n = 2 * half + 1
        # Cells on multiples of resolution, as the memory's points: no second rounding.
        origin = (np.round(np.asarray(robot, dtype=float)[:2] / res) - half) * res
        occupied = np.zeros((n, n), dtype=np.uint8)
        ij = np.round((self.memory.points() - origin) / res).astype(np.int64)[:, ::-1]
        ij = ij[((ij >= 0) & (ij < n)).all(axis=1)]
        occupied[ij[:, 0], ij[:, 1]] = 1
        # OpenCV's dilation: scipy.ndimage's cost as much as the search on this grid
        blocked, near = (cv2.dilate(occupied, d).astype(bool)
                         for d in (self.disc, self.turn_disc))
        # The robot's own cell and the disc around it are free: the local rules keep it off
        # what is that close, and a start inside the dilation would leave no route at all.
        lo, hi = half - self.disc.shape[0] // 2, half + self.disc.shape[0] // 2 + 1
        blocked[lo:hi, lo:hi] &= self.disc == 0
        return origin, blocked, near

    def plan(self, robot, goal):
        """Route from robot (x, y) to goal (x, y) [m], both in the fixed frame."""
        rx, ry = float(robot[0]), float(robot[1])
        gx, gy = float(goal[0]), float(goal[1])
        straight = math.atan2(gy - ry, gx - rx)
        res = self.params.resolution
        origin, blocked, near = self.grid(robot)
        n = blocked.shape[0]
        half = n // 2
        gcol, grow = np.round((np.array([gx, gy]) - origin) / res).astype(int)
        inside = 0 <= grow < n and 0 <= gcol < n
        if inside and blocked[grow, gcol]:
            return Route(straight, 'no route: the goal lies within %.2f m of a remembered '
                         'obstacle' % self.clearance, np.zeros((0, 2)))
        dist, pred = dijkstra(self.graph(~blocked, 1.0 + self.params.near_cost * near),
                              indices=half * n + half, return_predecessors=True)
        if inside:
            target = grow * n + gcol
            if not np.isfinite(dist[target]):
                return Route(straight, 'no route: the goal cannot be reached round the '
                             'remembered obstacles', np.zeros((0, 2)))
        else:
            # Out of the window through its edge: the edge cell with the least path length +
            # straight distance on to the goal (inner cells would lead into the near side of
            # a baffle, whose straight distance ignores the baffle).
            edge = np.zeros((n, n), dtype=bool)
            edge[[0, -1], :] = edge[:, [0, -1]] = True
            rows, cols = np.nonzero(edge)
            cost = dist[rows * n + cols] + np.hypot(origin[0] + cols * res - gx,
                                                    origin[1] + rows * res - gy)
            if not np.isfinite(cost).any():
                return Route(straight, 'no route: the window\'s edge cannot be reached round '
                             'the remembered obstacles', np.zeros((0, 2)))
            k = int(np.argmin(cost))
            target = rows[k] * n + cols[k]
        cells = [target]
        while cells[-1] != half * n + half:
            cells.append(pred[cells[-1]])
        rows, cols = np.divmod(np.array(cells[::-1]), n)
        path = origin + np.column_stack([cols, rows]) * res
        if inside:
            path[-1] = (gx, gy)
        bearing, reach = self.carrot(path, (rx, ry), straight, origin, blocked)
        return Route(bearing, '', path, reach)

    def carrot(self, path, robot, straight, origin, blocked):
        """(bearing [rad], reach [m]) from robot (x, y) to the path's point `lookahead` along it
        (its end if shorter), or to the visible carrot before it (module docstring); the
        straight bearing when the carrot is within a cell of the robot."""
        along = np.concatenate([[0.0], np.cumsum(np.hypot(*np.diff(path, axis=0).T))])
        k = min(int(np.searchsorted(along, self.params.lookahead)), len(path) - 1)
        reach = math.inf
        if not self.chord_clear(robot, path[k], origin, blocked):
            # The disc round the robot is never blocked: path[1] is always visible.
            k -= 1
            while k > 1 and not self.chord_clear(robot, path[k], origin, blocked):
                k -= 1
            reach = max(math.dist(path[k], robot), self.turn_clearance)
        d = path[k] - robot
        if math.hypot(d[0], d[1]) < self.params.resolution:
            return straight, math.inf
        return math.atan2(d[1], d[0]), reach

    def chord_clear(self, a, b, origin, blocked):
        """Whether the segment a-b [m] crosses no blocked cell (sampled every half cell)."""
        res = self.params.resolution
        t = np.linspace(0.0, 1.0, max(2, int(math.ceil(2.0 * math.dist(a, b) / res)) + 1))
        xy = np.asarray(a, dtype=float) + t[:, None] * (np.asarray(b) - np.asarray(a))
        col, row = np.round((xy - origin) / res).astype(np.int64).T
        n = blocked.shape[0]
        ok = (row >= 0) & (row < n) & (col >= 0) & (col < n)
        return not blocked[row[ok], col[ok]].any()

    def graph(self, free, cost):
        """8-connected graph of the free cells of an (H, W) grid, each edge both ways
        (csgraph's own symmetrising costs as much as the search), weighted by its length [m]
        times the mean cost per metre of its two cells (H, W)."""
        h, w = free.shape
        idx = np.arange(h * w).reshape(h, w)
        rows, cols, lengths = [], [], []
        for dr, dc in STEPS:
            a = (slice(0, h - dr), slice(max(0, -dc), w - max(0, dc)))
            b = (slice(dr, h), slice(max(0, dc), w - max(0, -dc)))
            both = free[a] & free[b]
            rows.append(idx[a][both])
            cols.append(idx[b][both])
            lengths.append(self.params.resolution * math.hypot(dr, dc) * 0.5
                           * (cost[a][both] + cost[b][both]))
        rows, cols = np.concatenate(rows), np.concatenate(cols)
        return csr_matrix((np.tile(np.concatenate(lengths), 2),
                           (np.concatenate([rows, cols]), np.concatenate([cols, rows]))),
                          shape=(h * w, h * w))
