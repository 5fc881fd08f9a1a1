"""The spinning 2D lidar of the simulator (no ROS): scan timing, ray casting and what the
world does to the beams (puddles swallow them, ditches relabel the ground, grass and foliage
return from inside, grazing surfaces drop out), noise and ground-truth labels.

The geometry and volume sampling that need no physics engine are in lidar.py, the pybullet ray
casts and their shortcuts in raycaster.py.
"""
import math

import numpy as np
from andabata_msgs.msg import ObjectClass, PointLabel

from andabata_bullet_sim import lidar, raycaster
from andabata_bullet_sim.world import inside_rect


class Scan:
    """One 2D scan: ranges per beam, ground-truth labels and classes, and its timing."""

    def __init__(self, stamp, ranges, labels, classes, half_turn, completes_half_turn):
        self.stamp = stamp
        self.ranges = ranges
        self.labels = labels
        self.classes = classes
        self.half_turn = half_turn
        self.completes_half_turn = completes_half_turn


class Scanner:
    """The lidar on `robot` in `scene` (pybullet client `cid`), configured by sim.yaml's
    `laser` and `ground_truth`. `rng` is the simulator's noise stream, drawn from in step order
    with the other sensors'."""

    def __init__(self, cid, scene, robot, sim_cfg, rng, noise=True, labels=True):
        self.cid = cid
        self.scene = scene
        self.robot = robot
        self.laser = sim_cfg['laser']
        self.rng = rng
        self.noise = noise
        self.labels_on = labels
        lc = self.laser
        self.angles = lidar.beam_angles(lc['angle_min'], lc['angle_max'], lc['beams'])
        self.geom = lidar.BeamGeometry(self.angles, robot.r_mount_laser, robot.p_base_laser)
        self.period = 1.0 / lc['rate']
        self.beam_times = np.arange(len(self.angles)) * lc['time_increment']  # after the first beam
        self.cos_max_slope = math.cos(sim_cfg['ground_truth']['max_traversable_slope'])
        # indexed by body uid; the last entry (index -1: no hit) stays NONE
        self.class_lut = np.full(max(scene.body_info) + 2, ObjectClass.NONE, dtype=np.uint8)
        for uid, (cls, _) in scene.body_info.items():
            self.class_lut[uid] = cls
        self._guess = None  # the last scan's hit distances per beam, see raycaster.ray_test()
        self._hist = []
        self._index = 0

    @property
    def recording(self):
        return bool(self._hist)

    def restart(self):
        """Forget the robot's past poses (it was put somewhere else)."""
        self._hist = []

    def record(self, t):
        """Keep the last few (time, base position, rotation, spin angle) to cast scans from.

        The first record after restart() sets the next scan: the first to begin at t or later."""
        if not self._hist:
            self._index = int(math.ceil(t / self.period - 1e-9))
        p, r, _ = self.robot.base_pose()
        self._hist.append((t, p, r, self.robot.spin_angle()))
        del self._hist[:-6]

    def scan_if_due(self, t):
        """The Scan that has just ended at time t, else None."""
        if t < (self._index + 1) * self.period - 1e-9:
            return None
        scan, origins, dirs = self._scan()
        scan.ranges, scan.labels, scan.classes = self.cast(origins, dirs)
        return scan

    def _scan(self):
        """The 2D scan that began at index * period and has just ended.

        Beam i is fired time_increment * i after the first; each is cast from the base pose and
        spin angle interpolated between the physics steps around the scan.
        """
        t0 = self._index * self.period
        self._index += 1
        ta, pa, ra, phia = next(h for h in reversed(self._hist) if h[0] <= t0 + 1e-9) \
            if self._hist[0][0] <= t0 + 1e-9 else self._hist[0]
        tb, pb_, rb, phib = self._hist[-1]
        span = max(tb - ta, 1e-9)
        s = (t0 + self.beam_times - ta) / span
        phi = phia + (phib - phia) * s
        origins, dirs = self.geom.rays(s, phi, pa, ra, pb_, rb)
        phi_start = phia + (phib - phia) * (t0 - ta) / span
        phi_end = phia + (phib - phia) * (t0 + self.period - ta) / span
        half_turn = int(math.floor(phi_start / math.pi + 1e-9))
        completes = int(math.floor(phi_end / math.pi + 1e-9)) > half_turn
        return Scan(t0, None, None, None, half_turn, completes), origins, dirs

    def _cast_rays(self, origins, dirs):
        """Closest solid hit of each beam: body uid (-1 none), distance (inf none), normal."""
        n = len(origins)
        rmax = self.laser['range_max']
        guess = self._guess if self._guess is not None and len(self._guess) == n else None
        cast = ~raycaster.sky_beams(origins, dirs, rmax, self.scene.object_tops,
                                    self.scene.terrain_tops())
        uid = np.full(n, -1, np.int64)
        t = np.full(n, np.inf)
        nrm = np.zeros((n, 3))
        uid[cast], t[cast], nrm[cast] = raycaster.ray_test(
            self.cid, origins[cast], dirs[cast], rmax, None if guess is None else guess[cast])
        self._guess = t.copy()
        return uid, t, nrm

    def _plane(self, origins, dirs):
        """The scan's origin (2,) and the horizontal normal (2,) of its vertical plane."""
        u = dirs[(len(dirs) - 1) * 3 // 4]  # a horizontal beam: the plane's normal is _|_ to it
        return origins[0, :2], np.array([-u[1], u[0]]) / max(math.hypot(u[0], u[1]), 1e-9)

    def _near(self, plane, centres, radii):
        """Which things (centre (m, 2), radius (m,)) a scan could touch: within range of the
        scanner and close to its vertical scanning plane (turning by < 0.05 rad per scan)."""
        if len(centres) == 0:
            return np.zeros(0, bool)
        o, nh = plane
        rel = centres - o
        rmax = self.laser['range_max']
        return ((np.hypot(rel[:, 0], rel[:, 1]) < rmax + radii + 0.5)
                & (np.abs(rel @ nh) < radii + 0.05 * rmax + 0.5))

    def cast(self, origins, dirs):
        """Ranges (float32, +inf no return), PointLabel and ObjectClass per ray."""
        lc = self.laser
        rmax = lc['range_max']
        n = len(origins)
        uid, t_hit, nrm = self._cast_rays(origins, dirs)
        cls = self.class_lut[uid]  # uid -1 (nothing) -> the last entry, NONE
        # puddles swallow the beam; ditches relabel the ground
        puddle = ditch = None
        near_p, near_d, near_c, near_s = np.split(
            self._near(self._plane(origins, dirs), self.scene.thing_xy, self.scene.thing_r),
            self.scene.thing_split)
        if near_p.any() or near_d.any():
            g = np.nonzero(cls == ObjectClass.GROUND)[0]
            hp = origins[g] + dirs[g] * t_hit[g, None]
            for x, y, rad in self.scene.puddle_arr[near_p]:
                if puddle is None:
                    puddle = np.zeros(n, bool)
                puddle[g[(hp[:, 0] - x) ** 2 + (hp[:, 1] - y) ** 2 <= rad * rad]] = True
            for d in (d for d, ok in zip(self.scene.ditches, near_d) if ok):
                if ditch is None:
                    ditch = np.zeros(n, bool)
                ditch[g[inside_rect(hp[:, 0], hp[:, 1], d, self.scene.terrain.res)]] = True
        # porous volumes: tall grass and foliage
        limit = np.minimum(t_hit, rmax)
        if near_c.any():
            ca = self.scene.cyl_arr[near_c]
            cyl_height = self.scene.cyl_height[near_c]
            t_in, t_out = lidar.cylinder_interval(origins, dirs, ca[:, 0], ca[:, 1], ca[:, 2],
                                                  ca[:, 3], ca[:, 4])
            tv, kv = lidar.sample_volume_returns(t_in, t_out, ca[:, 5], limit, self.rng)
            got = np.nonzero(kv >= 0)[0]
            if len(got):  # the grass top follows the terrain
                hp = origins[got] + dirs[got] * tv[got, None]
                top = self.scene.terrain.height_at(hp[:, 0], hp[:, 1]) + cyl_height[kv[got]]
                bad = got[hp[:, 2] > top]
                kv[bad] = -1
                tv[bad] = np.inf
            take = tv < limit
            t_hit[take] = tv[take]
            cls[take] = self.scene.cyl_class[near_c][kv[take]]
            for m in (puddle, ditch):
                if m is not None:
                    m[take] = False
            np.minimum(limit, tv, out=limit)
        if near_s.any():
            sa = self.scene.sph_arr[near_s]
            t_in, t_out = lidar.sphere_interval(origins, dirs, sa[:, 0:3], sa[:, 3])
            tv, kv = lidar.sample_volume_returns(t_in, t_out, sa[:, 4], limit, self.rng)
            take = tv < limit
            t_hit[take] = tv[take]
            cls[take] = self.scene.sph_class[near_s][kv[take]]
            for m in (puddle, ditch):
                if m is not None:
                    m[take] = False
        if ditch is not None:
            cls[ditch] = ObjectClass.DITCH
        ranges = t_hit
        ret = np.isfinite(ranges)
        if puddle is not None:
            cls[puddle] = ObjectClass.PUDDLE
            ret &= ~puddle
        if self.noise:  # surfaces seen at grazing incidence return too little light
            cos_inc = np.where(uid >= 0, np.abs(np.einsum('ij,ij->i', nrm, dirs)), 1.0)
            lo, hi_ = math.cos(lc['dropout_incidence_none']), math.cos(lc['dropout_incidence_full'])
            p = np.minimum(np.maximum((cos_inc - lo) / (hi_ - lo), 0.0), 1.0)  # np.clip is slow
            ret &= self.rng.random(n) < p
            ranges[ret] += self.rng.normal(0.0, lc['range_noise_std'], int(np.count_nonzero(ret)))
        ranges[~ret] = np.inf
        ranges[ret & (ranges > rmax)] = np.inf
        ranges[ret & (ranges < lc['range_min'])] = -np.inf
        finite = np.isfinite(ranges)
        labels = np.full(n, PointLabel.NONTRAVERSABLE, dtype=np.uint8)
        if self.labels_on:  # the normals of misses are 0: never flat ground
            labels[(cls == ObjectClass.GROUND) & (nrm[:, 2] >= self.cos_max_slope)] = \
                PointLabel.TRAVERSABLE
        labels[~finite] = PointLabel.NONE
        cls[~finite & (cls != ObjectClass.PUDDLE)] = ObjectClass.NONE
        return ranges.astype(np.float32), labels, cls
