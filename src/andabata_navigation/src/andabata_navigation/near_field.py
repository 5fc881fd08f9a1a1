"""Near-field safety layer (ours; not in the paper): is the way just ahead clear, at 40 Hz?

The polar map is built from one 3D scan per 3.3 s: a person walking at 1.3 m/s is 4 m from
where that map saw it. The 2D scans come at 40 Hz, but each is one vertical plane that the
spinning head turns by pi in 3.3 s, so no azimuth is seen more often than once per half turn.
This layer keeps the obstacle points of the 2D scans of the last `memory` seconds (a half turn:
the newest view of every azimuth, and the plane comes back to an azimuth only then, so a walker
leaves a trail no longer than that) in the fixed frame, and at each scan looks for them in the
corridor the footprint sweeps driving straight on (forward or backward): within `stop_distance`
of its front (rear) the robot must not move that way, up to `slow_distance` its speed is scaled
down linearly.

A person walking across the line meets the robot from the side: by the time they are in the
corridor it is too late to stop, and the plane sees them only once per half turn. So points
that are new - no point within `match_radius` in the scans of the plane's previous pass over
their azimuth (older than `revisit`) - count as moving, and for them the corridor is
`moving_margin` wider on either side: one pass of the plane sees a walker of up to
moving_margin / 3.3 s before they reach the corridor. Static things (and grass, whose scatter
has old points all around each new one) keep the narrow corridor, so the robot still drives
along walls and through gaps.

Obstacle points are those `min_height`..`max_height` above the robot's ground plane (base_link's
xy plane, which follows a uniform slope, unlike a levelled one): ground returns and low growth
lie below, a canopy the robot drives under above (the obstacle-point rule of the polar map,
`step_height` / `overhang_height`). Tall grass is an obstacle here as in the simulator, where
it blocks the robot; its scatter is static by the rule above.
"""
from dataclasses import dataclass

import numpy as np

from andabata_navigation.footprint import check_footprint


class ScanError(ValueError):
    """A 2D scan that cannot be used; the message says what is wrong."""


def scan_points(angle_min, angle_increment, ranges, range_min, range_max):
    """Points (N, 3) [m] of a 2D scan in its own frame (the xy plane; returns outside
    [range_min, range_max], +-inf and NaN are no points) and their beam indices (N,).
    ScanError on a malformed scan, and on finite negative ranges: a range is a distance, so the
    driver is broken (below range_min they would be "too close", no points: a clear view)."""
    r = np.asarray(ranges, dtype=float)
    if r.ndim != 1 or len(r) == 0:
        raise ScanError('scan has no ranges')
    if not (np.isfinite(angle_min) and np.isfinite(angle_increment) and angle_increment != 0.0):
        raise ScanError('scan angles are not usable: angle_min %r, angle_increment %r'
                        % (angle_min, angle_increment))
    if not (np.isfinite(range_max) and 0.0 <= range_min < range_max):
        raise ScanError('scan range limits are not usable: range_min %r, range_max %r'
                        % (range_min, range_max))
    negative = np.nonzero(np.isfinite(r) & (r < 0.0))[0]
    if len(negative):
        raise ScanError('%d of %d ranges are negative (beam %d: %r m)'
                        % (len(negative), len(r), negative[0], float(r[negative[0]])))
    ok = np.isfinite(r) & (r >= range_min) & (r <= range_max)
    index = np.nonzero(ok)[0]
    a = angle_min + angle_increment * index
    return np.column_stack([r[ok] * np.cos(a), r[ok] * np.sin(a), np.zeros(len(a))]), index


@dataclass
class NearFieldParams:
    min_height: float = 0.2      # [m] obstacle points stand this high above the ground plane...
    max_height: float = 1.5      # [m] ...and no higher
    padding: float = 0.05        # [m] added to the footprint's half width for the corridor
    stop_distance: float = 0.5   # [m] a point this close ahead of the footprint: no motion that way
    slow_distance: float = 1.5   # [m] speed scaled by (gap - stop) / (slow - stop) below this
    memory: float = 3.4          # [s] points are kept this long (a half turn of the scanner: 3.3 s)
    moving_margin: float = 4.5   # [m] the corridor is this much wider each side for moving points
    match_radius: float = 0.5    # [m] a point with no older one this close is moving...
    revisit: float = 2.3         # [s] ...among those at least this old (the plane's previous pass)


