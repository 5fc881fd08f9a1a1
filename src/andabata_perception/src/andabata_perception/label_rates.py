"""Runtime label rates: the classifier's labels against the true label of every point, binned by
horizontal distance from the robot (no ROS).

Two errors matter to the navigation: ground labelled nontraversable ("false red": the polar map
blocks free space) and obstacles labelled traversable ("missed": the map lets the robot drive
into them). Points the classifier leaves indefinite count in neither numerator, but in the
totals: an indefinite point is neither red nor green on the map.
"""
import json

import numpy as np

TRAVERSABLE, NONTRAVERSABLE = 1, 2  # andabata_msgs/PointLabel (the msg module is not needed here)
BANDS = (0.0, 2.0, 4.0, 6.0, 8.0, 12.0)  # [m] edges of the distance bands
COUNTS = ('ground', 'ground_red', 'obstacle', 'obstacle_green')


class LabelTally(object):
    """Counts per distance band, summed over clouds (and over worlds with add_tally)."""

    def __init__(self, bands=BANDS):
        self.bands = tuple(float(b) for b in bands)
        if len(self.bands) < 2 or any(b >= c for b, c in zip(self.bands, self.bands[1:])):
            raise ValueError('bands must be at least two increasing edges, got %r' % (bands,))
        self.counts = {k: np.zeros(len(self.bands) - 1, np.int64) for k in COUNTS}
        self.clouds = 0

    def add(self, xy, truth, predicted, centre_xy):
        """One cloud: xy (N, 2) [m] in a frame where the robot is at centre_xy, the true and the
        predicted PointLabel of each point. Points beyond the last band are ignored."""
        xy = np.asarray(xy, np.float64).reshape(-1, 2)
        truth = np.asarray(truth).reshape(-1)
        predicted = np.asarray(predicted).reshape(-1)
        if not (xy.shape[0] == truth.shape[0] == predicted.shape[0]):
            raise ValueError('%d points, %d true labels, %d predicted labels'
                             % (xy.shape[0], truth.shape[0], predicted.shape[0]))
        d = np.hypot(xy[:, 0] - centre_xy[0], xy[:, 1] - centre_xy[1])
        band = np.searchsorted(self.bands, d, side='right') - 1
        inside = (band >= 0) & (band < len(self.bands) - 1) & np.isfinite(d)
        nb = len(self.bands) - 1

        def count(mask):
            return np.bincount(band[inside & mask], minlength=nb)[:nb]
        ground, obstacle = truth == TRAVERSABLE, truth == NONTRAVERSABLE
        self.counts['ground'] += count(ground)
        self.counts['ground_red'] += count(ground & (predicted == NONTRAVERSABLE))
        self.counts['obstacle'] += count(obstacle)
        self.counts['obstacle_green'] += count(obstacle & (predicted == TRAVERSABLE))
        self.clouds += 1

    def add_tally(self, other):
        if other.bands != self.bands:
            raise ValueError('bands differ: %r vs %r' % (other.bands, self.bands))
        for k in COUNTS:
            self.counts[k] += other.counts[k]
        self.clouds += other.clouds

    def rows(self):
        """Per band: (low, high, ground, false-red rate, obstacles, missed rate); rates are None
        for an empty band."""
        out = []
        for i in range(len(self.bands) - 1):
            g, o = int(self.counts['ground'][i]), int(self.counts['obstacle'][i])
            out.append((self.bands[i], self.bands[i + 1], g,
                        self.counts['ground_red'][i] / g if g else None, o,
                        self.counts['obstacle_green'][i] / o if o else None))
        return out

    def false_red(self, max_range=8.0):
        """Worst false-red rate over the bands that end within max_range [m] (None if empty)."""
        rates = [r[3] for r in self.rows() if r[1] <= max_range + 1e-9 and r[3] is not None]
        return max(rates) if rates else None

    def missed(self, max_range=4.0):
        """Obstacle points labelled traversable over all bands within max_range, pooled."""
        sel = np.array([hi <= max_range + 1e-9 for hi in self.bands[1:]])
        total = int(self.counts['obstacle'][sel].sum())
        return float(self.counts['obstacle_green'][sel].sum()) / total if total else None

    def to_dict(self):
        return {'bands': list(self.bands), 'clouds': self.clouds,
                'counts': {k: self.counts[k].tolist() for k in COUNTS}}

    @classmethod
    def from_dict(cls, d):
        t = cls(d['bands'])
        for k in COUNTS:
            t.counts[k] = np.asarray(d['counts'][k], np.int64)
        t.clouds = int(d['clouds'])
        return t

    def save(self, path):
        with open(path, 'w') as f:
            json.dump(self.to_dict(), f, indent=1)

    @classmethod
    def load(cls, path):
        with open(path) as f:
            return cls.from_dict(json.load(f))

    def table(self):
        """Markdown table of the bands (the perception README's form)."""
        lines = ['| range | true ground points | ground labelled nontraversable | true obstacle points '
                 '| obstacles labelled traversable |', '|---|---|---|---|---|']
        for lo, hi, g, fr, o, m in self.rows():
            lines.append('| %g-%g m | %s | %s | %s | %s |' % (
                lo, hi, '{:,}'.format(g), '-' if fr is None else '%.1f %%' % (100 * fr),
                '{:,}'.format(o), '-' if m is None else '%.1f %%' % (100 * m)))
        return '\n'.join(lines)


def match_classified(features_xyz, classified_xyz, tolerance=1e-4):
    """The classifier keeps the order of points/features and may append points of its own
    after them: the first N classified points must be the N feature points. Raises ValueError
    when they are not (the clouds cannot be compared point by point)."""
    n = features_xyz.shape[0]
    if classified_xyz.shape[0] < n:
        raise ValueError('classified cloud has %d points, its feature cloud %d'
                         % (classified_xyz.shape[0], n))
    head = classified_xyz[:n]
    both = np.isfinite(head) & np.isfinite(features_xyz)
    if n and np.max(np.abs(np.where(both, head - features_xyz, 0.0))) > tolerance:
        raise ValueError('classified points are not the feature points in the same order')
    return np.arange(n)
