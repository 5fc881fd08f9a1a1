"""Choice of the motion direction on a polar map: minimise J = G / T (paper eqs. 8-10).

n(i) counts the traversable (green) cells of sector i from the inside out and stops at the
first nontraversable (red) cell or at the outer edge; empty (white) and indefinite (grey) cells
are neither counted nor stop the count. Sector indices wrap around (sector -1 is sector
num_sectors - 1). T(i) is the paper's.

Candidate lines (ours; the paper's d_i is the centre line of sector i): each sector holds
`lines_per_sector` evenly spaced lines, and d_i is the admissible line of sector i with the
least G (the centre line when the goal is elsewhere and nothing blocks it). One line per sector
(lines_per_sector 1) is the paper's. A gap 0.15 m wider than the robot admits a band of lines
a few centimetres wide: 11.25 deg apart, centre lines miss it from 2 m on.

Admissibility (ours; the paper has none), from the robot's footprint as in costmap_2d: a line
is blocked when an obstacle point (PolarMapBuilder: nontraversable points standing above their
ground or, where their ray crossed it, below it; plus the near edge of drop-off cells) lies in
the corridor the footprint sweeps along it, i.e. ahead of the robot (within `reach`) and closer
to the line than the footprint's half width + padding; a point nearer than that half width
blocks every line within 90 deg of it, and a point within the circle the footprint sweeps
turning in place (circumradius + padding) leaves only the lines within `close_turn` of the
heading (the robot drives on past it).
Toward the route's visible carrot (route.py) the lines within its band need be clear only
as far as the carrot (`carrot_reach` < `reach`): a bend round a gap is taken one leg at a time.
A sector is blocked when all its lines are.
Negative obstacles (ours): a *drop* cell is an EMPTY cell in the innermost `negative_annuli`
annuli that directly follows a green cell of its sector and whose first non-empty cell beyond
is red or grey (a ditch's far wall; nothing or green ground beyond is a gap or blind spot of
the scan), or a cell whose ground (mean height of its traversable points) lies more than
`drop_height` below the ground of the cell before it (the floor of a ditch seen from close by
is flat, hence green). A drop stops
n(i) like red; a drop within `negative_blocked_annuli` annuli adds the inner edge of the green
cell before it to the obstacle points.
When every line is blocked there is no valid direction (the recovery chain takes over). A map
with no points at all blocks nothing: every sector is admissible with n = 0 and the goal decides.
"""
import math
from dataclasses import dataclass

import numpy as np

from andabata_navigation.footprint import circumradius, half_width as footprint_half_width
from andabata_navigation.labels import (CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE,
                                        CELL_TRAVERSABLE)

TWO_PI = 2.0 * np.pi
assert max(CELL_EMPTY, CELL_INDEFINITE, CELL_NONTRAVERSABLE, CELL_TRAVERSABLE) < 4  # drop_cells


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
    num_annuli = labels.shape[1]
    drop = np.zeros(labels.shape, dtype=bool)
    last = min(max(int(negative_annuli), 0), num_annuli)   # drops lie in annuli 1 .. last - 1
    if last < 2:
        return drop
    empty = labels == CELL_EMPTY
    # The first cell seen farther out in the same sector must not be green: a ditch ends in its
    # far wall; ground seen beyond a gap is a blind spot of the scanner, not a drop. A running
    # minimum from the outside of annulus * 4 + label (empty: past the last annulus, EMPTY)
    # leaves in its two low bits the label of the first non-empty cell at or beyond each cell.
    code = np.where(empty, num_annuli * 4 + CELL_EMPTY,
                    4 * np.arange(num_annuli) + labels.astype(np.int64))
    beyond = np.minimum.accumulate(code[:, ::-1], axis=1)[:, ::-1][:, 1:last] & 3
    drop[:, 1:last] = (empty[:, 1:last] & (labels[:, :last - 1] == CELL_TRAVERSABLE)
                       & (beyond != CELL_EMPTY) & (beyond != CELL_TRAVERSABLE))
    if heights is not None and np.isfinite(drop_height):
        h = np.asarray(heights, dtype=float)
        with np.errstate(invalid='ignore'):   # NaN (empty) compares False
            drop[:, 1:last] |= h[:, 1:last] < h[:, :last - 1] - drop_height
            drop[:, 2:last] |= h[:, 2:last] < h[:, :last - 2] - 1.5 * drop_height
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
    nxt = np.concatenate((n[1:], n[:1]))    # n(i + 1) (np.roll costs more than T itself)
    prv = np.concatenate((n[-1:], n[:-1]))  # n(i - 1)
    return k3 * (1.0 + n) + k4 * (nxt + prv - np.abs(nxt - prv))


