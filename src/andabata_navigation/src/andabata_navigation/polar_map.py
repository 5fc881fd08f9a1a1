"""Polar traversability map of the paper (section 4.2, eq. 7), vectorised with numpy.

The grid is world-aligned: sector i spans [i, i+1) * 2 pi / num_sectors counter-clockwise from
east, so sector edges fall on east, north, west and south. Annulus a spans [r_{a+1}, r_{a+2});
points inside the central circle r < r_1 or beyond the last radius are not mapped.
"""
from dataclasses import dataclass
from fractions import Fraction

import numpy as np

from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE, POINT_INDEFINITE,
                                        POINT_NONTRAVERSABLE, POINT_TRAVERSABLE)

TWO_PI = 2.0 * np.pi
# Point labels that count in a cell: TRAVERSABLE, NONTRAVERSABLE, INDEFINITE (NONE does not).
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
    spans: np.ndarray = None     # max - min z of each cell's classified points [m], NaN idem;
    #                              points > overhang_height above the lowest are left out

    @property
    def num_sectors(self):
        return self.labels.shape[0]

    @property
    def num_annuli(self):
        return self.labels.shape[1]

    @property
    def sector_width(self):
        return TWO_PI / self.num_sectors


class PolarMapBuilder:
    """Builds polar maps from classified points (x, y[, z]) and PointLabel labels."""

    def __init__(self, radii, num_sectors=32, nontraversable_fraction=0.15,
                 traversable_fraction=0.85, overhang_height=1.5):
        radii = np.asarray(radii, dtype=float)
        if radii.ndim != 1 or radii.size < 2 or np.any(np.diff(radii) <= 0) or radii[0] <= 0:
            raise ValueError('radii must be positive and strictly increasing, got %r' % (radii,))
        if num_sectors < 1:
            raise ValueError('num_sectors must be >= 1, got %r' % num_sectors)
        if not 0.0 < nontraversable_fraction <= 1.0 or not 0.0 <= traversable_fraction < 1.0:
            raise ValueError('fractions must lie in (0, 1]: %r, %r'
                             % (nontraversable_fraction, traversable_fraction))
        if not overhang_height > 0.0:
            raise ValueError('overhang_height must be > 0 m, got %r' % (overhang_height,))
        self.overhang_height = float(overhang_height)
        self.radii = radii
        self.num_sectors = int(num_sectors)
        self.num_annuli = radii.size - 1
        self._radii2 = radii ** 2
        # Exact rationals: integer comparisons keep the 15 % / 85 % edges free of rounding.
        self.nontraversable_fraction = Fraction(nontraversable_fraction).limit_denominator(10000)
        self.traversable_fraction = Fraction(traversable_fraction).limit_denominator(10000)

    def cell_index(self, points, center):
        """Flat cell index (sector * num_annuli + annulus) per point, -1 where unmapped.

        NaN or infinite coordinates are unmapped."""
        pts = np.asarray(points)
        dx = pts[:, 0] - center[0]
        dy = pts[:, 1] - center[1]
        r2 = dx * dx + dy * dy
        # Annulus = number of radii at or below r, minus one: ten vectorised comparisons are
        # much cheaper than searchsorted, and NaN compares False (-> -1, unmapped).
        annulus = np.full(r2.shape, -1, dtype=np.int32)
        for edge in self._radii2:
            annulus += r2 >= edge
        # arctan2 lies in [-pi, pi]: floor to a signed sector, then fold negatives up by S
        # (sector 0 starts at east). NaN angles cast to garbage, unmapped by their annulus -1.
        with np.errstate(invalid='ignore'):
            sector = np.floor(np.arctan2(dy, dx) * (self.num_sectors / TWO_PI)).astype(np.int32)
        sector = np.where(sector < 0, sector + self.num_sectors, sector)
        np.minimum(sector, self.num_sectors - 1, out=sector)  # +pi and rounding to exactly 2 pi
        ok = (annulus >= 0) & (annulus < self.num_annuli)
        return np.where(ok, sector * self.num_annuli + annulus, -1)

    def build(self, points, labels, center, fallback=None):
        """Map of the points around center (x, y) [m]; labels are PointLabel constants.

        fallback: optional (points, labels) of the previous 3D scan. A cell without any point
        of this scan takes its counts from the fallback instead (our rule, not the paper's): a
        rotating scanner on a turning robot leaves angular gaps in a scan, and a gap read as
        "empty" would hide an obstacle that the previous scan saw."""
        hist, zsum, span = self._histogram(points, labels, center)
        if fallback is not None:
            unseen = hist.sum(axis=1) == 0
            if unseen.any():
                old = self._histogram(fallback[0], fallback[1], center)
                hist[unseen], zsum[unseen], span[unseen] = (a[unseen] for a in old)
        trav = hist[:, POINT_TRAVERSABLE]
        nontrav = hist[:, POINT_NONTRAVERSABLE]
        total = trav + nontrav + hist[:, POINT_INDEFINITE]
        shape = (self.num_sectors, self.num_annuli)
        with np.errstate(invalid='ignore', divide='ignore'):
            heights = np.where(total > 0, zsum / total, np.nan)
        return PolarMap(heights=heights.reshape(shape), spans=span.reshape(shape),
                        center=(float(center[0]), float(center[1])), radii=self.radii.copy(),
                        labels=self.label_cells(total, trav, nontrav).reshape(shape),
                        point_counts=total.reshape(shape),
                        traversable_counts=trav.reshape(shape),
                        nontraversable_counts=nontrav.reshape(shape))

    def _histogram(self, points, labels, center):
        """(cells, labels) point counts, sum of z and z span (max - min) per cell; NaN z
        for 2D points, NaN span for empty cells."""
        pts = np.asarray(points)
        lab = np.asarray(labels)
        if pts.ndim != 2 or pts.shape[1] < 2:
            raise ValueError('points must be shaped (N, 2 or 3), got %r' % (pts.shape,))
        if lab.shape != (pts.shape[0],):
            raise ValueError('labels must be shaped (%d,), got %r' % (pts.shape[0], lab.shape))
        if not np.all(np.isfinite(center[:2])):
            raise ValueError('map centre must be finite, got %r' % (center,))
        cells = self.cell_index(pts, center)
        keep = (cells >= 0) & (lab >= _MIN_LABEL) & (lab <= _MAX_LABEL)  # classified points only
        n_cells = self.num_sectors * self.num_annuli
        # One histogram over (cell, label) pairs gives every per-cell count at once.
        hist = np.bincount(cells[keep] * _NUM_LABELS + lab[keep].astype(np.int64),
                           minlength=n_cells * _NUM_LABELS).reshape(n_cells, _NUM_LABELS)
        if pts.shape[1] >= 3:
            z = pts[keep, 2].astype(float)
            zsum = np.bincount(cells[keep], weights=z, minlength=n_cells)
            zmax = np.full(n_cells, -np.inf)
            zmin = np.full(n_cells, np.inf)
            np.minimum.at(zmin, cells[keep], z)
            # Points higher than overhang_height above the cell's lowest one (a canopy the
            # robot drives under) do not widen the span.
            low = z <= zmin[cells[keep]] + self.overhang_height
            np.maximum.at(zmax, cells[keep][low], z[low])
            with np.errstate(invalid='ignore'):
                span = np.where(np.isfinite(zmax), zmax - zmin, np.nan)
        else:
            zsum = np.full(n_cells, np.nan)
            span = np.full(n_cells, np.nan)
        return hist, zsum, span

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
