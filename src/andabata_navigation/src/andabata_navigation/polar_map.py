"""Polar traversability map of the paper (section 4.2, eq. 7), vectorised with numpy.

The grid is world-aligned: sector i spans [i, i+1) * 2 pi / num_sectors counter-clockwise from
east, so sector edges fall on east, north, west and south. Annulus a spans [r_{a+1}, r_{a+2});
points inside the central circle r < r_1 or beyond the last radius are not mapped.
"""
import math
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE, POINT_INDEFINITE, POINT_NO_RETURN,
                                        POINT_NONE, POINT_NONTRAVERSABLE, POINT_TRAVERSABLE)

TWO_PI = 2.0 * np.pi
# Point labels that count in a cell: TRAVERSABLE, NONTRAVERSABLE, INDEFINITE (NONE does not);
# NO_RETURN (expected ground that gave no return: water, a drop) counts as NONTRAVERSABLE.
_MIN_LABEL = min(POINT_TRAVERSABLE, POINT_NONTRAVERSABLE, POINT_INDEFINITE)
_MAX_LABEL = max(POINT_TRAVERSABLE, POINT_NONTRAVERSABLE, POINT_INDEFINITE)
_NUM_LABELS = _MAX_LABEL + 1


def paper_radii(tau=1.0682, num_radii=10, max_radius=10.0):
    """Radii r_j = R (tau^j - 1) / (tau^N - 1), j = 1..N, of eq. (7) [m]."""
    if not tau > 1.0 or num_radii < 2 or not max_radius > 0.0:
        raise ValueError('need tau > 1, num_radii >= 2, max_radius > 0 (got %r, %r, %r)'
                         % (tau, num_radii, max_radius))
    j = np.arange(1, num_radii + 1, dtype=float)
    return max_radius * (tau ** j - 1.0) / (tau ** num_radii - 1.0)


def _bearing_sector(dx, dy, num_sectors):
    """Sector of each point (dx, dy) by arctan2: the reference _SectorTable keeps near edges."""
    # atan2(-dy, -dx) + pi is the bearing in [0, 2 pi] (sector 0 starts at east); NaN
    # bearings cast to garbage, unmapped by the annulus.
    with np.errstate(invalid='ignore'):
        sector = (np.arctan2(-dy, -dx) + np.pi) * (num_sectors / TWO_PI)
        sector = sector.astype(np.int64)
    np.minimum(sector, num_sectors - 1, out=sector)  # exactly 2 pi
    return sector


class _SectorTable:
    """Sector of each point times `scale` (int64), without arctan2 (a third of the map's time).

    With num_sectors a multiple of 8 (up to 248: the table index is a uint8), the bearing is
    folded into the first octant (|dx|, |dy|, which one is larger) and its tangent min/max
    compared with the tangents of the sector edges there; a table turns (signs, fold, edge
    count) into the sector. Points within EDGE_EPS of an edge (incl. the axes and diagonals)
    take _bearing_sector's answer: the two only differ by rounding that close to an edge, so
    the cells are exactly arctan2's. Other sector counts use _bearing_sector throughout."""

    EDGE_EPS = 1e-9   # [-] in tan(bearing); both methods err by < 1e-14 there

    def __init__(self, num_sectors, scale):
        self.num_sectors, self.scale = num_sectors, scale
        per = num_sectors // 8 if num_sectors % 8 == 0 and num_sectors <= 248 else 0
        self.edges = np.tan(np.arange(per + 1) * (TWO_PI / num_sectors))
        self.edges[per] = 1.0 if per else 0.0  # tan(pi / 4), not 0.9999999999999999
        # table[negative dy, negative dx, |dy| > |dx|, edges at least EDGE_EPS below]
        table = np.zeros((2, 2, 2, per + 1), dtype=np.int64)
        for neg_y in (0, 1):
            for neg_x in (0, 1):
                quadrant = (0, 1, 3, 2)[2 * neg_y + neg_x]
                for steep in (0, 1):
                    for below in range(1, per + 1):
                        inside = below - 1    # sector within the folded octant
                        if steep != quadrant % 2:   # past the diagonal: mirrored
                            inside = 2 * per - 1 - inside
                        table[neg_y, neg_x, steep, below] = (quadrant * 2 * per + inside) * scale
        self.table = table.ravel()
        self.per = per

    def sector_key(self, dx, dy):
        if not self.per:
            return _bearing_sector(dx, dy, self.num_sectors) * self.scale
        ax, ay = np.abs(dx), np.abs(dy)
        with np.errstate(invalid='ignore', divide='ignore'):
            t = np.minimum(ax, ay)
            t /= np.maximum(ax, ay)           # tan of the folded bearing, in [0, 1]
        below = np.zeros(t.shape, dtype=np.uint8)
        near = np.zeros(t.shape, dtype=np.uint8)
        for e in self.edges:
            np.add(below, t >= e + self.EDGE_EPS, out=below)
            np.add(near, t > e - self.EDGE_EPS, out=near)
        near = np.flatnonzero(near != below)
        code = np.multiply(dy < 0, np.uint8(2 * 2 * (self.per + 1)))
        code += np.multiply(dx < 0, np.uint8(2 * (self.per + 1)))
        code += np.multiply(ay > ax, np.uint8(self.per + 1))
        code += below
        key = np.take(self.table, code)
        if near.size:
            key[near] = _bearing_sector(dx[near], dy[near], self.num_sectors) * self.scale
        return key


