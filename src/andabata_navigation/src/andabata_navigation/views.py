"""Headless views: the polar traversability map and a classified scan seen from above, drawn
with OpenCV into RGB images (uint8, rows x columns x 3), north up, east right.

No rospy: `view_node` sends the images as sensor_msgs/Image (rgb8), and the mission report's
figure 11 shows the same drawing. Only the generated message classes are used, for the labels.
"""
import math

import cv2
import numpy as np

from andabata_msgs.msg import PointLabel, PolarTraversabilityMap

# RGB; the report's figures 10 (points) and 11 (cells) take them too
CELL_COLOURS = {PolarTraversabilityMap.EMPTY: (255, 255, 255),
                PolarTraversabilityMap.TRAVERSABLE: (44, 160, 44),
                PolarTraversabilityMap.NONTRAVERSABLE: (214, 39, 40),
                PolarTraversabilityMap.INDEFINITE: (160, 160, 160)}
# drawn in this order: obstacles on top
POINT_COLOURS = {PointLabel.TRAVERSABLE: (44, 160, 44),
                 PointLabel.INDEFINITE: (31, 119, 180),
                 PointLabel.NO_RETURN: (23, 190, 207),
                 PointLabel.NONTRAVERSABLE: (214, 39, 40)}
ARROW_COLOURS = {'heading': (0, 0, 0), 'goal': (0, 0, 255), 'chosen': (255, 0, 255)}
BACKGROUND = (255, 255, 255)
CENTRE = (238, 238, 238)     # r < r_1: not mapped
GRID = (85, 85, 85)
INK = (0, 0, 0)
FONT = cv2.FONT_HERSHEY_SIMPLEX


def _check_size(size):
    if not (isinstance(size, (int, np.integer)) and size >= 64):
        raise ValueError('image size must be an integer >= 64 px, got %r' % (size,))
    return int(size)


def _text(img, text, origin, colour=INK, scale=None):
    scale = scale or img.shape[0] / 1000.0
    cv2.putText(img, text, origin, FONT, scale, colour, max(1, int(round(2 * scale))),
                cv2.LINE_AA)


