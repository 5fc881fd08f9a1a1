"""Choice of the motion direction on a polar map: minimise J = G / T (paper eqs. 8-10).

Candidate d_i is the centre line of sector i. n(i) counts the traversable (green) cells of sector
i from the inside out and stops at the first nontraversable (red) cell or at the outer edge;
empty (white) and indefinite (grey) cells are neither counted nor stop the count. Sector indices
wrap around (sector -1 is sector num_sectors - 1).

Admissibility (our rule, the paper has none): a sector is blocked, J = +inf, when
  * its count stopped at a red cell before any green one (n(i) = 0 and the sector has red), or
  * one of the innermost `blocked_annuli` cells of this sector or of its `clearance_sectors`
    neighbours on each side is red: an obstacle right next to the robot. The neighbours count
    because the robot is wider than a sector near it (0.54 m against 0.29 m at r_2 = 1.51 m):
    an obstacle beside the centre line would hit the robot's side.
Negative obstacles (our rule, the paper has none): the paper lets empty cells pass, so a ditch,
whose near edge shadows the floor behind it, reads as green, white, then red far wall, and the
robot drives in. A *drop* cell is an EMPTY cell in the innermost `negative_annuli` annuli that
directly follows a green cell of its sector and whose first non-empty cell beyond is red or grey
(a ditch's far wall; nothing or green ground beyond is a gap or blind spot of the scan).
A drop stops n(i) like red, and a drop in the innermost `negative_blocked_annuli` annuli
blocks its sector and the `clearance_sectors` neighbours on each side. A non-empty cell whose mean point height lies
more than `drop_height` below the cell before it is a drop as well (the floor of a ditch seen
from close by is flat, hence green).
Clearance (ours): a sector is also blocked when its centre line passes within
`clearance_radius` of a red or drop cell of the innermost `clearance_annuli` annuli. Red counts
there only when its points span at least `obstacle_span` in height: the classifier labels
12-19 % of flat-ground points at 2.3-4.2 m nontraversable, so 28-35 % of those cells are red on
flat ground, while a rock, trunk or fence stands tall.
When every sector is blocked - e.g. a map that is all red - there is no valid direction and
the robot stops instead of driving into the least bad obstacle. A map with no points at all
(all white) blocks nothing: every sector is admissible with n = 0 and the goal decides.
"""
from dataclasses import dataclass

import numpy as np

from andabata_navigation.labels import CELL_EMPTY, CELL_NONTRAVERSABLE, CELL_TRAVERSABLE

TWO_PI = 2.0 * np.pi


def wrap_angle(a):
    """Wrap angle(s) to [-pi, pi)."""
    return (np.asarray(a, dtype=float) + np.pi) % TWO_PI - np.pi


def sector_centres(num_sectors):
    """Centre-line direction of each sector [rad], wrapped to [-pi, pi)."""
    return wrap_angle((np.arange(num_sectors) + 0.5) * (TWO_PI / num_sectors))


def drop_cells(labels, negative_annuli, heights=None, drop_height=np.inf):
    """Cells that look like a drop-off (see the module docstring), (S, A) bool.

    heights: optional (S, A) mean point height per cell [m] (NaN where empty); a cell lower
    than the cell before it by more than drop_height [m] (or than the one two before by more
    than 1.5 drop_height) is a drop too, whatever its label: a ditch floor seen from close by
    is flat and classified traversable."""
    labels = np.asarray(labels)
    empty = labels == CELL_EMPTY
    drop = np.zeros(labels.shape, dtype=bool)
    drop[:, 1:] = empty[:, 1:] & (labels[:, :-1] == CELL_TRAVERSABLE)
    # The first cell seen farther out in the same sector must not be green: a ditch ends in its
    # far wall; ground seen beyond a gap is a blind spot of the scanner, not a drop.
    beyond = np.full(labels.shape, CELL_EMPTY, dtype=labels.dtype)
    nxt = np.full(labels.shape[0], CELL_EMPTY, dtype=labels.dtype)
    for a in range(labels.shape[1] - 1, 0, -1):
        nxt = np.where(empty[:, a], nxt, labels[:, a])
        beyond[:, a - 1] = nxt
    drop &= (beyond != CELL_EMPTY) & (beyond != CELL_TRAVERSABLE)
    if heights is not None and np.isfinite(drop_height):
        h = np.asarray(heights, dtype=float)
        with np.errstate(invalid='ignore'):   # NaN (empty) compares False
            drop[:, 1:] |= h[:, 1:] < h[:, :-1] - drop_height
            drop[:, 2:] |= h[:, 2:] < h[:, :-2] - 1.5 * drop_height
    drop[:, max(int(negative_annuli), 0):] = False
    return drop