def goal_match(d, goal, heading, previous, k1, k2, goal_weight=1.0):
    """G(d_i) = w |Delta_i| + k1 |delta_i| + k2 |gamma_i| with wrapped angular differences
    (w = 1 in the paper; the recovery chain widens it)."""
    return (goal_weight * np.abs(wrap_angle(d - goal)) + k1 * np.abs(wrap_angle(d - heading))
            + k2 * np.abs(wrap_angle(d - previous)))


def blocked_lines(obstacles, num_lines, half_width, reach):
    """(num_lines,) bool: line c, at (c + 1/2) 2 pi / num_lines ccw from east, passes within
    half_width [m] of an obstacle point (x, y) [m] relative to the robot that lies ahead of it,
    closer than reach [m]; a point nearer than half_width blocks the lines within 90 deg.

    Each point blocks the lines within asin(half_width / rho) of its bearing: a cumulative sum
    over the start and end of those intervals marks them all at once (no loop over lines)."""
    pts = np.asarray(obstacles, dtype=float).reshape(-1, 2)
    # Squared range first (a superset, rounding aside), then hypot, arctan2 and arcsin only
    # on those points: most obstacle points of a map lie beyond reach.
    pts = pts[pts[:, 0] * pts[:, 0] + pts[:, 1] * pts[:, 1] < (reach * (1.0 + 1e-9)) ** 2]
    rho = np.hypot(pts[:, 0], pts[:, 1])
    keep = rho < reach
    if not keep.any():
        return np.zeros(num_lines, dtype=bool)
    rho, pts = rho[keep], pts[keep]
    theta = np.arctan2(pts[:, 1], pts[:, 0])
    alpha = np.arcsin(np.minimum(half_width / np.maximum(rho, 1e-9), 1.0))
    step = TWO_PI / num_lines
    lo = np.ceil((theta - alpha) / step - 0.5).astype(np.int64)
    hi = np.floor((theta + alpha) / step - 0.5).astype(np.int64)
    ok = hi >= lo
    n = 3 * num_lines + 1   # intervals reach from -3/4 to +3/4 turn: unrolled, then folded
    edges = (np.bincount(lo[ok] + num_lines, minlength=n)
             - np.bincount(hi[ok] + 1 + num_lines, minlength=n))
    cover = np.cumsum(edges)[:3 * num_lines].reshape(3, num_lines).sum(axis=0)
    return cover > 0


def drop_points(drop, radii, max_annuli, per_cell=5):
    """(N, 2) points along the inner edge of the green cell before each drop cell of the
    innermost max_annuli annuli (where the ground may already fall away), relative to the
    centre [m]."""
    s, a = np.nonzero(np.asarray(drop)[:, :max(int(max_annuli), 0)])
    if s.size == 0:
        return np.zeros((0, 2))
    width = TWO_PI / drop.shape[0]
    r = np.asarray(radii, dtype=float)[np.maximum(a - 1, 0)]
    ang = (s[:, None] + (np.arange(per_cell) + 0.5)[None, :] / per_cell) * width
    return np.column_stack([(r[:, None] * np.cos(ang)).ravel(),
                            (r[:, None] * np.sin(ang)).ravel()])


@dataclass
class Choice:
    valid: bool
    sector: int           # -1 when not valid
    direction: float      # [rad]; previous direction when not valid
    g: np.ndarray         # per sector: G of its best admissible line (of its centre if none)
    t: np.ndarray
    j: np.ndarray         # per sector: least J of its lines, +inf when all are blocked
    n: np.ndarray
    blocked: np.ndarray   # per sector: every line blocked


