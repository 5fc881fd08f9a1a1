"""The pybullet simulator of Andabata in a world (no ROS): physics, drive and sensors.

Simulator.step() advances one fixed physics step and returns the sensor readings that fall
due at that step, as plain Python/numpy data; the ROS node only converts them to messages.
"""
import math

import numpy as np
import pybullet as pb
from andabata_msgs.msg import ObjectClass, PointLabel

from andabata_bullet_sim import drive, geodesy, lidar, raycaster
from andabata_bullet_sim.robot import Robot
from andabata_bullet_sim.scene import Scene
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


class Simulator:
    def __init__(self, world, urdf_path, robot_cfg, sim_cfg, seed=0, labels=True, noise=True,
                 start=None):
        """start: (x, y, yaw) overriding the world's start pose."""
        if start is None:
            start = (world.start['x'], world.start['y'], world.start['yaw'])
        self.world = world
        self.cfg = sim_cfg
        self.robot_cfg = robot_cfg
        self.labels_on = labels
        self.noise = noise
        self.rng = np.random.default_rng(seed)
        # The magnetometer's noise has a stream of its own: every other sensor's noise stays
        # what it was for a seed before imu/mag existed.
        self.mag_rng = np.random.default_rng([seed, 145])
        ph = sim_cfg['physics']
        self.rate = ph['rate']
        self.dt = 1.0 / self.rate
        self.k = 0
        self.cid = pb.connect(pb.DIRECT)
        c = self.cid
        pb.setGravity(0, 0, -ph['gravity'], physicsClientId=c)
        pb.setPhysicsEngineParameter(fixedTimeStep=self.dt, numSolverIterations=ph['solver_iterations'],
                                     numSubSteps=0, deterministicOverlappingPairs=1,
                                     physicsClientId=c)
        self.scene = Scene(c, world, sim_cfg)
        self._guess = None  # the last scan's hit distances per beam, see ray_test()
        self.robot = Robot(c, urdf_path, robot_cfg, sim_cfg, self.scene.terrain_uids)
        self._setup_sensors()
        ok, msg = self.reset_pose(start[0], start[1], start[2], settle=True)
        if not ok:
            raise ValueError('start %s' % msg)

    def reset_pose(self, x, y, yaw, settle=False):
        """Put the robot at rest on the terrain at (x, y, yaw). Returns (ok, message).

        settle=True (at start-up) runs the physics until the robot rests on its wheels and
        restarts the clock at 0; otherwise the clock and the scanner keep running.
        """
        hx, hy = self.world.extent[0] / 2, self.world.extent[1] / 2
        if not all(map(math.isfinite, (x, y, yaw))):
            return False, 'pose (%r, %r, %r) is not finite' % (x, y, yaw)
        if not (abs(x) <= hx and abs(y) <= hy):
            return False, 'pose (%g, %g) is outside the world extent %r' % (x, y, self.world.extent)
        a = np.linspace(0, 2 * math.pi, 13)
        g = float(np.max(self.scene.terrain.height_at(
            np.concatenate([[x], x + 0.45 * np.cos(a)]), np.concatenate([[y], y + 0.45 * np.sin(a)]))))
        self.robot.place(x, y, g + 0.02, yaw)
        self.cmd = (0.0, 0.0)
        self.cmd_time = -math.inf
        self._prev_vel = None
        self._hist = []
        if settle:
            for _ in range(int(round(self.cfg['physics']['settle_time'] * self.rate))):
                self._physics_step(spin=False)
            self.robot.stop_spin()
            self.k = 0
            self._hist = []
            self.cmd_time = -math.inf
            self.scans_completed = 0
        return True, 'robot at (%.2f, %.2f), yaw %.2f rad' % (x, y, yaw)

    # --- driving ----------------------------------------------------------------------
    @property
    def time(self):
        return self.k * self.dt

    def command(self, v, w):
        """A cmd_vel. Non-finite input stops the robot and returns False."""
        if not (math.isfinite(v) and math.isfinite(w)):
            self.cmd = (0.0, 0.0)
            self.cmd_time = -math.inf
            return False
        self.cmd = (float(v), float(w))
        self.cmd_time = self.time
        return True

    def tread_setpoints(self):
        if self.time - self.cmd_time > self.cfg['physics']['cmd_timeout']:
            return 0.0, 0.0  # the motor driver's watchdog
        rc = self.robot_cfg
        return drive.tread_setpoints(self.cmd[0], self.cmd[1], rc['y_icr'], rc['v_max'])

    def _physics_step(self, spin=True):
        self.robot.actuate(*self.tread_setpoints(), spin=spin)
        if self.scene.walkers:  # where they are at the end of this step
            self.scene.move_walkers(self.time + self.dt)
        pb.stepSimulation(physicsClientId=self.cid)

    # --- sensors ----------------------------------------------------------------------
    def _setup_sensors(self):
        lc = self.cfg['laser']
        self.angles = lidar.beam_angles(lc['angle_min'], lc['angle_max'], lc['beams'])
        self.geom = lidar.BeamGeometry(self.angles, self.robot.r_mount_laser,
                                       self.robot.p_base_laser)
        self.every = {s: int(round(self.rate / self.cfg[s]['rate']))
                      for s in ('joint_states', 'imu', 'gps', 'ground_truth')}
        self.every['collisions'] = int(round(self.rate / self.cfg['ground_truth']['collision_rate']))
        self.scan_period = 1.0 / lc['rate']
        self.beam_dt = lc['time_increment']
        self.beam_times = np.arange(len(self.angles)) * self.beam_dt  # after the first beam
        d = self.world.datum
        gc = self.cfg['gps']
        self.gps = geodesy.GpsModel(d['latitude'], d['longitude'], d['altitude'],
                                    gc['noise_std'] if self.noise else 0.0, gc['resolution'],
                                    gc['altitude_noise_std'] if self.noise else 0.0, self.rng)
        self.cos_max_slope = math.cos(self.cfg['ground_truth']['max_traversable_slope'])
        # indexed by body uid; the last entry (index -1: no hit) stays NONE
        self.class_lut = np.full(max(self.scene.body_info) + 2, ObjectClass.NONE, dtype=np.uint8)
        for uid, (cls, _) in self.scene.body_info.items():
            self.class_lut[uid] = cls

    def _record(self):
        """Keep the last few (time, base position, rotation, spin angle) for the scanner."""
        p, r, _ = self.robot.base_pose()
        self._hist.append((self.time, p, r, self.robot.spin_angle()))
        del self._hist[:-6]

    def step(self):
        """Advance one physics step; return {name: reading} of what falls due now."""
        if not self._hist:
            self._record()
            self._scan_index = int(math.ceil(self.time / self.scan_period - 1e-9))
        self._physics_step()
        self.k += 1
        self._record()
        out = {}
        e = self.every
        if self.time >= (self._scan_index + 1) * self.scan_period - 1e-9:
            scan, origins, dirs = self._scan()
            scan.ranges, scan.labels, scan.classes = self.cast(origins, dirs)
            out['scan'] = scan
        if self.k % e['joint_states'] == 0:
            out['joint_states'] = self.robot.joint_states()
        if self.k % e['imu'] == 0:
            out['imu'] = self._imu()
        if self.k % e['gps'] == 0:
            p, _, _ = self.robot.base_pose()
            out['gps'] = self.gps.measure(*p)
        if self.k % e['ground_truth'] == 0:
            out['ground_truth'] = self.ground_truth()
        if self.k % e['collisions'] == 0:
            out['collisions'] = self.collisions()
        return out

    def _imu(self):
        p, rm, q = self.robot.base_pose()
        lin, ang = self.robot.velocity()
        lin = np.array(lin)
        roll, pitch, yaw = pb.getEulerFromQuaternion(q)
        n = self.noise
        ic, mc = self.cfg['imu'], self.cfg['magnetometer']
        # The phone's magnetometer: the Earth's field (ENU) in the body (imu_link = base_link).
        d, h = mc['declination'], mc['field_horizontal']
        field = rm.T @ np.array([h * math.sin(d), h * math.cos(d), mc['field_up']])
        if n:
            field = field + self.mag_rng.normal(0, mc['noise_std'], 3)
        yaw += d  # a phone's orientation is referred to magnetic north as well
        rp = ic['roll_pitch_noise_std'] if n else 0.0
        roll += self.rng.normal(0, rp) if n else 0.0
        pitch += self.rng.normal(0, rp) if n else 0.0
        yaw += self.rng.normal(0, ic['yaw_noise_std']) if n else 0.0
        yaw = math.atan2(math.sin(yaw), math.cos(yaw))
        gyro = rm.T @ np.array(ang)
        if n:
            gyro = gyro + self.rng.normal(0, ic['gyro_noise_std'], 3)
        dt = self.every['imu'] * self.dt
        acc_w = np.zeros(3) if self._prev_vel is None else (lin - self._prev_vel) / dt
        self._prev_vel = lin
        acc = rm.T @ (acc_w + np.array([0, 0, self.cfg['physics']['gravity']]))
        if n:
            acc = acc + self.rng.normal(0, ic['accel_noise_std'], 3)
        return {'orientation': pb.getQuaternionFromEuler((roll, pitch, yaw)),
                'angular_velocity': gyro, 'linear_acceleration': acc, 'magnetic_field': field}

    def ground_truth(self):
        """Base pose (position, quaternion xyzw) and twist in the base frame."""
        p, rm, q = self.robot.base_pose()
        lin, ang = self.robot.velocity()
        ang = np.array(ang)
        wx, wy, wz = ang
        bx, by, bz = rm @ self.robot.base_inertial  # from the centre of mass to base_link
        v_base = np.array(lin) - (wy * bz - wz * by, wz * bx - wx * bz, wx * by - wy * bx)
        return {'position': p, 'orientation': q, 'linear': rm.T @ v_base, 'angular': rm.T @ ang}

    def collisions(self):
        """[(name, ObjectClass, contact point (3,), normal force [N])] for non-ground contacts."""
        out = {}
        for cp in pb.getContactPoints(bodyA=self.robot.uid, physicsClientId=self.cid):
            other = cp[2]
            if other in self.scene.terrain_uids or other == self.robot.uid:
                continue
            cls, name = self.scene.body_info.get(other, (ObjectClass.NONE, 'unknown'))
            prev = out.get(name)
            if prev is None or cp[9] > prev[3]:
                out[name] = (name, cls, np.array(cp[6]), cp[9])
        return list(out.values())

    def _scan(self):
        """The 2D scan that began at scan_index * scan_period and has just ended.

        Beam i is fired time_increment * i after the first; each is cast from the base pose and
        spin angle interpolated between the physics steps around the scan.
        """
        t0 = self._scan_index * self.scan_period
        self._scan_index += 1
        ta, pa, ra, phia = next(h for h in reversed(self._hist) if h[0] <= t0 + 1e-9) \
            if self._hist[0][0] <= t0 + 1e-9 else self._hist[0]
        tb, pb_, rb, phib = self._hist[-1]
        n = len(self.angles)
        span = max(tb - ta, 1e-9)
        s = (t0 + self.beam_times - ta) / span
        phi = phia + (phib - phia) * s
        origins, dirs = self.geom.rays(s, phi, pa, ra, pb_, rb)
        phi_start = phia + (phib - phia) * (t0 - ta) / span
        phi_end = phia + (phib - phia) * (t0 + self.scan_period - ta) / span
        half_turn = int(math.floor(phi_start / math.pi + 1e-9))
        completes = int(math.floor(phi_end / math.pi + 1e-9)) > half_turn
        self.scans_completed += 1
        return Scan(t0, None, None, None, half_turn, completes), origins, dirs

    def _cast_rays(self, origins, dirs):
        """Closest solid hit of each beam: body uid (-1 none), distance (inf none), normal."""
        n = len(origins)
        rmax = self.cfg['laser']['range_max']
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
        rmax = self.cfg['laser']['range_max']
        return ((np.hypot(rel[:, 0], rel[:, 1]) < rmax + radii + 0.5)
                & (np.abs(rel @ nh) < radii + 0.05 * rmax + 0.5))

    def cast(self, origins, dirs):
        """Ranges (float32, +inf no return), PointLabel and ObjectClass per ray."""
        lc = self.cfg['laser']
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

    def close(self):
        if self.cid is not None and pb.isConnected(self.cid):
            pb.disconnect(self.cid)
        self.cid = None
