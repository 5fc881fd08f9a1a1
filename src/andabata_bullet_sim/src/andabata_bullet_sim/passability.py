"""Is a world passable for the robot? A grid planner on footprint-dilated obstacles (no ROS).

Every solid object (rock, trunk, grass, fence, barrier, box, cylinder) and every ditch is
rasterised onto a grid of the world's extent; the free space is where the distance to the
nearest occupied cell exceeds the footprint's half width (the obstacles dilated by a disc of
that radius, scipy's exact Euclidean distance transform), and the world is passable when the
start and the goal lie in one connected region of it (8-neighbour breadth-first labelling);
Canopies and puddles are not
solid for the robot and do not count.
"""
import math
import numpy as np
from scipy import ndimage

SOLID = ('rock', 'tree', 'grass', 'fence', 'barrier', 'box', 'cylinder', 'ditch')


class Grid:
    """Occupancy of a world's extent at `res` [m]; cell (j, i) at (x0 + i res, y0 + j res)."""

    def __init__(self, extent, res):
        self.res = float(res)
        self.nx = int(math.ceil(extent[0] / res)) + 1
        self.ny = int(math.ceil(extent[1] / res)) + 1
        self.x0, self.y0 = -extent[0] / 2.0, -extent[1] / 2.0
        self.occupied = np.zeros((self.ny, self.nx), dtype=bool)
        self.gx = self.x0 + self.res * np.arange(self.nx)
        self.gy = self.y0 + self.res * np.arange(self.ny)

    def cell(self, x, y):
        return (int(round((y - self.y0) / self.res)), int(round((x - self.x0) / self.res)))

    def inside(self, x, y):
        j, i = self.cell(x, y)
        return 0 <= j < self.ny and 0 <= i < self.nx

    def _window(self, x, y, reach):
        i0 = max(int(math.floor((x - reach - self.x0) / self.res)), 0)
        i1 = min(int(math.ceil((x + reach - self.x0) / self.res)) + 1, self.nx)
        j0 = max(int(math.floor((y - reach - self.y0) / self.res)), 0)
        j1 = min(int(math.ceil((y + reach - self.y0) / self.res)) + 1, self.ny)
        xx, yy = np.meshgrid(self.gx[i0:i1], self.gy[j0:j1])
        return (slice(j0, j1), slice(i0, i1)), xx, yy

    def add_disc(self, x, y, radius):
        win, xx, yy = self._window(x, y, radius + self.res)
        self.occupied[win] |= np.hypot(xx - x, yy - y) <= radius + 0.5 * self.res

    def add_rectangle(self, x, y, length, width, yaw):
        win, xx, yy = self._window(x, y, 0.5 * math.hypot(length, width) + self.res)
        c, s = math.cos(yaw), math.sin(yaw)
        u = c * (xx - x) + s * (yy - y)
        v = -s * (xx - x) + c * (yy - y)
        pad = 0.5 * self.res
        self.occupied[win] |= (np.abs(u) <= length / 2 + pad) & (np.abs(v) <= width / 2 + pad)

    def add_polyline(self, points, thickness):
        for (ax, ay), (bx, by) in zip(points[:-1], points[1:]):
            length = math.hypot(bx - ax, by - ay)
            self.add_rectangle((ax + bx) / 2, (ay + by) / 2, length + thickness, thickness,
                               math.atan2(by - ay, bx - ax))


def occupancy(world_objects, extent, res=0.05):
    """Grid of the solid objects of a (validated) world's object list."""
    grid = Grid(extent, res)
    for o in world_objects:
        cls = o['class']
        if cls == 'rock':
            grid.add_rectangle(o['x'], o['y'], o['size'][0], o['size'][1], o.get('yaw', 0.0))
        elif cls == 'tree':
            grid.add_disc(o['x'], o['y'], o['trunk_radius'])
        elif cls in ('grass', 'cylinder'):
            grid.add_disc(o['x'], o['y'], o['radius'])
        elif cls in ('fence', 'barrier'):
            grid.add_polyline(o['points'], o['thickness'])
        elif cls in ('box',):
            grid.add_rectangle(o['x'], o['y'], o['size'][0], o['size'][1], o.get('yaw', 0.0))
        elif cls == 'ditch':
            grid.add_rectangle(o['x'], o['y'], o['length'], o['width'], o.get('yaw', 0.0))
    return grid


def free_space(grid, half_width):
    """Cells where a disc of radius half_width [m] fits: distance to the nearest occupied cell
    (or to the world's edge) above it."""
    border = np.ones((grid.ny + 2, grid.nx + 2), dtype=bool)
    border[1:-1, 1:-1] = ~grid.occupied
    dist = ndimage.distance_transform_edt(border)[1:-1, 1:-1] * grid.res
    return dist > half_width


def connected(free, start, goal):
    """Whether cells start and goal (j, i) lie in one 8-connected region of `free`."""
    labels, _ = ndimage.label(free, structure=np.ones((3, 3)))
    return labels[start] != 0 and labels[start] == labels[goal]


class Impassable(ValueError):
    """The world has no route for the robot; the message says why."""


def check_passable(objects, extent, start, goal, half_width, res=0.05):
    """Raise Impassable unless a robot of footprint half width half_width [m] fits at the start
    (x, y), at the goal (x, y) and along a route between them."""
    grid = occupancy(objects, extent, res)
    free = free_space(grid, half_width)
    cells = []
    for what, (x, y) in (('start', start), ('goal', goal)):
        if not grid.inside(x, y):
            raise Impassable('%s (%.2f, %.2f) is outside the extent' % (what, x, y))
        c = grid.cell(x, y)
        if not free[c]:
            raise Impassable('%s (%.2f, %.2f) is closer than %.2f m (the footprint half width) '
                             'to an obstacle' % (what, x, y, half_width))
        cells.append(c)
    if not connected(free, cells[0], cells[1]):
        raise Impassable('no route from start (%.2f, %.2f) to goal (%.2f, %.2f) for a footprint '
                         '%.2f m wide' % (start[0], start[1], goal[0], goal[1], 2 * half_width))