@dataclass
class PolarMap:
    """Cell arrays are shaped (num_sectors, num_annuli); annulus 0 is the innermost ring."""
    center: tuple
    radii: np.ndarray
    labels: np.ndarray
    point_counts: np.ndarray
    traversable_counts: np.ndarray
    nontraversable_counts: np.ndarray
    heights: np.ndarray = None   # mean z of each cell's classified points [m], NaN if none/2D
    ground: np.ndarray = None    # mean z of each cell's traversable points [m], NaN if none/2D
    obstacles: np.ndarray = None  # (N, 2) obstacle points (x, y) relative to the centre [m]

    @property
    def num_sectors(self):
        return self.labels.shape[0]

    @property
    def num_annuli(self):
        return self.labels.shape[1]

    @property
    def sector_width(self):
        return TWO_PI / self.num_sectors


class _Scan:
    """One scan's points binned around a centre: what both the map and the obstacles need."""

    def __init__(self, builder, points, labels, center):
        pts = np.asarray(points)
        lab = np.asarray(labels)
        if pts.ndim != 2 or pts.shape[1] < 2:
            raise ValueError('points must be shaped (N, 2 or 3), got %r' % (pts.shape,))
        if lab.shape != (pts.shape[0],):
            raise ValueError('labels must be shaped (%d,), got %r' % (pts.shape[0], lab.shape))
        if not np.all(np.isfinite(center[:2])):
            raise ValueError('map centre must be finite, got %r' % (center,))
        self.dx = pts[:, 0] - center[0]
        self.dy = pts[:, 1] - center[1]
        self.r2 = self.dx * self.dx + self.dy * self.dy
        self.labels = lab
        self.z = pts[:, 2].astype(float, copy=False) if pts.shape[1] >= 3 else None
        n_cells = builder.num_sectors * builder.num_annuli
        # key = (cell + 1) * _NUM_LABELS + label, 0 for unmapped points and labels other than
        # TRAVERSABLE/NONTRAVERSABLE/INDEFINITE (dummy cell 0 / label column NONE, dropped
        # afterwards): one bincount over it counts every (cell, label), no boolean indexing.
        lab = lab.astype(np.int64)
        self.no_return = lab == POINT_NO_RETURN
        self.any_no_return = bool(self.no_return.any())
        if self.any_no_return:
            lab[self.no_return] = POINT_NONTRAVERSABLE
        if lab.size and (lab.max() > _MAX_LABEL or lab.min() < 0):
            lab[(lab > _MAX_LABEL) | (lab < 0)] = POINT_NONE
        self.key = builder.cell_key(self.dx, self.dy, self.r2, lab)
        size = (n_cells + 1) * _NUM_LABELS
        self.hist = np.bincount(self.key, minlength=size).reshape(n_cells + 1, _NUM_LABELS)[1:]
        if self.z is not None:
            # z summed per (cell, label) at once: the TRAVERSABLE column is the ground, the
            # classified columns together all points (the same sums, added in another order).
            sums = np.bincount(self.key, weights=self.z, minlength=size).reshape(
                n_cells + 1, _NUM_LABELS)[1:]
            self.ground_sum = sums[:, POINT_TRAVERSABLE].copy()
            self.zsum = sums[:, _MIN_LABEL:].sum(axis=1)
        else:
            self.zsum = np.full(n_cells, np.nan)
            self.ground_sum = np.full(n_cells, np.nan)

    def cells_of(self, idx):
        """Flat cell index (sector * num_annuli + annulus) of the points idx, -1 where unmapped."""
        return self.key[idx] // _NUM_LABELS - 1


