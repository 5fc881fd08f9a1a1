"""The path the robot really drives until the next map, checked against obstacle points (ours).

The corridor rule (direction.blocked_lines) checks a straight corridor from the current pose
along each candidate line. Steering does not drive that line: it turns toward the direction
with omega = g delta while driving on at v cos(delta) (`slow_turns`), saturated by eqs. (5)-(6),
so a direction 0.4-1.5 rad off the heading makes the robot arc, and between two maps (up to
1.4 s apart) it moves 0.3-0.4 m along that arc; a post beside the robot that the straight
corridor misses can meet the chassis side on the way (clutter test seeds 302 and 308 of an
earlier bench). SweptArc integrates steering's own control law for `horizon` seconds from the
current pose and reports a direction as hit when an obstacle point comes inside the footprint
(its bounding rectangle, grown by `padding`) at any step. A point already inside the padded
footprint at the start is checked against the bare footprint only: the robot may move on past
something in its padding, as long as the motion does not bring it into contact.
The arcs depend only on the heading error and the speed: they are integrated once per speed
for heading errors `resolution` apart and looked up, so a check costs one footprint test.
"""
from dataclasses import dataclass

import numpy as np

from andabata_navigation.footprint import check_footprint


@dataclass
class SweptArcParams:
    horizon: float = 1.5    # [s] how long the arc is followed (the longest gap between maps)
    step: float = 0.1       # [s] integration step; the footprint is checked at each
    padding: float = 0.05   # [m] added to the footprint rectangle on every side
    g: float = 1.0          # [1/s] steering's heading gain
    slow_turns: bool = True  # steering's v = v_sp max(0, cos delta)
    resolution: float = 0.01  # [rad] arcs are tabulated for heading errors this far apart

    def __post_init__(self):
        if not (self.horizon > 0.0 and 0.0 < self.step <= self.horizon):
            raise ValueError('swept arc: horizon must be > 0 s and step in (0, horizon], got '
                             '%r, %r' % (self.horizon, self.step))
        if not (self.padding >= 0.0 and self.g > 0.0 and 0.0 < self.resolution <= 0.1):
            raise ValueError('swept arc: padding must be >= 0 m, g > 0 1/s and resolution in '
                             '(0, 0.1] rad, got %r, %r, %r'
                             % (self.padding, self.g, self.resolution))


class SweptArc:

    def __init__(self, footprint, y_icr, v_max, params=None):
        poly = check_footprint(footprint)
        if not (y_icr > 0.0 and v_max > 0.0):
            raise ValueError('swept arc: y_icr and v_max must be > 0, got %r, %r'
                             % (y_icr, v_max))
        self.y_icr, self.v_max = float(y_icr), float(v_max)
        self.params = params or SweptArcParams()
        (self.x0, self.y0), (self.x1, self.y1) = poly.min(axis=0), poly.max(axis=0)
        self.steps = int(np.ceil(self.params.horizon / self.params.step - 1e-9))
        # Points farther than this from the start cannot be reached within the horizon.
        self.circumradius = float(np.hypot(*poly.T).max()) + self.params.padding
        half = int(np.ceil(np.pi / self.params.resolution))
        self.table_deltas = np.linspace(-np.pi, np.pi, 2 * half + 1)
        self.tables = {}   # speed [m/s] -> poses() of table_deltas, cos and sin of their yaw

    def poses(self, deltas, speed):
        """(K, steps, 3) poses (x, y, yaw change) [m, m, rad] after each step, relative to the
        start pose with its heading along +x, for initial heading errors deltas (K,) [rad]."""
        p = self.params
        delta = np.asarray(deltas, dtype=float).copy()
        x, y, yaw = np.zeros_like(delta), np.zeros_like(delta), np.zeros_like(delta)
        out = np.empty(delta.shape + (self.steps, 3))
        for k in range(self.steps):
            v = speed * (np.maximum(0.0, np.cos(delta)) if p.slow_turns else 1.0)
            omega = p.g * delta
            e = np.maximum(1.0, (np.abs(v) + self.y_icr * np.abs(omega)) / self.v_max)
            v, omega = v / e, omega / e   # eqs. (5)-(6)
            mid = yaw + 0.5 * omega * p.step
            x = x + v * np.cos(mid) * p.step
            y = y + v * np.sin(mid) * p.step
            yaw = yaw + omega * p.step
            delta = delta - omega * p.step
            out[..., k, 0], out[..., k, 1], out[..., k, 2] = x, y, yaw
        return out

    def lookup(self, deltas, speed):
        """poses() of the tabulated heading errors nearest to deltas (wrapped) [rad]."""
        return self._lookup(deltas, speed)[0]

    def _lookup(self, deltas, speed):
        """lookup() and the cos and sin of its yaw changes (K, steps)."""
        table = self.tables.get(speed)
        if table is None:
            if len(self.tables) > 8:   # mission speeds change rarely: keep a few
                self.tables.clear()
            poses = self.poses(self.table_deltas, speed)
            table = self.tables[speed] = (poses, np.cos(poses[..., 2]), np.sin(poses[..., 2]))
        step = self.table_deltas[1] - self.table_deltas[0]
        wrapped = (np.asarray(deltas, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
        i = np.rint((wrapped + np.pi) / step).astype(np.int64)
        return table[0][i], table[1][i], table[2][i]

    def inside(self, local, margin):
        """Whether points (..., 2) in base_link lie in the footprint rectangle grown by margin
        (broadcast against local's leading axes) [m]."""
        return self.inside_xy(local[..., 0], local[..., 1], margin)

    def inside_xy(self, x, y, margin):
        """inside() of the points' coordinates x, y given apart (no stacking) [m]."""
        return ((x >= self.x0 - margin) & (x <= self.x1 + margin)
                & (y >= self.y0 - margin) & (y <= self.y1 + margin))

    def hits(self, obstacles, heading, directions, speed):
        """(K,) bool: driving toward each of directions (K,) [rad] from heading [rad] at
        speed [m/s] brings an obstacle point (N, 2) [m] relative to the robot (world-aligned
        axes) into the footprint within the horizon."""
        directions = np.atleast_1d(np.asarray(directions, dtype=float))
        pts = np.asarray(obstacles, dtype=float).reshape(-1, 2)
        reach = self.circumradius + abs(speed) * self.params.horizon
        pts = pts[pts[:, 0] * pts[:, 0] + pts[:, 1] * pts[:, 1] < reach ** 2]
        if pts.size == 0 or directions.size == 0:
            return np.zeros(directions.size, dtype=bool)
        c, s = np.cos(heading), np.sin(heading)
        start = np.column_stack([c * pts[:, 0] + s * pts[:, 1], -s * pts[:, 0] + c * pts[:, 1]])
        margin = np.where(self.inside(start, self.params.padding), 0.0, self.params.padding)
        pose, cy, sy = self._lookup(directions - heading, float(speed))   # (K, steps, ...)
        dx = start[:, 0] - pose[..., 0, None]                             # (K, steps, N)
        dy = start[:, 1] - pose[..., 1, None]
        cy, sy = cy[..., None], sy[..., None]
        # the points in base_link at each step
        return self.inside_xy(cy * dx + sy * dy, cy * dy - sy * dx, margin).any(axis=(1, 2))