class NearField:
    """Obstacle points of the recent 2D scans (fixed frame) and the speed limits they give."""

    def __init__(self, footprint, params=None):
        poly = check_footprint(footprint)
        self.params = p = params or NearFieldParams()
        if not 0.0 <= p.min_height < p.max_height:
            raise ValueError('near field: need 0 <= min_height < max_height, got %r, %r'
                             % (p.min_height, p.max_height))
        if not 0.0 <= p.stop_distance < p.slow_distance:
            raise ValueError('near field: need 0 <= stop_distance < slow_distance, got %r, %r'
                             % (p.stop_distance, p.slow_distance))
        if not p.memory > 0.0 or not p.padding >= 0.0:
            raise ValueError('near field: memory must be > 0 and padding >= 0, got %r, %r'
                             % (p.memory, p.padding))
        if not (0.0 < p.revisit < p.memory and p.match_radius > 0.0 and p.moving_margin >= 0.0):
            raise ValueError('near field: need 0 < revisit < memory, match_radius > 0 and '
                             'moving_margin >= 0, got %r, %r, %r'
                             % (p.revisit, p.match_radius, p.moving_margin))
        self.front = float(poly[:, 0].max())
        self.rear = float(-poly[:, 0].min())
        self.half_width = float(np.abs(poly[:, 1]).max()) + p.padding
        # points farther than this from base_link cannot be in either corridor
        self.reach = float(np.hypot(max(self.front, self.rear) + p.slow_distance,
                                    self.half_width + p.moving_margin))
        # [(stamp [s], (M, 2) obstacle points in the fixed frame, (M,) moving)], oldest first
        self.scans = []

    def add_scan(self, stamp, points, pose):
        """One 2D scan: points (N, 3) [m] in base_link at its time (non-finite rows are ignored),
        pose (x, y, yaw) of base_link in the fixed frame then. A stamp older than the newest
        (time went back: a restarted bag or simulation) forgets what came before."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        keep = (np.all(np.isfinite(pts), axis=1)
                & (pts[:, 2] >= self.params.min_height) & (pts[:, 2] <= self.params.max_height)
                & (np.hypot(pts[:, 0], pts[:, 1]) <= self.reach))
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        bx, by = pts[keep, 0], pts[keep, 1]
        world = np.column_stack([x + c * bx - s * by, y + s * bx + c * by])
        if self.scans and stamp < self.scans[-1][0]:
            self.scans = []
        self.scans.append((float(stamp), world, self._moving(stamp, world)))
        old = stamp - self.params.memory
        while self.scans[0][0] < old:
            self.scans.pop(0)

    def _moving(self, stamp, world):
        """Which of the points (M, 2) have no point within match_radius in the scans at least
        revisit old (all of them before there are any such scans)."""
        p = self.params
        ref = [w for s, w, _ in self.scans if s <= stamp - p.revisit]
        ref = np.concatenate(ref) if ref else np.zeros((0, 2))
        if not len(world) or not len(ref):
            return np.ones(len(world), bool)
        lo, hi = world.min(axis=0) - p.match_radius, world.max(axis=0) + p.match_radius
        ref = ref[np.all((ref >= lo) & (ref <= hi), axis=1)]
        if not len(ref):
            return np.ones(len(world), bool)
        d2 = ((world[:, None, :] - ref[None, :, :]) ** 2).sum(axis=2)
        return d2.min(axis=1) > p.match_radius ** 2

    def points_in_base(self, pose):
        """The remembered obstacle points (M, 2) in base_link at pose (x, y, yaw) and which of
        them are moving (M,)."""
        if not self.scans:
            return np.zeros((0, 2)), np.zeros(0, bool)
        pts = np.concatenate([w for _, w, _ in self.scans])
        moving = np.concatenate([m for _, _, m in self.scans])
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        dx, dy = pts[:, 0] - x, pts[:, 1] - y
        return np.column_stack([c * dx + s * dy, -s * dx + c * dy]), moving

    def gaps(self, pose):
        """Free distance [m] ahead of the footprint's front and behind its rear along the
        corridor (inf: nothing there), with base_link at pose."""
        b, moving = self.points_in_base(pose)
        inside = np.abs(b[:, 1]) <= self.half_width + np.where(moving, self.params.moving_margin,
                                                               0.0)
        ahead = b[inside & (b[:, 0] > 0.0), 0]
        behind = -b[inside & (b[:, 0] < 0.0), 0]
        gap_ahead = max(0.0, float(ahead.min()) - self.front) if len(ahead) else np.inf
        gap_behind = max(0.0, float(behind.min()) - self.rear) if len(behind) else np.inf
        return gap_ahead, gap_behind

    def scale(self, gap):
        """Factor [0, 1] on the speed toward a gap [m]: 0 within stop_distance, 1 beyond
        slow_distance, linear between."""
        p = self.params
        return float(min(1.0, max(0.0, (gap - p.stop_distance)
                                  / (p.slow_distance - p.stop_distance))))

    def limits(self, pose):
        """Speed factors (forward, backward) with base_link at pose (x, y, yaw)."""
        ahead, behind = self.gaps(pose)
        return self.scale(ahead), self.scale(behind)