class PolarMapBuilder:
    """Builds polar maps from classified points (x, y[, z]) and PointLabel labels.

    Besides the paper's cells, build() returns the *obstacle points* (our addition): points
    labelled nontraversable within obstacle_range [m] of the centre that stand between
    step_height and overhang_height [m] above the ground of their cell, or lie more than
    step_height below it (the walls of a ditch) (the mean height of the
    cell's traversable points, else of the nearest such cell toward the robot, else the
    robot's own ground). Flat ground misclassified nontraversable lies on the ground and is no
    obstacle; a post, a fence or a bough at 0.4 m is; a canopy the robot drives under is not.
    Without z (2D points) every nontraversable point in range is an obstacle. NO_RETURN points
    (water, a drop-off: expected ground that gave no return) are obstacles at any height and
    count as nontraversable in their cell, so such a cell is never green.

    sensor_height [m]: the scanner's optical centre above base_link (0 = unknown). With it, a
    point below its ground by d is moved to where its ray crossed that ground, r h / (h + d)
    from the centre (h: the scanner above that ground): the rim of a ditch lies inside the
    scanner's blind radius, its floor and far wall are what the scan holds, and the ray
    passed over the hole there. The centre stands for the ray's origin; when the robot has
    driven toward the point since, the crossing still lies over the hole, only farther in."""

    def __init__(self, radii, num_sectors=32, nontraversable_fraction=0.15,
                 traversable_fraction=0.85, overhang_height=1.5, step_height=0.2,
                 obstacle_range=0.0, sensor_height=0.0):
        radii = np.asarray(radii, dtype=float)
        if radii.ndim != 1 or radii.size < 2 or np.any(np.diff(radii) <= 0) or radii[0] <= 0:
            raise ValueError('radii must be positive and strictly increasing, got %r' % (radii,))
        if num_sectors < 1:
            raise ValueError('num_sectors must be >= 1, got %r' % num_sectors)
        if not 0.0 < nontraversable_fraction <= 1.0 or not 0.0 <= traversable_fraction < 1.0:
            raise ValueError('fractions must lie in (0, 1]: %r, %r'
                             % (nontraversable_fraction, traversable_fraction))
        if not 0.0 <= step_height < overhang_height:
            raise ValueError('need 0 <= step_height < overhang_height [m], got %r, %r'
                             % (step_height, overhang_height))
        if not 0.0 <= obstacle_range <= radii[-1]:
            raise ValueError('obstacle_range must lie in [0, %g] m, got %r'
                             % (radii[-1], obstacle_range))
        if not (math.isfinite(sensor_height) and sensor_height >= 0.0):
            raise ValueError('sensor_height must be >= 0 m, got %r' % (sensor_height,))
        self.sensor_height = float(sensor_height)
        self.overhang_height = float(overhang_height)
        self.step_height = float(step_height)
        self.obstacle_range = float(obstacle_range)
        self.radii = radii
        self.num_sectors = int(num_sectors)
        self.num_annuli = radii.size - 1
        self._radii2 = radii ** 2
        # The radii below a point are counted in uint8 while its key's annulus part fits.
        self._count_dtype = np.uint8 if radii.size * _NUM_LABELS < 256 else np.int64
        self._sector_table = _SectorTable(self.num_sectors, self.num_annuli * _NUM_LABELS)
        # Exact rationals: integer comparisons keep the 15 % / 85 % edges free of rounding.
        self.nontraversable_fraction = Fraction(nontraversable_fraction).limit_denominator(10000)
        self.traversable_fraction = Fraction(traversable_fraction).limit_denominator(10000)

    def cell_index(self, points, center):
        """Flat cell index (sector * num_annuli + annulus) per point, -1 where unmapped.

        NaN or infinite coordinates are unmapped."""
        pts = np.asarray(points)
        dx = pts[:, 0] - center[0]
        dy = pts[:, 1] - center[1]
        return self.cell_index_of(dx, dy, dx * dx + dy * dy)

    def cell_index_of(self, dx, dy, r2):
        key = self.cell_key(dx, dy, r2, np.full(np.shape(r2), POINT_TRAVERSABLE))
        return key // _NUM_LABELS - 1

    def cell_key(self, dx, dy, r2, labels):
        """(cell + 1) * _NUM_LABELS + label per point (int64), 0 where unmapped; labels must
        lie in [0, _NUM_LABELS)."""
        # Radii below r, counted (ten comparisons are cheaper than searchsorted; NaN compares
        # False): annulus = count - 1, mapped when 1 <= count <= num_annuli.
        count = np.zeros(np.shape(r2), dtype=self._count_dtype)
        for edge in self._radii2:
            np.add(count, r2 >= edge, out=count)
        key = self._sector_table.sector_key(dx, dy)
        key += count * self._count_dtype(_NUM_LABELS)
        key += labels
        key *= (count >= 1) & (count <= self.num_annuli)
        return key

    def build(self, points, labels, center, fallback=None):
        """Map of the points around center (x, y[, z]) [m]; labels are PointLabel constants.
        center's z (the robot's ground, base_link) is the ground of the inner circle.

        fallback: optional (points, labels) of the previous 3D scan. A cell without any point
        of this scan takes its counts from the fallback instead (our rule, not the paper's): a
        rotating scanner on a turning robot leaves angular gaps in a scan, and a gap read as
        "empty" would hide an obstacle that the previous scan saw."""
        scan = _Scan(self, points, labels, center)
        hist, zsum, gsum = scan.hist, scan.zsum, scan.ground_sum
        old, unseen = None, None
        if fallback is not None:
            unseen = hist.sum(axis=1) == 0
            if unseen.any():
                old = _Scan(self, fallback[0], fallback[1], center)
                hist[unseen], zsum[unseen], gsum[unseen] = (
                    old.hist[unseen], old.zsum[unseen], old.ground_sum[unseen])
        trav = hist[:, POINT_TRAVERSABLE]
        nontrav = hist[:, POINT_NONTRAVERSABLE]
        total = trav + nontrav + hist[:, POINT_INDEFINITE]
        shape = (self.num_sectors, self.num_annuli)
        with np.errstate(invalid='ignore', divide='ignore'):
            heights = np.where(total > 0, zsum / total, np.nan)
            ground = np.where(trav > 0, gsum / trav, np.nan).reshape(shape)
        obstacles = self._obstacles(scan, ground, center)
        if old is not None and self.obstacle_range > 0.0:
            cells = old.cells_of(slice(None))
            in_unseen = cells >= 0
            in_unseen[in_unseen] = unseen[cells[in_unseen]]
            obstacles = np.concatenate([obstacles, self._obstacles(old, ground, center,
                                                                   in_unseen)])
        return PolarMap(heights=heights.reshape(shape), obstacles=obstacles, ground=ground,
                        center=tuple(float(c) for c in center), radii=self.radii.copy(),
                        labels=self.label_cells(total, trav, nontrav).reshape(shape),
                        point_counts=total.reshape(shape),
                        traversable_counts=trav.reshape(shape),
                        nontraversable_counts=nontrav.reshape(shape))

    def _obstacles(self, scan, ground, center, only=None):
        """(N, 2) obstacle points of a binned scan relative to the centre (class docstring)."""
        if self.obstacle_range <= 0.0:
            return np.zeros((0, 2))
        in_range = scan.r2 < self.obstacle_range ** 2
        if only is not None:
            in_range &= only
        idx = np.flatnonzero(in_range & (scan.labels == POINT_NONTRAVERSABLE))
        scale = np.ones(idx.size)
        if scan.z is not None and idx.size:
            inner = scan.r2[idx] < self._radii2[0]
            base = float(center[2]) if len(center) > 2 and np.isfinite(center[2]) else np.nan
            # Cells without a traversable point take the ground of the nearest such cell inside
            # them in their sector, else the robot's: flat index of that cell, -1 for none.
            src = np.where(np.isnan(ground), -1, np.arange(ground.size).reshape(ground.shape))
            src = np.maximum.accumulate(src, axis=1).ravel()
            src = np.where(inner, -1, src[np.maximum(scan.cells_of(idx), 0)])
            under = np.where(src >= 0, ground.ravel()[src], base)
            rise = scan.z[idx] - under
            with np.errstate(invalid='ignore'):   # no ground known (NaN): not an obstacle
                keep = (np.abs(rise) >= self.step_height) & (rise <= self.overhang_height)
            idx, rise, under, scale = idx[keep], rise[keep], under[keep], scale[keep]
            if self.sensor_height > 0.0 and np.isfinite(base):
                # below the ground: where the ray crossed it (class docstring)
                h = base + self.sensor_height - under
                with np.errstate(divide='ignore', invalid='ignore'):
                    scale = np.where((rise < 0.0) & (h > 0.0), h / (h - rise), 1.0)
        # No-return points lie on the expected ground: obstacles whatever their height.
        if scan.any_no_return:
            no_return = np.flatnonzero(in_range & scan.no_return)
            idx = np.concatenate([idx, no_return])
            scale = np.concatenate([scale, np.ones(no_return.size)])
        return np.column_stack([scan.dx[idx] * scale, scan.dy[idx] * scale])

    def label_cells(self, total, trav, nontrav):
        """Paper rules: empty; >= 15 % nontraversable -> red; > 85 % traversable -> green;
        otherwise grey. Red wins over green (both cannot hold with the default fractions)."""
        tf, nf = self.traversable_fraction, self.nontraversable_fraction
        labels = np.full(total.shape, CELL_INDEFINITE, dtype=np.uint8)
        labels[trav * tf.denominator > tf.numerator * total] = CELL_TRAVERSABLE
        labels[nontrav * nf.denominator >= nf.numerator * total] = CELL_NONTRAVERSABLE
        labels[total == 0] = CELL_EMPTY
        return labels


def cell_corners(radii, num_sectors, steps=2):
    """Outline vertices (x, y) of every cell relative to the centre, for display.

    Returns an array shaped (num_sectors, num_annuli, 2 * (steps + 1), 2): the inner arc
    counter-clockwise followed by the outer arc clockwise."""
    radii = np.asarray(radii, dtype=float)
    width = TWO_PI / num_sectors
    frac = np.linspace(0.0, 1.0, steps + 1)
    ang = (np.arange(num_sectors)[:, None] + frac[None, :]) * width         # (S, steps+1)
    unit = np.stack([np.cos(ang), np.sin(ang)], -1)[:, None]                # (S, 1, steps+1, 2)
    inner = radii[None, :-1, None, None] * unit
    outer = radii[None, 1:, None, None] * unit
    return np.concatenate([inner, outer[:, :, ::-1]], axis=2)