class PolarMapView:
    """Draws maps of one geometry (radii, sectors) into size x size images.

    Every pixel is assigned to its cell once (sector 0 starts at east, counter-clockwise);
    a map is then one lookup of the cells' colours, plus the grid and the arrows.
    """

    def __init__(self, size, radii, num_sectors):
        self.size = _check_size(size)
        self.radii = np.asarray(radii, dtype=float)
        self.num_sectors = int(num_sectors)
        if (self.radii.ndim != 1 or len(self.radii) < 2 or not np.all(np.diff(self.radii) > 0)
                or not self.radii[0] > 0 or self.num_sectors < 1):
            raise ValueError('polar map view: radii must rise from > 0 m (got %s) and '
                             'num_sectors be >= 1 (got %d)' % (self.radii, self.num_sectors))
        self.num_annuli = len(self.radii) - 1
        self.centre = (self.size - 1) / 2.0
        self.scale = (self.size / 2.0 - 2.0) / self.radii[-1]   # px per m, 2 px margin
        v, u = np.mgrid[0:self.size, 0:self.size]
        east, north = (u - self.centre) / self.scale, (self.centre - v) / self.scale
        r = np.hypot(east, north)
        sector = np.floor(np.mod(np.arctan2(north, east), 2 * np.pi)
                          / (2 * np.pi / self.num_sectors)).astype(int) % self.num_sectors
        annulus = np.searchsorted(self.radii, r, side='right') - 1
        inside = (annulus >= 0) & (annulus < self.num_annuli)
        # cell index per pixel; the two after the cells: the centre disc, the background
        cells = self.num_sectors * self.num_annuli
        self.index = np.where(inside, sector * self.num_annuli + annulus,
                              np.where(r < self.radii[0], cells, cells + 1))
        self.palette = np.array([CELL_COLOURS[k] for k in range(len(CELL_COLOURS))]
                                + [CENTRE, BACKGROUND], dtype=np.uint8)

    def fits(self, size, radii, num_sectors):
        return (size == self.size and num_sectors == self.num_sectors
                and np.array_equal(np.asarray(radii, dtype=float), self.radii))

    def pixel(self, east, north):
        """(column, row) of a point given in metres from the map centre."""
        return (int(round(self.centre + east * self.scale)),
                int(round(self.centre - north * self.scale)))

    def draw(self, labels, direction=float('nan'), goal_direction=float('nan'),
             heading=float('nan'), caption=''):
        """Image of one map: labels (num_sectors, num_annuli) or flat row-major
        (PolarTraversabilityMap.labels); angles [rad] ccw from east, NaN = not drawn."""
        labels = np.asarray(labels).astype(int, copy=False)
        if labels.size != self.num_sectors * self.num_annuli:
            raise ValueError('polar map view: %d labels for %d sectors x %d annuli'
                             % (labels.size, self.num_sectors, self.num_annuli))
        unknown = set(np.unique(labels).tolist()) - set(CELL_COLOURS)
        if unknown:
            raise ValueError('polar map view: unknown cell labels %s (PolarTraversabilityMap: '
                             '%s)' % (sorted(unknown), sorted(CELL_COLOURS)))
        codes = np.concatenate([labels.ravel(), [len(CELL_COLOURS), len(CELL_COLOURS) + 1]])
        img = self.palette[codes[self.index]]
        c = self.pixel(0.0, 0.0)
        for r in self.radii:
            cv2.circle(img, c, int(round(r * self.scale)), GRID, 1, cv2.LINE_8)
        width = 2 * math.pi / self.num_sectors
        for s in range(self.num_sectors):
            a = s * width
            cv2.line(img, self.pixel(self.radii[0] * math.cos(a), self.radii[0] * math.sin(a)),
                     self.pixel(self.radii[-1] * math.cos(a), self.radii[-1] * math.sin(a)),
                     GRID, 1, cv2.LINE_8)
        reach = 0.95 * self.radii[-1]
        thickness = max(2, self.size // 150)
        for y, (name, angle) in enumerate((('heading', heading), ('goal', goal_direction),
                                           ('chosen', direction))):
            if math.isfinite(angle):
                tip = self.pixel(reach * math.cos(angle), reach * math.sin(angle))
                cv2.arrowedLine(img, c, tip, ARROW_COLOURS[name], thickness, cv2.LINE_AA,
                                tipLength=0.06)
            _text(img, name, (4, int(self.size * (0.04 + 0.035 * y))), ARROW_COLOURS[name])
        if caption:
            _text(img, caption, (4, self.size - 8))
        return img


def scale_bar_length(span):
    """A round length [m] (1, 2 or 5 x 10^k) near a fifth of span [m]."""
    target = span / 5.0
    k = 10.0 ** math.floor(math.log10(target))
    return max(m * k for m in (1, 2, 5) if m * k <= target)


class ScanTopView:
    """Draws classified points from above, centred at the robot, with its footprint and a
    scale bar, in a size x size image covering `half_range` metres each way."""

    def __init__(self, size, half_range, footprint, point_size=1):
        self.size = _check_size(size)
        if not half_range > 0 or not point_size >= 1:
            raise ValueError('scan top view: range must be > 0 m and point_size >= 1 px, got '
                             '%r, %r' % (half_range, point_size))
        self.half_range = float(half_range)
        self.footprint = np.asarray(footprint, dtype=float).reshape(-1, 2)
        self.point_size = int(point_size)
        self.centre = (self.size - 1) / 2.0
        self.scale = self.size / (2.0 * self.half_range)   # px per m
        self.bar = scale_bar_length(2 * self.half_range)

    def pixels(self, east, north):
        """Columns and rows (int arrays) of offsets [m] from the robot."""
        return (np.round(self.centre + np.asarray(east) * self.scale).astype(int),
                np.round(self.centre - np.asarray(north) * self.scale).astype(int))

    def draw(self, points, labels, x, y, heading, caption=''):
        """points (N, >=2) and labels (N,), in the frame of the robot pose x, y [m], heading
        [rad] (odom); heading NaN: no footprint."""
        img = np.full((self.size, self.size, 3), BACKGROUND, dtype=np.uint8)
        points, labels = np.asarray(points, dtype=float), np.asarray(labels)
        if points.ndim != 2 or points.shape[1] < 2 or len(points) != len(labels):
            raise ValueError('scan top view: points %s and labels %s do not pair up'
                             % (points.shape, labels.shape))
        seen = (np.all(np.isfinite(points[:, :2]), axis=1)
                & (np.abs(points[:, 0] - x) < 2 * self.half_range)
                & (np.abs(points[:, 1] - y) < 2 * self.half_range))
        points, labels = points[seen], labels[seen]
        u, v = self.pixels(points[:, 0] - x, points[:, 1] - y)
        for label, colour in POINT_COLOURS.items():
            sel = labels == label
            for du in range(self.point_size):
                for dv in range(self.point_size):
                    uu, vv = u[sel] + du, v[sel] + dv
                    keep = (uu >= 0) & (uu < self.size) & (vv >= 0) & (vv < self.size)
                    img[vv[keep], uu[keep]] = colour
        if math.isfinite(heading) and len(self.footprint) >= 3:
            ch, sh = math.cos(heading), math.sin(heading)
            fp = self.footprint @ np.array([[ch, sh], [-sh, ch]])
            fu, fv = self.pixels(fp[:, 0], fp[:, 1])
            cv2.polylines(img, [np.stack([fu, fv], axis=1).astype(np.int32)], True, INK,
                          max(1, self.size // 300), cv2.LINE_8)
            front = float(np.max(self.footprint[:, 0]))
            cu, cv_ = self.pixels([0.0, front * ch], [0.0, front * sh])
            cv2.arrowedLine(img, (int(cu[0]), int(cv_[0])), (int(cu[1]), int(cv_[1])), INK,
                            max(1, self.size // 300), cv2.LINE_AA, tipLength=0.3)
        # scale bar, bottom left: `bar` metres
        length = int(round(self.bar * self.scale))
        y0 = self.size - 10
        img[y0 - 1:y0 + 2, 10:10 + length + 1] = INK
        _text(img, '%g m' % self.bar, (10, y0 - 8))
        if caption:
            _text(img, caption, (4, int(self.size * 0.04)))
        return img
