"""Near-field safety layer (ours; not in the paper): is the way just ahead clear, at 40 Hz?

The polar map is built from one 3D scan per 3.3 s: a person walking at 1.3 m/s is 4 m from
where that map saw it. The 2D scans come at 40 Hz, but each is one vertical plane that the
spinning head turns by pi in 3.3 s, so no azimuth is seen more often than once per half turn.
This layer keeps the obstacle points of the recent 2D scans in the fixed frame and at each scan
looks for them in the corridor the footprint sweeps driving straight on (forward or backward):
within `stop_distance` of its front (rear) the robot must not move that way, up to
`slow_distance` its speed is scaled down linearly.

A scan is kept until the plane has seen every azimuth again, so a walker leaves a trail of about
one view: with the plane's azimuth in the fixed frame given (and `sweep_memory` > 0), until the
plane has swept pi (+ SWEEP_MARGIN) since, at least `revisit` and at most `sweep_memory` s;
otherwise for `memory` s (a half turn). The plane sweeps the fixed frame with the head's spin
plus the robot's turn: turning in place against the spin it takes far longer than a half turn,
and a post forgotten after a fixed 3.4 s was driven onto (clutter test world 431).

A person walking across the line meets the robot from the side: by the time they are in the
corridor it is too late to stop, and the plane sees them only once per half turn. So points
that are new - no point within `match_radius` in the scans at least `revisit` old - count as
moving, and ahead of the footprint the corridor is `moving_margin` wider on either side for
them: one pass of the plane sees a walker of up to moving_margin / 3.3 s before they reach the
corridor. Static things (and grass, whose scatter has old points all around each new one) keep
the narrow corridor, so the robot still drives along walls and through gaps.

What "new" is compared with must hold the plane's previous pass over every point that is now
in reach, however the robot moves: the scans of the last `reference_memory` s, kept as a grid
of the newest stamp per square (a robot turning against the head's spin sees an azimuth again
only after more than a half turn; turning with it, after less: `revisit` is well under a half
turn), with points out to twice the reach (a post comes into reach as the robot drives on; it
was seen farther away on the previous pass).
Without that, posts beside a robot driving down a corridor or turning in place counted as
moving and stopped it (clutter tuning worlds: "obstacle 0.00 m ahead").

Obstacle points are those `min_height`..`max_height` above the robot's ground plane (base_link's
xy plane, which follows a uniform slope, unlike a levelled one): ground returns and low growth
lie below, a canopy the robot drives under above (the obstacle-point rule of the polar map,
`step_height` / `overhang_height`). Tall grass is an obstacle here as in the simulator, where
it blocks the robot; its scatter is static by the rule above.
"""
from dataclasses import dataclass

import numpy as np

from andabata_navigation.footprint import check_footprint