@dataclass
class DirectionParams:
    """The numbers of the direction rules: the paper's gains of eqs. (9)-(10) and, ours, the
    footprint, drop-off and turning-circle rules (their defaults switch them off).

    half_width: footprint half width + padding [m]; reach: how far ahead obstacle points block
    a line [m] (0 = no footprint rule); negative_annuli, negative_blocked_annuli [-] and
    drop_height [m]: the drop-off rules (negative_blocked_annuli needs the map's radii);
    turn_radius: footprint circumradius + padding [m]: with an obstacle point that close,
    turning in place would swing a corner into it, so only lines within close_turn [rad] of
    the heading stay admissible."""
    k1: float
    k2: float
    k3: float
    k4: float
    half_width: float = 0.0
    reach: float = 0.0
    lines_per_sector: int = 1
    negative_annuli: int = 0
    negative_blocked_annuli: int = 0
    drop_height: float = float('inf')
    turn_radius: float = 0.0
    close_turn: float = math.pi / 4

    @classmethod
    def from_dict(cls, c, footprint):
        """From reactive_navigator's parameters (navigation.yaml, or its live values) and the
        footprint polygon [m]: half_width and turn_radius are the footprint's + padding."""
        padding = float(c['footprint_padding'])
        if not padding >= 0.0:
            raise ValueError('footprint_padding must be >= 0 m, got %r' % (padding,))
        return cls(float(c['k1']), float(c['k2']), float(c['k3']), float(c['k4']),
                   footprint_half_width(footprint) + padding, float(c['clearance_reach']),
                   int(c['lines_per_sector']), int(c['negative_annuli']),
                   int(c['negative_blocked_annuli']), float(c['drop_height']),
                   circumradius(footprint) + padding, float(c['close_turn'])).check()

    def check(self):
        if self.k3 <= 0.0 or self.k4 < 0.0 or self.k1 < 0.0 or self.k2 < 0.0:
            raise ValueError('gains must satisfy k1, k2, k4 >= 0 and k3 > 0 (got %r, %r, %r, %r)'
                             % (self.k1, self.k2, self.k3, self.k4))
        if min(self.negative_annuli, self.negative_blocked_annuli) < 0 or \
                self.lines_per_sector < 1:
            raise ValueError('negative_annuli and negative_blocked_annuli must be >= 0 and '
                             'lines_per_sector >= 1, got %r, %r, %r'
                             % (self.negative_annuli, self.negative_blocked_annuli,
                                self.lines_per_sector))
        if not self.drop_height > 0.0:
            raise ValueError('drop_height must be > 0 m, got %r' % (self.drop_height,))
        if not (self.half_width >= 0.0 and self.reach >= 0.0):
            raise ValueError('half_width and reach must be >= 0 m, got %r, %r'
                             % (self.half_width, self.reach))
        if not (self.turn_radius >= 0.0 and 0.0 < self.close_turn <= math.pi):
            raise ValueError('turn_radius must be >= 0 m and close_turn in (0, pi] rad, got '
                             '%r, %r' % (self.turn_radius, self.close_turn))
        return self