def count_clear(labels, stops=None):
    """n(i) per sector and whether the count was stopped by a red (or `stops`) cell.

    labels: (num_sectors, num_annuli) cell labels, annulus 0 innermost; stops: optional
    (num_sectors, num_annuli) bool of further cells that stop the count (drops)."""
    labels = np.asarray(labels)
    red = labels == CELL_NONTRAVERSABLE
    if stops is not None:
        red = red | stops
    has_red = red.any(axis=1)
    first_red = np.where(has_red, red.argmax(axis=1), labels.shape[1])
    before = np.arange(labels.shape[1])[None, :] < first_red[:, None]
    n = np.count_nonzero((labels == CELL_TRAVERSABLE) & before, axis=1)
    return n, has_red


def traversability(n, k3, k4):
    """T(i) = k3 (1 + n(i)) + k4 (n(i+1) + n(i-1) - |n(i+1) - n(i-1)|), indices circular."""
    n = np.asarray(n, dtype=float)
    nxt = np.roll(n, -1)   # n(i + 1)
    prv = np.roll(n, 1)    # n(i - 1)
    return k3 * (1.0 + n) + k4 * (nxt + prv - np.abs(nxt - prv))


def goal_match(d, goal, heading, previous, k1, k2):
    """G(d_i) = |Delta_i| + k1 |delta_i| + k2 |gamma_i| with wrapped angular differences."""
    return (np.abs(wrap_angle(d - goal)) + k1 * np.abs(wrap_angle(d - heading))
            + k2 * np.abs(wrap_angle(d - previous)))


@dataclass
class Choice:
    valid: bool
    sector: int           # -1 when not valid
    direction: float      # [rad]; previous direction when not valid
    g: np.ndarray
    t: np.ndarray
    j: np.ndarray         # +inf for blocked sectors
    n: np.ndarray
    blocked: np.ndarray


