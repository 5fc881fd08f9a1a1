"""Obstacle points of the previous scans near the robot (ours; the paper maps each scan alone).

The rotating scanner sees nothing below ~0.73 m close to the robot (r < r_1, the blind wedge
under its head): a thin post that the robot drives up beside was an obstacle point in the scan
before and is gone from the current one, and the footprint rule then let the robot turn into
it. The memory keeps the obstacle points of earlier scans in the fixed frame of the clouds
(`odom`: odometry moves them with the robot) and hands back those within `radius` of the robot
from scans at most `max_age` seconds old (sim time), besides the current scan's own.

Points are thinned to one per `resolution` square per scan, so the memory stays small.
"""
import numpy as np


class ObstacleMemory:

    def __init__(self, max_age, radius, resolution=0.05):
        if not max_age >= 0.0 or not radius >= 0.0 or not resolution > 0.0:
            raise ValueError('need max_age >= 0 s, radius >= 0 m, resolution > 0 m, got '
                             '%r, %r, %r' % (max_age, radius, resolution))
        self.max_age = float(max_age)
        self.radius = float(radius)
        self.resolution = float(resolution)
        self.scans = []   # [(scan_id, stamp [s], (N, 2) points in the fixed frame [m])]

    @classmethod
    def from_dict(cls, d):
        """From the parameter mapping {max_age, radius, resolution}; a missing key is an error."""
        names = {'max_age', 'radius', 'resolution'}
        if not isinstance(d, dict) or set(d) != names:
            have = set(d) if isinstance(d, dict) else set()
            raise ValueError('obstacle_memory parameters: missing %s, unknown %s'
                             % (sorted(names - have) or 'none', sorted(have - names) or 'none'))
        return cls(float(d['max_age']), float(d['radius']), float(d['resolution']))

    def clear(self):
        self.scans = []

    def remember(self, scan_id, stamp, now, center, obstacles):
        """Forgets scans older than max_age at now [s] and stores the obstacle points (N, 2)
        relative to center (x, y) [m] of scan scan_id (stamp [s]) the first time that scan is
        seen. Time going backwards (a restarted simulation) clears the memory."""
        if self.scans and (now < self.scans[-1][1] or stamp < self.scans[-1][1]):
            self.clear()
        self.scans = [s for s in self.scans if now - s[1] <= self.max_age]
        if self.max_age <= 0.0 or self.radius <= 0.0:
            return
        if not self.scans or self.scans[-1][0] != scan_id:
            pts = np.asarray(obstacles, dtype=float).reshape(-1, 2) + center[:2]
            cells = np.unique(np.round(pts / self.resolution), axis=0)
            self.scans.append((scan_id, float(stamp), cells * self.resolution))

    def points(self, exclude=None):
        """(N, 2) remembered points in the fixed frame [m], without those of scan exclude."""
        old = [s[2] for s in self.scans if s[0] != exclude]
        return np.concatenate(old) if old else np.zeros((0, 2))

    def recall(self, scan_id, stamp, now, center, obstacles):
        """Obstacle points of the current map plus the remembered ones, relative to center.

        scan_id, stamp [s]: the scan the map is built from; its obstacles (N, 2) relative to
        center (x, y) [m] are remembered (remember()); now [s]: time of the map."""
        obstacles = np.asarray(obstacles, dtype=float).reshape(-1, 2)
        self.remember(scan_id, stamp, now, center, obstacles)
        old = self.points(exclude=scan_id) - (float(center[0]), float(center[1]))
        near = old[np.einsum('ij,ij->i', old, old) <= self.radius ** 2]
        return np.concatenate([obstacles, near]) if near.size else obstacles