class DirectionChooser:

    def __init__(self, params, radii=None, arc=None):
        """params: DirectionParams; radii: the map's radii [m] (for drops); arc: a
        swept_arc.SweptArc, or None: the best lines are checked along the arc steering
        drives until the next map."""
        params.check()
        if params.negative_blocked_annuli > 0 and radii is None:
            raise ValueError('negative_blocked_annuli needs the map radii')
        self.turn_radius, self.close_turn = float(params.turn_radius), float(params.close_turn)
        self.arc = arc
        self.radii = None if radii is None else np.asarray(radii, dtype=float)
        self.half_width, self.reach = float(params.half_width), float(params.reach)
        self.lines_per_sector = int(params.lines_per_sector)
        self.drop_height = float(params.drop_height)
        self.negative_annuli = int(params.negative_annuli)
        self.negative_blocked_annuli = int(params.negative_blocked_annuli)
        self.k1, self.k2 = float(params.k1), float(params.k2)
        self.k3, self.k4 = float(params.k3), float(params.k4)
        self._lines = {}   # (num_sectors, lines_per_sector) -> sector_centres of the lines

    def tight(self, obstacles):
        """Whether an obstacle point lies within turn_radius (no turning in place)."""
        pts = np.asarray(obstacles, dtype=float).reshape(-1, 2)
        return bool(self.turn_radius > 0.0 and pts.size and
                    np.min(pts[:, 0] ** 2 + pts[:, 1] ** 2) < self.turn_radius ** 2)

    def check_arcs(self, j_lines, lines, obstacles, heading, speed, batch=8):
        """Sets J to inf, in place, for lines whose swept arc hits an obstacle point, best J
        first in batches, until the best remaining line is clear: usually one batch."""
        order = np.argsort(j_lines)
        for first in range(0, order.size, batch):
            cand = order[first:first + batch]
            cand = cand[np.isfinite(j_lines[cand])]
            if cand.size == 0:
                return
            hit = self.arc.hits(obstacles, heading, lines[cand], speed)
            j_lines[cand[hit]] = np.inf
            if not hit.all():
                return

    def choose(self, labels, goal, heading, previous, heights=None, obstacles=None,
               goal_weight=1.0, exclude_side=0, speed=0.0, carrot_reach=math.inf,
               carrot_band=0.0):
        """Direction on a map of cell labels (num_sectors, num_annuli); angles in rad.

        heights: optional mean height of each cell's ground (traversable points) [m] for the
        drop-off rule (all points would make a cell holding a trunk and its canopy a cliff
        top); obstacles:
        optional (N, 2) obstacle points relative to the centre [m] (PolarMap.obstacles);
        goal_weight: factor on |Delta| in G (< 1 widens it: the recovery chain lets the
        robot stray farther from the goal direction); exclude_side: +1 blocks the lines left
        of the goal direction (ccw), -1 those right of it, 0 none (recovery: the other side);
        speed: the robot's speed setpoint [m/s] for the swept arc; carrot_reach [m],
        carrot_band [rad]: the lines within carrot_band of `goal` (a visible carrot's bearing)
        are blocked only by obstacle points closer than carrot_reach (if below reach)."""
        labels = np.asarray(labels)
        for name, value in (('goal', goal), ('heading', heading), ('previous', previous)):
            if not np.isfinite(value):
                raise ValueError('%s direction must be finite, got %r' % (name, value))
        num_sectors, k = labels.shape[0], self.lines_per_sector
        drop = drop_cells(labels, self.negative_annuli, heights, self.drop_height)
        n, _ = count_clear(labels, drop)
        t = traversability(n, self.k3, self.k4)
        lines = self._lines.get((num_sectors, k))
        if lines is None:
            lines = self._lines[num_sectors, k] = sector_centres(num_sectors * k)
        g_lines = goal_match(lines, goal, heading, previous, self.k1, self.k2, goal_weight)
        blocked_l = np.zeros(lines.size, dtype=bool)
        if self.reach > 0.0:
            pts = [np.zeros((0, 2))] if obstacles is None else [np.asarray(obstacles, float)]
            if self.negative_blocked_annuli > 0:
                pts.append(drop_points(drop, self.radii, self.negative_blocked_annuli))
            pts = np.concatenate(pts)
            blocked_l = blocked_lines(pts, lines.size, self.half_width, self.reach)
            if carrot_reach < self.reach:
                toward = np.abs(wrap_angle(lines - goal)) <= carrot_band
                blocked_l[toward] = blocked_lines(pts, lines.size, self.half_width,
                                                  carrot_reach)[toward]
            if self.tight(pts):
                blocked_l |= np.abs(wrap_angle(lines - heading)) > self.close_turn
        if exclude_side:
            blocked_l = blocked_l | (np.sign(wrap_angle(lines - goal)) == np.sign(exclude_side))
        j_lines = np.where(blocked_l, np.inf, g_lines / np.repeat(t, k))
        if self.arc is not None and self.reach > 0.0:
            self.check_arcs(j_lines, lines, pts, heading, speed)
            blocked_l = np.isinf(j_lines)
        per = j_lines.reshape(num_sectors, k)
        best_in = per.argmin(axis=1)
        j = per[np.arange(num_sectors), best_in]
        blocked = blocked_l.reshape(num_sectors, k).all(axis=1)
        g_sec = g_lines.reshape(num_sectors, k)
        g = np.where(blocked, g_sec[:, k // 2], g_sec[np.arange(num_sectors), best_in])
        if blocked.all():
            return Choice(False, -1, float(wrap_angle(previous)), g, t, j, n, blocked)
        best = int(np.argmin(j_lines))
        return Choice(True, best // k, float(lines[best]), g, t, j, n, blocked)