CELL = 0.05  # [m] obstacle points are kept one per square of this side
# [rad] beyond pi the plane must sweep before a scan is forgotten: the robot's own motion since
# shifts the bearing of a point it saw by up to ~0.1 rad at 2 m per 0.2 m driven
SWEEP_MARGIN = 0.1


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
    revisit: float = 1.0         # [s] ...among those at least this old...
    reference_memory: float = 10.0  # [s] ...and at most this old
    sweep_memory: float = 0.0    # [s] > 0: points kept until the plane swept pi, up to this long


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
        if not (0.0 < p.revisit < p.memory <= p.reference_memory and p.match_radius > 0.0
                and p.moving_margin >= 0.0):
            raise ValueError('near field: need 0 < revisit < memory <= reference_memory, '
                             'match_radius > 0 and moving_margin >= 0, got %r, %r, %r, %r, %r'
                             % (p.revisit, p.memory, p.reference_memory, p.match_radius,
                                p.moving_margin))
        if p.sweep_memory != 0.0 and not p.revisit < p.sweep_memory <= p.reference_memory:
            raise ValueError('near field: need sweep_memory 0 (off) or revisit < sweep_memory '
                             '<= reference_memory, got %r' % (p.sweep_memory,))
        self.front = float(poly[:, 0].max())
        self.rear = float(-poly[:, 0].min())
        self.half_width = float(np.abs(poly[:, 1]).max()) + p.padding
        # points farther than this from base_link cannot be in either corridor
        self.reach = float(np.hypot(max(self.front, self.rear) + p.slow_distance,
                                    self.half_width + p.moving_margin))
        # [(stamp [s], (M, 2) obstacle points in the fixed frame, (M,) moving, plane azimuth
        # [rad] unwrapped, NaN unknown)], oldest first, points out to 2 reach (the reference
        # of _moving)
        self.scans = []
        self.pending = 0     # the newest scans not yet in the reference grid (< revisit old)
        # Reference of _moving: per square of side match_radius / 2, the newest stamp of a scan
        # at least revisit old with a point in it, wrapped around (index modulo the side): no
        # two points 2 reach + what a robot at up to 3 m/s drives in reference_memory apart
        # share a square.
        self.ref_cell = p.match_radius / 2.0
        side = int(np.ceil((4.0 * self.reach + 3.0 * p.reference_memory) / self.ref_cell))
        self.ref = np.full((side, side), -np.inf)

    def add_scan(self, stamp, points, pose, plane_azimuth=None):
        """One 2D scan: points (N, 3) [m] in base_link at its time (non-finite rows are ignored),
        pose (x, y, yaw) of base_link in the fixed frame then, plane_azimuth [rad] the
        direction of the scan plane in the fixed frame (None: unknown, `memory` alone). A stamp
        older than the newest (time went back: a restarted bag or simulation) forgets what
        came before."""
        pts = np.asarray(points, dtype=float).reshape(-1, 3)
        keep = (np.all(np.isfinite(pts), axis=1)
                & (pts[:, 2] >= self.params.min_height) & (pts[:, 2] <= self.params.max_height)
                & (np.hypot(pts[:, 0], pts[:, 1]) <= 2.0 * self.reach))
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        bx, by = pts[keep, 0], pts[keep, 1]
        world = np.column_stack([x + c * bx - s * by, y + s * bx + c * by])
        # one point per CELL square: a post's column of returns is one point in the plane
        world = world[np.unique(np.floor(world / CELL).astype(np.int64), axis=0,
                                return_index=True)[1]]
        if self.scans and stamp < self.scans[-1][0]:
            self.scans, self.pending = [], 0
            self.ref[:] = -np.inf
        # scans that became revisit old join the reference (in order: newer stamps overwrite)
        while self.pending and self.scans[-self.pending][0] <= stamp - self.params.revisit:
            t, w = self.scans[-self.pending][:2]
            self.ref[self._ref_index(w)] = t
            self.pending -= 1
        azimuth = np.nan if plane_azimuth is None else float(plane_azimuth)
        if self.scans and np.isfinite(self.scans[-1][3]):   # unwrapped: the sweep is a range
            last = self.scans[-1][3]
            azimuth = last + (azimuth - last + np.pi) % (2.0 * np.pi) - np.pi
        self.scans.append((float(stamp), world, self._moving(stamp, world), azimuth))
        self.pending += 1
        # forgotten scans are in the reference grid already (older than revisit)
        del self.scans[:self._forgotten(stamp)]

    def _forgotten(self, stamp):
        """How many of the oldest scans to forget at stamp (module docstring)."""
        p = self.params
        t = np.array([scan[0] for scan in self.scans])
        a = np.array([scan[3] for scan in self.scans])
        if p.sweep_memory <= 0.0 or not np.all(np.isfinite(a)):
            return int(np.count_nonzero(t < stamp - p.memory))
        # azimuth swept from each scan on (the plane moves continuously: the range of them all)
        swept = (np.maximum.accumulate(a[::-1]) - np.minimum.accumulate(a[::-1]))[::-1]
        forget = (t < stamp - p.sweep_memory) | ((swept >= np.pi + SWEEP_MARGIN)
                                                & (t <= stamp - p.revisit))
        return int(np.argmin(forget)) if not forget.all() else len(forget)

    def _ref_index(self, world, offset=(0, 0)):
        ij = np.floor(world / self.ref_cell).astype(np.int64) + offset
        return tuple((ij % self.ref.shape[0]).T)

    def _moving(self, stamp, world):
        """Which of the points (M, 2) have no point of a scan revisit to reference_memory old
        in their own or a neighbouring square of side match_radius / 2 (0.25-0.71 match_radius
        away)."""
        since = stamp - self.params.reference_memory
        static = np.zeros(len(world), bool)
        for di in (-1, 0, 1):
            for dj in (-1, 0, 1):
                static |= self.ref[self._ref_index(world, (di, dj))] >= since
        return ~static

    def points_in_base(self, pose):
        """The remembered obstacle points (M, 2) in base_link at pose (x, y, yaw) and which of
        them are moving (M,)."""
        if not self.scans:
            return np.zeros((0, 2)), np.zeros(0, bool)
        pts = np.concatenate([scan[1] for scan in self.scans])
        moving = np.concatenate([scan[2] for scan in self.scans])
        x, y, yaw = pose
        c, s = np.cos(yaw), np.sin(yaw)
        dx, dy = pts[:, 0] - x, pts[:, 1] - y
        return np.column_stack([c * dx + s * dy, -s * dx + c * dy]), moving

    def gaps(self, pose):
        """Free distance [m] ahead of the footprint's front and behind its rear along the
        corridor (inf: nothing there), with base_link at pose."""
        b, moving = self.points_in_base(pose)
        side = np.abs(b[:, 1])
        # Beside the robot (not ahead of its front, behind its rear), only a point on the bare
        # footprint counts: one in the padding or a moving one is not met by driving straight
        # on, and stopping for it left the robot standing beside posts in clutter.
        beside = (b[:, 0] <= self.front) & (b[:, 0] >= -self.rear)
        inside = np.where(beside, side <= self.half_width - self.params.padding,
                          (side <= self.half_width)
                          | (moving & (side <= self.half_width + self.params.moving_margin)))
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
