"""The pybullet simulator of Andabata in a world (no ROS): physics, drive and sensors.

Simulator.step() advances one fixed physics step and returns the sensor readings that fall
due at that step, as plain Python/numpy data; the ROS node only converts them to messages.
"""
import math
import os

import numpy as np
import pybullet as pb
from andabata_msgs.msg import ObjectClass, PointLabel

from andabata_bullet_sim import drive, geodesy, lidar, raycaster
from andabata_bullet_sim.raycaster import GRASS, ROBOT, SOLID
from andabata_bullet_sim.scene import Scene
from andabata_bullet_sim.world import inside_rect


WHEELS = ('front_left', 'front_right', 'rear_left', 'rear_right')


def quat_to_matrix(q):
    return np.array(pb.getMatrixFromQuaternion(q)).reshape(3, 3)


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
        self._load_robot(urdf_path)
        self._setup_sensors()
        self.k = 0
        self.susp_force = [0.0] * 4
        self._susp_qd_prev = [0.0] * 4
        self._motors = None  # the wheel and spin motor targets last sent to Bullet
        self._pose = None  # base_pose() of the current step
        self._parked = False
        ok, msg = self.reset_pose(start[0], start[1], start[2], settle=True)
        if not ok:
            raise ValueError('start %s' % msg)

    # --- robot ------------------------------------------------------------------------
    def _load_robot(self, urdf_path):
        c = self.cid
        if not os.path.isfile(urdf_path):
            raise FileNotFoundError('URDF not found: %s' % urdf_path)
        self.robot = pb.loadURDF(urdf_path, [0, 0, 1], flags=pb.URDF_USE_INERTIA_FROM_FILE,
                                 physicsClientId=c)
        r = self.robot
        self.joint = {}
        self.link = {}
        for j in range(pb.getNumJoints(r, physicsClientId=c)):
            info = pb.getJointInfo(r, j, physicsClientId=c)
            self.joint[info[1].decode()] = j
            self.link[info[12].decode()] = j
        self.link['base_link'] = -1
        for j in range(-1, pb.getNumJoints(r, physicsClientId=c)):
            pb.setCollisionFilterGroupMask(r, j, ROBOT, SOLID | GRASS, physicsClientId=c)
        self.wheel_j = [self.joint[w + '_wheel'] for w in WHEELS]
        self.susp_j = [self.joint[w + '_suspension'] for w in WHEELS]
        self.spin_j = self.joint['laser_rotation']
        self.left_j = [self.joint['front_left_wheel'], self.joint['rear_left_wheel']]
        self.right_j = [self.joint['front_right_wheel'], self.joint['rear_right_wheel']]
        ph = self.cfg['physics']
        self.wheel_index = {j: k for k, j in enumerate(self.wheel_j)}
        for j in self.wheel_j:  # their friction on the terrain is _tyre_forces()
            pb.changeDynamics(r, j, lateralFriction=0.0, rollingFriction=0.0,
                              spinningFriction=0.0, physicsClientId=c)
        # joint forces replace the default motors of the suspension
        pb.setJointMotorControlArray(r, self.susp_j, pb.VELOCITY_CONTROL, forces=[0.0] * 4,
                                     physicsClientId=c)
        for j in range(pb.getNumJoints(r, physicsClientId=c)):
            pb.changeDynamics(r, j, jointDamping=0.0, linearDamping=0.0, angularDamping=0.0,
                              physicsClientId=c)
        masses = {name: pb.getDynamicsInfo(r, j, physicsClientId=c)[0] for name, j in self.link.items()}
        self.total_mass = sum(masses.values())
        unsprung = sum(masses[w + '_wheel_link'] + masses[w + '_suspension_link'] for w in WHEELS)
        self.preload = (self.total_mass - unsprung) * ph['gravity'] / 4.0
        self.base_inertial = np.array(pb.getDynamicsInfo(r, -1, physicsClientId=c)[3])
        # the scanner's pose on the base, read from the URDF at phi = 0
        pb.resetBasePositionAndOrientation(r, [0, 0, 0], [0, 0, 0, 1], physicsClientId=c)
        pb.resetJointState(r, self.spin_j, 0.0, physicsClientId=c)
        ls = pb.getLinkState(r, self.link['laser_link'], computeForwardKinematics=1, physicsClientId=c)
        com = np.array(pb.getBasePositionAndOrientation(r, physicsClientId=c)[0])
        self.p_base_laser = np.array(ls[4]) - (com - self.base_inertial)
        self.r_mount_laser = quat_to_matrix(ls[5])
        jinfo = pb.getJointInfo(r, self.spin_j, physicsClientId=c)
        if np.linalg.norm(np.array(jinfo[13]) - [0, 0, 1]) > 1e-6 or \
                np.linalg.norm(self.p_base_laser[:2]) > 1e-6:
            raise ValueError('laser_rotation must spin about base z through the optical centre')
        gi = pb.getLinkState(r, self.link['imu_link'], computeForwardKinematics=1, physicsClientId=c)
        if np.linalg.norm(np.array(gi[5]) - [0, 0, 0, 1]) > 1e-6:
            raise ValueError('imu_link must be aligned with base_link')
        self.wheel_radius = self.robot_cfg['wheel_radius']
        self.treads = drive.FirstOrderTreads(self.robot_cfg['tread_time_constant'], self.dt)
        self.spin_rate = math.pi / self.cfg['laser']['half_turn_period']

    def base_pose(self):
        """Position (3,), rotation matrix and quaternion of the base_link frame in the world."""
        if self._pose is None:  # kept until the next physics step or teleport
            p, q = pb.getBasePositionAndOrientation(self.robot, physicsClientId=self.cid)
            r = quat_to_matrix(q)
            self._pose = (np.array(p) - r @ self.base_inertial, r, q)
        return self._pose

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
        c, r = self.cid, self.robot
        a = np.linspace(0, 2 * math.pi, 13)
        g = float(np.max(self.scene.terrain.height_at(
            np.concatenate([[x], x + 0.45 * np.cos(a)]), np.concatenate([[y], y + 0.45 * np.sin(a)]))))
        q = pb.getQuaternionFromEuler((0, 0, yaw))
        rm = quat_to_matrix(q)
        pb.resetBasePositionAndOrientation(
            r, (np.array([x, y, g + 0.02]) + rm @ self.base_inertial).tolist(), q, physicsClientId=c)
        pb.resetBaseVelocity(r, [0, 0, 0], [0, 0, 0], physicsClientId=c)
        self._pose = None
        for j in self.wheel_j + self.susp_j:
            pb.resetJointState(r, j, 0.0, 0.0, physicsClientId=c)
        self.treads.reset()
        self._motors = None
        self.cmd = (0.0, 0.0)
        self.cmd_time = -math.inf
        self._prev_vel = None
        self._hist = []
        if settle:
            for _ in range(int(round(self.cfg['physics']['settle_time'] * self.rate))):
                self._physics_step(spin=False)
            pb.resetJointState(r, self.spin_j, 0.0, 0.0, physicsClientId=c)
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
        c, r = self.cid, self.robot
        ph = self.cfg['physics']
        sl, sr = self.tread_setpoints()
        vl, vr = self.treads.step(sl, sr)
        wl, wr = vl / self.wheel_radius, vr / self.wheel_radius
        if (wl, wr, spin) != self._motors:  # Bullet keeps motor targets from step to step
            self._motors = (wl, wr, spin)
            pb.setJointMotorControlArray(r, self.left_j + self.right_j, pb.VELOCITY_CONTROL,
                                         targetVelocities=[wl, wl, wr, wr],
                                         forces=[ph['wheel_max_torque']] * 4, physicsClientId=c)
            pb.setJointMotorControl2(r, self.spin_j, pb.VELOCITY_CONTROL,
                                     targetVelocity=self.spin_rate if spin else 0.0, force=50.0,
                                     physicsClientId=c)
        k, d, pre = ph['suspension_stiffness'], ph['suspension_damping'], self.preload
        js = pb.getJointStates(r, self.susp_j, physicsClientId=c)
        qd = [st[1] for st in js]
        # explicit damping on the raw joint speed chatters at the step rate against the
        # wheel contact; the mean of the last two speeds has no gain at that frequency
        self.susp_force = [-(pre + k * st[0]) - d * (0.5 * (v + v_prev))
                           for st, v, v_prev in zip(js, qd, self._susp_qd_prev)]
        self._susp_qd_prev = qd
        pb.setJointMotorControlArray(r, self.susp_j, pb.TORQUE_CONTROL, forces=self.susp_force,
                                     physicsClientId=c)
        parked = sl == 0.0 and sr == 0.0 and abs(vl) < 1e-3 and abs(vr) < 1e-3
        if parked != self._parked:
            # stopped treads hold the robot with Bullet's static friction: the regularised
            # law alone would let a parked robot creep down a slope
            self._parked = parked
            for j in self.wheel_j:
                pb.changeDynamics(r, j, lateralFriction=ph['friction'] if parked else 0.0,
                                  physicsClientId=c)
        if not parked:
            self._tyre_forces()
        if self.scene.walkers:  # where they are at the end of this step
            self.scene.move_walkers(self.time + self.dt)
        pb.stepSimulation(physicsClientId=c)
        self._pose = None

    def _tyre_forces(self):
        """Isotropic, regularised Coulomb friction of the wheels on the terrain.

        Bullet's multibody friction clamps two directions separately (a pyramid), which makes
        skid steering turn erratically; an isotropic law F = -mu N s / sqrt(|s|^2 + eps^2) on
        the slip velocity s gives the ICR of a square skid-steer base at (a^2 + b^2) / b.
        The normal forces are those of the previous step.
        """
        c, r = self.cid, self.robot
        cps = [cp for cp in pb.getContactPoints(bodyA=r, physicsClientId=c)
               if cp[2] in self.scene.terrain_uids]
        if not cps:
            return
        mu = self.cfg['physics']['friction']
        eps2 = self.cfg['physics']['slip_regularisation'] ** 2
        states = pb.getLinkStates(r, self.wheel_j, computeLinkVelocity=1, physicsClientId=c)
        for cp in cps:  # scalar arithmetic: numpy is slower than Python on 3-vectors
            k = self.wheel_index.get(cp[3])
            if k is None or cp[9] <= 0.0:
                continue
            st = states[k]
            px, py, pz = cp[5]
            nx, ny, nz = cp[7]
            cx, cy, cz = st[0]
            vx, vy, vz = st[6]
            wx, wy, wz = st[7]
            rx, ry, rz = px - cx, py - cy, pz - cz
            vx += wy * rz - wz * ry
            vy += wz * rx - wx * rz
            vz += wx * ry - wy * rx
            vn = vx * nx + vy * ny + vz * nz
            sx, sy, sz = vx - vn * nx, vy - vn * ny, vz - vn * nz
            g = -mu * cp[9] / math.sqrt(sx * sx + sy * sy + sz * sz + eps2)
            pb.applyExternalForce(r, cp[3], (g * sx, g * sy, g * sz), cp[5], pb.WORLD_FRAME,
                                  physicsClientId=c)

    # --- sensors ----------------------------------------------------------------------
    def _setup_sensors(self):
        lc = self.cfg['laser']
        self.angles = lidar.beam_angles(lc['angle_min'], lc['angle_max'], lc['beams'])
        self.geom = lidar.BeamGeometry(self.angles, self.r_mount_laser, self.p_base_laser)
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

    def spin_angle(self):
        return pb.getJointState(self.robot, self.spin_j, physicsClientId=self.cid)[0]

    def _record(self):
        """Keep the last few (time, base position, rotation, spin angle) for the scanner."""
        p, r, _ = self.base_pose()
        self._hist.append((self.time, p, r, self.spin_angle()))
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
            out['joint_states'] = self.joint_states()
        if self.k % e['imu'] == 0:
            out['imu'] = self._imu()
        if self.k % e['gps'] == 0:
            p, _, _ = self.base_pose()
            out['gps'] = self.gps.measure(*p)
        if self.k % e['ground_truth'] == 0:
            out['ground_truth'] = self.ground_truth()
        if self.k % e['collisions'] == 0:
            out['collisions'] = self.collisions()
        return out

    def joint_states(self):
        c, r = self.cid, self.robot
        names = ['laser_rotation'] + [w + '_wheel' for w in WHEELS] + [w + '_suspension' for w in WHEELS]
        js = pb.getJointStates(r, [self.spin_j] + self.wheel_j + self.susp_j, physicsClientId=c)
        pos = [s[0] for s in js]
        vel = [s[1] for s in js]
        eff = [0.0] + [s[3] for s in js[1:5]] + list(self.susp_force)
        return names, pos, vel, eff

    def _imu(self):
        p, rm, q = self.base_pose()
        lin, ang = pb.getBaseVelocity(self.robot, physicsClientId=self.cid)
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
        p, rm, q = self.base_pose()
        lin, ang = pb.getBaseVelocity(self.robot, physicsClientId=self.cid)
        ang = np.array(ang)
        wx, wy, wz = ang
        bx, by, bz = rm @ self.base_inertial  # from the centre of mass to base_link
        v_base = np.array(lin) - (wy * bz - wz * by, wz * bx - wx * bz, wx * by - wy * bx)
        return {'position': p, 'orientation': q, 'linear': rm.T @ v_base, 'angular': rm.T @ ang}

    def collisions(self):
        """[(name, ObjectClass, contact point (3,), normal force [N])] for non-ground contacts."""
        out = {}
        for cp in pb.getContactPoints(bodyA=self.robot, physicsClientId=self.cid):
            other = cp[2]
            if other in self.scene.terrain_uids or other == self.robot:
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