class DirectionChooser:

    def __init__(self, k1=0.15, k2=0.15, k3=1.0, k4=0.3, blocked_annuli=1, clearance_sectors=1,
                 negative_annuli=0, negative_blocked_annuli=0, drop_height=float('inf'),
                 clearance_radius=0.0, clearance_annuli=0, radii=None, obstacle_span=0.0):
        if k3 <= 0.0 or k4 < 0.0 or k1 < 0.0 or k2 < 0.0:
            raise ValueError('gains must satisfy k1, k2, k4 >= 0 and k3 > 0 (got %r, %r, %r, %r)'
                             % (k1, k2, k3, k4))
        if min(blocked_annuli, clearance_sectors, negative_annuli, negative_blocked_annuli) < 0:
            raise ValueError('blocked_annuli, clearance_sectors, negative_annuli and '
                             'negative_blocked_annuli must be >= 0, got %r, %r, %r, %r'
                             % (blocked_annuli, clearance_sectors, negative_annuli,
                                negative_blocked_annuli))
        if not drop_height > 0.0:
            raise ValueError('drop_height must be > 0 m, got %r' % (drop_height,))
        if not clearance_radius >= 0.0 or clearance_annuli < 0:
            raise ValueError('clearance_radius must be >= 0 m and clearance_annuli >= 0, got '
                             '%r, %r' % (clearance_radius, clearance_annuli))
        if clearance_radius > 0.0 and clearance_annuli > 0:
            if radii is None or len(radii) < 2:
                raise ValueError('clearance_radius needs the map radii')
            self.inner_radii = np.asarray(radii, dtype=float)[:-1]
        else:
            self.inner_radii = None
        if not obstacle_span >= 0.0:
            raise ValueError('obstacle_span must be >= 0 m, got %r' % (obstacle_span,))
        self.obstacle_span = float(obstacle_span)
        self.clearance_radius = float(clearance_radius)
        self.clearance_annuli = int(clearance_annuli)
        self.drop_height = float(drop_height)
        self.negative_annuli = int(negative_annuli)
        self.negative_blocked_annuli = int(negative_blocked_annuli)
        self.clearance_sectors = int(clearance_sectors)
        self.k1, self.k2, self.k3, self.k4 = float(k1), float(k2), float(k3), float(k4)
        self.blocked_annuli = int(blocked_annuli)

    def choose(self, labels, goal, heading, previous, heights=None, spans=None):
        """Direction on a map of cell labels (num_sectors, num_annuli); angles in rad.

        heights: optional mean point height per cell [m] for the drop-off rule; spans:
        optional height span per cell [m]: only red cells spanning at least obstacle_span
        count for the clearance rule."""
        labels = np.asarray(labels)
        for name, value in (('goal', goal), ('heading', heading), ('previous', previous)):
            if not np.isfinite(value):
                raise ValueError('%s direction must be finite, got %r' % (name, value))
        d = sector_centres(labels.shape[0])
        drop = drop_cells(labels, self.negative_annuli, heights, self.drop_height)
        n, has_red = count_clear(labels, drop)
        near = ((labels[:, :self.blocked_annuli] == CELL_NONTRAVERSABLE).any(axis=1)
                | drop[:, :self.negative_blocked_annuli].any(axis=1))
        near = np.logical_or.reduce([np.roll(near, k) for k in
                                     range(-self.clearance_sectors, self.clearance_sectors + 1)])
        tall = labels == CELL_NONTRAVERSABLE
        if spans is not None and self.obstacle_span > 0.0:
            with np.errstate(invalid='ignore'):
                tall &= np.asarray(spans) >= self.obstacle_span
        blocked = ((n == 0) & has_red) | near | self.too_close(tall, drop)
        g = goal_match(d, goal, heading, previous, self.k1, self.k2)
        t = traversability(n, self.k3, self.k4)
        j = np.where(blocked, np.inf, g / t)
        if blocked.all():
            return Choice(False, -1, float(wrap_angle(previous)), g, t, j, n, blocked)
        best = int(np.argmin(j))
        return Choice(True, best, float(d[best]), g, t, j, n, blocked)

    def too_close(self, red, drop):
        """Sectors whose centre line passes within clearance_radius [m] of a red or drop cell
        of the innermost clearance_annuli annuli (our rule): a robot 0.54 m wide, whose
        corners swing out to 0.43 m when it turns, needs more room beside an obstacle than one
        sector; the cells' nearest edge counts (for a drop, the edge of the green cell before
        it, where the ground may already fall away)."""
        num_sectors = red.shape[0]
        if self.inner_radii is None:
            return np.zeros(num_sectors, dtype=bool)
        k = min(self.clearance_annuli, red.shape[1], self.inner_radii.size)
        radius = np.where(drop[:, :k], self.inner_radii[np.maximum(np.arange(k) - 1, 0)],
                          np.where(red[:, :k], self.inner_radii[:k], np.inf))
        nearest = radius.min(axis=1)                       # per obstacle sector [m]
        if not np.isfinite(nearest).any():
            return np.zeros(num_sectors, dtype=bool)
        # Angle off the obstacle cell's edge within which a centre line passes too close.
        reach = np.arcsin(np.minimum(1.0, self.clearance_radius / nearest))
        width = TWO_PI / num_sectors
        idx = np.arange(num_sectors)
        apart = np.abs(wrap_angle((idx[:, None] - idx[None, :]) * width))   # [i, j]
        off_edge = np.maximum(apart - 0.5 * width, 0.0)
        return (off_edge < reach[None, :]).any(axis=1)
